//! The AMB control loop as an engineer checks it: ISO 14839-3 sensitivity against closed forms
//! and the Nyquist criterion, the stability report's mode classes and eigenvalue sensitivities
//! against finite differences, and the retuned controller preset.

use crate::common::{assert_rel, one_mass};
use rotordyn::analysis::{ModeClass, Sensitivity, Zone};
use rotordyn::damping::{RayleighBasis, RayleighDamping};
use rotordyn::support::AxisDynamics;
use rotordyn::support::magnetic::{Actuator, Axis, Controller, MagneticBearing};
use rotordyn::*;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

#[test]
fn one_mass_sensitivity_is_the_closed_form() {
    for controller in [
        Controller::paper_table1(),
        Controller::paper_retuned(),
        // The ideal PD loop: L = k_i P (kp + kd s) / (m s² + k + k_x).
        Controller::builder()
            .sensor_gain(1.6e4)
            .controller_gain(4.0)
            .kp(0.6)
            .kd(1e-3)
            .derivative_filter_time_constant(0.0)
            .amplifier_time_constant(0.0)
            .delay_time(0.0)
            .build()
            .unwrap(),
    ] {
        let (rotor, amb) = one_mass(controller);
        let m = rotor.mass_matrix().unwrap();
        let k = rotor.stiffness_matrix().unwrap();
        let x = Dof::X.global(0);
        let (m00, k00) = (m.get(x, x).copied().unwrap(), k.get(x, x).copied().unwrap());
        let w = log_grid(10.0, 1e5, 300);
        let s = Sensitivity::new(&rotor, 0.0).unwrap().solve(&w).unwrap();
        assert_eq!(s.axes.len(), 2);
        for axis in &s.axes {
            for (i, &wi) in w.iter().enumerate() {
                let jw = Complex64::new(0.0, wi);
                let plant = 1.0 / (m00 * jw * jw + k00 + amb.displacement_stiffness());
                let l = amb.current_stiffness() * controller.transfer(jw) * plant;
                let expected = 1.0 / (1.0 + l);
                let got = axis.sensitivity[i];
                assert!(
                    (got - expected).norm() <= 1e-9 * expected.norm(),
                    "ω = {wi}: S = {got} against {expected}"
                );
                assert!((axis.open_loop[i] - l).norm() <= 1e-8 * l.norm().max(1.0));
            }
            let peak = w
                .iter()
                .zip(&axis.sensitivity)
                .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
                .unwrap();
            assert_eq!(axis.peak_frequency, *peak.0);
            assert_eq!(axis.zone, Zone::of(axis.peak));
        }
    }
}

#[test]
fn phase_margin_of_the_ideal_pd_loop_is_the_closed_form() {
    // Undamped one mass on an ideal PD bearing: L = k_i P (kp + kd jω)/(k + k_x − m ω²) with
    // k + k_x < 0 (the structure is too soft to stand alone), so |L| = 1 at
    // (m ω² − k − k_x)² = (k_i P)² (kp² + kd² ω²), a quadratic in ω², and there
    // PM = arg L + 180° = atan2(kd ω, kp) (the denominator is negative real).
    let controller = Controller::builder()
        .sensor_gain(1.6e4)
        .controller_gain(4.0)
        .kp(0.6)
        .kd(2e-4)
        .derivative_filter_time_constant(0.0)
        .amplifier_time_constant(0.0)
        .delay_time(0.0)
        .build()
        .unwrap();
    let (rotor, amb) = one_mass(controller);
    let m = rotor.mass_matrix().unwrap();
    let k = rotor.stiffness_matrix().unwrap();
    let x = Dof::X.global(0);
    let (m00, k00) = (m.get(x, x).copied().unwrap(), k.get(x, x).copied().unwrap());
    let kk = k00 + amb.displacement_stiffness();
    assert!(kk < 0.0);
    let g = amb.current_stiffness() * controller.overall_gain();
    // m² u² − (2 m kk + g² kd²) u + kk² − g² kp² = 0, u = ω².
    let (a, b, c) = (
        m00 * m00,
        -(2.0 * m00 * kk + g * g * 4e-8),
        kk * kk - g * g * 0.36,
    );
    let u = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let crossover = u.sqrt();
    let pm = (2e-4 * crossover).atan2(0.6).to_degrees();
    let w = log_grid(crossover / 3.0, crossover * 3.0, 4001);
    let s = Sensitivity::new(&rotor, 0.0).unwrap().solve(&w).unwrap();
    let margin = s.axes[0].phase_margin().unwrap();
    assert_rel(margin.frequency, crossover, 1e-5);
    assert!(
        (margin.margin - pm).abs() < 1e-3,
        "{} vs {pm}",
        margin.margin
    );
}

