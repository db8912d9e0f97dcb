//! Parameter studies (feature `study`): Monte Carlo against a closed-form output
//! distribution, determinism for a seed and under any split of the cases, the plans' case
//! order, the distributions, model templates, failing cases, study files and their errors.

use crate::common::{assert_rel, rigid_rotor};
use proptest::prelude::*;
use rotordyn::study::{
    Apply, Base, CaseModel, Design, Distribution, KeyPath, ModelOutputs, ModelTemplate, Output,
    Parameter, Plan, Study, StudySpec, percentile,
};
use rotordyn::{Disk, Error, LinearBearing};
use std::path::PathBuf;

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/models")
        .join(name)
}

fn study_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/studies")
        .join(name)
}

/// Disk mass of the rigid rotor [kg] (the shaft adds 0.031 kg).
const MASS: f64 = 10.0;

/// A rigid rotor on two springs of stiffness `k` each, no damping: its bounce mode is
/// ω = √(2k/m), the lowest (the conical mode is 1.7× higher).
fn bounce_rotor(k: f64) -> rotordyn::Result<CaseModel> {
    let support = || LinearBearing::isotropic(k, 0.0).expect("valid bearing");
    Ok(CaseModel {
        rotor: rigid_rotor(Disk::new(MASS, 0.2, 0.1), support),
        unbalance: None,
        damping: None,
    })
}

fn modal_at_rest(modes: usize) -> Output {
    Output::Modal {
        speeds: vec![0.0],
        modes,
        max_damping_ratio: 0.99,
    }
}

/// Monte Carlo of the bounce frequency ω = ω0 √(1 + sZ) with k = k0 (1 + sZ), Z ~ N(0, 1):
/// to second order in s, E[ω] = ω0 (1 − s²/8) and Var[ω] = ω0² (s²/4 + 7s⁴/32). The sample
/// mean and variance of 4000 cases agree within 3.5 standard errors, and the mean resolves
/// the second-order shift better than the first-order prediction ω0 does.
#[test]
fn monte_carlo_bounce_frequency_matches_its_second_order_moments() {
    let (k0, s, n) = (1e5, 0.1, 4000);
    let model = move |v: &[f64]| bounce_rotor(v[0]);
    let design = Design::new(
        Plan::Random {
            samples: n,
            seed: 19,
        },
        vec![Parameter::random(
            "k",
            Distribution::Normal {
                mean: k0,
                std: s * k0,
            },
        )],
    )
    .unwrap();
    let study = Study::new(
        design,
        ModelOutputs::new(model, vec![modal_at_rest(1)]).unwrap(),
    )
    .unwrap();
    let table = study.run();
    assert_eq!(table.failures().count(), 0);
    let w: Vec<f64> = table
        .column("damped_frequency_1@0")
        .unwrap()
        .into_iter()
        .map(Option::unwrap)
        .collect();
    // ω0 of the model itself (its shaft is nearly, not exactly, rigid).
    let w0 = {
        let case = bounce_rotor(k0).unwrap();
        modal_at_rest(1).evaluate(&case).unwrap()[0].unwrap()
    };
    assert_rel(w0, (2.0 * k0 / (MASS + 0.0314)).sqrt(), 1e-3);
    let nf = n as f64;
    let mean = w.iter().sum::<f64>() / nf;
    let var = w.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (nf - 1.0);
    let (mean_pred, var_pred) = (
        w0 * (1.0 - s * s / 8.0),
        w0 * w0 * (s * s / 4.0 + 7.0 * s.powi(4) / 32.0),
    );
    let se_mean = (var_pred / nf).sqrt();
    let se_var = var_pred * (2.0 / (nf - 1.0)).sqrt();
    assert!(
        (mean - mean_pred).abs() < 3.5 * se_mean,
        "mean {mean} vs {mean_pred} ± {se_mean}"
    );
    assert!(
        (var - var_pred).abs() < 3.5 * se_var,
        "variance {var} vs {var_pred} ± {se_var}"
    );
    // The sampled k themselves: mean k0, std s k0.
    let k = table.summary("k").unwrap();
    assert!((k.mean - k0).abs() < 3.5 * s * k0 / nf.sqrt());
    assert_rel(k.std, s * k0, 3.5 * (0.5 / nf).sqrt());
}

