//! Steady-state harmonic response against closed forms and an independent frequency-domain solve.

use crate::common::{assert_rel, dense_structural, far_sensor_rotor, rigid_rotor};
use num_complex::Complex64;
use rotordyn::support::magnetic::Axis;
use rotordyn::*;

#[test]
fn central_unbalance_on_a_rigid_rotor_is_the_forced_oscillator() {
    // Bounce only: X = m e Ω² / (2k − M Ω² + 2jcΩ), Y = −jX (a forward circle).
    let (k, c) = (1e6, 800.0);
    let rotor = rigid_rotor(Disk::new(10.0, 0.1, 0.2), || {
        LinearBearing::isotropic(k, c).unwrap()
    });
    let m = rotor.total_mass();
    let me = 10.0 * 2e-5;
    let load = UnbalanceLoad::new(
        &rotor,
        vec![Unbalance {
            node: 2,
            magnitude: me,
            phase: 0.4,
        }],
    )
    .unwrap();
    let mut h = HarmonicResponse::new(&rotor).unwrap();
    let resonance = (2.0 * k / m).sqrt();
    for w in [0.3 * resonance, resonance, 2.5 * resonance] {
        let q = h.unbalance(&load, w).unwrap();
        let exact = Complex64::from_polar(me * w * w, 0.4)
            / Complex64::new(2.0 * k - m * w * w, 2.0 * c * w);
        let x = q[Dof::X.global(2)];
        // The shaft is 7e5 times stiffer than the bearings: its flexibility is what is left.
        assert!(
            (x - exact).norm() < 1e-5 * exact.norm(),
            "{w}: {x} vs {exact}"
        );
        let y = q[Dof::Y.global(2)];
        assert!((y + Complex64::new(0.0, 1.0) * x).norm() < 1e-9 * x.norm());
    }
    // A sweep is the same as one solve per speed.
    let speeds = [200.0, 400.0];
    let sweep = h.unbalance_sweep(&load, &speeds).unwrap();
    assert_eq!(sweep[1], h.unbalance(&load, 400.0).unwrap());
}

#[test]
fn magnetic_bearings_enter_with_their_exact_impedance() {
    // Independent solve: (K − Ω² M + jΩ(−ΩG)) + Z(jΩ) at the bearing nodes, dense, nalgebra.
    let rotor = rigid_rotor(Disk::new(40.0, 0.5, 1.0), || {
        MagneticBearing::paper_table1(3.0).unwrap()
    });
    let amb = MagneticBearing::paper_table1(3.0).unwrap();
    let speed = 838.0;
    let z = amb.impedance(Axis::X, speed).unwrap();
    let load = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(2, 40.0, 5e-5, 0.0)]).unwrap();
    let q = HarmonicResponse::new(&rotor)
        .unwrap()
        .unbalance(&load, speed)
        .unwrap();

    let (free, [k, m, g]) = dense_structural(&rotor);
    let n = free.len();
    let jw = Complex64::new(0.0, speed);
    let mut a = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        k[(i, j)] - speed * speed * m[(i, j)] - jw * speed * g[(i, j)]
    });
    for node in [0, 4] {
        for dof in [Dof::X, Dof::Y] {
            let i = free.local_index(dof.global(node)).unwrap();
            a[(i, i)] += z;
        }
    }
    let f = free.restrict_vector(&load.amplitudes(rotor.n_dofs(), speed).unwrap());
    let x = a.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
    let largest = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for (l, &g) in free.global_indices().iter().enumerate() {
        assert!((q[g] - x[l]).norm() <= 1e-9 * largest, "dof {g}");
    }
    assert_rel(
        q[Dof::X.global(2)].norm(),
        x[free.local_index(Dof::X.global(2)).unwrap()].norm(),
        1e-10,
    );
}

