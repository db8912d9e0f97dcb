//! Thermal chain speed on the paper's AMB–rotor: the steady n = 0 / n = 1 solve with both AMB
//! stator networks (standstill and spinning at 838 rad/s), and the thermal moments and
//! consistent load of the solved field.

use criterion::{Criterion, criterion_group, criterion_main};
use rotordyn::paper;
use rotordyn::thermal::{Frame, ThermalSections};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rotor = paper::rotor(3.0).unwrap();
    for (name, frame) in [
        ("standstill", Frame::Rotor),
        ("838 rad/s, stator frame", Frame::Stator { speed: 838.0 }),
    ] {
        let problem = paper::thermal_problem(&rotor, 100.0, frame).unwrap();
        c.bench_function(
            &format!("paper AMB-rotor steady thermal solve, {name}"),
            |b| b.iter(|| black_box(problem.solve().unwrap())),
        );
    }
    let field = paper::thermal_problem(&rotor, 100.0, Frame::Rotor)
        .unwrap()
        .solve()
        .unwrap();
    let sections = ThermalSections::new(paper::REFERENCE_TEMPERATURE);
    c.bench_function("paper rotor thermal moments and load from the field", |b| {
        b.iter(|| black_box(sections.thermal_load(&rotor, &field).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
