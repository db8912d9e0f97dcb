//! Magnetic bearings in a rotor model: assembly with (non-)collocated sensors, statics under
//! integral action (errata E13), and the ideal PD bearing against a linear bearing in every
//! analysis.

use crate::common::{all_eigenvalues, assert_rel, assert_roots_of_dynamic_stiffness};
use num_complex::Complex64;
use rotordyn::analysis::SupportDynamics;
use rotordyn::support::magnetic::{Actuator, Axis, Controller};
use rotordyn::*;

const G: f64 = 10.0;

/// A 0.2 m shaft of 10 elements, a disk at node 5, AMBs (Table 1, 3 A) at nodes 2 and 8, or
/// pins there.
fn rotor(amb: bool, sensor_of_first: usize) -> Rotor {
    let b = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.2, 0.035, &Material::paper_steel()).with_elements(10))
        .disk(5, Disk::paper())
        .gravity([0.0, -G, 0.0]);
    let bearing = || MagneticBearing::paper_table1(3.0).unwrap();
    if amb {
        b.support_with_sensor(2, sensor_of_first, bearing())
            .support(8, bearing())
    } else {
        b.pinned(2).pinned(8)
    }
    .build()
    .unwrap()
}

#[test]
fn integral_action_holds_the_sensors_and_carries_the_pin_reactions() {
    let amb = rotor(true, 2);
    let sol = Statics::new(&amb).solve().unwrap();
    let pins = Statics::new(&rotor(false, 2)).solve().unwrap();
    for (s, node) in [(0, 2), (1, 8)] {
        assert!(sol.displacements[node][1].abs() < 1e-15);
        let pin = pins
            .constraint_reactions
            .iter()
            .find(|r| r.node == node && r.dof == Dof::Y);
        assert_rel(sol.support_forces[s][1], pin.unwrap().value, 1e-9);
        // The coil current carries the load W = −F: i_c = W / k_i.
        let bearing = MagneticBearing::paper_table1(3.0).unwrap();
        let i_c = bearing
            .control_current(Axis::Y, -sol.support_forces[s][1], 0.0)
            .unwrap();
        assert_rel(
            i_c,
            -sol.support_forces[s][1] / bearing.current_stiffness(),
            1e-14,
        );
        assert!(i_c < 0.0 && i_c.abs() < bearing.bias_current());
    }
    assert_rel(sol.displacements[5][1], pins.displacements[5][1], 1e-9);
}

#[test]
fn frozen_coefficients_sag_by_the_load_over_k_amb() {
    // The paper's treatment: K_amb(838) ≈ 1.434e7 N/m, so ≈ 2.8 µm per 40 N (errata E13).
    let amb = rotor(true, 2);
    let frozen = Statics::new(&amb)
        .support_model(StaticSupportModel::FrozenAt { frequency: 838.0 })
        .solve()
        .unwrap();
    let k = MagneticBearing::paper_table1(3.0)
        .unwrap()
        .coefficients(838.0)
        .unwrap();
    for (s, node) in [(0, 2), (1, 8)] {
        let f = frozen.support_forces[s][1];
        assert_rel(frozen.displacements[node][1], -f / k.stiffness[1][1], 1e-10);
        assert!(frozen.displacements[node][1] < -1e-6);
    }
    let carried: f64 = frozen.support_forces.iter().map(|f| f[1]).sum();
    assert_rel(carried, amb.total_mass() * G, 1e-10);
}

#[test]
fn non_collocated_sensor_is_held_and_the_force_acts_at_the_actuator() {
    // Sensor of the first bearing at node 1, actuator at node 2.
    let amb = rotor(true, 1);
    let sol = Statics::new(&amb).solve().unwrap();
    assert!(sol.displacements[1][1].abs() < 1e-15, "sensor held");
    assert!(sol.displacements[2][1].abs() > 1e-9, "actuator moves");
    // Two forces at z = 0.04 m and 0.16 m carry the weight: equilibrium alone fixes them.
    let z = amb.node_positions();
    let weight = amb.total_mass() * G;
    let moment: f64 = amb
        .elements()
        .iter()
        .enumerate()
        .map(|(e, el)| el.mass() * G * (z[e] + z[e + 1]) / 2.0)
        .sum::<f64>()
        + Disk::paper().mass * G * z[5];
    let f2 = (moment - weight * z[2]) / (z[8] - z[2]);
    assert_rel(sol.support_forces[1][1], f2, 1e-9);
    assert_rel(sol.support_forces[0][1], weight - f2, 1e-9);
}

