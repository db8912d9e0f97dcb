//! The sampled (digital) AMB controller in the time domain: its discrete PID against the
//! recurrence it stands for, its 1X steady state against the continuous loop as T → 0, and its
//! stability boundary against the discrete-time characteristic equation of one mass.

use crate::common::{amb_rotor_with, one_mass};
use nalgebra::{DMatrix, DVector};
use rotordyn::analysis::SupportDynamics;
use rotordyn::support::magnetic::Controller;
use rotordyn::*;

#[test]
fn discrete_pid_is_the_backward_euler_recurrence() {
    let period = 1e-4;
    for controller in [
        Controller::paper_table1(),
        Controller::paper_table1()
            .to_builder()
            .kic(0.0)
            .build()
            .unwrap(),
        Controller::paper_table1()
            .to_builder()
            .derivative_filter_time_constant(0.0)
            .build()
            .unwrap(),
        Controller::paper_table1()
            .to_builder()
            .kd(0.0)
            .build()
            .unwrap(),
    ] {
        let d = controller.discrete(period).unwrap();
        let (kp, kic, kd, t0) = (
            controller.kp(),
            controller.kic(),
            controller.kd(),
            controller.derivative_filter_time_constant(),
        );
        let g = controller.sensor_gain() * controller.controller_gain();
        let mut x = DVector::zeros(d.n_states());
        let (mut integral, mut derivative, mut previous) = (0.0, 0.0, 0.0);
        for k in 0..200 {
            let u = 1e-5 * (0.37 * k as f64).sin() + 2e-6;
            integral += kic * period * u;
            derivative = t0 / (t0 + period) * derivative + kd / (t0 + period) * (u - previous);
            previous = u;
            let expected = g * (kp * u + integral + derivative);
            let v = (&d.c * &x)[0] + d.d * u;
            x = &d.a * &x + &d.b * u;
            assert!(
                (v - expected).abs() <= 1e-12 * expected.abs().max(1e-3),
                "{k}"
            );
        }
    }
    assert!(Controller::paper_table1().discrete(0.0).is_err());
    assert!(Controller::paper_table1().discrete(f64::NAN).is_err());
}

/// The rigid rotor of `common::amb_rotor_with(controller)`, an unbalance at its disk (node 2).
fn rigid_rotor(controller: Controller) -> (Rotor, UnbalanceLoad) {
    let rotor = amb_rotor_with(controller);
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(2, 1.0, 1e-5, 0.0)]).unwrap();
    (rotor, unbalance)
}

/// The 1X amplitude of `x(t)` by least squares on `c + a cos Ωt + b sin Ωt`.
fn amplitude_1x(times: &[f64], x: &[f64], omega: f64) -> f64 {
    let mut n = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (&t, &v) in times.iter().zip(x) {
        let phi = nalgebra::Vector3::new(1.0, (omega * t).cos(), (omega * t).sin());
        n += phi * phi.transpose();
        r += phi * v;
    }
    let p = n.lu().solve(&r).unwrap();
    p[1].hypot(p[2])
}

#[test]
fn sampled_steady_state_tends_to_the_continuous_loop_as_the_period_shrinks() {
    // The continuous reference has no Padé delay: the sampled loop's delay (one sample, plus
    // half a sample of hold) vanishes with T. Both errors are O(T).
    let speed = 838.0;
    let continuous = Controller::paper_table1()
        .to_builder()
        .delay_time(0.0)
        .build()
        .unwrap();
    let (rotor, unbalance) = rigid_rotor(continuous);
    let reference = HarmonicResponse::new(&rotor)
        .unwrap()
        .unbalance(&unbalance, speed)
        .unwrap()[Dof::X.global(2)]
    .norm();
    let errors: Vec<f64> = [4e-5, 2e-5, 1e-5]
        .iter()
        .map(|&period| {
            let history = TimeResponse::new(&rotor, speed)
                .support_dynamics(SupportDynamics::Sampled {
                    period,
                    delay_samples: 1,
                })
                .unbalance(unbalance.clone())
                .gravity(false)
                .revolutions(50.0)
                .discard_revolutions(40.0)
                .output_nodes(vec![2])
                .run()
                .unwrap();
            let a = amplitude_1x(&history.times, &history.x[0], speed);
            (a - reference).abs() / reference
        })
        .collect();
    for pair in errors.windows(2) {
        let order = pair[0] / pair[1];
        assert!((1.6..2.5).contains(&order), "errors {errors:?}: not O(T)");
    }
    assert!(errors[2] < 0.02, "{errors:?}");
}

