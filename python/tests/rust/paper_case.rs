//! The Rust side of `python/tests/test_paper.py`: one case of the paper study through
//! `rotordyn::paper::study::run_case`, printed as `key value…` lines (floats in Rust's
//! shortest round-trip form), for the test to compare with `rotordyn.paper.run_case`.
//!
//! ```text
//! cargo run -p rotordyn-python --example paper_case -- VARIANT IB SPEED AMBIENT REVOLUTIONS DISCARD STEPS XI
//! ```

use rotordyn::paper::study::{Case, StudySettings, Variant, run_case};
use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [variant, ib, speed, ambient, revolutions, discard, steps, xi] = &args[..] else {
        return Err(
            "usage: paper_case VARIANT IB SPEED AMBIENT REVOLUTIONS DISCARD STEPS XI".into(),
        );
    };
    let variant = Variant::ALL
        .into_iter()
        .find(|v| v.name() == variant)
        .ok_or("unknown variant")?;
    let case = Case {
        variant,
        bias_current: ib.parse()?,
        speed: speed.parse()?,
        ambient: ambient.parse()?,
    };
    let settings = StudySettings {
        revolutions: revolutions.parse()?,
        discard: discard.parse()?,
        steps_per_revolution: steps.parse()?,
        damping_ratio: xi.parse()?,
    };
    let result = run_case(&case, &settings)?;
    let s = &result.summary;
    let line = |key: &str, values: &[f64]| {
        let values: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
        println!("{key} {}", values.join(" "));
    };
    line("peak_to_peak", &s.peak_to_peak);
    line("orbit_centre", &s.orbit_centre);
    line("dominant_frequency", &s.dominant_frequency);
    line("amplitude_1x", &s.amplitude_1x);
    line("ratio_1x", &s.ratio_1x);
    line("harmonic_amplitude", &s.harmonic_amplitude);
    line("static_displacement", &s.static_displacement);
    line("exact_max_real_part", &[s.exact_max_real_part]);
    let eigenvalue = s.least_damped.eigenvalue;
    line("least_damped.eigenvalue", &[eigenvalue.re, eigenvalue.im]);
    line(
        "least_damped.damping_ratio",
        &[s.least_damped.damping_ratio],
    );
    line("sensitivity_peak", &[s.sensitivity_peak]);
    line(
        "sensitivity_peak_frequency",
        &[s.sensitivity_peak_frequency],
    );
    line("max_rotor_temperature", &[s.max_rotor_temperature]);
    line("mean_rotor_temperature", &[s.mean_rotor_temperature]);
    line("disk_thermal_moment", &[s.disk_thermal_moment]);
    if let Some(v) = s.frozen_peak_to_peak {
        line("frozen_peak_to_peak", &v);
    }
    line("history.times", &result.history.times);
    line("history.x", &result.history.x[0]);
    line("history.y", &result.history.y[0]);
    println!("least_damped.class {}", s.least_damped.class.name());
    println!(
        "sensitivity_zone {}",
        s.sensitivity_zone.map_or("None", |z| z.name())
    );
    Ok(())
}
