//! Modal answers on badly scaled and large models: the dense solver against closed forms, the
//! shift-invert solver and an independent balanced reference (nalgebra's own Parlett–Reinsch
//! balancing and Schur form); eigen-residuals; the automatic solver choice.

use nalgebra::DMatrix;
use num_complex::Complex64;
use proptest::prelude::*;
use rotordyn::*;

/// A Jeffcott-type rotor: a 0.5 m Euler–Bernoulli shaft of 20 mm diameter (E = 200 GPa) that is
/// nearly massless (ρ = 1e-2 kg/m³), a 10 kg disk (I_d = 0.05, I_p = 0.1 kg·m²) at mid-span and
/// isotropic bearings k_b, c_b at both ends. cond(M) ≈ 1e11.
fn jeffcott(k_b: f64, c_b: f64) -> Rotor {
    let light = Material::new("light", 1e-2, 2e11, ShearProperty::PoissonRatio(0.3));
    RotorBuilder::new()
        .beam_theory(BeamTheory::EulerBernoulli)
        .shaft(ShaftSegment::solid(0.5, 0.02, &light).with_elements(10))
        .disk(5, Disk::new(10.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(k_b, c_b).unwrap())
        .support(10, LinearBearing::isotropic(k_b, c_b).unwrap())
        .build()
        .unwrap()
}

/// The root nearest `start` of the polynomial with coefficients `c` (highest power first), by
/// Newton's method: the polynomial, not the finite-element model, defines the root.
fn root_near(c: &[Complex64], start: Complex64) -> Complex64 {
    let mut s = start;
    for _ in 0..100 {
        let (mut p, mut dp) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        for &a in c {
            dp = dp * s + p;
            p = p * s + a;
        }
        let step = p / dp;
        s -= step;
        if step.norm() <= 1e-15 * s.norm() {
            break;
        }
    }
    s
}

fn c(re: f64) -> Complex64 {
    Complex64::new(re, 0.0)
}

/// The closed forms of the massless-shaft Jeffcott rotor on damped supports, at spin Ω:
/// - bounce: the disk m on the shaft's mid-span stiffness k_s = 48EI/L³ in series with the two
///   bearings 2(k_b + c_b s): 2c_b m s³ + m(k_s + 2k_b) s² + 2k_s c_b s + 2k_s k_b = 0;
/// - tilt: I_d s² ∓ jΩ I_p s + k_t(s) = 0 (forward −, backward +, in complex coordinates),
///   1/k_t = 1/k_θ + 2/(L²(k_b + c_b s)), k_θ = 12EI/L (a couple at mid-span of a pinned beam),
///   i.e. I_d L² c_b s³ + (I_d(L²k_b + 2k_θ) ∓ jΩ I_p L² c_b) s² + (k_θ L² c_b ∓ jΩ I_p (L²k_b
///   + 2k_θ)) s + k_θ L² k_b = 0.
fn closed_form_roots(
    k_b: f64,
    c_b: f64,
    speed: f64,
    modes: &[Mode],
) -> Vec<(Complex64, Complex64)> {
    let (l, ei) = (0.5f64, 2e11 * std::f64::consts::PI * 0.02f64.powi(4) / 64.0);
    let (m, i_d, i_p) = (10.0, 0.05, 0.1);
    let (k_s, k_t) = (48.0 * ei / l.powi(3), 12.0 * ei / l);
    let bounce = [
        c(2.0 * c_b * m),
        c(m * (k_s + 2.0 * k_b)),
        c(2.0 * k_s * c_b),
        c(2.0 * k_s * k_b),
    ];
    let tilt = |sign: f64| {
        let g = Complex64::new(0.0, -sign * speed * i_p);
        [
            c(i_d * l * l * c_b),
            c(i_d * (l * l * k_b + 2.0 * k_t)) + g * l * l * c_b,
            c(k_t * l * l * c_b) + g * (l * l * k_b + 2.0 * k_t),
            c(k_t * l * l * k_b),
        ]
    };
    // Each of the four lowest FE modes against the root of its own polynomial next to it.
    modes
        .iter()
        .map(|mode| {
            let lambda = mode.eigenvalue;
            let candidates = [
                root_near(&bounce, lambda),
                root_near(&tilt(1.0), lambda),
                root_near(&tilt(-1.0), lambda),
            ];
            let exact = candidates
                .into_iter()
                .min_by(|a, b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
                .unwrap();
            (lambda, exact)
        })
        .collect()
}

#[test]
fn badly_scaled_jeffcott_rotor_matches_its_closed_form_with_both_solvers() {
    let (k_b, c_b) = (1e6, 100.0);
    let rotor = jeffcott(k_b, c_b);
    for speed in [0.0, 500.0, 3000.0] {
        let solve = |solver| {
            Modal::new(&rotor)
                .speed(speed)
                .modes(4)
                .solver(solver)
                .solve()
                .unwrap()
        };
        let dense = solve(EigenSolver::Dense);
        let partial = solve(EigenSolver::ShiftInvert);
        assert!(dense.stability.stable && dense.stability.complete && dense.stability.reliable);
        assert!(partial.stability.stable && !partial.stability.complete);
        for (d, p) in dense.modes.iter().zip(&partial.modes) {
            assert!(
                (d.eigenvalue - p.eigenvalue).norm() <= 1e-9 * d.eigenvalue.norm(),
                "Ω = {speed}: dense {} vs shift-invert {}",
                d.eigenvalue,
                p.eigenvalue
            );
            assert!(
                d.residual < 1e-12 && p.residual < 1e-12,
                "Ω = {speed}: residuals {:e}, {:e}",
                d.residual,
                p.residual
            );
        }
        // The residual shaft mass, m_s/m = 1.6e-7 (and its share of the disk's inertia), moves
        // the roots by ≈ 1e-7 of |λ| (measured 1.5e-9 … 8.4e-8): the bound asserted is 2e-7.
        for (fe, exact) in closed_form_roots(k_b, c_b, speed, &dense.modes) {
            assert!(
                (fe - exact).norm() <= 2e-7 * exact.norm(),
                "Ω = {speed}: FE {fe} vs closed form {exact}"
            );
            // ζ = −Re λ/|λ| then moves by at most as much, absolutely (measured: 6.5e-12 for the
            // bounce pair, ≤ 2.9e-8 for the conical ones).
            let zeta = |l: Complex64| -l.re / l.norm();
            assert!(
                (zeta(fe) - zeta(exact)).abs() <= 2e-7,
                "Ω = {speed}: ζ {:e} vs {:e}",
                zeta(fe),
                zeta(exact)
            );
        }
    }
}

#[test]
fn badly_scaled_undamped_jeffcott_rotor_is_neutral_not_unstable() {
    let rotor = jeffcott(1e6, 0.0);
    for speed in [0.0, 500.0, 3000.0] {
        let sol = Modal::new(&rotor).speed(speed).modes(8).solve().unwrap();
        assert_eq!(sol.solver, EigenSolver::Dense);
        assert!(
            sol.stability.stable && sol.stability.reliable,
            "Ω = {speed}"
        );
        for m in &sol.modes {
            assert!(
                m.damping_ratio.abs() <= 1e-9,
                "Ω = {speed}: ζ = {:e} at {} rad/s",
                m.damping_ratio,
                m.damped_frequency
            );
        }
    }
}

/// The eigenvalues of the free lateral system computed independently of the crate's solvers,
/// with nalgebra: the inverse first-order matrix `A⁻¹ = [−K⁻¹D, −K⁻¹M; I, 0]` (dense LU of K,
/// supports at their constant coefficients), nalgebra's own Parlett–Reinsch balancing and its
/// Schur form; λ = 1/μ.
fn balanced_reference(rotor: &Rotor, speed: f64) -> Vec<Complex64> {
    let free = rotor.free_lateral_dofs();
    let n = free.len();
    let dense = |a: &GlobalMatrix| {
        let a = free.restrict_matrix(a).unwrap().to_dense();
        DMatrix::from_fn(n, n, |i, j| a[(i, j)])
    };
    let (ks, cs) = rotor.support_matrices(speed.abs()).unwrap();
    let m = dense(&rotor.mass_matrix().unwrap());
    let k = dense(&rotor.stiffness_matrix().unwrap()) + dense(&ks);
    let d = dense(&cs) - dense(&rotor.gyroscopic_matrix().unwrap()) * speed;
    let lu = k.lu();
    let (kd, km) = (lu.solve(&d).unwrap(), lu.solve(&m).unwrap());
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(n + i, i)] = 1.0;
        for j in 0..n {
            a[(i, j)] = -kd[(i, j)];
            a[(i, n + j)] = -km[(i, j)];
        }
    }
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a);
    a.schur()
        .complex_eigenvalues()
        .iter()
        .map(|mu| 1.0 / mu)
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Mass scales from 1e-6 to 1e6 (shaft density, disk mass and inertia), stiff and soft,
    /// cross-coupled and damped bearings: the dense solver, the shift-invert solver and the
    /// balanced reference agree, and every reported eigenpair has a backward error < 1e-8.
    #[test]
    fn dense_shift_invert_and_balanced_reference_agree_on_badly_scaled_models(
        density_exp in -6.0f64..0.0,
        disk_exp in -6.0f64..6.0,
        stiffness_exp in 5.0f64..9.0,
        coupling in -0.5f64..0.5,
        damping_exp in 0.0f64..4.0,
        speed in 0.0f64..3000.0,
        elements in 4usize..9,
    ) {
        let shaft = Material::new("shaft", 7850.0 * 10f64.powf(density_exp), 2e11,
            ShearProperty::PoissonRatio(0.3));
        let mass = 10f64.powf(disk_exp);
        let k = 10f64.powf(stiffness_exp);
        let bearing = || LinearBearing::constant(SupportCoefficients {
            stiffness: [[k, coupling * k], [coupling * k, 1.3 * k]],
            damping: [[10f64.powf(damping_exp), 0.0], [0.0, 2.0 * 10f64.powf(damping_exp)]],
        }).unwrap();
        let rotor = RotorBuilder::new()
            .shaft(ShaftSegment::solid(0.6, 0.03, &shaft).with_elements(elements))
            .disk(elements / 2, Disk::new(mass, 0.01 * mass, 0.02 * mass))
            .support(0, bearing())
            .support(elements, bearing())
            .build()
            .unwrap();
        let solve = |solver| Modal::new(&rotor).speed(speed).modes(4).max_damping_ratio(1.0)
            .solver(solver).solve().unwrap();
        let dense = solve(EigenSolver::Dense);
        let partial = solve(EigenSolver::ShiftInvert);
        let reference = balanced_reference(&rotor, speed);
        prop_assert!(dense.stability.reliable && dense.stability.stable);
        for (d, p) in dense.modes.iter().zip(&partial.modes) {
            let scale = d.eigenvalue.norm();
            prop_assert!((d.eigenvalue - p.eigenvalue).norm() <= 1e-8 * scale,
                "dense {} vs shift-invert {}", d.eigenvalue, p.eigenvalue);
            let nearest = reference.iter().map(|r| (r - d.eigenvalue).norm())
                .fold(f64::INFINITY, f64::min);
            prop_assert!(nearest <= 1e-8 * scale, "dense {} off the reference by {:e}",
                d.eigenvalue, nearest);
            prop_assert!(d.residual < 1e-8 && p.residual < 1e-8,
                "residuals {:e} {:e}", d.residual, p.residual);
        }
    }
}