#[test]
fn invalid_harmonic_inputs_are_errors() {
    let rotor = rigid_rotor(Disk::new(10.0, 0.1, 0.2), || {
        MagneticBearing::paper_table1(3.0).unwrap()
    });
    let mut h = HarmonicResponse::new(&rotor).unwrap();
    let zero = vec![Complex64::new(0.0, 0.0); rotor.n_dofs()];
    assert!(
        h.solve(0.0, &zero).is_err(),
        "a magnetic bearing needs Ω > 0"
    );
    assert!(h.solve(100.0, &zero[1..]).is_err());
    let mut nan = zero.clone();
    nan[3] = Complex64::new(f64::NAN, 0.0);
    assert!(h.solve(100.0, &nan).is_err());
    assert!(h.solve(f64::INFINITY, &zero).is_err());
    // An undamped resonance is singular.
    let undamped = rigid_rotor(Disk::new(10.0, 0.1, 0.2), || {
        LinearBearing::isotropic(1e6, 0.0).unwrap()
    });
    let w = (2e6 / undamped.total_mass()).sqrt();
    let mut f = zero.clone();
    f[Dof::X.global(2)] = Complex64::new(1.0, 0.0);
    let r = HarmonicResponse::new(&undamped).unwrap().solve(w, &f);
    assert!(r.is_err() || r.unwrap()[Dof::X.global(2)].norm() > 1e-3);
}

/// The free-DOF response `[K + K_s − Ω²M + jΩ(C_s − ΩG)] Q = F`, dense (nalgebra), as global
/// amplitudes.
fn dense_response(rotor: &Rotor, speed: f64, load: &[Complex64]) -> Vec<Complex64> {
    let (free, [k, m, g]) = dense_structural(rotor);
    let dense = |a: &GlobalMatrix| free.restrict_matrix(a).unwrap().to_dense();
    let (ks, cs) = rotor.support_matrices(speed).unwrap();
    let (ks, cs) = (dense(&ks), dense(&cs));
    let n = free.len();
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        Complex64::new(
            k[(i, j)] + ks[(i, j)] - speed * speed * m[(i, j)],
            speed * (cs[(i, j)] - speed * g[(i, j)]),
        )
    });
    let f = nalgebra::DVector::from_vec(free.restrict_vector(load));
    let x = a.lu().solve(&f).unwrap();
    free.expand_vector(x.as_slice(), rotor.n_dofs())
}

#[track_caller]
fn assert_close(q: &[Complex64], reference: &[Complex64], tol: f64) {
    let largest = reference.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for (i, (a, b)) in q.iter().zip(reference).enumerate() {
        assert!((a - b).norm() <= tol * largest, "dof {i}: {a} vs {b}");
    }
}

#[test]
fn paper_rotor_sweep_matches_a_dense_solve() {
    // Banded pattern: the complex banded LU, refilled per frequency.
    let rotor = paper::rotor(3.0).unwrap();
    let load = UnbalanceLoad::new(
        &rotor,
        vec![Unbalance::disk(paper::DISK_NODE, 4.8, 5e-5, 0.3)],
    )
    .unwrap();
    let speeds = [13.0, 143.0, 500.0, 838.0, 1300.0];
    let sweep = HarmonicResponse::new(&rotor)
        .unwrap()
        .unbalance_sweep(&load, &speeds)
        .unwrap();
    for (q, &w) in sweep.iter().zip(&speeds) {
        let f = load.amplitudes(rotor.n_dofs(), w).unwrap();
        assert_close(q, &dense_response(&rotor, w, &f), 1e-9);
    }
}

#[test]
fn a_far_sensor_takes_the_sparse_lu_and_matches_a_dense_solve() {
    // The sensor of the left bearing at the right end couples the first and last nodes: the
    // band is the whole matrix, so the sparse LU (symbolic part reused) solves it.
    let rotor = far_sensor_rotor();
    let load = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(20, 8.0, 1e-5, 0.0)]).unwrap();
    let mut h = HarmonicResponse::new(&rotor).unwrap();
    for w in [100.0, 700.0, 2000.0] {
        let q = h.unbalance(&load, w).unwrap();
        let f = load.amplitudes(rotor.n_dofs(), w).unwrap();
        assert_close(&q, &dense_response(&rotor, w, &f), 1e-9);
    }
}
