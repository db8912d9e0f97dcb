//! Non-synchronous frequency response (`FrequencyResponse`, receptances) against closed forms,
//! reciprocity, the synchronous solve, a dense solve with the AMB impedance Z(jω) and time
//! integration.

use crate::common::{amb_rotor, dense_structural, far_sensor_rotor};
use num_complex::Complex64;
use rotordyn::analysis::{Excitation, SupportDynamics};
use rotordyn::support::magnetic::Axis;
use rotordyn::*;

const J: Complex64 = Complex64::new(0.0, 1.0);

/// A rigid, nearly massless 0.4 m shaft (E = 2e14 Pa, ρ = 1e-3 kg/m³, 4 elements) with `disk`
/// at its centre (node 2) and isotropic bearings `k`, `c` at both ends (nodes 0 and 4, ±0.2 m).
fn rigid_rotor(disk: Disk, k: f64, c: f64) -> Rotor {
    let stiff = Material::new("stiff", 1e-3, 2e14, ShearProperty::PoissonRatio(0.3));
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.4, 0.1, &stiff).with_elements(4))
        .disk(2, disk)
        .support(0, LinearBearing::isotropic(k, c).unwrap())
        .support(4, LinearBearing::isotropic(k, c).unwrap())
        .build()
        .unwrap()
}