/// A 40-element shaft with two disks on anisotropic, damped bearings (164 free DOFs).
fn shaft(elements: usize) -> Rotor {
    let steel = Material::paper_steel();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(1.2, 0.06, &steel).with_elements(elements))
        .disk(elements / 3, Disk::new(15.0, 0.1, 0.2))
        .disk(2 * elements / 3, Disk::new(10.0, 0.06, 0.12))
        .support(0, LinearBearing::isotropic(2e7, 1e3).unwrap())
        .support(
            elements,
            LinearBearing::constant(SupportCoefficients {
                stiffness: [[1.5e7, 0.0], [0.0, 3e7]],
                damping: [[2e3, 0.0], [0.0, 1e3]],
            })
            .unwrap(),
        )
        .build()
        .unwrap()
}

#[test]
fn auto_solver_gives_the_same_modes_on_both_sides_of_the_crossover() {
    // 4 free DOFs per node: 2 × 4 × (elements + 1) states.
    let below = rotordyn::analysis::AUTO_DENSE_LIMIT / 8 - 2;
    let above = rotordyn::analysis::AUTO_DENSE_LIMIT / 8 + 2;
    for elements in [below, above] {
        let rotor = shaft(elements);
        let solve = |solver| {
            Modal::new(&rotor)
                .speed(800.0)
                .solver(solver)
                .solve()
                .unwrap()
        };
        let auto = solve(EigenSolver::Auto);
        let expected = if elements == below {
            EigenSolver::Dense
        } else {
            EigenSolver::ShiftInvert
        };
        assert_eq!(auto.solver, expected);
        let other = solve(if elements == below {
            EigenSolver::ShiftInvert
        } else {
            EigenSolver::Dense
        });
        assert_eq!(auto.modes.len(), 12);
        for (a, o) in auto.modes.iter().zip(&other.modes) {
            assert!((a.eigenvalue - o.eigenvalue).norm() <= 1e-9 * a.eigenvalue.norm());
            assert!(a.residual < 1e-12 && o.residual < 1e-12);
        }
    }
}