/// The paper rotor with the printed or the retuned controller at 3 A, 838 rad/s, its 1 %
/// Rayleigh damping (structural basis) and the x axis of bearing A open when `open`.
fn paper(controller: Controller, open: bool) -> (Rotor, GlobalMatrix) {
    let amb = MagneticBearing::new(Actuator::paper_table1(), 3.0, controller).unwrap();
    let opened = if open {
        let off = controller
            .to_builder()
            .kp(0.0)
            .kic(0.0)
            .kd(0.0)
            .build()
            .unwrap();
        MagneticBearing::with_axis_controllers(Actuator::paper_table1(), 3.0, off, controller)
            .unwrap()
    } else {
        amb.clone()
    };
    let rotor = rotordyn::paper::shaft_and_disk()
        .support(rotordyn::paper::AMB_NODES[0], opened)
        .support(rotordyn::paper::AMB_NODES[1], amb)
        .build()
        .unwrap();
    let closed = rotordyn::paper::rotor_with(3.0, controller).unwrap();
    let (r, _) = RayleighDamping::from_rotor(&closed, 838.0, 0.01, 0.01).unwrap();
    let c = r.matrix(&rotor, RayleighBasis::Structural).unwrap();
    (rotor, c)
}

/// Eigenvalues with Re λ > 0 (pairs counted twice).
fn unstable_poles(rotor: &Rotor, c: &GlobalMatrix) -> usize {
    let s = Modal::new(rotor)
        .speed(838.0)
        .damping(c)
        .all_modes()
        .max_damping_ratio(1.0)
        .solve()
        .unwrap();
    assert!(s.stability.complete && s.stability.reliable);
    2 * s.modes.iter().filter(|m| m.eigenvalue.re > 0.0).count()
        + s.overdamped.iter().filter(|&&r| r > 0.0).count()
}

#[test]
fn nyquist_criterion_agrees_with_the_closed_loop_eigenvalues() {
    // Z = P − Δarg(1 + L)/π over ω from 0 to ∞ (L(−jω) = conj L(jω)): closed-loop poles in the
    // right half plane from the open-loop ones and the winding of 1 + L. Integral action off
    // (kic = 0), so that L is finite at ω = 0.
    for (controller, unstable) in [
        (
            Controller::paper_table1()
                .to_builder()
                .kic(0.0)
                .build()
                .unwrap(),
            true,
        ),
        (
            Controller::paper_retuned()
                .to_builder()
                .kic(0.0)
                .build()
                .unwrap(),
            false,
        ),
    ] {
        let (closed, c) = paper(controller, false);
        let (open, c_open) = paper(controller, true);
        let z = unstable_poles(&closed, &c);
        let p = unstable_poles(&open, &c_open);
        assert!(p >= 1, "the open axis leaves k_x < 0 unstable");
        assert_eq!(z > 0, unstable);
        let w = log_grid(1e-2, 1e7, 12_000);
        let s = Sensitivity::new(&closed, 838.0)
            .unwrap()
            .damping(&c)
            .unwrap()
            .solve(&w)
            .unwrap();
        let axis = s
            .axes
            .iter()
            .find(|a| a.node == rotordyn::paper::AMB_NODES[0] && a.axis == Axis::X)
            .unwrap();
        let mut winding = 0.0;
        for pair in axis.open_loop.windows(2) {
            let step = ((1.0 + pair[1]) / (1.0 + pair[0])).arg();
            assert!(step.abs() < 1.0, "grid too coarse for the winding");
            winding += step;
        }
        assert!(axis.open_loop[w.len() - 1].norm() < 1e-2, "L → 0");
        let predicted = p as f64 - winding / std::f64::consts::PI;
        assert!(
            (predicted - z as f64).abs() < 1e-3,
            "Nyquist gives {predicted}, the eigenvalues {z} (P = {p})"
        );
    }
}

