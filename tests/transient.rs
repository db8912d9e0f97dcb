//! Rotor time responses at constant speed against the exact harmonic steady state, the two AMB
//! treatments, the static part (errata E13) and the errors.

use crate::common::amb_rotor;
use num_complex::Complex64;
use rotordyn::analysis::{SupportDynamics, TransientStart};
use rotordyn::post::Window;
use rotordyn::*;

/// A flexible 0.6 m shaft with a 10 kg disk at node 3 on two linear bearings, Rayleigh damped.
fn flexible_rotor() -> (Rotor, GlobalMatrix) {
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
        .disk(3, Disk::new(10.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(1e7, 2e3).unwrap())
        .support(6, LinearBearing::isotropic(1e7, 2e3).unwrap())
        .build()
        .unwrap();
    let (rayleigh, _) = RayleighDamping::from_rotor(&rotor, 0.0, 0.05, 0.05).unwrap();
    let c = rayleigh.matrix(&rotor, RayleighBasis::Structural).unwrap();
    (rotor, c)
}

/// The exact synchronous response to `unbalance` with the extra damping `c`.
fn harmonic(
    rotor: &Rotor,
    c: &GlobalMatrix,
    unbalance: &UnbalanceLoad,
    speed: f64,
) -> Vec<Complex64> {
    HarmonicResponse::new(rotor)
        .unwrap()
        .damping(c)
        .unwrap()
        .unbalance(unbalance, speed)
        .unwrap()
}

/// Largest deviation of the recorded `dof` at `node` from its static part plus
/// `Re(Q e^{jΩt})` \[m or rad\].
fn dof_deviation(h: &TimeHistory, q: &[Complex64], node: usize, dof: Dof) -> f64 {
    let k = h.nodes.iter().position(|&n| n == node).unwrap();
    let static_part = match dof {
        Dof::X => h.static_displacement[k][0],
        Dof::Y => h.static_displacement[k][1],
        Dof::ThetaX => h.static_rotation[k][0],
        _ => h.static_rotation[k][1],
    };
    let amplitude = q[dof.global(node)];
    let samples = h.samples(node, dof).unwrap();
    h.times
        .iter()
        .zip(samples)
        .fold(0.0, |worst: f64, (&t, &v)| {
            let e = Complex64::from_polar(1.0, h.speed * t);
            worst.max((v - static_part - (amplitude * e).re).abs())
        })
}

/// Largest deviation of the recorded (x, y) at `node` from `Re(Q e^{jΩt})`, relative to |Q_x|.
fn deviation(h: &TimeHistory, q: &[Complex64], node: usize) -> f64 {
    let worst = dof_deviation(h, q, node, Dof::X).max(dof_deviation(h, q, node, Dof::Y));
    worst / q[Dof::X.global(node)].norm()
}

/// log2 of successive error ratios for halved time steps.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// The deviations from the harmonic solution `q` at `node` in the last of `revolutions` at
/// `speed` for each number of steps per revolution, asserting the convergence order
/// `order` ± 0.2.
fn assert_order(
    response: TimeResponse<'_>,
    q: &[Complex64],
    node: usize,
    revolutions: f64,
    steps: [usize; 3],
    order: f64,
) -> Vec<f64> {
    let errors: Vec<f64> = steps
        .iter()
        .map(|&n| {
            let h = response
                .clone()
                .gravity(false)
                .steps_per_revolution(n)
                .revolutions(revolutions)
                .discard_revolutions(revolutions - 1.0)
                .output_nodes(vec![node])
                .run()
                .unwrap();
            deviation(&h, q, node)
        })
        .collect();
    for p in orders(&errors) {
        assert!((p - order).abs() < 0.2, "order {p} from errors {errors:?}");
    }
    errors
}

/// The frozen response of `rotor` (damped by `c`) at 300 rad/s to a 1e-4 kg·m unbalance at
/// node 3, and its harmonic solution.
fn frozen_unbalance(rotor: &Rotor, c: GlobalMatrix) -> (TimeResponse<'_>, Vec<Complex64>) {
    let speed = 300.0;
    let unbalance = UnbalanceLoad::new(rotor, vec![Unbalance::disk(3, 10.0, 1e-5, 0.3)]).unwrap();
    let q = harmonic(rotor, &c, &unbalance, speed);
    let response = TimeResponse::new(rotor, speed)
        .support_dynamics(SupportDynamics::Frozen)
        .damping(c)
        .unbalance(unbalance);
    (response, q)
}

#[test]
fn frozen_response_converges_to_the_harmonic_solution_at_second_order() {
    let (rotor, c) = flexible_rotor();
    let (response, q) = frozen_unbalance(&rotor, c);
    let errors = assert_order(response, &q, 3, 60.0, [16, 32, 64], 2.0);
    assert!(errors[2] < 2e-3, "{errors:?}");
}

#[test]
fn exact_closed_loop_response_converges_to_the_harmonic_solution_at_second_order() {
    // The harmonic solution uses the AMB impedance Z(jΩ) in the frequency domain; the time
    // response integrates the controller, amplifier and Padé states. A little stiffness-
    // proportional damping (ξ = 1 % at the stiff shaft's 6.4e6 rad/s, 1e-6 at Ω) lets the
    // shaft modes excited by the start from rest decay: the trapezoidal rule does not damp them.
    let rotor = amb_rotor();
    let speed = 838.0;
    let c = RayleighDamping {
        eta: 0.0,
        beta: 3e-9,
    }
    .matrix(&rotor, RayleighBasis::Structural)
    .unwrap();
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(2, 1.0, 1e-4, 0.0)]).unwrap();
    let q = harmonic(&rotor, &c, &unbalance, speed);
    let response = TimeResponse::new(&rotor, speed)
        .damping(c)
        .unbalance(unbalance);
    assert_order(response, &q, 2, 40.0, [64, 128, 256], 2.0);
}