fn jeffcott_study(samples: usize, seed: u64) -> Study {
    let stiffness = [
        KeyPath::parse("linear_bearing[*].kxx").unwrap(),
        KeyPath::parse("linear_bearing[*].kyy").unwrap(),
    ];
    let model = ModelTemplate::from_path(model_path("jeffcott_rotor.toml"))
        .unwrap()
        .target(stiffness, Apply::Scale)
        .unwrap()
        .target([KeyPath::parse("disk[0].mass").unwrap()], Apply::Set)
        .unwrap();
    let design = Design::new(
        Plan::Random { samples, seed },
        vec![
            Parameter::random(
                "k_factor",
                Distribution::Normal {
                    mean: 1.0,
                    std: 0.1,
                },
            ),
            Parameter::random(
                "disk_mass",
                Distribution::Uniform {
                    low: 5.0,
                    high: 7.0,
                },
            ),
        ],
    )
    .unwrap();
    let outputs = vec![Output::Modal {
        speeds: vec![0.0, 300.0],
        modes: 2,
        max_damping_ratio: 0.99,
    }];
    Study::new(design, ModelOutputs::new(model, outputs).unwrap()).unwrap()
}

/// The same seed gives the same table, bit for bit; the cases run in pieces (any split, as
/// on a cluster) give the rows of the whole study; another seed gives other values.
#[test]
fn a_seed_fixes_the_table_whatever_the_split() {
    let study = jeffcott_study(24, 5);
    let whole = study.run();
    assert_eq!(whole, jeffcott_study(24, 5).run());
    let mut pieces = Vec::new();
    for range in [0..7, 7..8, 8..24] {
        pieces.extend(study.run_cases(range, &|| {}).unwrap().records().to_vec());
    }
    assert_eq!(pieces, whole.records());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    whole.write_csv(&mut a).unwrap();
    jeffcott_study(24, 5).run().write_csv(&mut b).unwrap();
    assert_eq!(a, b);
    let other = jeffcott_study(24, 6).run();
    assert_ne!(other.column("k_factor"), whole.column("k_factor"));
    // Case i is its own stream: a longer study starts with the same cases.
    assert_eq!(
        jeffcott_study(30, 5).run().records()[..24],
        *whole.records()
    );
}

/// The template sets what the parameters say: the stiffness scaled in both directions (the
/// bounce frequency of the Jeffcott rotor's model file moves with √k to first order), the disk
/// mass set.
#[test]
fn model_template_edits_the_file_per_case() {
    let template = ModelTemplate::from_path(model_path("jeffcott_rotor.toml"))
        .unwrap()
        .target(
            [
                KeyPath::parse("linear_bearing[*].kxx").unwrap(),
                KeyPath::parse("linear_bearing[*].kyy").unwrap(),
            ],
            Apply::Scale,
        )
        .unwrap()
        .target([KeyPath::parse("shaft[0].elements").unwrap()], Apply::Set)
        .unwrap();
    let file = template.file(&[2.0, 12.0]).unwrap();
    let text = file.to_toml_string().unwrap();
    assert!(
        text.contains("kxx = 4000000.0") && text.contains("kyy = 4000000.0"),
        "{text}"
    );
    assert_eq!(file.build().unwrap().n_nodes(), 13);
    // An integer key takes integral values only: the case fails with the file's message.
    let Err(Error::ModelFile { message, .. }) = template.file(&[1.0, 12.5]) else {
        panic!("a fractional element count is an error");
    };
    assert!(message.contains("elements"), "{message}");
    // Paths that reach no number are refused up front.
    for (path, why) in [
        ("disk[3].mass", "beyond"),
        ("material[0].name", "not a number"),
        ("shaft[*].nothing", "no key"),
    ] {
        let Err(Error::InvalidTable { reason, .. }) =
            ModelTemplate::from_path(model_path("jeffcott_rotor.toml"))
                .unwrap()
                .target([KeyPath::parse(path).unwrap()], Apply::Set)
        else {
            panic!("{path} is refused");
        };
        assert!(reason.contains(why), "{path}: {reason}");
    }
    for bad in ["", "shaft[", "shaft[x].length", "shaft[0]length", ".a"] {
        assert!(KeyPath::parse(bad).is_err(), "{bad:?}");
    }
}

