//! Newmark-β steps per second: an 80-DOF system (the paper rotor's 16 nodes × 5), the paper
//! rotor's free lateral system (64 DOFs) with its AMB coefficients frozen at 838 rad/s, and a
//! 2000-DOF banded chain; cost per step should grow about linearly with the DOFs.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use rotordyn::{GlobalMatrix, Newmark, paper};
use std::hint::black_box;

const STEPS: usize = 10_000;

/// Banded symmetric matrix of half-bandwidth `b`: `d` on the diagonal, `o / k` on the
/// `k`-th off-diagonals (a beam-like 5-DOF-per-node coupling for `b = 5`).
fn banded(n: usize, b: usize, d: f64, o: f64) -> GlobalMatrix {
    let mut t = Vec::new();
    for i in 0..n {
        t.push(Triplet::new(i, i, d));
        for k in 1..=b {
            if i + k < n {
                let v = -o / k as f64;
                t.push(Triplet::new(i, i + k, v));
                t.push(Triplet::new(i + k, i, v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

/// `Σ s_i A_i`.
fn sum(terms: &[(f64, &GlobalMatrix)]) -> GlobalMatrix {
    let n = terms[0].1.nrows();
    let mut t = Vec::new();
    for &(s, a) in terms {
        for j in 0..n {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                t.push(Triplet::new(i, j, s * v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

/// The paper rotor's free lateral `(M, C, K)` with the supports frozen at `omega`:
/// `C = C_s − Ω G`, `K = K + K_s`.
fn paper_rotor(omega: f64) -> (GlobalMatrix, GlobalMatrix, GlobalMatrix) {
    let rotor = paper::rotor(3.0).unwrap();
    let free = rotor.free_lateral_dofs();
    let r = |a: GlobalMatrix| free.restrict_matrix(&a).unwrap();
    let (ks, cs) = rotor.support_matrices(omega).unwrap();
    let m = r(rotor.mass_matrix().unwrap());
    let k = r(sum(&[
        (1.0, &rotor.stiffness_matrix().unwrap()),
        (1.0, &ks),
    ]));
    let c = r(sum(&[
        (1.0, &cs),
        (-omega, &rotor.gyroscopic_matrix().unwrap()),
    ]));
    (m, c, k)
}

fn steps(c: &mut Criterion, name: &str, nm: &Newmark) {
    let n = nm.n_dofs();
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(STEPS as u64));
    group.bench_function(format!("{STEPS} steps"), |b| {
        b.iter(|| {
            let mut s = nm
                .start(|t: f64, f: &mut [f64]| f[0] = (1e3 * t).sin())
                .unwrap();
            for _ in 0..STEPS {
                s.step().unwrap();
            }
            black_box(s.displacement()[n - 1])
        })
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    for n in [80, 2000] {
        let m = banded(n, 5, 1.0, 0.05);
        let k = banded(n, 5, 4e6, 1e6);
        let cm = banded(n, 5, 40.0, 10.0);
        let nm = Newmark::new(&m, &cm, &k)
            .unwrap()
            .time_step(1e-5)
            .initial(vec![1e-3; n], vec![0.0; n]);
        steps(c, &format!("newmark {n} DOF"), &nm);
    }
    let omega = 838.0;
    let (m, cm, k) = paper_rotor(omega);
    let n = m.nrows();
    let nm = Newmark::new(&m, &cm, &k)
        .unwrap()
        .time_step(2.0 * std::f64::consts::PI / (1024.0 * omega))
        .initial(vec![1e-6; n], vec![0.0; n]);
    steps(
        c,
        "newmark paper rotor, free lateral DOFs, frozen AMB coefficients at 838 rad/s",
        &nm,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