#[test]
fn both_treatments_agree_on_frequency_independent_bearings() {
    // Newmark average acceleration is the trapezoidal rule on [q, q̇]: identical up to round-off.
    let (rotor, c) = flexible_rotor();
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(3, 10.0, 1e-5, 0.0)]).unwrap();
    let run = |d| {
        TimeResponse::new(&rotor, 500.0)
            .support_dynamics(d)
            .damping(c.clone())
            .unbalance(unbalance.clone())
            .revolutions(3.0)
            .run()
            .unwrap()
    };
    let (a, b) = (run(SupportDynamics::Frozen), run(SupportDynamics::Exact));
    let scale = a.x[3].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (xa, xb) in a.x.iter().flatten().zip(b.x.iter().flatten()) {
        assert!((xa - xb).abs() < 1e-9 * scale, "{xa} vs {xb}");
    }
    assert_eq!(a.static_displacement, b.static_displacement);
}

#[test]
fn a_steady_state_start_is_on_the_harmonic_solution_from_the_first_step() {
    // The discrete steady state is the exact one at ω_h = (2/Δt) tan(ΩΔt/2): with 1024 steps
    // per revolution ω_h/Ω − 1 = 3.1e-6, so the history equals Re(Q e^{jΩt}) to ~1e-5.
    let (rotor, c) = flexible_rotor();
    let speed = 300.0;
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(3, 10.0, 1e-5, 0.0)]).unwrap();
    let q = harmonic(&rotor, &c, &unbalance, speed);
    for d in [SupportDynamics::Frozen, SupportDynamics::Exact] {
        let h = TimeResponse::new(&rotor, speed)
            .support_dynamics(d)
            .damping(c.clone())
            .unbalance(unbalance.clone())
            .start(TransientStart::SteadyState)
            .revolutions(2.0)
            .run()
            .unwrap();
        let e = deviation(&h, &q, 3);
        assert!(e < 2e-5, "{d:?}: {e}");
    }
}

#[test]
fn magnetic_bearing_rotor_starts_on_the_closed_loop_steady_state() {
    let rotor = amb_rotor();
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(2, 1.0, 1e-4, 0.0)]).unwrap();
    let q = HarmonicResponse::new(&rotor)
        .unwrap()
        .unbalance(&unbalance, 838.0)
        .unwrap();
    let h = TimeResponse::new(&rotor, 838.0)
        .gravity(false)
        .unbalance(unbalance)
        .start(TransientStart::SteadyState)
        .revolutions(3.0)
        .run()
        .unwrap();
    assert!(deviation(&h, &q, 2) < 2e-5);
}