/// A case that fails (a diameter drawn negative) is recorded with the file's message and the
/// study goes on; the CSV writes its error and empty outputs.
#[test]
fn failing_cases_are_recorded_and_the_study_goes_on() {
    let model = ModelTemplate::from_path(model_path("jeffcott_rotor.toml"))
        .unwrap()
        .target(
            [KeyPath::parse("shaft[0].outer_diameter").unwrap()],
            Apply::Set,
        )
        .unwrap();
    let design = Design::new(
        Plan::List,
        vec![Parameter::list("diameter", vec![0.02, -0.02, 0.025])],
    )
    .unwrap();
    let study = Study::new(
        design,
        ModelOutputs::new(model, vec![modal_at_rest(2)]).unwrap(),
    )
    .unwrap();
    let table = study.run();
    let failed: Vec<_> = table.failures().map(|r| r.index).collect();
    assert_eq!(failed, [1]);
    let Err(e) = &table.records()[1].outputs else {
        unreachable!()
    };
    assert!(e.to_string().contains("shaft[0].outer_diameter"), "{e}");
    let mut csv = Vec::new();
    table.write_csv(&mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "case,diameter,damped_frequency_1@0,log_dec_1@0,damped_frequency_2@0,log_dec_2@0,error"
    );
    assert!(
        lines[2].starts_with("1,-0.02,,,,,\"") && lines[2].contains("outer_diameter"),
        "{}",
        lines[2]
    );
    assert!(
        lines[1].ends_with(','),
        "a good case has an empty error cell"
    );
    // The thicker shaft is stiffer.
    let f = table.column("damped_frequency_1@0").unwrap();
    assert!(f[2].unwrap() > f[0].unwrap() && f[1].is_none());
}

/// Grid cases in row-major order (the last parameter fastest); list plans zip.
#[test]
fn grid_and_list_plans_order_their_cases() {
    let grid = Design::new(
        Plan::Grid,
        vec![
            Parameter::list("a", vec![1.0, 2.0]),
            Parameter::list("b", vec![10.0, 20.0, 30.0]),
        ],
    )
    .unwrap();
    assert_eq!(grid.n_cases(), 6);
    let cases: Vec<Vec<f64>> = (0..6).map(|i| grid.case(i).unwrap()).collect();
    assert_eq!(
        cases,
        [
            [1.0, 10.0],
            [1.0, 20.0],
            [1.0, 30.0],
            [2.0, 10.0],
            [2.0, 20.0],
            [2.0, 30.0]
        ]
    );
    assert!(matches!(grid.case(6), Err(Error::SizeMismatch { .. })));
    let list = Design::new(
        Plan::List,
        vec![
            Parameter::list("a", vec![1.0, 2.0]),
            Parameter::list("b", vec![10.0, 20.0]),
        ],
    )
    .unwrap();
    assert_eq!(list.case(1).unwrap(), [2.0, 20.0]);
    let mismatch = Design::new(
        Plan::List,
        vec![
            Parameter::list("a", vec![1.0, 2.0]),
            Parameter::list("b", vec![10.0]),
        ],
    );
    assert!(matches!(
        mismatch,
        Err(Error::SizeMismatch {
            found: 1,
            expected: 2,
            ..
        })
    ));
    for bad in [
        Design::new(Plan::Grid, vec![]),
        Design::new(
            Plan::Grid,
            vec![
                Parameter::list("a", vec![]),
                Parameter::list("b", vec![1.0]),
            ],
        ),
        Design::new(
            Plan::Grid,
            vec![
                Parameter::list("a", vec![1.0]),
                Parameter::list("a", vec![1.0]),
            ],
        ),
        Design::new(Plan::Grid, vec![Parameter::list("a", vec![f64::NAN])]),
        Design::new(
            Plan::Grid,
            vec![Parameter::random(
                "a",
                Distribution::Uniform {
                    low: 0.0,
                    high: 1.0,
                },
            )],
        ),
        Design::new(
            Plan::Random {
                samples: 3,
                seed: 1,
            },
            vec![Parameter::list("a", vec![1.0])],
        ),
        Design::new(
            Plan::Random {
                samples: 0,
                seed: 1,
            },
            vec![Parameter::random(
                "a",
                Distribution::Uniform {
                    low: 0.0,
                    high: 1.0,
                },
            )],
        ),
        Design::new(
            Plan::Grid,
            (0..9)
                .map(|i| Parameter::list(format!("p{i}"), vec![0.0; 10]))
                .collect(),
        ),
    ] {
        assert!(bad.is_err());
    }
}