#[test]
fn support_matrices_put_k_x_on_the_actuator_and_the_rest_on_the_sensor() {
    let amb = rotor(true, 1);
    let bearing = MagneticBearing::paper_table1(3.0).unwrap();
    let c = bearing.equivalent_coefficients(Axis::X, 1047.0).unwrap();
    let (k, d) = amb.support_matrices(1047.0).unwrap();
    let (k, d) = (k.to_dense(), d.to_dense());
    let x = |node: usize| Dof::X.global(node);
    assert_rel(k[(x(2), x(2))], bearing.displacement_stiffness(), 1e-14);
    assert_rel(
        k[(x(2), x(1))],
        c.stiffness - bearing.displacement_stiffness(),
        1e-14,
    );
    assert_rel(d[(x(2), x(1))], c.damping, 1e-14);
    assert_eq!(d[(x(2), x(2))], 0.0);
    // Collocated: Eq. 12, K_amb and C_amb on the node's x and y.
    let y = |node: usize| Dof::Y.global(node);
    assert_rel(k[(x(8), x(8))], c.stiffness, 1e-14);
    assert_rel(k[(y(8), y(8))], c.stiffness, 1e-14);
    assert_rel(d[(y(8), y(8))], c.damping, 1e-14);
    assert!(
        amb.support_matrices(0.0).is_err(),
        "C_amb is undefined at ω = 0"
    );
}

// ---------------------------------------------------------------------------------------------
// The ideal PD bearing (b = T0 = a·Ts = 0, kic = 0) is a linear bearing

// P1·P2·P3 = 6.4e4 A/m with P2 = 1.25, P3 = 3.2 (P2 ≠ 1); kd gives a moderately damped rotor.
const PD_KP: f64 = 0.6;
const PD_KD: f64 = 2e-4;

/// The ideal PD controller: no integrator, no derivative filter, no delay, ideal amplifier.
fn ideal_pd_controller() -> Controller {
    Controller::builder()
        .sensor_gain(1.6e4)
        .amplifier_gain(1.25)
        .controller_gain(3.2)
        .kp(PD_KP)
        .kd(PD_KD)
        .amplifier_time_constant(0.0)
        .derivative_filter_time_constant(0.0)
        .delay_time(0.0)
        .build()
        .unwrap()
}

fn ideal_pd_bearing() -> MagneticBearing {
    MagneticBearing::new(Actuator::paper_table1(), 3.0, ideal_pd_controller()).unwrap()
}

/// The linear bearing it equals, from k_x, k_i of Eq. 10 and the gains written out:
/// K = k_x + k_i·P·kp, C = k_i·P·kd.
fn equivalent_linear_bearing() -> LinearBearing {
    let amb = ideal_pd_bearing();
    let (kx, ki) = (amb.displacement_stiffness(), amb.current_stiffness());
    let p = 1.6e4 * 1.25 * 3.2;
    LinearBearing::isotropic(kx + ki * p * PD_KP, ki * p * PD_KD).unwrap()
}

/// A flexible 0.8 m shaft of 10 elements with two disks, on `support()` at nodes 1 and 9 (the
/// first one's sensor at `sensor_of_first`), under gravity.
fn flexible_rotor<S: Support + 'static>(support: impl Fn() -> S, sensor_of_first: usize) -> Rotor {
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.8, 0.05, &Material::paper_steel()).with_elements(10))
        .disk(4, Disk::new(8.0, 0.04, 0.08))
        .disk(7, Disk::new(4.0, 0.02, 0.04))
        .support_with_sensor(1, sensor_of_first, support())
        .support(9, support())
        .gravity([0.0, -9.81, 0.0])
        .build()
        .unwrap()
}

/// Every eigenvalue (each oscillatory pair once, Im λ > 0, and the real roots), sorted.
fn eigenvalues(rotor: &Rotor, speed: f64, policy: SupportPolicy) -> Vec<Complex64> {
    let sol = Modal::new(rotor)
        .speed(speed)
        .policy(policy)
        .modes(usize::MAX)
        .solve()
        .unwrap();
    let mut values = all_eigenvalues(&sol);
    values.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    values
}

#[track_caller]
fn assert_same_eigenvalues(a: &[Complex64], b: &[Complex64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?}\nvs\n{b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).norm() <= tol * y.norm(), "{x} vs {y}");
    }
}