/// A flexible 0.6 m shaft on two linear bearings with an overhung-ish disk at node 5 (strong
/// gyroscopic coupling), Rayleigh damped (symmetric C).
fn flexible_rotor() -> (Rotor, GlobalMatrix) {
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
        .disk(5, Disk::new(10.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(1e7, 2e3).unwrap())
        .support(4, LinearBearing::isotropic(1e7, 2e3).unwrap())
        .build()
        .unwrap();
    let (rayleigh, _) = RayleighDamping::from_rotor(&rotor, 0.0, 0.05, 0.05).unwrap();
    let c = rayleigh.matrix(&rotor, RayleighBasis::Structural).unwrap();
    (rotor, c)
}

#[track_caller]
fn assert_complex(a: Complex64, b: Complex64, tol: f64) {
    let r = (a - b).norm() / b.norm();
    assert!(r <= tol, "{a} vs {b}: relative difference {r:e} > {tol:e}");
}

#[test]
fn rigid_rotor_receptances_are_the_closed_forms_with_gyroscopic_tilt() {
    // Bounce: H = 1/(2k − m ω² + 2jωc), unaffected by the spin. Tilt under a rotating moment:
    // H = 1/(2ka² − J_d ω² ± J_p Ω ω + 2jωca²), + forward (stiffened), − backward (E3).
    let (k, c, a) = (1e6, 800.0, 0.2);
    let (mass, jd, jp) = (10.0, 0.1, 0.2);
    let rotor = rigid_rotor(Disk::new(mass, jd, jp), k, c);
    let speed = 900.0;
    let mut response = FrequencyResponse::new(&rotor, speed).unwrap();
    let bounce = (2.0 * k / mass).sqrt();
    let frequencies = [0.3 * bounce, bounce, 2.5 * bounce, 3000.0];
    let h = response
        .receptance(
            Excitation::Dof {
                node: 2,
                dof: Dof::X,
            },
            &[(2, Dof::X), (2, Dof::Y), (2, Dof::ThetaY)],
            &frequencies,
        )
        .unwrap();
    let forward = response
        .receptance(
            Excitation::Forward { node: 2 },
            &[(2, Dof::Y)],
            &frequencies,
        )
        .unwrap();
    let x = h.output(2, Dof::X).unwrap();
    for (i, &w) in frequencies.iter().enumerate() {
        let exact = 1.0 / Complex64::new(2.0 * k - mass * w * w, 2.0 * c * w);
        // The shaft's flexibility (7e5 times the bearings') is what is left.
        assert_complex(x[i], exact, 3e-5);
        assert!(h.values[1][i].norm() < 1e-12 * exact.norm());
        assert!(h.values[2][i].norm() < 1e-7 * exact.norm());
        assert_complex(forward.values[0][i], -J * exact, 3e-5);
    }
    let amplitude = h.amplitude(2, Dof::X).unwrap();
    let phase = h.phase(2, Dof::X).unwrap();
    assert!((amplitude[1] - 1.0 / (2.0 * c * bounce)).abs() < 1e-5 * amplitude[1]);
    assert!(
        (phase[1] + std::f64::consts::FRAC_PI_2).abs() < 1e-5,
        "{}",
        phase[1]
    );
    assert!(phase[0].abs() < 0.2 && phase[2] < -2.9, "{phase:?}");

    // Tilt: slopes φx = θy, φy = −θx; a forward moment (M_φx, M_φy) = (1, −j) is
    // M_θy = 1, M_θx = +j; the response's θy is the φx receptance.
    let (kt, ct) = (2.0 * k * a * a, 2.0 * c * a * a);
    for (sense, m_theta_x) in [(1.0, J), (-1.0, -J)] {
        for w in [200.0, 700.0, 2100.0] {
            let mut load = vec![Complex64::new(0.0, 0.0); rotor.n_dofs()];
            load[Dof::ThetaY.global(2)] = Complex64::new(1.0, 0.0);
            load[Dof::ThetaX.global(2)] = m_theta_x;
            let q = response.solve(w, &load).unwrap();
            let exact = 1.0 / Complex64::new(kt - jd * w * w + sense * jp * speed * w, ct * w);
            assert_complex(q[Dof::ThetaY.global(2)], exact, 1e-5);
            assert_complex(q[Dof::ThetaX.global(2)], m_theta_x * exact, 1e-5);
            assert!(q[Dof::X.global(2)].norm() < 1e-9 * exact.norm() * a);
        }
    }
}

#[test]
fn receptances_are_reciprocal_with_the_spin_reversed() {
    // K, M, C and the supports are symmetric, G skew: A(ω; Ω)ᵀ = A(ω; −Ω), so
    // H(ω; Ω)ᵀ = H(ω; −Ω), i.e. H_ij(ω; Ω) = H_ji(ω; −Ω); at Ω = 0 H is symmetric. The
    // bearings' symmetric cross-coupling k_xy = k_yx breaks the mirror symmetry y → −y that
    // would otherwise make same-plane receptances even in Ω (and so trivially symmetric).
    let steel = Material::paper_steel();
    let bearing = || {
        LinearBearing::constant(SupportCoefficients {
            stiffness: [[1e7, 3e6], [3e6, 2e7]],
            damping: [[2e3, 500.0], [500.0, 3e3]],
        })
        .unwrap()
    };
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
        .disk(5, Disk::new(10.0, 0.05, 0.1))
        .support(0, bearing())
        .support(4, bearing())
        .build()
        .unwrap();
    let c = RayleighDamping {
        eta: 5.0,
        beta: 2e-6,
    }
    .matrix(&rotor, RayleighBasis::Structural)
    .unwrap();
    let frequencies = [150.0, 900.0, 2500.0, 6000.0];
    let input = |(node, dof): (usize, Dof)| Excitation::Dof { node, dof };
    let receptance = |speed: f64, from: (usize, Dof), to: (usize, Dof)| {
        FrequencyResponse::new(&rotor, speed)
            .unwrap()
            .damping(&c)
            .unwrap()
            .receptance(input(from), &[to], &frequencies)
            .unwrap()
            .values
            .remove(0)
    };
    let difference = |h: &[Complex64], g: &[Complex64]| {
        h.iter()
            .zip(g)
            .map(|(a, b)| (a - b).norm() / a.norm().max(b.norm()))
            .fold(0.0, f64::max)
    };
    let (mut worst, mut asymmetry) = (0.0f64, f64::INFINITY);
    let pairs = [
        ((2, Dof::X), (5, Dof::ThetaY)),
        ((1, Dof::Y), (6, Dof::X)),
        ((2, Dof::ThetaX), (6, Dof::Y)),
    ];
    for (a, b) in pairs {
        for speed in [0.0, 1500.0, -800.0] {
            let h = receptance(speed, a, b);
            worst = worst.max(difference(&h, &receptance(-speed, b, a)));
            if speed != 0.0 {
                // Not symmetric at the same spin: gyroscopic coupling is not reciprocal.
                asymmetry = asymmetry.min(difference(&h, &receptance(speed, b, a)));
            }
        }
    }
    assert!(worst < 1e-12, "reciprocity {worst:e}");
    assert!(asymmetry > 1e-3, "asymmetry {asymmetry:e}");
}

#[test]
fn at_the_spin_frequency_receptances_are_the_synchronous_response() {
    // Paper rotor (band solver, AMBs) and a far-sensor rotor (sparse solver).
    let paper_rotor = paper::rotor(3.0).unwrap();
    let far = far_sensor_rotor();
    for (rotor, node, speeds) in [
        (&paper_rotor, paper::DISK_NODE, [143.0, 838.0, 1300.0]),
        (&far, 20, [100.0, 700.0, 2000.0]),
    ] {
        let outputs: Vec<(usize, Dof)> = (0..rotor.n_nodes())
            .flat_map(|n| Dof::LATERAL.map(|d| (n, d)))
            .collect();
        let me = 4.8 * 5e-5;
        let unbalance =
            UnbalanceLoad::new(rotor, vec![Unbalance::disk(node, 4.8, 5e-5, 0.3)]).unwrap();
        let mut harmonic = HarmonicResponse::new(rotor).unwrap();
        for &w in &speeds {
            let mut response = FrequencyResponse::new(rotor, w).unwrap();
            let input = Excitation::Dof {
                node,
                dof: Dof::ThetaX,
            };
            let h = response.receptance(input, &outputs, &[w]).unwrap();
            let q = harmonic
                .solve(w, &input.amplitudes(rotor).unwrap())
                .unwrap();
            // The unbalance force is m e Ω² e^{jφ} times the unit forward force.
            let f = response
                .receptance(Excitation::Forward { node }, &outputs, &[w])
                .unwrap();
            let u = harmonic.unbalance(&unbalance, w).unwrap();
            let scale = Complex64::from_polar(me * w * w, 0.3);
            let largest = |v: &[Complex64]| v.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let (lq, lu) = (largest(&q), largest(&u));
            for (k, &(n, d)) in outputs.iter().enumerate() {
                let g = d.global(n);
                assert!(
                    (h.values[k][0] - q[g]).norm() <= 1e-12 * lq,
                    "{n} {d:?} at {w}"
                );
                assert!((scale * f.values[k][0] - u[g]).norm() <= 1e-11 * lu);
            }
        }
    }
}

#[test]
fn magnetic_bearings_enter_at_the_motion_frequency() {
    // Independent dense solve: K − ω²M − jωΩG + Z(jω) at the bearing nodes, ω ≠ Ω (E6).
    let amb = MagneticBearing::paper_table1(3.0).unwrap();
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.4, 0.05, &steel).with_elements(8))
        .disk(6, Disk::new(8.0, 0.04, 0.07))
        .support(1, amb.clone())
        .support(7, amb.clone())
        .build()
        .unwrap();
    let speed = 838.0;
    let (free, [k, m, g]) = dense_structural(&rotor);
    let n = free.len();
    let frequencies = [60.0, 400.0, 2500.0];
    let outputs: Vec<(usize, Dof)> = (0..rotor.n_nodes())
        .flat_map(|n| Dof::LATERAL.map(|d| (n, d)))
        .collect();
    let input = Excitation::Backward { node: 6 };
    let h = FrequencyResponse::new(&rotor, speed)
        .unwrap()
        .receptance(input, &outputs, &frequencies)
        .unwrap();
    let mut synchronous_differs = 0.0f64;
    for (i, &w) in frequencies.iter().enumerate() {
        let z = amb.impedance(Axis::X, w).unwrap();
        assert_eq!(z, amb.impedance(Axis::Y, w).unwrap());
        let mut a = nalgebra::DMatrix::from_fn(n, n, |r, s| {
            k[(r, s)] - w * w * m[(r, s)] - J * w * speed * g[(r, s)]
        });
        for node in [1, 7] {
            for dof in [Dof::X, Dof::Y] {
                let d = free.local_index(dof.global(node)).unwrap();
                a[(d, d)] += z;
            }
        }
        let f = free.restrict_vector(&input.amplitudes(&rotor).unwrap());
        let x = a.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
        let largest = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (kk, &(node, dof)) in outputs.iter().enumerate() {
            let reference = x[free.local_index(dof.global(node)).unwrap()];
            assert!(
                (h.values[kk][i] - reference).norm() <= 1e-9 * largest,
                "{node} {dof:?} at {w}"
            );
        }
        // The paper's frozen Z(jΩ) would be a different answer.
        let frozen = amb.coefficients(speed).unwrap();
        let z_frozen = frozen.stiffness[0][0] + J * w * frozen.damping[0][0];
        synchronous_differs = synchronous_differs.max((z - z_frozen).norm() / z.norm());
    }
    assert!(synchronous_differs > 0.1, "{synchronous_differs}");
}

