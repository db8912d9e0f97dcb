//! The command-line runner `rotordyn` (feature `cli`): its JSON on the shipped model files
//! against closed forms, the documented keys, and its errors (docs/cli.md).

use crate::common::rel;
use rotordyn::ModelFile;
use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::{Command, Output};

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/models")
        .join(name)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .output()
        .expect("the rotordyn binary runs")
}

/// Runs a subcommand on a shipped model file; it must succeed with JSON on stdout and nothing
/// on stderr.
#[track_caller]
fn run_json(subcommand: &str, model: &str, args: &[&str]) -> Value {
    let path = model_path(model);
    let mut all = vec![subcommand, path.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = run(&all);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{all:?} failed: {stderr}");
    assert!(stderr.is_empty(), "{all:?} wrote to stderr: {stderr}");
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Asserts that `value` is an object with exactly the keys `keys`.
#[track_caller]
fn assert_keys(value: &Value, keys: &[&str]) {
    let object = value.as_object().expect("an object");
    let mut have: Vec<&str> = object.keys().map(String::as_str).collect();
    let mut want = keys.to_vec();
    have.sort_unstable();
    want.sort_unstable();
    assert_eq!(have, want);
}

fn number(value: &Value) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{value} is not a number"))
}

fn numbers(value: &Value) -> Vec<f64> {
    value.as_array().unwrap().iter().map(number).collect()
}

/// Asserts a failure: exit code `code`, nothing on stdout, a message containing `needle` on
/// stderr.
#[track_caller]
fn assert_fails(args: &[&str], code: i32, needle: &str) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    assert!(
        stderr.contains(needle),
        "{args:?}: stderr {stderr:?} does not mention {needle:?}"
    );
}

/// A model file written for one test, removed when dropped.
struct TempModel(PathBuf);

