//! Modal analysis speed: the paper rotor at one speed, a 50-speed Campbell sweep, the 12
//! lowest modes of a 400-element (2000-DOF) rotor; the dense/shift-invert crossover that sets
//! `AUTO_DENSE_LIMIT`; and large models (3000 and 20 000 elements) through `EigenSolver::Auto`.

use criterion::{Criterion, criterion_group, criterion_main};
use rotordyn::{
    Campbell, Disk, EigenSolver, LinearBearing, Material, Modal, RotorBuilder, ShaftSegment,
    SupportPolicy, paper,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rotor = paper::rotor(3.0).unwrap();
    for (name, policy) in [
        ("running-speed coefficients", SupportPolicy::RunningSpeed),
        ("exact AMB closed loop", SupportPolicy::Exact),
    ] {
        c.bench_function(
            &format!("paper rotor damped modal at 838 rad/s, {name}"),
            |b| {
                b.iter(|| {
                    black_box(
                        Modal::new(&rotor)
                            .speed(838.0)
                            .policy(policy)
                            .solve()
                            .unwrap(),
                    )
                })
            },
        );
    }
    let speeds: Vec<f64> = (0..50).map(|i| 25.0 + 25.0 * i as f64).collect();
    c.bench_function(
        "paper rotor Campbell, 50 speeds, exact AMB closed loop",
        |b| {
            b.iter(|| {
                black_box(
                    Campbell::new(&rotor)
                        .speeds(speeds.clone())
                        .solve()
                        .unwrap(),
                )
            })
        },
    );

    let big = shaft(400);
    c.bench_function(
        "400 elements (2005 DOFs), 12 lowest modes, shift-invert",
        |b| {
            b.iter(|| {
                black_box(
                    Modal::new(&big)
                        .speed(1000.0)
                        .modes(12)
                        .solver(EigenSolver::ShiftInvert)
                        .solve()
                        .unwrap(),
                )
            })
        },
    );
}

/// A uniform 2 m shaft of `n` elements with two disks on isotropic bearings.
fn shaft(n: usize) -> rotordyn::Rotor {
    let steel = Material::paper_steel();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(2.0, 0.08, &steel).with_elements(n))
        .disk(n / 3, Disk::new(30.0, 0.3, 0.6))
        .disk(2 * n / 3, Disk::new(20.0, 0.2, 0.4))
        .support(0, LinearBearing::isotropic(5e7, 2e3).unwrap())
        .support(n, LinearBearing::isotropic(5e7, 2e3).unwrap())
        .build()
        .unwrap()
}

/// Dense (all eigenvalues) against shift-invert (12 lowest modes) over the state size
/// 8 (n + 1): where they cross is `AUTO_DENSE_LIMIT`.
fn crossover(c: &mut Criterion) {
    let mut group = c.benchmark_group("crossover");
    for n in [10, 20, 35, 50, 65, 80] {
        let rotor = shaft(n);
        for solver in [EigenSolver::Dense, EigenSolver::ShiftInvert] {
            group.bench_function(format!("{} states, {}", 8 * (n + 1), solver.name()), |b| {
                b.iter(|| {
                    black_box(
                        Modal::new(&rotor)
                            .speed(1000.0)
                            .solver(solver)
                            .solve()
                            .unwrap(),
                    )
                })
            });
        }
    }
    group.finish();
}

/// The 12 lowest damped modes of large models with the default solver.
fn large(c: &mut Criterion) {
    let mut group = c.benchmark_group("large");
    for n in [3000, 20_000] {
        let rotor = shaft(n);
        group.bench_function(format!("{n} elements, 12 lowest modes, auto"), |b| {
            b.iter(|| black_box(Modal::new(&rotor).speed(1000.0).solve().unwrap()))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench, crossover
}
criterion_group! {
    name = large_models;
    config = Criterion::default().sample_size(10);
    targets = large
}
criterion_main!(benches, large_models);