/// Integrates the response of `rotor` (damped by `c`, supports as `dynamics`) at spin `speed`
/// under the unit `input` at `w`, `Re(F e^{jωt})`, from rest with Δt = 2π/(1024 Ω) over 40
/// revolutions, and asserts that the last two are `Re(H e^{jωt})` at every output: to 1e-4 with
/// `H(ω)`, and to 1e-9 with `H(ω_h)`, `ω_h = (2/Δt) tan(ωΔt/2)`, the frequency at which the
/// discrete scheme (Newmark average acceleration or the trapezoidal rule) is exact.
fn assert_settles_on_the_receptance(
    rotor: &Rotor,
    c: GlobalMatrix,
    dynamics: SupportDynamics,
    speed: f64,
    input: Excitation,
    outputs: &[(usize, Dof)],
    w: f64,
) {
    let dt = std::f64::consts::TAU / (1024.0 * speed);
    let w_h = 2.0 / dt * (w * dt / 2.0).tan();
    let h = FrequencyResponse::new(rotor, speed)
        .unwrap()
        .damping(&c)
        .unwrap()
        .receptance(input, outputs, &[w, w_h])
        .unwrap();
    let amplitudes = input.amplitudes(rotor).unwrap();
    let force = move |t: f64, f: &mut [f64]| {
        let e = Complex64::from_polar(1.0, w * t);
        for (f, a) in f.iter_mut().zip(&amplitudes) {
            *f = (a * e).re;
        }
    };
    let mut nodes: Vec<usize> = outputs.iter().map(|&(n, _)| n).collect();
    nodes.dedup();
    let history = TimeResponse::new(rotor, speed)
        .support_dynamics(dynamics)
        .gravity(false)
        .damping(c)
        .time_step(dt)
        .revolutions(40.0)
        .discard_revolutions(38.0)
        .output_nodes(nodes)
        .record_rotations(true)
        .run_with_load(Some(force))
        .unwrap();
    for (k, &(n, d)) in outputs.iter().enumerate() {
        let samples = history.samples(n, d).unwrap();
        let deviation = |hk: Complex64| {
            let worst = history
                .times
                .iter()
                .zip(samples)
                .map(|(&t, &v)| (v - (hk * Complex64::from_polar(1.0, w * t)).re).abs())
                .fold(0.0, f64::max);
            worst / hk.norm()
        };
        let (exact, discrete) = (deviation(h.values[k][0]), deviation(h.values[k][1]));
        assert!(exact < 1e-4, "{n} {d:?}: {exact:e}");
        assert!(discrete < 1e-9, "{n} {d:?}: {discrete:e}");
    }
}