#[test]
fn undamped_solvers_agree_and_mass_normalize() {
    let rotor = shaft(rotordyn::analysis::AUTO_DENSE_LIMIT / 4 + 5);
    let solve = |solver| {
        UndampedModal::new(&rotor)
            .modes(8)
            .solver(solver)
            .solve()
            .unwrap()
    };
    let (dense, partial) = (solve(EigenSolver::Dense), solve(EigenSolver::ShiftInvert));
    assert_eq!(dense.len(), 8);
    assert_eq!(partial.len(), 8);
    let m = rotor.mass_matrix().unwrap();
    for (d, p) in dense.iter().zip(&partial) {
        assert!((d.omega_squared - p.omega_squared).abs() <= 1e-10 * d.omega_squared);
        // φᵀ M φ = 1.
        let mut mphi = vec![0.0; rotor.n_dofs()];
        for j in 0..m.ncols() {
            for (i, &v) in m.row_idx_of_col(j).zip(m.val_of_col(j)) {
                mphi[i] += v * p.shape[j];
            }
        }
        let norm: f64 = mphi.iter().zip(&p.shape).map(|(a, b)| a * b).sum();
        assert!((norm - 1.0).abs() < 1e-10);
    }
}

#[test]
fn heavily_damped_pairs_are_listed_apart_and_do_not_take_mode_slots() {
    // A stiff shaft on soft, heavily damped bearings: a bounce pair with ζ ≈ 0.58, and
    // lightly damped bending modes.
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.8, 0.05, &steel).with_elements(10))
        .disk(5, Disk::new(20.0, 0.1, 0.2))
        .support(0, LinearBearing::isotropic(1e6, 7e3).unwrap())
        .support(10, LinearBearing::isotropic(1e6, 7e3).unwrap())
        .build()
        .unwrap();
    let all = Modal::new(&rotor)
        .max_damping_ratio(1.0)
        .all_modes()
        .solve()
        .unwrap();
    let filtered = Modal::new(&rotor)
        .modes(4)
        .max_damping_ratio(0.5)
        .solve()
        .unwrap();
    let light: Vec<&Mode> = all
        .modes
        .iter()
        .filter(|m| m.damping_ratio <= 0.5)
        .collect();
    assert!(
        all.modes.len() > light.len(),
        "the model must have heavily damped pairs"
    );
    assert_eq!(filtered.modes.len(), 4);
    for (f, l) in filtered.modes.iter().zip(&light) {
        assert_eq!(f.eigenvalue, l.eigenvalue);
    }
    assert!(!filtered.heavily_damped.is_empty());
    assert!(
        filtered
            .heavily_damped
            .iter()
            .all(|m| m.damping_ratio > 0.5)
    );
    // Heavily damped pairs are listed up to the last reported mode's |λ|, also when exactly
    // as many light modes exist as asked for; stiffness-proportional damping makes the top
    // of the spectrum heavily damped, above every light mode.
    let c = RayleighDamping::new(0.0, 2e-5)
        .unwrap()
        .matrix(&rotor, RayleighBasis::Structural)
        .unwrap();
    let light_count = Modal::new(&rotor)
        .damping(&c)
        .all_modes()
        .max_damping_ratio(0.5)
        .solve()
        .unwrap()
        .modes
        .len();
    for n in [1, light_count / 2, light_count] {
        let s = Modal::new(&rotor)
            .damping(&c)
            .modes(n)
            .max_damping_ratio(0.5)
            .solve()
            .unwrap();
        let last = s
            .modes
            .iter()
            .map(|m| m.natural_frequency)
            .fold(0.0, f64::max);
        assert!(
            s.heavily_damped.iter().all(|m| m.natural_frequency <= last),
            "modes({n})"
        );
    }
    assert!(Modal::new(&rotor).max_damping_ratio(0.0).solve().is_err());
    assert!(
        Modal::new(&rotor)
            .max_damping_ratio(f64::NAN)
            .solve()
            .is_err()
    );
}