fn samples(distribution: Distribution, n: usize) -> Vec<f64> {
    let design = Design::new(
        Plan::Random {
            samples: n,
            seed: 3,
        },
        vec![Parameter::random("x", distribution)],
    )
    .unwrap();
    (0..n).map(|i| design.case(i).unwrap()[0]).collect()
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (
        mean,
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    )
}

/// Sample moments of each distribution against their closed forms (20 000 draws, within
/// 4 standard errors); truncated draws stay inside their bounds.
#[test]
fn distributions_have_their_moments() {
    let n = 20_000;
    let tol = |std: f64| 4.0 * std / (n as f64).sqrt();
    let (m, s) = mean_std(&samples(
        Distribution::Uniform {
            low: 2.0,
            high: 5.0,
        },
        n,
    ));
    assert!((m - 3.5).abs() < tol(3.0 / 12f64.sqrt()) && (s - 3.0 / 12f64.sqrt()).abs() < 0.02);
    let (mu, sigma) = (0.5_f64, 0.25_f64);
    let x = samples(Distribution::LogNormal { mu, sigma }, n);
    let (m, _) = mean_std(&x);
    let exact_mean = (mu + sigma * sigma / 2.0).exp();
    let exact_std = exact_mean * ((sigma * sigma).exp() - 1.0).sqrt();
    assert!(
        (m - exact_mean).abs() < tol(exact_std),
        "{m} vs {exact_mean}"
    );
    let logs: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let (lm, ls) = mean_std(&logs);
    assert!((lm - mu).abs() < tol(sigma) && (ls - sigma).abs() < 0.01);
    // N(0, 1) truncated to [0, ∞): the half-normal, mean √(2/π), variance 1 − 2/π.
    let half = samples(
        Distribution::Truncated {
            base: Base::Normal {
                mean: 0.0,
                std: 1.0,
            },
            low: 0.0,
            high: f64::INFINITY,
        },
        n,
    );
    assert!(half.iter().all(|&v| v >= 0.0));
    let (m, s) = mean_std(&half);
    let hm = (2.0 / std::f64::consts::PI).sqrt();
    assert!(
        (m - hm).abs() < tol(1.0) && (s - (1.0 - hm * hm).sqrt()).abs() < 0.01,
        "{m} {s}"
    );
    // Two-sided, narrow: inside.
    let narrow = samples(
        Distribution::Truncated {
            base: Base::Normal {
                mean: 1.0,
                std: 0.1,
            },
            low: 0.95,
            high: 1.05,
        },
        1000,
    );
    assert!(narrow.iter().all(|v| (0.95..=1.05).contains(v)));
    // A truncation holding less than 1e-3 of the probability is refused.
    for d in [
        Distribution::Truncated {
            base: Base::Normal {
                mean: 0.0,
                std: 1.0,
            },
            low: 3.2,
            high: 10.0,
        },
        Distribution::Truncated {
            base: Base::LogNormal {
                mu: 0.0,
                sigma: 0.1,
            },
            low: -2.0,
            high: 0.0,
        },
        Distribution::Truncated {
            base: Base::Normal {
                mean: 0.0,
                std: 1.0,
            },
            low: 0.0,
            high: 1e-4,
        },
        Distribution::Normal {
            mean: 0.0,
            std: 0.0,
        },
        Distribution::Uniform {
            low: 1.0,
            high: 1.0,
        },
        Distribution::LogNormal {
            mu: f64::NAN,
            sigma: 1.0,
        },
    ] {
        assert!(d.validate("x").is_err(), "{d:?}");
    }
}