#[test]
fn frozen_time_response_settles_on_the_receptance_off_synchronous() {
    // A forward force (cos ωt, sin ωt) at the disk with ω = 1.7 Ω, integrated by Newmark: the
    // discrete steady state is exactly the response at ω_h (velocities jω_h Q, gyroscopic term
    // included), sampled at t_n.
    let (rotor, c) = flexible_rotor();
    let speed = 400.0;
    let outputs = [(2, Dof::X), (5, Dof::Y), (5, Dof::ThetaX), (6, Dof::ThetaY)];
    let input = Excitation::Forward { node: 5 };
    let frozen = SupportDynamics::Frozen;
    assert_settles_on_the_receptance(&rotor, c, frozen, speed, input, &outputs, 1.7 * speed);
}

#[test]
fn exact_closed_loop_time_response_settles_on_the_receptance_with_z_of_j_omega() {
    // The exact AMB loop (controller, amplifier and Padé states) integrated by the trapezoidal
    // rule under a force at ω = 0.45 Ω off the centre: its discrete steady state is the
    // response at s = jω_h, i.e. the receptance with Z(jω_h) (E6), not Z(jΩ).
    let rotor = amb_rotor();
    let c = RayleighDamping {
        eta: 0.0,
        beta: 3e-9,
    }
    .matrix(&rotor, RayleighBasis::Structural)
    .unwrap();
    let speed = 838.0;
    // Off-centre: bounce and tilt, and through the gyroscopic coupling the other plane.
    let outputs = [(0, Dof::X), (3, Dof::Y), (4, Dof::ThetaY), (4, Dof::ThetaX)];
    let input = Excitation::Dof {
        node: 3,
        dof: Dof::X,
    };
    let exact = SupportDynamics::Exact;
    assert_settles_on_the_receptance(&rotor, c, exact, speed, input, &outputs, 0.45 * speed);
}

