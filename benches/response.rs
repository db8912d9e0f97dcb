//! Response speed: the cost per frequency point of an unbalance sweep, of a receptance
//! sweep (non-synchronous, Ω = 838 rad/s fixed) and of an ISO 14839-3 sensitivity sweep (four
//! AMB loops, 500 frequencies; target ≤ 20 ms) on the paper rotor, and
//! rotor time responses (`TimeResponse`) at 838 rad/s with Δt = 2π/(1024 Ω): the paper's
//! frozen AMB coefficients (Newmark), the exact AMB closed loop (trapezoidal rule, 148 states),
//! and a 400-element rotor to show the cost per step growing linearly with the DOFs.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rotordyn::analysis::{Excitation, Sensitivity, SupportDynamics};
use rotordyn::{
    Dof, FrequencyResponse, HarmonicResponse, MagneticBearing, Material, RotorBuilder,
    ShaftSegment, TimeResponse, paper,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rotor = paper::rotor(3.0).unwrap();
    let unbalance = paper::unbalance(&rotor).unwrap();
    let speeds: Vec<f64> = (1..=100).map(|i| 13.0 * i as f64).collect();
    let mut h = HarmonicResponse::new(&rotor).unwrap();
    c.bench_function("paper rotor unbalance sweep, 100 frequencies", |b| {
        b.iter(|| black_box(h.unbalance_sweep(&unbalance, &speeds).unwrap()))
    });
    let mut response = FrequencyResponse::new(&rotor, 838.0).unwrap();
    let input = Excitation::Dof {
        node: paper::DISK_NODE,
        dof: Dof::X,
    };
    let outputs: Vec<(usize, Dof)> = [paper::DISK_NODE, paper::AMB_NODES[0], paper::AMB_NODES[1]]
        .into_iter()
        .flat_map(|n| Dof::LATERAL.map(|d| (n, d)))
        .collect();
    c.bench_function(
        "paper rotor receptance at 838 rad/s, 12 outputs, 100 frequencies",
        |b| b.iter(|| black_box(response.receptance(input, &outputs, &speeds).unwrap())),
    );
    let frequencies: Vec<f64> = (0..500)
        .map(|i| 10.0 * 1e4_f64.powf(i as f64 / 499.0))
        .collect();
    let mut sensitivity = Sensitivity::new(&rotor, 838.0).unwrap();
    c.bench_function(
        "paper rotor sensitivity at 838 rad/s, 4 loops, 500 frequencies",
        |b| b.iter(|| black_box(sensitivity.solve(&frequencies).unwrap())),
    );

    const REVOLUTIONS: usize = 10;
    let steps = (REVOLUTIONS * 1024) as u64;
    let mut group = c.benchmark_group("time response, 838 rad/s, 1024 steps/rev");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(20);
    for (name, dynamics) in [
        (
            "paper rotor, frozen K_amb/C_amb (Newmark)",
            SupportDynamics::Frozen,
        ),
        (
            "paper rotor, exact AMB closed loop (trapezoidal)",
            SupportDynamics::Exact,
        ),
    ] {
        let response = TimeResponse::new(&rotor, 838.0)
            .support_dynamics(dynamics)
            .unbalance(unbalance.clone())
            .revolutions(REVOLUTIONS as f64)
            .output_nodes(vec![paper::DISK_NODE])
            // The exact loop is unstable (errata E14): let it grow, the cost is the same.
            .divergence_bound(f64::INFINITY);
        group.bench_function(name, |b| b.iter(|| black_box(response.run().unwrap())));
    }
    // 400 elements of the paper's 35 mm shaft on two magnetic bearings: 1604 free DOFs.
    let steel = Material::paper_steel();
    let amb = MagneticBearing::paper_table1(3.0).unwrap();
    let long = RotorBuilder::new()
        .shaft(ShaftSegment::solid(2.0, 0.035, &steel).with_elements(400))
        .support(40, amb.clone())
        .support(360, amb)
        .gravity([0.0, -paper::GRAVITY, 0.0])
        .build()
        .unwrap();
    let response = TimeResponse::new(&long, 838.0)
        .support_dynamics(SupportDynamics::Frozen)
        .unbalance(
            rotordyn::UnbalanceLoad::new(
                &long,
                vec![rotordyn::Unbalance::disk(200, 4.8, 5e-5, 0.0)],
            )
            .unwrap(),
        )
        .revolutions(REVOLUTIONS as f64)
        .output_nodes(vec![200]);
    group.bench_function("400-element rotor (1604 DOFs), frozen (Newmark)", |b| {
        b.iter(|| black_box(response.run().unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
