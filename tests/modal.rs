//! Modal analysis against closed forms: Euler–Bernoulli and Timoshenko beams, the spinning
//! Rayleigh beam, a rigid rotor with gyroscopic split, and the AMB closed loop.

use crate::common::{
    all_eigenvalues, assert_rel, assert_roots_of_dynamic_stiffness, rayleigh_shaft_coefficients,
    rigid_rotor, steel,
};
use num_complex::Complex64;
use rotordyn::analysis::modal;
use rotordyn::support::magnetic::Axis;
use rotordyn::*;
use std::f64::consts::PI;

/// Distinct values of a sorted list (degenerate x/y pairs of isotropic rotors merged).
fn distinct(mut v: Vec<f64>, tol: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= tol * b.abs());
    v
}

fn pinned_shaft(l: f64, d: f64, n: usize, theory: BeamTheory) -> Rotor {
    RotorBuilder::new()
        .beam_theory(theory)
        .shaft(ShaftSegment::solid(l, d, &steel()).with_elements(n))
        .pinned(0)
        .pinned(n)
        .build()
        .unwrap()
}

fn frequencies(sol: &ModalSolution) -> Vec<f64> {
    distinct(sol.modes.iter().map(|m| m.damped_frequency).collect(), 1e-7)
}

#[test]
fn euler_bernoulli_shaft_converges_to_n_pi_over_l_squared() {
    let (l, d) = (1.0, 0.05);
    let s = steel();
    let c = (s.youngs_modulus * d * d / 16.0 / s.density).sqrt(); // √(EI/ρA)
    let exact = |n: f64| (n * PI / l).powi(2) * c;
    let mut previous = [f64::INFINITY; 2];
    for n in [5, 10, 20, 40] {
        let rotor = pinned_shaft(l, d, n, BeamTheory::EulerBernoulli);
        let f = frequencies(&Modal::new(&rotor).modes(8).solve().unwrap());
        let undamped: Vec<f64> = distinct(
            UndampedModal::new(&rotor)
                .solve()
                .unwrap()
                .iter()
                .map(|m| m.natural_frequency)
                .collect(),
            1e-9,
        );
        for k in 0..2 {
            // Consistent mass: convergence from above, monotone.
            let e = exact(k as f64 + 1.0);
            assert!(
                f[k] >= e * (1.0 - 1e-9) && f[k] < previous[k],
                "{n}: {} vs {e}",
                f[k]
            );
            assert_rel(undamped[k], f[k], 1e-8);
            previous[k] = f[k];
        }
    }
    // 40 elements: within 1e-7 (the error falls as h⁴).
    assert_rel(previous[0], exact(1.0), 1e-7);
    assert_rel(previous[1], exact(2.0), 1e-6);
}

#[test]
fn timoshenko_shaft_converges_to_the_frequency_equation() {
    // L/D = 5: shear and rotary inertia lower the frequencies by several per cent.
    let (l, d) = (0.25, 0.05);
    let s = steel();
    let sec = CircularSection::solid(d);
    let (a, i) = (sec.area(), sec.second_moment());
    let ei = s.youngs_modulus * i;
    let kga = sec.shear_coefficient(s.poisson_ratio()) * s.shear_modulus() * a;
    let (ra, ri) = (s.density * a, s.density * i);
    // (κGAk² − ρAω²)(EIk² + κGA − ρIω²) − (κGAk)² = 0, lower root in ω².
    let exact = |n: f64| {
        let k = n * PI / l;
        let qa = ra * ri;
        let qb = -(kga * k * k * ri + ra * ei * k * k + ra * kga);
        let qc = kga * ei * k.powi(4);
        ((-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)).sqrt()
    };
    let error = |n: usize| -> [f64; 2] {
        let rotor = pinned_shaft(l, d, n, BeamTheory::Timoshenko);
        let f = frequencies(&Modal::new(&rotor).modes(8).solve().unwrap());
        [f[0] / exact(1.0) - 1.0, f[1] / exact(2.0) - 1.0]
    };
    let (e40, e80) = (error(40), error(80));
    for k in 0..2 {
        // From above, at second order in the element length (measured: ratio 4.00).
        let order = (e40[k] / e80[k]).log2();
        assert!(
            e80[k] > 0.0 && (order - 2.0).abs() < 0.05,
            "mode {k}: order {order}"
        );
    }
    assert!(e80[0] < 5e-6 && e80[1] < 6e-5, "{e80:?}");
    let eb = (PI / l).powi(2) * (ei / ra).sqrt();
    assert!(
        exact(1.0) < 0.97 * eb,
        "shear and rotary inertia matter here"
    );
}

