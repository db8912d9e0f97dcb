//! The fast paths of issue 15 give the numbers of the general ones: the public frozen system,
//! Newmark on it against the trapezoidal rule on its first-order form (reordered into a band),
//! and the exact time response without support states against the exact first-order
//! integration.

use rotordyn::analysis::SupportDynamics;
use rotordyn::integrate::Trapezoidal;
use rotordyn::linalg::{GlobalMatrix, Triplet, from_triplets, linear_combination};
use rotordyn::{
    Disk, Error, HarmonicLoad, LinearBearing, Material, Newmark, Rotor, RotorBuilder, ShaftSegment,
    TimeResponse, Unbalance, UnbalanceLoad,
};

/// A 10-element shaft, a disk at node 5, two damped isotropic bearings.
fn rotor() -> Rotor {
    let steel = Material::paper_steel();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.03, &steel).with_elements(10))
        .disk(5, Disk::new(4.0, 0.01, 0.02))
        .support(1, LinearBearing::isotropic(2e7, 4e3).unwrap())
        .support(9, LinearBearing::isotropic(1e7, 2e3).unwrap())
        .build()
        .unwrap()
}

const SPEED: f64 = 900.0;

fn unbalance(rotor: &Rotor) -> UnbalanceLoad {
    UnbalanceLoad::new(rotor, vec![Unbalance::disk(5, 4.0, 2e-5, 0.3)]).unwrap()
}

/// The 1X load of the unbalance on the frozen system's DOFs.
fn harmonic(rotor: &Rotor, dofs: &rotordyn::DofSelection) -> HarmonicLoad {
    let f = dofs.restrict_vector(&unbalance(rotor).amplitudes(rotor.n_dofs(), SPEED).unwrap());
    HarmonicLoad {
        omega: SPEED,
        cos: f.iter().map(|f| f.re).collect(),
        sin: f.iter().map(|f| -f.im).collect(),
    }
}

fn entries(a: &GlobalMatrix) -> Vec<(usize, usize, f64)> {
    (0..a.ncols())
        .flat_map(|j| {
            a.row_idx_of_col(j)
                .zip(a.val_of_col(j))
                .map(move |(i, &v)| (i, j, v))
        })
        .collect()
}

/// Asserts two histories of one length, not negligible, equal to `tol` of their largest value.
#[track_caller]
fn assert_same_history(ours: &[f64], theirs: &[f64], tol: f64) {
    assert_eq!(ours.len(), theirs.len());
    let scale = theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-7, "a response to compare: {scale}");
    for (a, b) in ours.iter().zip(theirs) {
        assert!((a - b).abs() <= tol * scale, "{a} vs {b}");
    }
}

