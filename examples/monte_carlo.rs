//! A Monte Carlo tolerance study built in code (`rotordyn::study`, feature `study`): a
//! slender rotor with an off-centre disk made with the `RotorBuilder`, its shaft diameter, disk mass and
//! bearing stiffness drawn for 400 cases, the Campbell bands and the first forward critical
//! speed collected; as a model-file study would, but with any Rust code building each case.
//!
//! ```text
//! cargo run --release --example monte_carlo [-- --out DIR]
//! ```
//!
//! Writes into `target/monte_carlo/` (or DIR): `cases.csv` (one row per case),
//! `campbell_bands_0.{svg,png}`, `histogram_critical_speed_1.{svg,png}`, and prints the
//! statistics of the first critical speed beside the nominal rotor's.

mod common;

use common::output_dir;
use rotordyn::study::{
    Base, CaseModel, Design, Distribution, ModelOutputs, Output, Parameter, Plan, Study,
};
use rotordyn::{Disk, LinearBearing, Material, RotorBuilder, ShaftSegment};
use std::error::Error;

/// The rotor of one case: diameter d [m], disk mass m [kg], bearing stiffness k [N/m].
fn rotor(values: &[f64]) -> rotordyn::Result<CaseModel> {
    let [d, m, k] = [values[0], values[1], values[2]];
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, d, &steel).with_elements(10))
        .disk(3, Disk::new(m, 0.0025 * m, 0.005 * m)) // at 0.15 m: gyroscopic
        .support(0, LinearBearing::isotropic(k, 200.0)?)
        .support(10, LinearBearing::isotropic(k, 200.0)?)
        .build()?;
    Ok(CaseModel {
        rotor,
        unbalance: None,
        damping: None,
    })
}

fn main() -> Result<(), Box<dyn Error>> {
    let out = output_dir("monte_carlo")?;
    let design = Design::new(
        Plan::Random {
            samples: 400,
            seed: 2026,
        },
        vec![
            // Diameter 20 mm ± 0.1 mm (1σ), cut at ±3σ as a machined tolerance would be.
            Parameter::random(
                "diameter",
                Distribution::Truncated {
                    base: Base::Normal {
                        mean: 0.020,
                        std: 1e-4,
                    },
                    low: 0.0197,
                    high: 0.0203,
                },
            ),
            Parameter::random(
                "disk_mass",
                Distribution::Uniform {
                    low: 5.8,
                    high: 6.2,
                },
            ),
            // Bearing stiffness: log-normal, median 2e6 N/m, 20 % scatter.
            Parameter::random(
                "bearing_stiffness",
                Distribution::LogNormal {
                    mu: 2e6_f64.ln(),
                    sigma: 0.2,
                },
            ),
        ],
    )?;
    // From 100 rad/s: at rest each x, y pair is degenerate and its order is down to rounding.
    let speeds: Vec<f64> = (1..=30).map(|i| 100.0 * i as f64).collect();
    let outputs = vec![
        Output::Modal {
            speeds: speeds.clone(),
            modes: 4,
            max_damping_ratio: 0.99,
        },
        Output::CriticalSpeeds {
            speeds,
            modes: 2,
            order: 1.0,
            count: 1,
            forward_only: true,
            max_damping_ratio: 0.99,
        },
    ];
    let study = Study::new(design, ModelOutputs::new(rotor, outputs)?)?;
    let table = study.run();
    table.save_csv(out.join("cases.csv"))?;
    for (stem, figure) in table.figures(study.outputs(), &["critical_speed_1".into()])? {
        figure.save(out.join(stem))?;
    }
    println!(
        "{} cases, {} failed",
        table.records().len(),
        table.failures().count()
    );
    let nominal = rotor(&[0.020, 6.0, 2e6])?;
    let nominal = study.outputs()[1].evaluate(&nominal)?[0].unwrap_or(f64::NAN);
    if let Some(s) = table.summary("critical_speed_1") {
        println!(
            "first forward critical speed: nominal {nominal:.2} rad/s; mean {:.2}, std {:.2}, \
             5-95 % [{:.2}, {:.2}] rad/s",
            s.mean, s.std, s.p05, s.p95
        );
    }
    println!("table and figures in {}", out.display());
    Ok(())
}