#[test]
fn spinning_rayleigh_shaft_splits_into_forward_and_backward() {
    let (l, d) = (0.5, 0.1);
    // (ρA + ρIk²) ω² ∓ 2ρIk² Ω ω − EIk⁴ = 0.
    let (a, b, c) = rayleigh_shaft_coefficients(l, d);
    let rotor = pinned_shaft(l, d, 40, BeamTheory::Rayleigh);
    let mut last = (0.0, f64::INFINITY);
    for speed in [2000.0, 5000.0, 10000.0] {
        let sol = Modal::new(&rotor).speed(speed).modes(2).solve().unwrap();
        let forward = (b * speed + (b * b * speed * speed + 4.0 * a * c).sqrt()) / (2.0 * a);
        let backward = (-b * speed + (b * b * speed * speed + 4.0 * a * c).sqrt()) / (2.0 * a);
        let (lo, hi) = (&sol.modes[0], &sol.modes[1]);
        assert_eq!((lo.whirl, hi.whirl), (Whirl::Backward, Whirl::Forward));
        assert_rel(lo.damped_frequency, backward, 1e-6);
        assert_rel(hi.damped_frequency, forward, 1e-6);
        assert!(hi.damped_frequency > last.0 && lo.damped_frequency < last.1);
        last = (hi.damped_frequency, lo.damped_frequency);
    }
}

/// The mode whose damped frequency is nearest to `w`.
fn nearest_mode(sol: &ModalSolution, w: f64) -> &Mode {
    sol.modes
        .iter()
        .min_by(|x, y| {
            (x.damped_frequency - w)
                .abs()
                .total_cmp(&(y.damped_frequency - w).abs())
        })
        .unwrap()
}

/// Total mass, transverse and polar inertia about the centre of [`rigid_rotor`].
fn rigid_inertia(rotor: &Rotor, disk: Disk) -> (f64, f64, f64) {
    let e = &rotor.elements()[0];
    let (rho, a, i, l) = (
        e.density,
        e.section.area(),
        e.section.second_moment(),
        rotor.length(),
    );
    let m = rotor.total_mass();
    let jt = disk.diametral_inertia + rho * a * l.powi(3) / 12.0 + rho * i * l;
    let jp = disk.polar_inertia + 2.0 * rho * i * l;
    (m, jt, jp)
}

#[test]
fn rigid_rotor_bounce_and_gyroscopic_tilt() {
    // Fails with the printed sign of G_disk (Eq. 9, errata E3): the forward tilt would fall.
    let k = 1e6;
    let disk = Disk::new(10.0, 0.1, 0.2);
    let rotor = rigid_rotor(disk, || LinearBearing::isotropic(k, 0.0).unwrap());
    let (m, jt, jp) = rigid_inertia(&rotor, disk);
    let a = 0.2;
    for speed in [0.0, 300.0, 1000.0, -1000.0] {
        let sol = Modal::new(&rotor).speed(speed).modes(4).solve().unwrap();
        let bounce = (2.0 * k / m).sqrt();
        let w = speed.abs();
        let root = (jp * jp * w * w + 8.0 * k * a * a * jt).sqrt();
        let (fw, bw) = ((jp * w + root) / (2.0 * jt), (-jp * w + root) / (2.0 * jt));
        let f: Vec<f64> = sol.modes.iter().map(|m| m.damped_frequency).collect();
        assert_rel(f[0], bounce.min(bw), 1e-4);
        let tilt = |target: f64| nearest_mode(&sol, target);
        assert_rel(tilt(fw).damped_frequency, fw, 1e-4);
        assert_rel(tilt(bw).damped_frequency, bw, 1e-4);
        if speed != 0.0 {
            assert_eq!(tilt(fw).whirl, Whirl::Forward, "speed {speed}");
            assert_eq!(tilt(bw).whirl, Whirl::Backward, "speed {speed}");
        }
    }
}