#[test]
fn dense_solver_beyond_the_memory_limit_is_refused_before_allocating() {
    let rotor = shaft(40);
    let err = Modal::new(&rotor)
        .solver(EigenSolver::Dense)
        .memory_limit(1e5)
        .solve()
        .unwrap_err();
    assert!(matches!(err, Error::TooLarge { .. }), "{err}");
    let err = UndampedModal::new(&rotor)
        .all_modes()
        .memory_limit(1e5)
        .solve()
        .unwrap_err();
    assert!(matches!(err, Error::TooLarge { .. }), "{err}");
    // The shift-invert solver needs far less.
    assert!(
        Modal::new(&rotor)
            .solver(EigenSolver::ShiftInvert)
            .memory_limit(1e7)
            .solve()
            .is_ok()
    );
}

#[test]
fn large_model_solves_through_the_sparse_path_by_default() {
    // 3000 elements: 12 004 free DOFs; the dense path would need ~18 GB.
    let rotor = shaft(3000);
    let sol = Modal::new(&rotor).speed(500.0).solve().unwrap();
    assert_eq!(sol.solver, EigenSolver::ShiftInvert);
    assert_eq!(sol.modes.len(), 12);
    assert!(sol.stability.stable && !sol.stability.complete);
    assert!(sol.modes.iter().all(|m| m.residual < 1e-10));
    // Mesh-converged against the 40-element model's lowest modes (to 1e-4).
    let coarse = Modal::new(&shaft(120)).speed(500.0).solve().unwrap();
    for (f, c) in sol.modes.iter().zip(&coarse.modes).take(6) {
        assert!((f.damped_frequency / c.damped_frequency - 1.0).abs() < 1e-4);
    }
}

