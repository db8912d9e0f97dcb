//! Response speed: the cost per frequency point of an unbalance sweep on the paper rotor.

use criterion::{Criterion, criterion_group, criterion_main};
use rotordyn::{HarmonicResponse, Unbalance, UnbalanceLoad, paper};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rotor = paper::rotor(3.0).unwrap();
    let unbalance = UnbalanceLoad::new(
        &rotor,
        vec![Unbalance::disk(paper::DISK_NODE, 4.8, 5e-5, 0.0)],
    )
    .unwrap();
    let speeds: Vec<f64> = (1..=100).map(|i| 13.0 * i as f64).collect();
    let mut h = HarmonicResponse::new(&rotor).unwrap();
    c.bench_function("paper rotor unbalance sweep, 100 frequencies", |b| {
        b.iter(|| black_box(h.unbalance_sweep(&unbalance, &speeds).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