/// Sum over nodes of the orbit sense Im(X conj(Y)) (positive: counter-clockwise about +z).
fn orbit_sense(mode: &Mode) -> f64 {
    mode.shape.chunks(5).map(|n| (n[0] * n[1].conj()).im).sum()
}

fn bearing(kxx: f64, kxy: f64, kyx: f64, kyy: f64) -> LinearBearing {
    LinearBearing::constant(SupportCoefficients {
        stiffness: [[kxx, kxy], [kyx, kyy]],
        damping: [[300.0, 0.0], [0.0, 100.0]],
    })
    .unwrap()
}

fn two_bearing_rotor(right: LinearBearing) -> Rotor {
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel()).with_elements(6))
        .disk(4, Disk::new(8.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(5e6, 200.0).unwrap())
        .support(6, right)
        .build()
        .unwrap()
}

#[test]
fn eigenvalues_come_in_conjugate_pairs() {
    // Cross-coupled bearing: a general real state matrix.
    let rotor = two_bearing_rotor(bearing(4e6, 1e5, -1e5, 6e6));
    let sol = Modal::new(&rotor)
        .speed(700.0)
        .modes(usize::MAX)
        .solve()
        .unwrap();
    let n_free = rotor.free_lateral_dofs().len();
    assert_eq!(2 * sol.modes.len() + sol.overdamped.len(), 2 * n_free);
    assert!(sol.modes.iter().all(|m| m.eigenvalue.im > 0.0));
}

#[test]
fn reversed_spin_gives_the_mirror_image() {
    // Anisotropic but mirror-symmetric supports (no cross-coupling): the system at −Ω is the
    // mirror image (y → −y) of the one at +Ω.
    let rotor = two_bearing_rotor(bearing(4e6, 0.0, 0.0, 6e6));
    let all = |speed| Modal::new(&rotor).speed(speed).modes(8).solve().unwrap();
    let (plus, minus) = (all(700.0), all(-700.0));
    for (p, m) in plus.modes.iter().zip(&minus.modes) {
        assert_rel(p.eigenvalue.re, m.eigenvalue.re, 1e-8);
        assert_rel(p.damped_frequency, m.damped_frequency, 1e-10);
        // Same whirl relative to the spin, opposite sense about +z.
        assert_eq!(p.whirl, m.whirl);
        if p.whirl != Whirl::Mixed {
            assert!(orbit_sense(p) * orbit_sense(m) < 0.0);
        }
    }
}

#[test]
fn mesh_refinement_lowers_low_frequencies_monotonically() {
    let build = |n: usize| {
        RotorBuilder::new()
            .shaft(ShaftSegment::solid(0.8, 0.05, &steel()).with_elements(n))
            .disk(Location::Position(0.4), Disk::new(15.0, 0.08, 0.16))
            .support(0, LinearBearing::isotropic(2e7, 0.0).unwrap())
            .support(n, LinearBearing::isotropic(2e7, 0.0).unwrap())
            .build()
            .unwrap()
    };
    let mut previous = [f64::INFINITY; 4];
    for n in [2, 4, 8, 16, 32] {
        let sol = Modal::new(&build(n))
            .speed(1500.0)
            .modes(4)
            .solve()
            .unwrap();
        for (k, m) in sol.modes.iter().enumerate() {
            assert!(
                m.damped_frequency < previous[k] * (1.0 + 1e-12),
                "mode {k}, {n} elements"
            );
            previous[k] = m.damped_frequency;
        }
    }
}

/// The rigid rotor on two Table 1 magnetic bearings at 3 A.
fn amb_rotor(disk: Disk) -> Rotor {
    rigid_rotor(disk, || MagneticBearing::paper_table1(3.0).unwrap())
}