#[test]
fn stability_verdict_covers_every_eigenvalue_not_only_the_reported_modes() {
    // The paper rotor's exact AMB loop is unstable (errata E14) through modes above the two
    // lowest: asking for two modes must not hide it.
    let rotor = paper::rotor(3.0).unwrap();
    let all = Modal::new(&rotor).speed(838.0).all_modes().solve().unwrap();
    let two = Modal::new(&rotor).speed(838.0).modes(2).solve().unwrap();
    assert_eq!(two.modes.len(), 2);
    assert!(!all.stability.stable && !two.stability.stable);
    assert!(two.stability.complete && two.stability.reliable);
    assert_eq!(two.stability.max_real_part, all.stability.max_real_part);
    assert!(
        two.modes
            .iter()
            .all(|m| m.eigenvalue.re < two.stability.max_real_part)
    );
}

#[test]
fn shift_invert_verdict_is_complete_exactly_when_it_found_every_eigenvalue() {
    // The rigid AMB rotor: 20 free DOFs and 4 × 5 controller states, 60 eigenvalues. Asking
    // for 40 modes (2 × 40 + 8 eigenvalues) is asking for all of them: the dense solver's
    // answer, complete; 5 or 12 modes (18, 32 eigenvalues) are fewer.
    let rotor = crate::common::amb_rotor();
    let all = Modal::new(&rotor)
        .speed(500.0)
        .solver(EigenSolver::ShiftInvert)
        .modes(40)
        .solve()
        .unwrap();
    let dense = Modal::new(&rotor)
        .speed(500.0)
        .solver(EigenSolver::Dense)
        .solve()
        .unwrap();
    assert!(all.stability.complete);
    assert!(
        (all.stability.max_real_part - dense.stability.max_real_part).abs() < 1e-6,
        "{} vs {}",
        all.stability.max_real_part,
        dense.stability.max_real_part
    );
    assert_eq!(all.solver, EigenSolver::Dense);
    let (a, d) = (all.stability, dense.stability);
    assert_eq!(
        (a.max_real_part, a.stable, a.residual),
        (d.max_real_part, d.stable, d.residual)
    );
    for modes in [5, 12] {
        let few = Modal::new(&rotor)
            .speed(500.0)
            .solver(EigenSolver::ShiftInvert)
            .modes(modes)
            .solve()
            .unwrap();
        assert!(!few.stability.complete, "modes({modes})");
        assert_eq!(few.solver, EigenSolver::ShiftInvert);
    }
}
