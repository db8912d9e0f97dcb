//! Newmark-β steps per second: an 80-DOF system (the paper rotor's 16 nodes × 5) and a
//! 2000-DOF banded chain, both with mass, damping and stiffness; cost per step should grow
//! about linearly with the DOFs.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use rotordyn::{GlobalMatrix, Newmark};
use std::hint::black_box;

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

fn bench(c: &mut Criterion) {
    const STEPS: usize = 10_000;
    for n in [80, 2000] {
        let m = banded(n, 5, 1.0, 0.05);
        let k = banded(n, 5, 4e6, 1e6);
        let cm = banded(n, 5, 40.0, 10.0);
        let nm = Newmark::new(&m, &cm, &k)
            .unwrap()
            .time_step(1e-5)
            .initial(vec![1e-3; n], vec![0.0; n]);
        let mut group = c.benchmark_group(format!("newmark {n} DOF"));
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