#[test]
fn exact_closed_loop_satisfies_the_characteristic_equation() {
    // Different proportional gains on x and y keep the roots of the two axes apart.
    let controller_y = support::magnetic::Controller::paper_table1()
        .to_builder()
        .kp(0.8)
        .build()
        .unwrap();
    let amb = || {
        let table = MagneticBearing::paper_table1(3.0).unwrap();
        MagneticBearing::with_axis_controllers(
            *table.actuator(),
            3.0,
            *table.controller(Axis::X),
            controller_y,
        )
        .unwrap()
    };
    let disk = Disk::new(150.0, 2.0, 4.0);
    let rotor = rigid_rotor(disk, amb);
    let (m, jt, _) = rigid_inertia(&rotor, disk);
    let bearing = amb();
    let z = |axis, s: Complex64| {
        bearing.displacement_stiffness()
            + bearing.current_stiffness() * bearing.controller(axis).transfer(s)
    };
    let sol = Modal::new(&rotor).modes(usize::MAX).solve().unwrap();
    let roots: Vec<Complex64> = all_eigenvalues(&sol)
        .into_iter()
        .filter(|l| l.norm() < 1e6) // rigid-body and controller roots, not shaft bending
        .collect();
    // Bounce m s² + 2 Z(s) = 0 and tilt J s² + 2 a² Z(s) = 0, each with its 7 roots, per axis;
    // complex roots are listed once per conjugate pair.
    let count: usize = roots.iter().map(|r| if r.im > 0.0 { 2 } else { 1 }).sum();
    assert_eq!(count, 28, "{roots:?}");
    // Each closed-loop eigenvalue makes the dynamic stiffness s² M + K + Σ Z(s) (the bearings'
    // impedance on their nodes' x or y) singular: an independent frequency-domain check of the
    // coupled state-space model, including the shaft's flexibility.
    assert_roots_of_dynamic_stiffness(&rotor, z, &roots);
    // The rigid-body equations m s² + 2 Z(s) = 0 and J s² + 2 a² Z(s) = 0 hold too, up to the
    // shaft's small flexibility.
    let a2 = 0.2f64 * 0.2;
    for s in roots.iter().filter(|s| s.norm() < 1e3) {
        let rigid = [Axis::X, Axis::Y]
            .into_iter()
            .flat_map(|axis| {
                [(m, 1.0), (jt, a2)].map(|(inertia, arm)| {
                    let (i, sup) = (inertia * s * s, 2.0 * arm * z(axis, *s));
                    (i + sup).norm() / (i.norm() + sup.norm())
                })
            })
            .fold(f64::INFINITY, f64::min);
        assert!(rigid < 1e-3, "root {s}: rigid-body residual {rigid:e}");
    }
}

#[test]
fn exact_policy_catches_what_frozen_coefficients_hide() {
    // A light rotor: at the running speed the frozen K_amb, C_amb > 0 say stable, but the
    // closed loop with its delays is unstable (errata E14).
    let rotor = amb_rotor(Disk::new(2.0, 0.02, 0.04));
    let frozen = Modal::new(&rotor)
        .speed(838.0)
        .policy(SupportPolicy::RunningSpeed)
        .solve()
        .unwrap();
    let exact = Modal::new(&rotor).speed(838.0).solve().unwrap();
    assert!(frozen.stability.stable);
    assert!(!exact.stability.stable && exact.stability.max_real_part > 100.0);
    // A heavy rotor is stable on the same bearings: its bounce and tilt modes stay below the
    // band above 5357 rad/s where the loop's damping is negative.
    let heavy = amb_rotor(Disk::new(150.0, 2.0, 4.0));
    let heavy = Modal::new(&heavy).speed(838.0).solve().unwrap();
    assert!(heavy.stability.stable, "{:?}", heavy.stability);
    let worst = &exact.modes[exact.stability.least_damped.unwrap()];
    assert!(
        worst.damping_ratio < 0.0 && worst.damped_frequency > 5357.0,
        "{worst:?}"
    );
}