#[test]
fn gravity_through_the_exact_loop_settles_on_the_consistent_static_state() {
    // Gravity applied as a time load (no superposed static part) and integrated with the
    // controller states: integral action drives the sensors to zero (errata E13). Frozen
    // coefficients settle at the sag W / K_amb(Ω) of the frozen statics instead.
    let rotor = amb_rotor();
    let speed = 838.0;
    let weight = rotor.gravity_load();
    let gravity = |_t: f64, f: &mut [f64]| f.copy_from_slice(&weight);
    let frozen_statics = Statics::new(&rotor)
        .support_model(StaticSupportModel::FrozenAt { frequency: speed })
        .solve()
        .unwrap();
    let sag = frozen_statics.displacements[0][1];
    assert!(sag < -1e-6, "{sag}");
    let settle = |d| {
        let h = TimeResponse::new(&rotor, speed)
            .support_dynamics(d)
            .gravity(false)
            .steps_per_revolution(64)
            .revolutions(400.0)
            .discard_revolutions(399.0)
            .output_nodes(vec![0, 2])
            .run_with_load(Some(gravity))
            .unwrap();
        h.orbit(0).unwrap().centre[1]
    };
    let exact = settle(SupportDynamics::Exact);
    assert!(exact.abs() < 1e-3 * sag.abs(), "{exact} vs sag {sag}");
    let frozen = settle(SupportDynamics::Frozen);
    assert!((frozen - sag).abs() < 1e-6 * sag.abs(), "{frozen} vs {sag}");
}

#[test]
fn the_static_part_follows_the_chosen_static_model() {
    let rotor = paper::rotor(3.0).unwrap();
    let speed = 838.0;
    let history = |model| {
        TimeResponse::new(&rotor, speed)
            .support_dynamics(SupportDynamics::Frozen)
            .static_support_model(model)
            .revolutions(1.0)
            .output_nodes(paper::AMB_NODES.to_vec())
            .run()
            .unwrap()
    };
    // Consistent: the bearings hold their sensors (collocated) at zero.
    let consistent = history(StaticSupportModel::Consistent);
    for s in &consistent.static_displacement {
        assert!(s[0].abs() < 1e-15 && s[1].abs() < 1e-15, "{s:?}");
    }
    // Frozen: the sag of the frozen statics, ~W / K_amb(838).
    let model = StaticSupportModel::FrozenAt { frequency: speed };
    let frozen = history(model);
    let statics = Statics::new(&rotor).support_model(model).solve().unwrap();
    for (s, &node) in frozen.static_displacement.iter().zip(&paper::AMB_NODES) {
        assert_eq!(s[1], statics.displacements[node][1]);
        assert!(s[1] < -1e-6);
    }
    // Without a time-varying load the rotor stays on its static state.
    for (k, xs) in frozen.y.iter().enumerate() {
        for v in xs {
            assert!((v - frozen.static_displacement[k][1]).abs() < 1e-18);
        }
    }
}

#[test]
fn thermal_bows_in_both_frames() {
    // A uniform thermal curvature over the whole shaft (E9 consistent load).
    let (rotor, c) = flexible_rotor();
    let speed = 400.0;
    let ei = rotor.elements()[0].youngs_modulus * rotor.elements()[0].section.second_moment();
    let moments = vec![ThermalMoment::from_curvature(ei, 0.0, 1e-4); rotor.n_nodes()];
    let bow = ThermalLoad::at_nodes(&rotor, moments).unwrap();
    let run = |load: ThermalLoad| {
        TimeResponse::new(&rotor, speed)
            .support_dynamics(SupportDynamics::Frozen)
            .gravity(false)
            .damping(c.clone())
            .thermal(load)
            .start(TransientStart::SteadyState)
            .revolutions(2.0)
            .output_nodes(vec![3])
            .run()
            .unwrap()
    };
    // Stator-fixed: a static bow, the orbit centre moves toward +y by κL²/8 = 4.5 µm.
    let fixed = run(bow.clone());
    let centre = fixed.orbit(3).unwrap().centre;
    assert!(
        (centre[1] - 1e-4 * 0.36 / 8.0).abs() < 1e-9 * 4.5e-6,
        "{centre:?}"
    );
    assert!(centre[0].abs() < 1e-18);
    // Rotor-fixed: a 1X response equal to the harmonic solution of the bow's amplitude.
    let rotating = run(bow.clone().frame(ThermalFrame::RotorFixed));
    let (_, amplitude) = bow
        .frame(ThermalFrame::RotorFixed)
        .static_and_harmonic(&rotor)
        .unwrap();
    let q = HarmonicResponse::new(&rotor)
        .unwrap()
        .damping(&c)
        .unwrap()
        .solve(speed, &amplitude)
        .unwrap();
    assert!(deviation(&rotating, &q, 3) < 2e-5);
    let spectrum = rotating.spectrum(3, Dof::Y, Window::Rectangular).unwrap();
    let peak = spectrum.dominant().unwrap();
    assert!((peak.frequency - speed).abs() <= spectrum.resolution());
}