/// Percentiles follow numpy's default (linear between closest ranks).
#[test]
fn percentiles_interpolate_between_ranks() {
    let x = [1.0, 2.0, 4.0, 8.0];
    assert_eq!(percentile(&x, 0.0), Some(1.0));
    assert_eq!(percentile(&x, 100.0), Some(8.0));
    assert_eq!(percentile(&x, 50.0), Some(3.0)); // rank 1.5
    assert_rel(percentile(&x, 90.0).unwrap(), 6.8, 1e-15); // rank 2.7: 4 + 0.7·4
    assert_eq!(percentile(&[], 50.0), None);
    assert_eq!(percentile(&x, 101.0), None);
}

/// The shipped study files read; the Monte Carlo one's first cases run, with the columns the
/// file asks for, and its parameters inside their distributions' ranges.
#[test]
fn shipped_study_files_read_and_run() {
    let spec = StudySpec::from_path(study_path("paper_rotor_monte_carlo.toml")).unwrap();
    let study = &spec.study;
    assert_eq!(study.n_cases(), 200);
    assert_eq!(
        study.parameter_names(),
        ["kp_factor", "kd_factor", "bias_current", "disk_mass"]
    );
    assert_eq!(spec.histograms, ["critical_speed_1", "log_dec_2@1000"]);
    let names = study.output_names();
    for name in [
        "damped_frequency_4@2000",
        "log_dec_2@1000",
        "critical_speed_1",
        "amplitude_p1@3000",
        "peak_speed_p0",
    ] {
        assert!(names.iter().any(|n| n == name), "{name}");
    }
    let table = study.run_cases(0..2, &|| {}).unwrap();
    assert_eq!(table.failures().count(), 0, "{:?}", table.failures().next());
    for r in table.records() {
        assert!((2.7..3.3).contains(&r.values[2]) && r.values[3] >= 4.5);
    }
    let paper = StudySpec::from_path(study_path("paper_bias_ambient.toml")).unwrap();
    assert_eq!(paper.study.n_cases(), 9);
    assert_eq!(paper.study.design().case(5).unwrap(), [3.0, 700.0]);
    assert!(
        paper
            .study
            .output_names()
            .iter()
            .any(|n| n == "peak_to_peak_x")
    );
}

#[track_caller]
fn spec_error(text: &str) -> (usize, String) {
    match StudySpec::from_toml_str(text, env!("CARGO_MANIFEST_DIR")) {
        Err(Error::StudyFile { line, message, .. }) => (line, message),
        other => panic!("expected a study file error, got {other:?}"),
    }
}

const SPEC_HEAD: &str = "model = \"examples/models/jeffcott_rotor.toml\"\n[plan]\nkind = \"random\"\nsamples = 4\nseed = 1\n";