/// The spectral radius of the one-mass loop sampled at `period` with an ideal amplifier, a PD
/// controller (backward difference) and one sample of delay, from the exact zero-order-hold
/// discretization of the plant: state `[x_k, ẋ_k, x_{k−1}, v_{k−1}]`.
fn spectral_radius(m: f64, k: f64, gain: f64, kp: f64, kd: f64, period: f64) -> f64 {
    // m ẍ = −k x + gain·v (gain = −k_i P2 < 0): the augmented [A B; 0 0] T exponential.
    let mut augmented = DMatrix::<f64>::zeros(3, 3);
    augmented[(0, 1)] = period;
    augmented[(1, 0)] = -k / m * period;
    augmented[(1, 2)] = gain / m * period;
    let e = augmented.exp();
    let g = 1.6e4 * 4.0; // P1·P3
    let mut z = DMatrix::<f64>::zeros(4, 4);
    // x, ẋ at k+1 from the held v_{k−1}.
    for i in 0..2 {
        z[(i, 0)] = e[(i, 0)];
        z[(i, 1)] = e[(i, 1)];
        z[(i, 3)] = e[(i, 2)];
    }
    z[(2, 0)] = 1.0; // x_k is the next "previous"
    // v_k = g (kp x_k + kd (x_k − x_{k−1})/T)
    z[(3, 0)] = g * (kp + kd / period);
    z[(3, 2)] = -g * kd / period;
    z.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

#[test]
fn sampled_stability_boundary_is_the_discrete_characteristic_equation() {
    let period = 1e-4;
    let pd = |kd: f64| {
        Controller::builder()
            .sensor_gain(1.6e4)
            .controller_gain(4.0)
            .kp(0.6)
            .kd(kd)
            .derivative_filter_time_constant(0.0)
            .amplifier_time_constant(0.0)
            .delay_time(0.0)
            .build()
            .unwrap()
    };
    let (rotor, amb) = one_mass(pd(1e-4));
    let mm = rotor.mass_matrix().unwrap();
    let kk = rotor.stiffness_matrix().unwrap();
    let x = Dof::X.global(0);
    let m = *mm.get(x, x).unwrap();
    let k = *kk.get(x, x).unwrap() + amb.displacement_stiffness();
    let gain = -amb.current_stiffness() * 1.0;
    let rho = |kd: f64| spectral_radius(m, k, gain, 0.6, kd, period);
    // The upper kd boundary by bisection from a stable kd.
    let (mut lo, mut hi) = (2e-4, 1e-1);
    assert!(rho(lo) < 1.0 && rho(hi) > 1.0, "{} {}", rho(lo), rho(hi));
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if rho(mid) < 1.0 { lo = mid } else { hi = mid }
    }
    let critical = lo;
    // The time response with the library's sampled loop, 1 % either side, after a kick.
    let growth = |kd: f64| -> f64 {
        let (rotor, _) = one_mass(pd(kd));
        let kick = move |t: f64, f: &mut [f64]| {
            if t < period {
                f[Dof::X.global(0)] = 10.0;
            }
        };
        let history = TimeResponse::new(&rotor, 100.0)
            .support_dynamics(SupportDynamics::Sampled {
                period,
                delay_samples: 1,
            })
            .gravity(false)
            .revolutions(6.0)
            .output_nodes(vec![0])
            .divergence_bound(f64::INFINITY)
            .run_with_load(Some(kick))
            .unwrap();
        let x = &history.x[0];
        let fifth = x.len() / 5;
        let peak = |s: &[f64]| s.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        peak(&x[4 * fifth..]) / peak(&x[..fifth])
    };
    let (below, above) = (growth(0.99 * critical), growth(1.01 * critical));
    assert!(below < 0.5, "kd = 0.99 kd_c: the kick grows by {below}");
    assert!(
        above > 2.0,
        "kd = 1.01 kd_c: the kick grows by only {above}"
    );
}

#[test]
fn sampled_treatment_rejects_what_it_cannot_do() {
    let (rotor, unbalance) = rigid_rotor(Controller::paper_table1());
    let base = TimeResponse::new(&rotor, 838.0)
        .unbalance(unbalance)
        .revolutions(2.0);
    for period in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        let r = base
            .clone()
            .support_dynamics(SupportDynamics::Sampled {
                period,
                delay_samples: 1,
            })
            .run();
        assert!(
            matches!(r, Err(Error::InvalidParameter { .. })),
            "{period}: {r:?}"
        );
    }
    let sampled = SupportDynamics::Sampled {
        period: 1e-4,
        delay_samples: 1,
    };
    let r = base
        .clone()
        .support_dynamics(sampled)
        .start(rotordyn::TransientStart::SteadyState)
        .run();
    assert!(matches!(r, Err(Error::InvalidParameter { .. })), "{r:?}");
    // The step divides the period.
    let dt = base.clone().support_dynamics(sampled).step_size().unwrap();
    let ratio = 1e-4 / dt;
    assert!((ratio - ratio.round()).abs() < 1e-9 && dt <= TAU_OVER_1024 / 838.0);
    // A rotor on linear bearings has nothing to sample.
    let steel = Material::paper_steel();
    let plain = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(4))
        .support(0, LinearBearing::isotropic(1e7, 100.0).unwrap())
        .support(4, LinearBearing::isotropic(1e7, 100.0).unwrap())
        .build()
        .unwrap();
    let r = TimeResponse::new(&plain, 300.0)
        .support_dynamics(sampled)
        .revolutions(1.0)
        .run();
    assert!(matches!(r, Err(Error::InvalidParameter { .. })), "{r:?}");
}

const TAU_OVER_1024: f64 = std::f64::consts::TAU / 1024.0;