#[test]
fn mode_frequency_policy_matches_each_mode_to_its_own_frequency() {
    // A tabulated bearing whose stiffness rises with frequency.
    let table = CoefficientTable::new(
        vec![0.0, 1e4],
        vec![
            SupportCoefficients::isotropic(1e6, 50.0),
            SupportCoefficients::isotropic(1e8, 50.0),
        ],
    )
    .unwrap();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel()).with_elements(6))
        .disk(3, Disk::new(8.0, 0.05, 0.1))
        .support(0, LinearBearing::tabulated(table.clone()))
        .support(6, LinearBearing::tabulated(table))
        .build()
        .unwrap();
    let sol = Modal::new(&rotor)
        .speed(300.0)
        .modes(4)
        .policy(SupportPolicy::ModeFrequency)
        .solve()
        .unwrap();
    for m in &sol.modes {
        let f = m.support_frequency.unwrap();
        assert_rel(f, m.damped_frequency, 1e-7);
    }
    // Each differs from the running-speed evaluation.
    let frozen = Modal::new(&rotor)
        .speed(300.0)
        .modes(4)
        .policy(SupportPolicy::RunningSpeed)
        .solve()
        .unwrap();
    assert!(sol.modes[0].damped_frequency > 1.01 * frozen.modes[0].damped_frequency);
}

#[test]
fn frozen_magnetic_bearing_at_zero_speed_is_an_error() {
    let rotor = amb_rotor(Disk::new(10.0, 0.1, 0.2));
    let err = Modal::new(&rotor)
        .policy(SupportPolicy::RunningSpeed)
        .solve()
        .unwrap_err();
    assert!(
        matches!(err, Error::InvalidParameter { ref field, .. } if field.contains("omega")),
        "{err}"
    );
    assert!(Modal::new(&rotor).speed(f64::NAN).solve().is_err());
    assert!(Modal::new(&rotor).modes(0).solve().is_err());
}

#[test]
fn shift_invert_solver_finds_the_same_lowest_modes() {
    let n = 60;
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(2.0, 0.08, &steel()).with_elements(n))
        .disk(n / 3, Disk::new(30.0, 0.3, 0.6))
        .disk(2 * n / 3, Disk::new(20.0, 0.2, 0.4))
        .support(0, LinearBearing::isotropic(5e7, 2e3).unwrap())
        .support(
            n,
            LinearBearing::constant(SupportCoefficients {
                stiffness: [[4e7, 2e6], [-2e6, 6e7]],
                damping: [[3e3, 0.0], [0.0, 1e3]],
            })
            .unwrap(),
        )
        .build()
        .unwrap();
    let dense = Modal::new(&rotor)
        .speed(1000.0)
        .modes(12)
        .solver(EigenSolver::Dense)
        .solve()
        .unwrap();
    let partial = Modal::new(&rotor)
        .speed(1000.0)
        .modes(12)
        .solver(EigenSolver::ShiftInvert)
        .solve()
        .unwrap();
    assert_eq!(partial.modes.len(), 12);
    for (d, p) in dense.modes.iter().zip(&partial.modes) {
        assert!((p.eigenvalue - d.eigenvalue).norm() <= 1e-9 * d.eigenvalue.norm());
        assert!(p.residual < 1e-14 && d.residual < 1e-14);
        assert_eq!(p.whirl, d.whirl);
        assert!(modal::mac(&p.shape, &d.shape) > 1.0 - 1e-9);
    }
    assert!(dense.stability.complete && !partial.stability.complete);
    assert_eq!(partial.solver, EigenSolver::ShiftInvert);
    // Exact support dynamics (controller states) in the sparse pencil too, and the frozen
    // coefficients, agree with the dense solver, down to the x/y pairs of the heavily damped
    // (ζ ≈ 0.9) rigid modes split by 3e-8 only, which the refinement of clusters separates;
    // to 1e-8 on the stiff shaft's mode at 3.7e7 rad/s.
    let amb = amb_rotor(Disk::new(10.0, 0.1, 0.2));
    for policy in [SupportPolicy::Exact, SupportPolicy::RunningSpeed] {
        let solve = |solver| {
            Modal::new(&amb)
                .speed(500.0)
                .modes(6)
                .policy(policy)
                .solver(solver)
                .solve()
                .unwrap()
        };
        let (d, p) = (solve(EigenSolver::Dense), solve(EigenSolver::ShiftInvert));
        assert_eq!(d.modes.len(), p.modes.len());
        for (d, p) in d.modes.iter().zip(&p.modes) {
            assert!(
                (d.eigenvalue - p.eigenvalue).norm() <= 1e-8 * d.eigenvalue.norm(),
                "{policy:?}: {} vs {} (residuals {:e}, {:e})",
                d.eigenvalue,
                p.eigenvalue,
                d.residual,
                p.residual
            );
            assert!(
                p.residual < 1e-12,
                "{policy:?}: residual {:e} {:e} {}",
                p.residual,
                d.residual,
                p.eigenvalue
            );
        }
    }
}