impl TempModel {
    fn new(name: &str, text: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("rotordyn-cli-{}-{name}.toml", std::process::id()));
        std::fs::write(&path, text).unwrap();
        Self(path)
    }

    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempModel {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn modal_of_the_simply_supported_shaft_gives_the_beam_frequencies() {
    // ω_n = (nπ/L)² √(EI/(ρA)), EI/(ρA) = E d²/(16 ρ), from the file's values.
    let file = ModelFile::from_path(model_path("simply_supported_shaft.toml")).unwrap();
    let (shaft, steel) = (&file.shaft[0], &file.material[0]);
    let c = (steel.youngs_modulus * shaft.outer_diameter.powi(2) / (16.0 * steel.density)).sqrt();
    let omega = |n: f64| (n * PI / shaft.length).powi(2) * c;

    let json = run_json(
        "modal",
        "simply_supported_shaft.toml",
        &["--speed", "0", "--modes", "6"],
    );
    assert_keys(
        &json,
        &["speed", "policy", "modes", "overdamped", "stability"],
    );
    assert_eq!(number(&json["speed"]), 0.0);
    assert_eq!(json["policy"], "exact");
    assert_keys(
        &json["stability"],
        &["max_real_part", "stable", "least_damped"],
    );
    assert_eq!(json["stability"]["stable"], true);
    assert!(json["overdamped"].as_array().unwrap().is_empty());
    let modes = json["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    for m in modes {
        assert_keys(
            m,
            &[
                "damped_frequency",
                "natural_frequency",
                "damping_ratio",
                "log_dec",
                "whirl",
                "support_frequency",
            ],
        );
        assert!(["forward", "backward", "mixed"].contains(&m["whirl"].as_str().unwrap()));
    }
    // Distinct frequencies: each comes twice (the x-z and y-z planes).
    let mut distinct: Vec<f64> = Vec::new();
    for m in modes {
        let w = number(&m["natural_frequency"]);
        if distinct.last().is_none_or(|&d| rel(w, d, 1.0) > 1e-6) {
            distinct.push(w);
        }
    }
    assert_eq!(distinct.len(), 3, "{distinct:?}");
    for (n, w) in distinct.iter().enumerate() {
        let exact = omega(n as f64 + 1.0);
        assert!(rel(*w, exact, 1.0) < 1e-4, "mode {n}: {w} vs {exact}");
    }
}

#[test]
fn modal_accepts_negative_speeds_and_the_policies() {
    for policy in ["exact", "running-speed", "mode-frequency"] {
        let json = run_json(
            "modal",
            "jeffcott_rotor.toml",
            &["--speed", "-100", "--modes", "2", "--policy", policy],
        );
        assert_eq!(number(&json["speed"]), -100.0);
        assert_eq!(json["policy"], policy);
        assert_eq!(json["modes"].as_array().unwrap().len(), 2);
    }
}

#[test]
fn campbell_of_the_jeffcott_rotor_finds_the_critical_speeds() {
    let json = run_json(
        "campbell",
        "jeffcott_rotor.toml",
        &[
            "--speeds", "0:600:4", "--modes", "2", "--order", "1", "--order", "2",
        ],
    );
    assert_keys(
        &json,
        &[
            "speeds",
            "orders",
            "policy",
            "branches",
            "critical_speeds",
            "stability_threshold",
            "stable",
            "max_real_part",
        ],
    );
    assert_eq!(numbers(&json["speeds"]), [0.0, 200.0, 400.0, 600.0]);
    assert_eq!(numbers(&json["orders"]), [1.0, 2.0]);
    let n = 4;
    let branches = json["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 2);
    for b in branches {
        assert_keys(
            b,
            &[
                "whirl",
                "damped_frequency",
                "log_dec",
                "damping_ratio",
                "whirl_per_speed",
            ],
        );
        for key in [
            "damped_frequency",
            "log_dec",
            "damping_ratio",
            "whirl_per_speed",
        ] {
            assert_eq!(b[key].as_array().unwrap().len(), n, "{key}");
        }
    }
    assert_eq!(json["stable"].as_array().unwrap().len(), n);
    assert_eq!(json["max_real_part"].as_array().unwrap().len(), n);
    assert!(json["stable"].as_array().unwrap().iter().all(|s| s == true));
    assert!(json["stability_threshold"].is_null());

    // The first mode does not depend on the speed (Euler-Bernoulli shaft, disk at mid-span,
    // which does not tilt in it), so the critical speeds are ω₁ and ω₁/2 exactly.
    let modal = run_json("modal", "jeffcott_rotor.toml", &["--speed", "0"]);
    let omega_1 = number(&modal["modes"][0]["damped_frequency"]);
    assert!(rel(omega_1, 295.6, 1.0) < 0.1, "{omega_1}"); // √(k/m), less the shaft's mass
    let critical = json["critical_speeds"].as_array().unwrap();
    assert!(!critical.is_empty());
    for c in critical {
        assert_keys(c, &["branch", "order", "speed", "frequency", "whirl"]);
        let (order, speed) = (number(&c["order"]), number(&c["speed"]));
        assert!(rel(number(&c["frequency"]), order * speed, 1.0) < 1e-12);
        assert!(c["branch"].as_u64().unwrap() < 2);
    }
    for order in [1.0, 2.0] {
        assert!(
            critical.iter().any(|c| number(&c["order"]) == order
                && rel(number(&c["speed"]), omega_1 / order, 1.0) < 1e-6),
            "no critical speed at ω₁/{order} = {}: {critical:?}",
            omega_1 / order
        );
    }
}

#[test]
fn campbell_writes_missing_branch_values_as_null() {
    // A one-element shaft on bearings whose damping grows enormous with frequency: at the
    // running speed 1000 rad/s they pin the shaft's ends, the rigid-body modes turn overdamped,
    // and the branches that followed them have no value there (NaN in the library).
    let bearing = |node: usize| {
        format!(
            "[[linear_bearing]]\nnode = {node}\nfrequencies = [0.0, 1000.0]\nkxx = 1e5\n\
             kyy = 1e5\ncxx = [1.0, 1e9]\ncyy = [1.0, 1e9]\n"
        )
    };
    let text = format!(
        "[[material]]\nname = \"steel\"\ndensity = 7850.0\nyoungs_modulus = 200e9\n\
         poisson_ratio = 0.3\n\n[[shaft]]\nlength = 0.5\nouter_diameter = 0.05\n\
         material = \"steel\"\n\n{}\n{}",
        bearing(0),
        bearing(1)
    );
    let model = TempModel::new("overdamped", &text);
    let out = run(&[
        "campbell",
        model.path(),
        "--speeds",
        "0:1000:2",
        "--modes",
        "8",
        "--policy",
        "running-speed",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let branches = json["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 8);
    let missing: Vec<&Value> = branches
        .iter()
        .filter(|b| b["damped_frequency"][1].is_null())
        .collect();
    assert!(!missing.is_empty(), "no branch lost its mode: {branches:?}");
    for b in missing {
        assert!(b["log_dec"][1].is_null() && b["damping_ratio"][1].is_null());
        assert!(b["damped_frequency"][0].is_number());
    }
}

#[test]
fn static_of_the_jeffcott_rotor_carries_the_weight() {
    // Total mass from the file's values: the shaft ρ π d²/4 L and the disk.
    let file = ModelFile::from_path(model_path("jeffcott_rotor.toml")).unwrap();
    let (shaft, steel) = (&file.shaft[0], &file.material[0]);
    let mass = steel.density * PI / 4.0 * shaft.outer_diameter.powi(2) * shaft.length
        + file.disk.iter().map(|d| d.mass).sum::<f64>();
    let g = -file.gravity.unwrap()[1];

    let json = run_json("static", "jeffcott_rotor.toml", &[]);
    assert_keys(
        &json,
        &[
            "support_model",
            "frozen_at",
            "total_mass",
            "gravity",
            "nodes",
            "support_forces",
            "constraint_reactions",
            "condition",
        ],
    );
    assert_eq!(json["support_model"], "consistent");
    assert!(json["frozen_at"].is_null());
    assert!(rel(number(&json["total_mass"]), mass, 1.0) < 1e-12);
    assert_eq!(numbers(&json["gravity"]), [0.0, -g, 0.0]);

    let nodes = json["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 11);
    for (i, n) in nodes.iter().enumerate() {
        assert_keys(n, &["node", "z", "x", "y", "axial", "theta_x", "theta_y"]);
        assert_eq!(n["node"], i);
        assert!(rel(number(&n["z"]), 0.05 * i as f64, 1.0) < 1e-12);
    }
    assert!(number(&nodes[5]["y"]) < 0.0); // the disk sags along −y

    let forces = json["support_forces"].as_array().unwrap();
    assert_eq!(forces.len(), 2);
    for (f, node) in forces.iter().zip([0, 10]) {
        assert_keys(f, &["support", "node", "sensor_node", "fx", "fy"]);
        assert_eq!(f["node"], node);
        assert_eq!(f["sensor_node"], node);
    }
    let carried: f64 = forces.iter().map(|f| number(&f["fy"])).sum();
    let sideways: f64 = forces.iter().map(|f| number(&f["fx"])).sum();
    assert!(
        rel(carried, mass * g, 1.0) < 1e-9,
        "{carried} vs {}",
        mass * g
    );
    assert!(sideways.abs() < 1e-9 * carried);

    let reactions = json["constraint_reactions"].as_array().unwrap();
    assert_eq!(reactions.len(), 1);
    assert_keys(&reactions[0], &["node", "dof", "value"]);
    assert_eq!(reactions[0]["node"], 0);
    assert_eq!(reactions[0]["dof"], "z");
}

#[test]
fn static_frozen_at_lets_the_magnetic_bearings_sag() {
    // Integral action holds the AMB sensors (nodes 4 and 9) at zero; frozen coefficients sag.
    let consistent = run_json("static", "paper_rotor.toml", &[]);
    let frozen = run_json("static", "paper_rotor.toml", &["--frozen-at", "1000"]);
    assert_eq!(frozen["support_model"], "frozen_at");
    assert_eq!(number(&frozen["frozen_at"]), 1000.0);
    for node in [4, 9] {
        assert!(number(&consistent["nodes"][node]["y"]).abs() < 1e-12);
        assert!(number(&frozen["nodes"][node]["y"]) < -1e-7);
    }
}

#[test]
fn bad_input_is_reported_on_stderr_with_a_non_zero_exit_code() {
    let jeffcott = model_path("jeffcott_rotor.toml");
    let jeffcott = jeffcott.to_str().unwrap();

    // Model file errors: exit code 1, the file named.
    let missing = model_path("no_such_model.toml");
    let missing = missing.to_str().unwrap();
    assert_fails(&["static", missing], 1, "rotordyn: cannot read");
    assert_fails(&["modal", missing, "--speed", "0"], 1, "no_such_model.toml");
    let bad = TempModel::new("bad-syntax", "name = \"unterminated\n");
    assert_fails(&["static", bad.path()], 1, "model file line 1");
    let invalid = TempModel::new(
        "invalid",
        "[[shaft]]\nlength = 1.0\nouter_diameter = 0.05\nmaterial = \"steel\"\n",
    );
    assert_fails(
        &["campbell", invalid.path(), "--speeds", "0:1:2"],
        1,
        "unknown material",
    );
    // An analysis error: a magnetic bearing has no coefficients at ω = 0.
    let paper = model_path("paper_rotor.toml");
    assert_fails(
        &[
            "modal",
            paper.to_str().unwrap(),
            "--speed",
            "0",
            "--policy",
            "running-speed",
        ],
        1,
        "rotordyn: modal analysis of",
    );

    // Usage errors: exit code 2, the option named.
    for (speeds, why) in [
        ("5:1:10", "must be less than STOP"),
        ("1:1:3", "must be less than STOP"),
        ("a:b:c", "START `a` is not a number"),
        ("0:x:3", "STOP `x` is not a number"),
        ("0:1:0", "N `0` is not an integer >= 1"),
        ("0:1:2.5", "N `2.5` is not an integer >= 1"),
        ("0:1:-3", "N `-3` is not an integer >= 1"),
        ("0:inf:3", "STOP `inf` is not finite"),
        ("0:1", "is not START:STOP:N"),
        ("0:1:2:3", "is not START:STOP:N"),
        ("0:1:100000000", "too many"),
    ] {
        assert_fails(&["campbell", jeffcott, "--speeds", speeds], 2, why);
        assert_fails(&["campbell", jeffcott, "--speeds", speeds], 2, "--speeds");
    }
    assert_fails(&["campbell", jeffcott], 2, "--speeds");
    assert_fails(&["modal", jeffcott], 2, "--speed");
    assert_fails(&["modal", jeffcott, "--speed", "nan"], 2, "not finite");
    assert_fails(&["modal", jeffcott, "--speed", "fast"], 2, "not a number");
    assert_fails(
        &["modal", jeffcott, "--speed", "0", "--modes", "0"],
        2,
        "--modes",
    );
    assert_fails(
        &["modal", jeffcott, "--speed", "0", "--policy", "frozen"],
        2,
        "--policy",
    );
    assert_fails(&["dynamic", jeffcott], 2, "dynamic");
    assert_fails(&[], 2, "Usage");
}

#[test]
fn a_single_speed_campbell_is_start_alone() {
    let json = run_json(
        "campbell",
        "jeffcott_rotor.toml",
        &["--speeds", "150:0:1", "--modes", "1"],
    );
    assert_eq!(numbers(&json["speeds"]), [150.0]);
    assert_eq!(
        json["branches"][0]["damped_frequency"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    assert!(json["critical_speeds"].as_array().unwrap().is_empty());
}
