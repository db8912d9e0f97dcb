//! Campbell diagrams: branches against the spinning Rayleigh beam, critical speeds, tracking
//! through crossings, stability thresholds.

use crate::common::{assert_rel, rayleigh_shaft_coefficients, steel};
use rotordyn::*;

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

#[test]
fn rayleigh_shaft_branches_and_critical_speeds_match_the_closed_form() {
    // Pinned–pinned Rayleigh shaft: (ρA + ρIk²) ω² ∓ 2ρIk² Ω ω − EIk⁴ = 0, so the 1X
    // crossings are Ω = √(c/(a ∓ b)).
    let (l, d) = (0.5, 0.1);
    let (a, b, c) = rayleigh_shaft_coefficients(l, d);
    let rotor = RotorBuilder::new()
        .beam_theory(BeamTheory::Rayleigh)
        .shaft(ShaftSegment::solid(l, d, &steel()).with_elements(20))
        .pinned(0)
        .pinned(20)
        .build()
        .unwrap();
    let speeds = linspace(0.0, 8000.0, 101);
    let diagram = Campbell::new(&rotor)
        .speeds(speeds.clone())
        .modes(2)
        .solve()
        .unwrap();
    let forward = diagram
        .branches
        .iter()
        .find(|b| b.whirl == Whirl::Forward)
        .unwrap();
    let backward = diagram
        .branches
        .iter()
        .find(|b| b.whirl == Whirl::Backward)
        .unwrap();
    for (i, w) in speeds.iter().enumerate().skip(1) {
        let root = (b * b * w * w + 4.0 * a * c).sqrt();
        assert_rel(
            forward.damped_frequency[i],
            (b * w + root) / (2.0 * a),
            2e-5,
        );
        assert_rel(
            backward.damped_frequency[i],
            (-b * w + root) / (2.0 * a),
            2e-5,
        );
        assert_eq!(forward.whirl_per_speed[i], Whirl::Forward);
    }
    let crit = |whirl| {
        diagram
            .critical_speeds
            .iter()
            .find(|c| c.whirl == whirl && c.order == 1.0)
            .unwrap()
            .speed
    };
    assert_rel(crit(Whirl::Backward), (c / (a + b)).sqrt(), 1e-4);
    assert_rel(crit(Whirl::Forward), (c / (a - b)).sqrt(), 1e-4);
    // Order 2 crosses earlier.
    let twice = Campbell::new(&rotor)
        .speeds(speeds)
        .modes(2)
        .orders(&[2.0])
        .solve()
        .unwrap();
    let c2 = twice
        .critical_speeds
        .iter()
        .find(|c| c.whirl == Whirl::Forward)
        .unwrap();
    assert_rel(2.0 * c2.speed, c2.frequency, 1e-12);
    assert!(c2.speed < crit(Whirl::Forward));
}

#[test]
fn branches_keep_their_identity_through_crossings() {
    // An overhung disk with a large polar inertia: its forward conical mode rises steeply and
    // crosses the backward branch of the next mode.
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.6, 0.04, &steel()).with_elements(8))
        .shaft(ShaftSegment::solid(0.05, 0.04, &steel()).with_elements(2))
        .disk(10, Disk::new(6.0, 0.02, 0.2))
        .support(0, LinearBearing::isotropic(2e7, 100.0).unwrap())
        .support(8, LinearBearing::isotropic(2e7, 100.0).unwrap())
        .build()
        .unwrap();
    let speeds = linspace(50.0, 5950.0, 60);
    let diagram = Campbell::new(&rotor)
        .speeds(speeds)
        .modes(4)
        .solve()
        .unwrap();
    let mut crossed = false;
    for (i, br) in diagram.branches.iter().enumerate() {
        for w in &br.whirl_per_speed {
            assert_eq!(*w, br.whirl, "branch {i} changes whirl");
        }
        for other in &diagram.branches[i + 1..] {
            let d: Vec<f64> = br
                .damped_frequency
                .iter()
                .zip(&other.damped_frequency)
                .map(|(x, y)| x - y)
                .collect();
            crossed |= d.windows(2).any(|w| w[0] * w[1] < 0.0);
        }
    }
    assert!(crossed, "the test needs two crossing branches");
}

#[test]
fn stability_threshold_separates_stable_from_unstable_speeds() {
    // Heavy disk with a large polar inertia on two Table 1 magnetic bearings: stable at rest;
    // spinning drives the backward tilt mode down into the band below 126 rad/s where the
    // loop's damping is negative.
    let stiff = Material::new("stiff", 10.0, 2e14, ShearProperty::PoissonRatio(0.3));
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.4, 0.1, &stiff).with_elements(4))
        .disk(2, Disk::new(150.0, 10.0, 20.0))
        .support(0, MagneticBearing::paper_table1(3.0).unwrap())
        .support(4, MagneticBearing::paper_table1(3.0).unwrap())
        .build()
        .unwrap();
    let speeds = linspace(0.0, 800.0, 17);
    let step = speeds[1] - speeds[0];
    let diagram = Campbell::new(&rotor)
        .speeds(speeds)
        .modes(4)
        .solve()
        .unwrap();
    assert!(diagram.stable[0]);
    let t = diagram.stability_threshold.expect("unstable somewhere");
    let at = |w: f64| {
        Modal::new(&rotor)
            .speed(w)
            .solve()
            .unwrap()
            .stability
            .stable
    };
    assert!(at(t - step) && !at(t + step), "threshold {t}");
}

#[test]
fn invalid_sweeps_are_errors() {
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.05, &steel()).with_elements(4))
        .pinned(0)
        .pinned(4)
        .build()
        .unwrap();
    assert!(Campbell::new(&rotor).solve().is_err());
    assert!(
        Campbell::new(&rotor)
            .speeds(vec![0.0, 0.0])
            .solve()
            .is_err()
    );
    assert!(
        Campbell::new(&rotor)
            .speeds(vec![0.0, f64::NAN])
            .solve()
            .is_err()
    );
    assert!(
        Campbell::new(&rotor)
            .speeds(vec![1.0])
            .modes(0)
            .solve()
            .is_err()
    );
    assert!(
        Campbell::new(&rotor)
            .speeds(vec![1.0])
            .orders(&[f64::INFINITY])
            .solve()
            .is_err()
    );
}

#[test]
fn degenerate_pairs_at_rest_split_into_continuous_branches() {
    // An isotropic rotor: at Ω = 0 every mode is a double pair with arbitrary shapes; the
    // branches must still continue to their own forward and backward modes, not jump.
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.8, 0.05, &steel()).with_elements(8))
        .disk(4, Disk::new(10.0, 0.05, 0.1))
        .support(0, LinearBearing::isotropic(1e7, 500.0).unwrap())
        .support(8, LinearBearing::isotropic(1e7, 500.0).unwrap())
        .build()
        .unwrap();
    let diagram = Campbell::new(&rotor)
        .speeds(linspace(0.0, 600.0, 7))
        .modes(4)
        .solve()
        .unwrap();
    for br in &diagram.branches {
        for w in br.damped_frequency.windows(2) {
            assert!(
                (w[1] - w[0]).abs() < 0.05 * w[0],
                "jump {} -> {}",
                w[0],
                w[1]
            );
        }
    }
    let whirls: Vec<Whirl> = diagram.branches.iter().map(|b| b.whirl).collect();
    assert_eq!(
        whirls.iter().filter(|&&w| w == Whirl::Forward).count(),
        2,
        "{whirls:?}"
    );
}