/// Errors of a study file name the line and the entry.
#[test]
fn study_file_errors_name_line_and_entry() {
    let param = "[[parameter]]\nname = \"k\"\npath = \"linear_bearing[0].kxx\"\ndistribution = \"normal\"\nmean = 1e6\nstd = 1e5\n";
    let output = "[[output]]\nkind = \"modal\"\nspeeds = [0.0]\nmodes = 2\n";
    let ok = format!("{SPEC_HEAD}{param}{output}");
    StudySpec::from_toml_str(&ok, env!("CARGO_MANIFEST_DIR")).unwrap();
    let cases = [
        (ok.replace("std = 1e5", "std = -1e5"), 6, "parameter[0]"),
        (ok.replace("kxx", "kzz"), 6, "no key"),
        (ok.replace("normal", "gaussian"), 6, "gaussian"),
        (ok.replace("mean = 1e6", "mu = 1e6"), 6, "mu: a normal distribution takes no mu"),
        (ok.replace("mean = 1e6\n", ""), 6, "mean: a normal distribution needs mean"),
        (ok.replace("modes = 2", "modes = 0"), 12, "output[0]"),
        (
            ok.replace("kind = \"modal\"", "kind = \"modes\""),
            13,
            "modes",
        ),
        (ok.replace("seed = 1", "seed = 1\nextra = 2"), 6, "extra"),
        (
            ok.replace("kind = \"random\"", "kind = \"grid\""),
            2,
            "plan: samples: only a random plan",
        ),
        (
            format!(
                "{ok}[[output]]\nkind = \"unbalance\"\nspeeds = [1.0]\nprobes = [{{ node = 99, angle_deg = 0.0 }}]\n"
            ),
            16,
            "output[1]: invalid table unbalance output: the model has no unbalance",
        ),
        (
            format!(
                "{ok}[[output]]\nkind = \"unbalance\"\nspeeds = [1.0]\nprobes = [{{ node = 99, angle_deg = 0.0 }}]\n"
            )
            .replace("jeffcott_rotor", "paper_rotor")
            .replace("linear_bearing[0].kxx", "disk[0].mass")
            .replace("mean = 1e6\nstd = 1e5", "mean = 4.8\nstd = 0.1"),
            16,
            "output[1]: probe 0: node 99 is out of range (the model has 16 nodes",
        ),
        (
            ok.replace("jeffcott_rotor", "missing_rotor"),
            1,
            "missing_rotor",
        ),
    ];
    for (text, line, needle) in cases {
        let (l, message) = spec_error(&text);
        assert!(message.contains(needle), "{needle}: {message}");
        assert_eq!(l, line, "{needle}: {message}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any numbers in a study file's parameter and output entries: an error or a study, never
    /// a panic; and a study's first case runs to a record (an error or finite outputs).
    #[test]
    fn hostile_study_numbers_never_panic(
        mean in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e300), Just(0.0), -2.0..2.0_f64],
        std in prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), Just(1e300), 0.0..1.0_f64],
        low in prop_oneof![Just(f64::NEG_INFINITY), -5.0..5.0_f64],
        speed in prop_oneof![Just(f64::NAN), Just(-1e12), Just(1e300), 0.0..1e4_f64],
        modes in 0_usize..5,
    ) {
        let text = format!(
            "{SPEC_HEAD}[[parameter]]\nname = \"f\"\npath = [\"linear_bearing[*].kxx\", \"linear_bearing[*].kyy\"]\napply = \"scale\"\ndistribution = \"normal\"\nmean = {mean:?}\nstd = {std:?}\nlow = {low:?}\n[[output]]\nkind = \"modal\"\nspeeds = [{speed:?}]\nmodes = {modes}\n"
        ).replace("NaN", "nan");
        if let Ok(spec) = StudySpec::from_toml_str(&text, env!("CARGO_MANIFEST_DIR")) {
            let record = spec.study.case(0);
            if let Ok(row) = &record.outputs {
                let finite = row.iter().flatten().all(|v| v.is_finite());
                prop_assert!(finite);
            }
        }
    }
}