#[test]
fn the_frozen_system_is_symmetric_where_it_must_be_and_gyroscopic_where_it_spins() {
    let rotor = rotor();
    let s = rotor.frozen_system(SPEED).unwrap();
    let n = s.dofs.len();
    assert_eq!(n, 4 * rotor.n_nodes());
    let (m, k, c, g) = (
        s.m.to_dense(),
        s.k.to_dense(),
        s.c.to_dense(),
        s.g.to_dense(),
    );
    let (c0, c2) = (
        rotor.frozen_system(0.0).unwrap().c.to_dense(),
        rotor.frozen_system(2.0 * SPEED).unwrap().c.to_dense(),
    );
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[(i, j)], m[(j, i)]);
            assert!((k[(i, j)] - k[(j, i)]).abs() <= 1e-9 * k[(i, i)].abs().max(k[(j, j)].abs()));
            assert_eq!(g[(i, j)], -g[(j, i)]);
            // c = C_s − Ω G: linear in Ω for speed-independent bearings.
            assert!((c[(i, j)] - (c0[(i, j)] - SPEED * g[(i, j)])).abs() <= 1e-9);
            assert!((c2[(i, j)] - 2.0 * c[(i, j)] + c0[(i, j)]).abs() <= 1e-9);
        }
    }
    // The bearings are in K and C: 2e7 N/m on x and y of node 1.
    let x1 = s.dofs.local_index(5).unwrap();
    let bare = rotor.stiffness_matrix().unwrap().to_dense()[(5, 5)];
    assert!((k[(x1, x1)] - bare - 2e7).abs() <= 1e-6 * 2e7);
    assert!((c0[(x1, x1)] - 4e3).abs() <= 1e-9);
    assert!(matches!(
        rotor.frozen_system(f64::NAN),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn newmark_on_the_frozen_system_is_the_frozen_time_response() {
    let rotor = rotor();
    let s = rotor.frozen_system(SPEED).unwrap();
    let dt = std::f64::consts::TAU / (256.0 * SPEED);
    let disk: Vec<usize> = [25, 26].map(|g| s.dofs.local_index(g).unwrap()).to_vec();
    let direct = Newmark::new(&s.m, &s.c, &s.k)
        .unwrap()
        .time_step(dt)
        .output_dofs(disk)
        .run(256 * 8, harmonic(&rotor, &s.dofs))
        .unwrap();
    let history = TimeResponse::new(&rotor, SPEED)
        .support_dynamics(SupportDynamics::Frozen)
        .gravity(false)
        .steps_per_revolution(256)
        .revolutions(8.0)
        .unbalance(unbalance(&rotor))
        .output_nodes(vec![5])
        .run()
        .unwrap();
    assert_same_history(&history.x[0], &direct.displacements[0], 1e-12);
    assert_same_history(&history.y[0], &direct.displacements[1], 1e-12);
}

#[test]
fn exact_response_without_support_states_is_the_trapezoidal_rule_on_the_first_order_form() {
    // The default exact treatment takes the Newmark path for linear bearings; integrate the
    // first-order form E ẏ = A y + f, y = [q, q̇], by the trapezoidal rule instead (its
    // factorization through the reverse Cuthill–McKee band) and compare.
    let rotor = rotor();
    let s = rotor.frozen_system(SPEED).unwrap();
    let n = s.dofs.len();
    let mut e = Vec::new();
    let mut a = Vec::new();
    for i in 0..n {
        e.push(Triplet::new(i, i, 1.0));
        a.push(Triplet::new(i, n + i, 1.0));
    }
    for (i, j, v) in entries(&s.m) {
        e.push(Triplet::new(n + i, n + j, v));
    }
    for (i, j, v) in entries(&s.k) {
        a.push(Triplet::new(n + i, j, -v));
    }
    for (i, j, v) in entries(&s.c) {
        a.push(Triplet::new(n + i, n + j, -v));
    }
    let (e, a) = (
        from_triplets(2 * n, &e).unwrap(),
        from_triplets(2 * n, &a).unwrap(),
    );
    let force = harmonic(&rotor, &s.dofs);
    let first_order = HarmonicLoad {
        omega: SPEED,
        cos: [vec![0.0; n], force.cos.clone()].concat(),
        sin: [vec![0.0; n], force.sin.clone()].concat(),
    };
    let x5 = s.dofs.local_index(25).unwrap();
    let dt = std::f64::consts::TAU / (512.0 * SPEED);
    let reference = Trapezoidal::new(&e, &a)
        .unwrap()
        .time_step(dt)
        .output_states(vec![x5])
        .run(512 * 6, first_order)
        .unwrap();
    let history = TimeResponse::new(&rotor, SPEED)
        .gravity(false)
        .steps_per_revolution(512)
        .revolutions(6.0)
        .unbalance(unbalance(&rotor))
        .output_nodes(vec![5])
        .run()
        .unwrap();
    assert_same_history(&history.x[0], &reference.states[0], 1e-9);
}

#[test]
fn linear_combinations_check_their_terms() {
    let a = from_triplets(2, &[Triplet::new(1, 0, 2.0)]).unwrap();
    let b = from_triplets(3, &[Triplet::new(2, 2, 1.0)]).unwrap();
    assert!(matches!(
        linear_combination(2, &[(1.0, &a), (1.0, &b)]),
        Err(Error::SizeMismatch {
            expected: 2,
            found: 3,
            ..
        })
    ));
    assert!(matches!(
        from_triplets(2, &[Triplet::new(2, 0, 1.0)]),
        Err(Error::Numerical { .. })
    ));
    assert_eq!(linear_combination(2, &[]).unwrap().compute_nnz(), 0);
    let sum = linear_combination(2, &[(3.0, &a), (-1.0, &a)]).unwrap();
    assert_eq!(sum.to_dense()[(1, 0)], 4.0);
}