#[test]
fn paper_rotor_frozen_response_reaches_the_harmonic_amplitude() {
    // The paper's treatment (frozen K_amb, C_amb at 838 rad/s, no Rayleigh damping): after the
    // transient the disk orbit is the harmonic solution's, 3.24 µm.
    let rotor = paper::rotor(3.0).unwrap();
    let speed = 838.0;
    let unbalance = UnbalanceLoad::new(
        &rotor,
        vec![Unbalance::disk(paper::DISK_NODE, 4.8, 5e-5, 0.0)],
    )
    .unwrap();
    let q = HarmonicResponse::new(&rotor)
        .unwrap()
        .unbalance(&unbalance, speed)
        .unwrap();
    let h = TimeResponse::new(&rotor, speed)
        .support_dynamics(SupportDynamics::Frozen)
        .unbalance(unbalance)
        .revolutions(30.0)
        .discard_revolutions(20.0)
        .output_nodes(vec![paper::DISK_NODE])
        .run()
        .unwrap();
    let amplitude = q[Dof::X.global(paper::DISK_NODE)].norm();
    assert!((amplitude - 3.241e-6).abs() < 1e-9, "{amplitude}");
    let orbit = h.orbit(paper::DISK_NODE).unwrap();
    for p2p in orbit.peak_to_peak {
        assert!((p2p / (2.0 * amplitude) - 1.0).abs() < 0.01, "{p2p}");
    }
    let spectrum = h.spectrum(paper::DISK_NODE, Dof::X, Window::Hann).unwrap();
    assert!(spectrum.ratio(speed).unwrap() > 0.95);
}

#[test]
fn the_exact_paper_rotor_diverges_with_a_located_error() {
    // With the errata's delays the exact closed loop is unstable (E14): a named divergence.
    let rotor = paper::rotor(3.0).unwrap();
    let unbalance = UnbalanceLoad::new(
        &rotor,
        vec![Unbalance::disk(paper::DISK_NODE, 4.8, 5e-5, 0.0)],
    )
    .unwrap();
    let err = TimeResponse::new(&rotor, 838.0)
        .unbalance(unbalance)
        .divergence_bound(1e-3)
        .revolutions(50.0)
        .run()
        .unwrap_err();
    let Error::Diverged {
        time, step, dof, ..
    } = err
    else {
        panic!("{err}");
    };
    assert!(time > 0.0 && step > 0 && time < 50.0 * std::f64::consts::TAU / 838.0);
    assert!(dof < rotor.n_dofs(), "{dof}");
}

#[test]
fn newmark_parameters_of_the_frozen_treatment() {
    let (rotor, c) = flexible_rotor();
    let (response, q) = frozen_unbalance(&rotor, c);
    // γ = 1/2, β = 1/4 is the default, for both treatments (the trapezoidal rule is it).
    for d in [SupportDynamics::Frozen, SupportDynamics::Exact] {
        let short = response.clone().support_dynamics(d).revolutions(2.0);
        let explicit = short.clone().newmark_parameters(0.5, 0.25).run().unwrap();
        assert_eq!(explicit, short.run().unwrap());
    }
    // γ = 0.6, β = (γ + 1/2)²/4 (numerically dissipative, unconditionally stable) converges to
    // the same steady state, at first order.
    let dissipative = response.clone().newmark_parameters(0.6, 0.3025);
    let errors = assert_order(dissipative, &q, 3, 60.0, [64, 128, 256], 1.0);
    assert!(errors[2] < 2e-3, "{errors:?}");
    // γ = 1/2, β = 0.3: still second order.
    assert_order(
        response.newmark_parameters(0.5, 0.3),
        &q,
        3,
        60.0,
        [16, 32, 64],
        2.0,
    );
}