#[test]
fn printed_gains_lose_the_bounce_mode_and_the_retuned_loop_keeps_zones_a_to_c() {
    let w = log_grid(10.0, 1e5, 1500);
    for (controller, stable) in [
        (Controller::paper_table1(), false),
        (Controller::paper_retuned(), true),
    ] {
        let (rotor, c) = paper(controller, false);
        let report = Modal::new(&rotor)
            .speed(838.0)
            .damping(&c)
            .stability_report(6)
            .unwrap();
        assert_eq!(report.stability.stable, stable);
        let s = Sensitivity::new(&rotor, 838.0)
            .unwrap()
            .damping(&c)
            .unwrap()
            .solve(&w)
            .unwrap();
        if stable {
            assert!(report.least_damped().unwrap().damping_ratio() > 0.03);
            assert!(s.zone() <= Zone::C, "{:?}", s.zone());
            for m in report.modes.iter().filter(|m| {
                matches!(
                    m.class,
                    ModeClass::RigidCylindrical | ModeClass::RigidConical
                )
            }) {
                assert!(m.damping_ratio() > 0.11);
            }
        } else {
            // The unstable pair is the near-rigid bounce near 6.2e3 rad/s (ζ ≈ −0.11).
            let bounce: Vec<_> = report.unstable_modes().collect();
            assert_eq!(bounce.len(), 2);
            for m in bounce {
                assert_eq!(m.class, ModeClass::RigidCylindrical);
                assert!((m.mode.damped_frequency - 6.2e3).abs() < 2e2);
                assert!((m.damping_ratio() + 0.11).abs() < 0.01);
            }
            // The loop broken at bearing A: a negative phase margin at the bounce frequency.
            let a = &s.axes[0];
            let pm = a
                .phase_margins
                .iter()
                .find(|c| (c.frequency - 6.6e3).abs() < 3e2)
                .unwrap();
            assert!(pm.margin < -20.0 && pm.margin > -30.0, "{pm:?}");
        }
    }
}

/// A magnetic bearing whose internal state matrices are shifted by ε·I (and the same
/// actuator stiffness): the finite-difference reference of the controller share.
#[derive(Debug)]
struct Shifted {
    amb: MagneticBearing,
    epsilon: f64,
}

impl Support for Shifted {
    fn coefficients(&self, omega: f64) -> Result<SupportCoefficients> {
        self.amb.coefficients(omega)
    }
    fn is_frequency_dependent(&self) -> bool {
        true
    }
    fn actuator_stiffness(&self) -> [[f64; 2]; 2] {
        self.amb.actuator_stiffness()
    }
    fn dynamics(&self) -> Option<[AxisDynamics; 2]> {
        self.amb.dynamics().map(|axes| {
            axes.map(|mut a| {
                let n = a.n_states();
                a.a += nalgebra::DMatrix::identity(n, n) * self.epsilon;
                a
            })
        })
    }
}

#[test]
fn mode_shares_are_the_eigenvalue_sensitivities() {
    // p_c = ∂λ/∂ε for A_z → A_z + εI and ρ_M = −2 (∂λ/∂μ)/λ for the inertia scaled by 1 + μ,
    // by central differences on rebuilt rotors.
    let speed = 600.0;
    let build = |epsilon: f64, mu: f64| {
        let steel = Material::paper_steel();
        let dense = Material::new(
            "steel",
            steel.density * (1.0 + mu),
            steel.youngs_modulus,
            steel.shear,
        );
        let amb = MagneticBearing::new(Actuator::paper_table1(), 3.0, Controller::paper_retuned())
            .unwrap();
        let d = Disk::paper();
        RotorBuilder::new()
            .shaft(ShaftSegment::solid(0.2, 0.035, &dense).with_elements(8))
            .disk(
                4,
                Disk::new(
                    d.mass * (1.0 + mu),
                    d.diametral_inertia * (1.0 + mu),
                    d.polar_inertia * (1.0 + mu),
                ),
            )
            .support(
                1,
                Shifted {
                    amb: amb.clone(),
                    epsilon,
                },
            )
            .support(7, Shifted { amb, epsilon })
            .build()
            .unwrap()
    };
    let base = build(0.0, 0.0);
    let report = Modal::new(&base).speed(speed).stability_report(8).unwrap();
    let nearest = |rotor: &Rotor, target: Complex64| {
        Modal::new(rotor)
            .speed(speed)
            .all_modes()
            .max_damping_ratio(1.0)
            .solve()
            .unwrap()
            .modes
            .into_iter()
            .map(|m| m.eigenvalue)
            .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
            .unwrap()
    };
    let mut classes = std::collections::HashSet::new();
    for m in &report.modes {
        let lambda = m.eigenvalue();
        let h = 1e-4 * lambda.norm();
        let dc = (nearest(&build(h, 0.0), lambda) - nearest(&build(-h, 0.0), lambda)) / (2.0 * h);
        let dm = (nearest(&build(0.0, 1e-5), lambda) - nearest(&build(0.0, -1e-5), lambda)) / 2e-5;
        let inertia = -2.0 * dm / lambda;
        assert!(
            (m.controller_share - dc).norm() < 1e-4 * dc.norm().max(1.0),
            "λ = {lambda}: p_c = {} against {dc}",
            m.controller_share
        );
        assert!(
            (m.inertia_share - inertia).norm() < 1e-4 * inertia.norm().max(1.0),
            "λ = {lambda}: ρ_M = {} against {inertia}",
            m.inertia_share
        );
        classes.insert(m.class);
    }
    assert!(classes.len() >= 2, "{classes:?}");
}