#[test]
fn ideal_pd_bearing_has_the_modes_of_the_linear_bearing_under_every_policy() {
    let amb = flexible_rotor(ideal_pd_bearing, 1);
    let linear = flexible_rotor(equivalent_linear_bearing, 1);
    // Exact: no state per axis, the feedthroughs K and C only (axisymmetric pairing with
    // zero support states).
    assert!(
        amb.supports()[0]
            .support
            .dynamics()
            .unwrap()
            .iter()
            .all(|d| d.n_states() == 0)
    );
    for speed in [0.0, 1500.0] {
        let reference = eigenvalues(&linear, speed, SupportPolicy::RunningSpeed);
        assert!(
            reference.iter().all(|l| l.re < 0.0 && l.im > 0.0),
            "{reference:?}"
        );
        for policy in [
            SupportPolicy::RunningSpeed,
            SupportPolicy::ModeFrequency,
            SupportPolicy::Exact,
        ] {
            let values = eigenvalues(&amb, speed, policy);
            assert_same_eigenvalues(&values, &reference, 1e-9);
        }
    }
}

#[test]
fn non_collocated_ideal_pd_bearing_feeds_back_the_sensor_velocity_in_the_exact_loop() {
    // Sensor of the first bearing at node 2, actuator at node 1: k_x acts on the actuator,
    // k_i·P·(kp + kd s) on the sensor. The exact loop (no states, the feedthroughs D and D_v
    // on the sensor's displacement and velocity) equals the frequency-domain assembly.
    let amb = flexible_rotor(ideal_pd_bearing, 2);
    for speed in [0.0, 1500.0] {
        let reference = eigenvalues(&amb, speed, SupportPolicy::RunningSpeed);
        let exact = eigenvalues(&amb, speed, SupportPolicy::Exact);
        assert_same_eigenvalues(&exact, &reference, 1e-9);
    }
}

#[test]
fn ideal_pd_bearing_has_the_response_and_statics_of_the_linear_bearing() {
    let amb = flexible_rotor(ideal_pd_bearing, 1);
    let linear = flexible_rotor(equivalent_linear_bearing, 1);
    let unbalance = |rotor: &Rotor| {
        UnbalanceLoad::new(rotor, vec![Unbalance::disk(4, 8.0, 2e-5, 0.3)]).unwrap()
    };
    let mut h_amb = HarmonicResponse::new(&amb).unwrap();
    let mut h_linear = HarmonicResponse::new(&linear).unwrap();
    // A static (Ω = 0) complex load on both planes, then unbalance responses at speed.
    let mut load = vec![Complex64::new(0.0, 0.0); amb.n_dofs()];
    load[Dof::Y.global(4)] = Complex64::new(-80.0, 5.0);
    load[Dof::X.global(7)] = Complex64::new(10.0, 0.0);
    let mut cases = vec![(
        h_amb.solve(0.0, &load).unwrap(),
        h_linear.solve(0.0, &load).unwrap(),
    )];
    for speed in [300.0, 1500.0, 4000.0] {
        cases.push((
            h_amb.unbalance(&unbalance(&amb), speed).unwrap(),
            h_linear.unbalance(&unbalance(&linear), speed).unwrap(),
        ));
    }
    for (q, reference) in &cases {
        let largest = reference.iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert!(largest > 0.0);
        for (a, b) in q.iter().zip(reference) {
            assert!((a - b).norm() <= 1e-12 * largest, "{a} vs {b}");
        }
    }
    // Statics: the static stiffness k_x + k_i·H(0) is the linear bearing's K.
    let s_amb = Statics::new(&amb).solve().unwrap();
    let s_linear = Statics::new(&linear).solve().unwrap();
    for (a, b) in s_amb.displacements.iter().zip(&s_linear.displacements) {
        for (u, v) in a.iter().zip(b) {
            assert!(
                (u - v).abs() <= 1e-12 * s_linear.displacements[4][1].abs(),
                "{u} vs {v}"
            );
        }
    }
}