#[test]
fn axisymmetric_rotors_give_the_same_modes_through_complex_coordinates() {
    // The isotropic rotor goes through the complex half-size problem; a 1e-9 anisotropy of one
    // bearing forces the real solver. Both must agree, including the exact AMB states.
    let build = |kyy: f64| {
        let anisotropic = LinearBearing::constant(SupportCoefficients {
            stiffness: [[2e7, 0.0], [0.0, kyy]],
            damping: [[400.0, 0.0], [0.0, 400.0]],
        })
        .unwrap();
        RotorBuilder::new()
            .shaft(ShaftSegment::solid(0.2, 0.035, &steel()).with_elements(10))
            .disk(5, Disk::paper())
            .support(2, MagneticBearing::paper_table1(3.0).unwrap())
            .support(8, MagneticBearing::paper_table1(3.0).unwrap())
            .support(10, anisotropic)
            .build()
            .unwrap()
    };
    let (iso, aniso) = (build(2e7), build(2e7 * (1.0 + 1e-9)));
    for speed in [0.0, 838.0] {
        let a = Modal::new(&iso).speed(speed).modes(10).solve().unwrap();
        let b = Modal::new(&aniso).speed(speed).modes(10).solve().unwrap();
        assert_eq!(a.modes.len(), b.modes.len());
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!((x.eigenvalue - y.eigenvalue).norm() < 1e-6 * x.eigenvalue.norm());
            if speed > 0.0 {
                assert_eq!(x.whirl, y.whirl);
            }
            assert!(modal::mac(&x.shape, &y.shape) > 0.999 || speed == 0.0);
        }
        assert_rel(a.stability.max_real_part, b.stability.max_real_part, 1e-6);
        assert_eq!(a.overdamped.len(), b.overdamped.len());
    }
}

/// The tilt modes of [`rigid_rotor`] (bearings at ±a from the disk) on supports of stiffness
/// [[kxx, c], [c, kyy]], from the two-DOF model in the slopes φ = (θy, −θx):
/// Jt φ̈x + ΩJp φ̇y + 2a²(kxx φx + c φy) = 0, Jt φ̈y − ΩJp φ̇x + 2a²(c φx + kyy φy) = 0.
/// With φ = Φ e^{jωt} and (A, B, C) = 2a²(kxx, kyy, c):
/// (A − Jtω²)(B − Jtω²) − C² − (ωΩJp)² = 0, i.e.
/// Jt² ω⁴ − (Jt(A + B) + Ω²Jp²) ω² + AB − C² = 0, and Φ = (1, −(A − Jtω²)/(C + jωΩJp)).
/// Returns (ω, whirl ratio 2 Im(Φx conj Φy)/|Φ|² relative to the spin) of both modes.
fn rigid_tilt_closed_form(
    (jt, jp): (f64, f64),
    speed: f64,
    (kxx, kyy, c): (f64, f64, f64),
) -> [(f64, f64); 2] {
    let arm = 0.2;
    let (a, b, c) = (
        2.0 * arm * arm * kxx,
        2.0 * arm * arm * kyy,
        2.0 * arm * arm * c,
    );
    let p = jt * (a + b) + speed * speed * jp * jp;
    let disc = (p * p - 4.0 * jt * jt * (a * b - c * c)).sqrt();
    [p - disc, p + disc].map(|w2| {
        let w = (w2 / (2.0 * jt * jt)).sqrt();
        let phi_y = -(a - jt * w * w) / Complex64::new(c, w * speed * jp);
        let ratio = 2.0 * (phi_y.conj()).im / (1.0 + phi_y.norm_sqr());
        (w, ratio * speed.signum())
    })
}