#[test]
fn bad_sensitivity_and_report_inputs_are_typed_errors() {
    let (rotor, c) = paper(Controller::paper_retuned(), false);
    for speed in [f64::NAN, f64::INFINITY, 1e300] {
        assert!(matches!(
            Sensitivity::new(&rotor, speed),
            Err(Error::InvalidParameter { .. })
        ));
    }
    let mut s = Sensitivity::new(&rotor, 838.0)
        .unwrap()
        .damping(&c)
        .unwrap();
    for frequencies in [
        vec![],
        vec![0.0, 10.0],
        vec![-1.0],
        vec![f64::NAN],
        vec![10.0, 10.0],
        vec![20.0, 10.0],
        vec![10.0, f64::INFINITY],
    ] {
        assert!(
            matches!(s.solve(&frequencies), Err(Error::InvalidParameter { .. })),
            "{frequencies:?}"
        );
    }
    // A damping matrix of another rotor's size.
    let wrong = RayleighDamping::new(1.0, 1e-5)
        .unwrap()
        .matrix(
            &RotorBuilder::new()
                .shaft(ShaftSegment::solid(0.1, 0.02, &Material::paper_steel()))
                .build()
                .unwrap(),
            RayleighBasis::Structural,
        )
        .unwrap();
    assert!(
        Sensitivity::new(&rotor, 838.0)
            .unwrap()
            .damping(&wrong)
            .is_err()
    );
    // No loop to break: a rotor without magnetic bearings.
    let linear = rotordyn::paper::shaft_and_disk()
        .support(4, LinearBearing::isotropic(1e7, 1e2).unwrap())
        .support(9, LinearBearing::isotropic(1e7, 1e2).unwrap())
        .build()
        .unwrap();
    assert!(matches!(
        Sensitivity::new(&linear, 838.0).unwrap().solve(&[100.0]),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        Modal::new(&rotor).stability_report(0),
        Err(Error::InvalidParameter { .. })
    ));
    // A rotor on linear bearings has no controller: shares are those of the rotor alone.
    let report = Modal::new(&linear)
        .speed(838.0)
        .stability_report(4)
        .unwrap();
    for m in &report.modes {
        assert_eq!(m.controller_share, Complex64::new(0.0, 0.0));
        assert_ne!(m.class, ModeClass::Controller);
    }
}

#[test]
fn shift_invert_stability_report_searches_the_modes_asked_for() {
    // The retuned paper rotor: its least-damped mode (the flexible one near 1.26e4 rad/s) lies
    // above the three lowest modes; a shift-invert report over the 20 lowest finds it as the
    // dense one does.
    let (rotor, c) = paper(Controller::paper_retuned(), false);
    let dense = Modal::new(&rotor)
        .speed(838.0)
        .damping(&c)
        .stability_report(3)
        .unwrap();
    let sparse = Modal::new(&rotor)
        .speed(838.0)
        .damping(&c)
        .solver(EigenSolver::ShiftInvert)
        .modes(20)
        .stability_report(3)
        .unwrap();
    let (d, s) = (
        dense.least_damped().unwrap(),
        sparse.least_damped().unwrap(),
    );
    assert!((d.eigenvalue() - s.eigenvalue()).norm() < 1e-6 * d.eigenvalue().norm());
    assert_eq!(d.class, s.class);
    assert!(!sparse.stability.complete);
}