#[test]
fn ideal_pd_rotor_time_response_is_the_same_exact_and_frozen() {
    // No frequency dependence: the exact loop (trapezoidal rule on [q, q̇], no support states)
    // and the frozen coefficients (Newmark average acceleration) integrate the same equations
    // with equivalent schemes, and the linear-bearing rotor is the reference for both.
    let amb = flexible_rotor(ideal_pd_bearing, 1);
    let linear = flexible_rotor(equivalent_linear_bearing, 1);
    let run = |rotor: &Rotor, dynamics| {
        let unbalance =
            UnbalanceLoad::new(rotor, vec![Unbalance::disk(4, 8.0, 2e-5, 0.3)]).unwrap();
        TimeResponse::new(rotor, 1500.0)
            .unbalance(unbalance)
            .support_dynamics(dynamics)
            .steps_per_revolution(128)
            .revolutions(10.0)
            .output_nodes(vec![1, 4])
            .run()
            .unwrap()
    };
    let exact = run(&amb, SupportDynamics::Exact);
    let frozen = run(&amb, SupportDynamics::Frozen);
    let reference = run(&linear, SupportDynamics::Frozen);
    let dynamic_part = |h: &TimeHistory, k: usize| -> Vec<f64> {
        let (x, y, s) = (&h.x[k], &h.y[k], h.static_displacement[k]);
        x.iter()
            .map(|v| v - s[0])
            .chain(y.iter().map(|v| v - s[1]))
            .collect()
    };
    for k in 0..2 {
        let r = dynamic_part(&reference, k);
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1e-7, "{scale}");
        for h in [&exact, &frozen] {
            assert_eq!(h.static_displacement[k], reference.static_displacement[k]);
            let worst = dynamic_part(h, k)
                .iter()
                .zip(&r)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(worst <= 1e-10 * scale, "node {k}: {worst:e} of {scale:e}");
        }
    }
}

#[test]
fn improper_loop_with_states_has_the_roots_of_its_impedance() {
    // Integral action and Padé delay, but an unfiltered derivative and an ideal amplifier:
    // three states per axis (integrator, two Padé) and the velocity feedthrough
    // D_v = −k_i·P·kd. Each exact closed-loop eigenvalue makes s² M + K + Z(s) singular.
    let controller = ideal_pd_controller()
        .to_builder()
        .kic(30.0)
        .delay_time(1e-4)
        .build()
        .unwrap();
    let bearing = MagneticBearing::new(Actuator::paper_table1(), 3.0, controller).unwrap();
    let ss = bearing.current_realization(Axis::X);
    assert_eq!(ss.states, ["integrator", "pade_1", "pade_2"]);
    assert!(ss.d_velocity > 0.0);
    let rotor = flexible_rotor(|| bearing.clone(), 1);
    let sol = Modal::new(&rotor).modes(usize::MAX).solve().unwrap();
    let roots: Vec<Complex64> = all_eigenvalues(&sol)
        .into_iter()
        .filter(|l| l.norm() < 2e4)
        .collect();
    assert!(roots.len() > 6, "{roots:?}");
    let z = |axis, s: Complex64| {
        bearing.displacement_stiffness()
            + bearing.current_stiffness() * bearing.controller(axis).transfer(s)
    };
    assert_roots_of_dynamic_stiffness(&rotor, z, &roots);
}

/// A support whose exact model is malformed: B has one entry too many, or A is not finite.
#[derive(Debug)]
struct MalformedDynamics {
    finite: bool,
}

impl Support for MalformedDynamics {
    fn coefficients(&self, _omega: f64) -> Result<SupportCoefficients> {
        Ok(SupportCoefficients::isotropic(1e7, 1e3))
    }

    fn is_frequency_dependent(&self) -> bool {
        false
    }

    fn dynamics(&self) -> Option<[AxisDynamics; 2]> {
        let axis = AxisDynamics {
            a: nalgebra::DMatrix::from_element(1, 1, if self.finite { -1.0 } else { f64::NAN }),
            b: nalgebra::DVector::from_element(if self.finite { 2 } else { 1 }, 1.0),
            c: nalgebra::RowDVector::from_element(1, 1.0),
            d: 0.0,
            d_velocity: 0.0,
        };
        Some([axis.clone(), axis])
    }
}

#[test]
fn malformed_exact_support_models_are_errors_not_panics() {
    for finite in [true, false] {
        let rotor = flexible_rotor(|| MalformedDynamics { finite }, 1);
        let modal = Modal::new(&rotor).solve();
        assert!(matches!(modal, Err(Error::Numerical { .. })), "{modal:?}");
        let time = TimeResponse::new(&rotor, 100.0).revolutions(1.0).run();
        assert!(matches!(time, Err(Error::Numerical { .. })), "{time:?}");
        // The frequency-domain analyses do not use the exact model.
        let frozen = Modal::new(&rotor)
            .policy(SupportPolicy::RunningSpeed)
            .solve();
        assert!(frozen.is_ok());
    }
}