/// The rigid rotor on undamped bearings [[kxx, c], [c, kyy]].
fn rigid_on(kxx: f64, kyy: f64, c: f64) -> (Rotor, (f64, f64, f64)) {
    let disk = Disk::new(10.0, 0.1, 0.2);
    let rotor = rigid_rotor(disk, || {
        LinearBearing::constant(SupportCoefficients {
            stiffness: [[kxx, c], [c, kyy]],
            damping: [[0.0; 2]; 2],
        })
        .unwrap()
    });
    let inertia = rigid_inertia(&rotor, disk);
    (rotor, inertia)
}

/// Checks the tilt modes of [`rigid_on`] against [`rigid_tilt_closed_form`]: frequency, whirl
/// ratio and label; the bounce modes (planar: m ẍ + K x = 0 has real shapes) are mixed.
#[track_caller]
fn check_rigid_whirl(kxx: f64, kyy: f64, c: f64, speed: f64, labels: [Whirl; 2]) -> [f64; 2] {
    let (rotor, (m, jt, jp)) = rigid_on(kxx, kyy, c);
    let sol = Modal::new(&rotor).speed(speed).modes(4).solve().unwrap();
    let nearest = |w: f64| nearest_mode(&sol, w);
    let mut ratios = [0.0; 2];
    for (k, ((w, ratio), label)) in rigid_tilt_closed_form((jt, jp), speed, (kxx, kyy, c))
        .into_iter()
        .zip(labels)
        .enumerate()
    {
        let mode = nearest(w);
        assert_rel(mode.damped_frequency, w, 1e-5);
        assert!(
            (mode.whirl_ratio - ratio).abs() <= 1e-4 * ratio.abs(),
            "tilt {k}: W = {} vs {ratio}",
            mode.whirl_ratio
        );
        assert_eq!(mode.whirl, label, "tilt {k}, W = {}", mode.whirl_ratio);
        ratios[k] = mode.whirl_ratio;
    }
    // Bounce: the eigenvalues of K / m, planar along K's principal axes (|W| of the order of
    // the eigenvectors' rounding, ε (ω_max/ω)² with the stiff shaft's ω_max ≈ 9e6 rad/s).
    let (mean, half) = (
        0.5 * (kxx + kyy),
        (0.25 * (kxx - kyy).powi(2) + c * c).sqrt(),
    );
    for k in [mean - half, mean + half] {
        let mode = nearest((2.0 * k / m).sqrt());
        assert_rel(mode.damped_frequency, (2.0 * k / m).sqrt(), 1e-5);
        assert!(
            mode.whirl_ratio.abs() < 1e-6,
            "bounce W = {}",
            mode.whirl_ratio
        );
        assert_eq!(mode.whirl, Whirl::Mixed);
    }
    ratios
}

#[test]
fn anisotropic_rigid_rotor_whirl_matches_the_two_dof_closed_form() {
    // kxx ≠ kyy, no cross-coupling: the lower tilt mode whirls backward, the upper forward
    // (ω₁² < min(A, B)/Jt < max(A, B)/Jt < ω₂²), both elliptical; reversing the spin keeps
    // the labels relative to it.
    for speed in [300.0, -300.0, 50.0] {
        let ratios = check_rigid_whirl(1e6, 2e6, 0.0, speed, [Whirl::Backward, Whirl::Forward]);
        assert!(ratios[0] > -0.999 && ratios[1] < 0.999, "{ratios:?}");
    }
}

#[test]
fn cross_coupled_rigid_rotor_whirl_matches_the_two_dof_closed_form() {
    // kxy = kyx: at low speed the tilt orbits are nearly straight lines along K's principal
    // axes (|W| of a few per cent), still backward (lower) and forward (upper).
    let ratios = check_rigid_whirl(1.5e6, 1.5e6, 4e5, 20.0, [Whirl::Backward, Whirl::Forward]);
    assert!(ratios.iter().all(|r| r.abs() < 0.2), "{ratios:?}");
    // Faster, the gyroscopic coupling dominates and the orbits round out.
    check_rigid_whirl(1.5e6, 1.5e6, 4e5, 2000.0, [Whirl::Backward, Whirl::Forward]);
}