#[test]
fn bad_receptance_requests_are_typed_errors() {
    let (rotor, _) = flexible_rotor();
    let mut response = FrequencyResponse::new(&rotor, 300.0).unwrap();
    let x3 = Excitation::Dof {
        node: 3,
        dof: Dof::X,
    };
    let out = [(3, Dof::X)];
    let invalid = |r: Result<Receptance>, what: &str| match r {
        Err(Error::InvalidParameter { field, .. }) => {
            assert!(field.contains(what), "{field} does not name {what}")
        }
        other => panic!("{what}: {other:?}"),
    };
    invalid(response.receptance(x3, &[], &[100.0]), "outputs");
    invalid(response.receptance(x3, &out, &[]), "frequencies");
    for w in [0.0, -100.0, f64::NAN, f64::INFINITY] {
        invalid(response.receptance(x3, &out, &[100.0, w]), "frequency 1");
    }
    let axial = Excitation::Dof {
        node: 3,
        dof: Dof::Z,
    };
    invalid(response.receptance(axial, &out, &[100.0]), "DOF z");
    invalid(response.receptance(x3, &[(2, Dof::Z)], &[100.0]), "DOF z");
    assert!(matches!(
        response.receptance(Excitation::Forward { node: 7 }, &out, &[100.0]),
        Err(Error::NodeOutOfRange { node: 7, .. })
    ));
    assert!(matches!(
        response.receptance(x3, &[(3, Dof::X), (9, Dof::Y)], &[100.0]),
        Err(Error::NodeOutOfRange { node: 9, .. })
    ));
    assert!(matches!(
        FrequencyResponse::new(&rotor, f64::NAN),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(
        response
            .solve(f64::NAN, &vec![Complex64::new(0.0, 0.0); 35])
            .is_err()
    );
    assert!(response.solve(100.0, &[Complex64::new(1.0, 0.0)]).is_err());
    let h = response.receptance(x3, &out, &[100.0]).unwrap();
    assert!(h.output(3, Dof::Y).is_err() && h.amplitude(4, Dof::X).is_err());
    assert!(h.phase(3, Dof::X).is_ok());

    // A constrained input is an error, a constrained output exactly zero.
    let steel = Material::paper_steel();
    let pinned = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
        .pinned(0)
        .pinned(6)
        .build()
        .unwrap();
    let mut response = FrequencyResponse::new(&pinned, 0.0).unwrap();
    let at_pin = Excitation::Dof {
        node: 0,
        dof: Dof::Y,
    };
    invalid(
        response.receptance(at_pin, &out, &[100.0]),
        "DOF y of node 0",
    );
    assert!(at_pin.amplitudes(&pinned).is_err());
    let h = response
        .receptance(x3, &[(0, Dof::X), (0, Dof::ThetaY), (3, Dof::X)], &[100.0])
        .unwrap();
    assert_eq!(h.values[0][0], Complex64::new(0.0, 0.0));
    assert!(h.values[1][0].norm() > 0.0 && h.values[2][0].norm() > 0.0);

    // Magnetic bearings are undefined at ω = 0; an undamped resonance is singular.
    let amb_rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
        .support(1, MagneticBearing::paper_table1(3.0).unwrap())
        .support(5, MagneticBearing::paper_table1(3.0).unwrap())
        .build()
        .unwrap();
    let mut response = FrequencyResponse::new(&amb_rotor, 500.0).unwrap();
    let load = x3.amplitudes(&amb_rotor).unwrap();
    assert!(response.solve(0.0, &load).is_err());
    let undamped = rigid_rotor(Disk::new(10.0, 0.1, 0.2), 1e6, 0.0);
    let w = (2e6 / undamped.total_mass()).sqrt();
    let x2 = Excitation::Dof {
        node: 2,
        dof: Dof::X,
    };
    let r = FrequencyResponse::new(&undamped, 0.0)
        .unwrap()
        .receptance(x2, &[(2, Dof::X)], &[w]);
    assert!(r.is_err() || r.unwrap().values[0][0].norm() > 1e-3);
}
