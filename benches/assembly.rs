//! Cost of building models and assembling their global matrices, and of a static solve.

use criterion::{Criterion, criterion_group, criterion_main};
use rotordyn::{Disk, LinearBearing, Material, RotorBuilder, ShaftSegment, Statics};
use std::hint::black_box;

fn rotor(elements: usize) -> rotordyn::Rotor {
    let steel = Material::paper_steel();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(elements))
        .disk(elements / 2, Disk::new(10.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(1e8, 0.0).unwrap())
        .support(elements, LinearBearing::isotropic(1e8, 0.0).unwrap())
        .build()
        .unwrap()
}

fn bench(c: &mut Criterion) {
    for n in [15, 400] {
        let r = rotor(n);
        c.bench_function(&format!("assemble M K G, {n} elements"), |b| {
            b.iter(|| {
                let m = r.mass_matrix().unwrap();
                let k = r.stiffness_matrix().unwrap();
                let g = r.gyroscopic_matrix().unwrap();
                black_box((m, k, g))
            })
        });
        c.bench_function(&format!("static deflection, {n} elements"), |b| {
            b.iter(|| black_box(Statics::new(&r).solve().unwrap()))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