#[test]
fn rotation_histories_follow_the_harmonic_solution() {
    let (rotor, c) = flexible_rotor();
    let (response, q) = frozen_unbalance(&rotor, c);
    let response = response
        .start(TransientStart::SteadyState)
        .revolutions(2.0)
        .output_nodes(vec![1, 5, 6]);
    let with = response.clone().record_rotations(true).run().unwrap();
    let without = response.run().unwrap();
    // The translations do not change; without rotations none are stored.
    assert_eq!((&with.x, &with.y), (&without.x, &without.y));
    assert_eq!(with.static_rotation, without.static_rotation);
    assert!(without.theta_x.is_empty() && without.theta_y.is_empty());
    assert!(without.samples(1, Dof::ThetaX).is_err());
    for node in [1, 5, 6] {
        for dof in [Dof::ThetaX, Dof::ThetaY] {
            let e = dof_deviation(&with, &q, node, dof) / q[dof.global(node)].norm();
            assert!(e < 2e-5, "{node} {dof:?}: {e}");
        }
    }
    // The static part of the rotations is the statics' (gravity sags the shaft).
    let statics = Statics::new(&rotor).solve().unwrap();
    for (k, &node) in with.nodes.iter().enumerate() {
        assert_eq!(with.static_rotation[k][0], statics.displacements[node][3]);
        assert_eq!(with.static_rotation[k][1], statics.displacements[node][4]);
    }
    assert!(with.static_rotation[0][0].abs() > 1e-6);
    assert!(with.samples(1, Dof::Z).is_err());
}

#[test]
fn bad_input_is_a_named_error() {
    let (rotor, _) = flexible_rotor();
    let base = || TimeResponse::new(&rotor, 300.0).revolutions(1.0);
    let invalid = |r: TimeResponse<'_>, what: &str| match r.run() {
        Err(Error::InvalidParameter { field, .. }) => {
            assert!(field.contains(what), "{field} does not name {what}")
        }
        other => panic!("{what}: {other:?}"),
    };
    invalid(base().time_step(0.0), "time step");
    invalid(base().time_step(-1e-5), "time step");
    invalid(base().time_step(f64::NAN), "time step");
    invalid(base().revolutions(0.0), "revolutions");
    invalid(base().revolutions(f64::INFINITY), "revolutions");
    invalid(base().revolutions(1e300), "number of steps");
    invalid(base().discard_revolutions(1.0), "discarded");
    invalid(base().discard_revolutions(-1.0), "discarded");
    invalid(base().steps_per_revolution(0), "steps per revolution");
    invalid(base().decimation(0), "decimation");
    invalid(TimeResponse::new(&rotor, 0.0), "speed");
    invalid(TimeResponse::new(&rotor, f64::NAN), "speed");
    let frozen = || base().support_dynamics(SupportDynamics::Frozen);
    invalid(frozen().newmark_parameters(0.4, 0.25), "Newmark gamma");
    invalid(frozen().newmark_parameters(f64::NAN, 0.25), "Newmark gamma");
    invalid(frozen().newmark_parameters(0.5, 1.0 / 6.0), "Newmark beta");
    invalid(frozen().newmark_parameters(0.6, 0.29), "Newmark beta");
    invalid(
        frozen().newmark_parameters(0.5, f64::INFINITY),
        "Newmark beta",
    );
    invalid(base().newmark_parameters(0.6, 0.3025), "Newmark parameters");
    invalid(base().newmark_parameters(0.5, 0.3), "Newmark parameters");
    assert!(matches!(
        base().output_nodes(vec![0, 7]).run(),
        Err(Error::NodeOutOfRange { node: 7, .. })
    ));
    let small = paper::rotor(3.0).unwrap().mass_matrix().unwrap();
    assert!(base().damping(small).run().is_err());
    // A history asked for a node it did not record.
    let h = base().output_nodes(vec![1]).run().unwrap();
    assert!(h.orbit(2).is_err());
    assert!(h.samples(1, Dof::ThetaX).is_err());
}
