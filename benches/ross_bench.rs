//! Like with like against ROSS 3.1.0: the five headline tasks of issue 15 on one 16-node
//! stepped rotor (docs/performance.md has the ROSS script and the side-by-side figures).
//!
//! The model: steel E = 200 GPa, ρ = 7850 kg/m³, ν = 0.3; 15 solid Timoshenko elements (Cowper
//! κ), lengths/outer diameters in mm 15/20, 8/25, 27/50, 20/30, 60/35, 70/35, 70/35, 60/35,
//! 70/35, 60/35, 20/30, 27/50, 8/25, 15/20, 15/20 (16 nodes, 545 mm); a rigid disk at node 7
//! (m = 4.8 kg, Id = 1.25e-2, Ip = 2.5e-2 kg·m²); bearings at nodes 2 and 12,
//! kxx = kyy = 1e7 N/m, cxx = cyy = 3e4 N·s/m. The tasks: damped modal at 838 rad/s (12 modes);
//! Campbell over 50 speeds 0–2000 rad/s (6 branches), serial and with rayon, solved at every speed
//! or continued from speed to speed; an unbalance sweep
//! of 500 frequencies; Newmark, 51 200 steps of Δt = 2π/(1024·838 s⁻¹) on the frozen system
//! (disk translations recorded); the time response over the same 51 200 steps (the default
//! `SupportDynamics::Exact`, as ROSS's `lsim`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rotordyn::{
    Campbell, Disk, HarmonicResponse, LinearBearing, Material, Modal, Newmark, Rotor, RotorBuilder,
    ShaftSegment, TimeResponse, Unbalance, UnbalanceLoad,
};
use std::hint::black_box;

/// (length, outer diameter) of the 15 elements \[mm\].
const ELEMENTS: [(f64, f64); 15] = [
    (15.0, 20.0),
    (8.0, 25.0),
    (27.0, 50.0),
    (20.0, 30.0),
    (60.0, 35.0),
    (70.0, 35.0),
    (70.0, 35.0),
    (60.0, 35.0),
    (70.0, 35.0),
    (60.0, 35.0),
    (20.0, 30.0),
    (27.0, 50.0),
    (8.0, 25.0),
    (15.0, 20.0),
    (15.0, 20.0),
];
const DISK_NODE: usize = 7;
const SPEED: f64 = 838.0;
const STEPS: usize = 51_200;

fn rotor() -> Rotor {
    let steel = Material::paper_steel();
    let shaft = ELEMENTS.iter().fold(RotorBuilder::new(), |b, &(l, d)| {
        b.shaft(ShaftSegment::solid(l * 1e-3, d * 1e-3, &steel))
    });
    let bearing = || LinearBearing::isotropic(1e7, 3e4).unwrap();
    shaft
        .disk(DISK_NODE, Disk::new(4.8, 1.25e-2, 2.5e-2))
        .support(2, bearing())
        .support(12, bearing())
        .build()
        .unwrap()
}

fn unbalance(rotor: &Rotor) -> UnbalanceLoad {
    // 1e-4 kg·m at the disk.
    UnbalanceLoad::new(
        rotor,
        vec![Unbalance::disk(DISK_NODE, 4.8, 1e-4 / 4.8, 0.0)],
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let rotor = rotor();
    let mut group = c.benchmark_group("ross_bench");
    group.bench_function("damped modal, 1 speed, 12 modes", |b| {
        b.iter(|| black_box(Modal::new(&rotor).speed(SPEED).modes(12).solve().unwrap()))
    });
    let speeds: Vec<f64> = (0..50).map(|i| 2000.0 * i as f64 / 49.0).collect();
    let campbell = Campbell::new(&rotor).speeds(speeds).modes(6);
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.bench_function("Campbell, 50 speeds, serial", |b| {
        b.iter(|| serial.install(|| black_box(campbell.solve().unwrap())))
    });
    group.bench_function("Campbell, 50 speeds, rayon", |b| {
        b.iter(|| black_box(campbell.solve().unwrap()))
    });
    let continued = campbell.clone().continuation(true);
    group.bench_function("Campbell, 50 speeds, continuation, serial", |b| {
        b.iter(|| serial.install(|| black_box(continued.solve().unwrap())))
    });
    group.bench_function("Campbell, 50 speeds, continuation, rayon", |b| {
        b.iter(|| black_box(continued.solve().unwrap()))
    });
    let load = unbalance(&rotor);
    let frequencies: Vec<f64> = (0..500).map(|i| 2000.0 * i as f64 / 499.0).collect();
    let mut harmonic = HarmonicResponse::new(&rotor).unwrap();
    group.bench_function("unbalance sweep, 500 frequencies", |b| {
        b.iter(|| black_box(harmonic.unbalance_sweep(&load, &frequencies).unwrap()))
    });

    let dt = std::f64::consts::TAU / (1024.0 * SPEED);
    let system = rotor.frozen_system(SPEED).unwrap();
    let free = rotor.free_lateral_dofs();
    let disk: Vec<usize> = [0, 1]
        .into_iter()
        .filter_map(|d| free.local_index(5 * DISK_NODE + d))
        .collect();
    let amplitudes = free.restrict_vector(&load.amplitudes(rotor.n_dofs(), SPEED).unwrap());
    let newmark = Newmark::new(&system.m, &system.c, &system.k)
        .unwrap()
        .time_step(dt)
        .output_dofs(disk);
    group.throughput(Throughput::Elements(STEPS as u64));
    group.bench_function("Newmark, 51 200 steps", |b| {
        b.iter(|| {
            let force = rotordyn::HarmonicLoad {
                omega: SPEED,
                cos: amplitudes.iter().map(|f| f.re).collect(),
                sin: amplitudes.iter().map(|f| -f.im).collect(),
            };
            black_box(newmark.run(STEPS, force).unwrap())
        })
    });
    let response = TimeResponse::new(&rotor, SPEED)
        .unbalance(load.clone())
        .revolutions((STEPS / 1024) as f64)
        .output_nodes(vec![DISK_NODE]);
    group.bench_function("time response, 51 200 steps", |b| {
        b.iter(|| black_box(response.run().unwrap()))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
