//! `rotordyn study` (feature `cli`): the CSV of a study run whole equals the CSVs of its
//! parts run as a job array would, the JSON statistics, and its errors.

use crate::cli::{assert_keys, model_path, run};
use serde_json::Value;
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// A small Monte Carlo of the paper rotor's disk mass, written to a temp file.
fn spec(name: &str) -> PathBuf {
    let model = model_path("paper_rotor.toml");
    let text = format!(
        "name = \"cli test\"\nmodel = {:?}\n[plan]\nkind = \"random\"\nsamples = 12\nseed = 4\n\
         [[parameter]]\nname = \"k_factor\"\npath = [\"disk[0].mass\", \"disk[0].polar_inertia\"]\n\
         apply = \"scale\"\ndistribution = \"lognormal\"\nmu = 0.0\nsigma = 0.1\n\
         [[output]]\nkind = \"modal\"\nspeeds = [0.0, 200.0]\nmodes = 2\nmax_damping_ratio = 0.5\n\
         [[output]]\nkind = \"unbalance\"\nspeeds = {{ start = 50.0, stop = 400.0, n = 8 }}\n\
         probes = [{{ node = 7, angle_deg = 0.0 }}]\n[plot]\nhistograms = [\"peak_speed_p0\"]\n",
        model.display().to_string()
    );
    let path = temp(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[track_caller]
fn study(args: &[&str]) -> Value {
    let out = run(&[&["study"], args].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// The whole study and its parts 0..5, 5..12 give the same rows; the JSON has the statistics
/// of every column and the figures asked for.
#[test]
fn study_runs_whole_or_in_parts_with_the_same_rows() {
    let spec = spec("cli_study.toml");
    let spec = spec.to_str().unwrap();
    let (whole, a, b) = (temp("cli_whole.csv"), temp("cli_a.csv"), temp("cli_b.csv"));
    let plot = temp("cli_study_plot");
    let json = study(&[
        spec,
        "--out",
        whole.to_str().unwrap(),
        "--quiet",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert_keys(
        &json,
        &[
            "name", "spec", "csv", "cases", "range", "failed", "failures", "columns", "figures",
        ],
    );
    assert_eq!(json["cases"], 12);
    assert_eq!(json["failed"], 0);
    let columns = json["columns"].as_array().unwrap();
    assert_eq!(columns.len(), 1 + 8 + 8 + 2);
    let k = &columns[0];
    assert_eq!(k["name"], "k_factor");
    assert_keys(
        k,
        &[
            "name", "count", "mean", "std", "min", "p05", "p50", "p95", "max",
        ],
    );
    assert!(k["min"].as_f64() <= k["p50"].as_f64() && k["p50"].as_f64() <= k["max"].as_f64());
    let figures: Vec<&str> = json["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for stem in [
        "campbell_bands_0",
        "unbalance_bands_1",
        "histogram_peak_speed_p0",
    ] {
        for ext in ["svg", "png"] {
            let file = plot.join(format!("{stem}.{ext}"));
            assert!(
                figures.contains(&file.to_str().unwrap()),
                "{stem}.{ext} listed"
            );
            assert!(std::fs::metadata(&file).unwrap().len() > 0);
        }
    }
    study(&[
        spec,
        "--out",
        a.to_str().unwrap(),
        "--cases",
        "0:5",
        "--threads",
        "1",
    ]);
    let json_b = study(&[
        spec,
        "--out",
        b.to_str().unwrap(),
        "--cases",
        "5:12",
        "--quiet",
    ]);
    assert_eq!(json_b["range"], serde_json::json!([5, 12]));
    let read = |p: &PathBuf| std::fs::read_to_string(p).unwrap();
    let (whole, a, b) = (read(&whole), read(&a), read(&b));
    let body_b: Vec<&str> = b.lines().skip(1).collect();
    let joined: Vec<&str> = a.lines().chain(body_b).collect();
    assert_eq!(joined, whole.lines().collect::<Vec<_>>());
    assert_eq!(whole.lines().count(), 13);
}

/// A bad study file is an input error (exit 2) naming the line; cases beyond the study and
/// --unit are refused.
#[test]
fn study_errors_are_input_errors() {
    let spec = spec("cli_study_errors.toml");
    let out_csv = temp("cli_never.csv");
    let out = out_csv.to_str().unwrap();
    let bad = temp("cli_bad_study.toml");
    std::fs::write(&bad, "[plan]\nkind = \"grid\"\nbogus = 1\n").unwrap();
    for (args, needle) in [
        (vec![bad.to_str().unwrap(), "--out", out], "line 3"),
        (
            vec![spec.to_str().unwrap(), "--out", out, "--cases", "10:20"],
            "--cases",
        ),
        (
            vec![spec.to_str().unwrap(), "--out", out, "--unit", "rpm"],
            "--unit",
        ),
    ] {
        let result = run(&[&["study"], &args[..]].concat());
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{needle}: {stderr}");
        assert!(result.stdout.is_empty());
    }
    assert!(!out_csv.exists());
}
