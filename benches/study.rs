//! Study throughput (issue 19): a Monte Carlo of the paper rotor, modal analysis at 5 speeds
//! per case (4 modes, the exact AMB loop), 2 parameters drawn; 16 cases per iteration on the
//! rayon pool (every core), and one case alone for the per-case cost.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rotordyn::study::StudySpec;
use std::hint::black_box;

const CASES: usize = 16;

fn spec() -> String {
    format!(
        "model = \"examples/models/paper_rotor.toml\"
[plan]
kind = \"random\"
samples = {CASES}
seed = 1
[[parameter]]
name = \"kp_factor\"
path = \"magnetic_bearing[*].controller.kp\"
apply = \"scale\"
distribution = \"normal\"
mean = 1.0
std = 0.05
[[parameter]]
name = \"disk_mass\"
path = \"disk[0].mass\"
distribution = \"normal\"
mean = 4.8
std = 0.1
[[output]]
kind = \"modal\"
speeds = [0.0, 500.0, 1000.0, 1500.0, 2000.0]
modes = 4
"
    )
}

fn bench(c: &mut Criterion) {
    let spec = StudySpec::from_toml_str(&spec(), env!("CARGO_MANIFEST_DIR")).unwrap();
    let study = spec.study;
    let mut group = c.benchmark_group("paper rotor study, modal at 5 speeds");
    group.sample_size(10);
    group.throughput(Throughput::Elements(CASES as u64));
    group.bench_function(format!("{CASES} cases, rayon pool"), |b| {
        b.iter(|| black_box(study.run()))
    });
    group.throughput(Throughput::Elements(1));
    group.bench_function("one case", |b| b.iter(|| black_box(study.case(3))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