#[test]
fn planar_modes_of_a_non_spinning_anisotropic_rotor_are_mixed() {
    // Without spin the x–z and y–z planes decouple: every orbit is a straight line, and W is
    // rounding (up to ε (ω_max/ω)² ≈ 1e-7 on the nearly rigid rotor, whose shaft modes near
    // 9e6 rad/s are left out). A symmetric cross-coupling rotates the planes but keeps the
    // undamped modes real.
    let rigid = rigid_on(1e6, 2e6, 0.0).0;
    let rotated = rigid_on(1.5e6, 1.5e6, 4e5).0;
    let flexible = two_bearing_rotor(bearing(4e6, 0.0, 0.0, 6e6));
    for (rotor, modes, noise) in [(&rigid, 4, 1e-6), (&rotated, 4, 1e-6), (&flexible, 8, 1e-9)] {
        let sol = Modal::new(rotor).modes(modes).solve().unwrap();
        assert_eq!(sol.modes.len(), modes);
        for m in &sol.modes {
            assert!(m.whirl_ratio.abs() < noise, "W = {}", m.whirl_ratio);
            assert_eq!(m.whirl, Whirl::Mixed);
        }
    }
}

#[test]
fn cross_coupled_flexible_rotor_is_labelled_by_its_energy_not_by_every_node() {
    // kxy = kyx on both bearings: nearly planar orbits, and near the nodal points some orbits
    // turn the other way than the rest of the shaft (the old every-node rule called these
    // modes mixed). The label follows the kinetic-energy weighting, checked against a lumped
    // version of it: (E_f − E_b)/(E_f + E_b) with E_f,b = Σ m_i R²_f,b at node i and m_i the
    // row sums of M over the x DOFs (half of each element's mass, plus the disk).
    let bearing = |kxx: f64, kyy: f64| {
        LinearBearing::constant(SupportCoefficients {
            stiffness: [[kxx, 1e6], [1e6, kyy]],
            damping: [[0.0; 2]; 2],
        })
        .unwrap()
    };
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel()).with_elements(6))
        .disk(4, Disk::new(8.0, 0.05, 0.1))
        .support(0, bearing(5e6, 5e6))
        .support(6, bearing(4e6, 6e6))
        .build()
        .unwrap();
    let m = rotor.mass_matrix().unwrap().to_dense();
    let lumped: Vec<f64> = (0..rotor.n_nodes())
        .map(|i| {
            (0..rotor.n_nodes())
                .map(|j| m[(Dof::X.global(i), Dof::X.global(j))])
                .sum()
        })
        .collect();
    assert_rel(lumped.iter().sum(), rotor.total_mass(), 1e-12);
    let sol = Modal::new(&rotor).speed(700.0).modes(6).solve().unwrap();
    let mut disagreeing = 0;
    for mode in &sol.modes {
        let (mut h, mut size) = (0.0, 0.0);
        for (node, &mi) in mode.shape.chunks(5).zip(&lumped) {
            h += mi * 2.0 * (node[0] * node[1].conj()).im;
            size += mi * (node[0].norm_sqr() + node[1].norm_sqr());
        }
        let reference = h / size;
        let expected = if reference > 0.0 {
            Whirl::Forward
        } else {
            Whirl::Backward
        };
        assert_eq!(mode.whirl, expected, "W = {}", mode.whirl_ratio);
        assert!(
            (mode.whirl_ratio - reference).abs() < 0.1 * reference.abs(),
            "W = {} vs lumped {reference}",
            mode.whirl_ratio
        );
        let r = &mode.node_whirl_ratios;
        assert_eq!(r.len(), rotor.n_nodes());
        if r.iter().any(|&x| x > 0.0) && r.iter().any(|&x| x < 0.0) {
            disagreeing += 1;
        }
    }
    assert!(disagreeing >= 3, "{disagreeing} modes with both senses");
}
