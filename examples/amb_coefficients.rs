//! The content of the paper's Fig. 8: equivalent AMB stiffness and damping (Eq. 11) against
//! the motion frequency, Table 1 parameters (μ0 = 1.3e-6 as printed) with the errata E7
//! defaults b = Ts = 1e-4 s, a = 0.25, for bias currents 2.0, 2.5, 3.0 and 3.5 A.
//!
//! ```text
//! cargo run --example amb_coefficients > amb_coefficients.csv
//! ```
//!
//! Writes CSV to stdout (nothing else); a short summary goes to stderr.

use rotordyn::support::magnetic::{Axis, MagneticBearing};
use std::io::{self, BufWriter, Write};

const BIAS_CURRENTS: [f64; 4] = [2.0, 2.5, 3.0, 3.5];
const OMEGA_MIN: f64 = 1.0;
const OMEGA_MAX: f64 = 20_000.0;
const POINTS: usize = 400;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    match write_csv(&mut BufWriter::new(io::stdout().lock())) {
        // `| head` closes the pipe early: not an error.
        Err(e)
            if e.downcast_ref::<io::Error>().map(io::Error::kind)
                == Some(io::ErrorKind::BrokenPipe) =>
        {
            Ok(())
        }
        other => other,
    }
}

fn write_csv(out: &mut impl Write) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(
        out,
        "omega_rad_s,bias_current_a,k_x_n_per_m,k_i_n_per_a,k_amb_n_per_m,c_amb_ns_per_m"
    )?;
    for ib in BIAS_CURRENTS {
        let amb = MagneticBearing::paper_table1(ib)?;
        let (k_x, k_i) = (amb.displacement_stiffness(), amb.current_stiffness());
        let mut previous: Option<(f64, f64)> = None;
        for n in 0..POINTS {
            let omega = OMEGA_MIN * (OMEGA_MAX / OMEGA_MIN).powf(n as f64 / (POINTS - 1) as f64);
            let c = amb.equivalent_coefficients(Axis::X, omega)?;
            writeln!(
                out,
                "{omega},{ib},{k_x},{k_i},{},{}",
                c.stiffness, c.damping
            )?;
            if let Some((w0, c0)) = previous
                && (c0 < 0.0) != (c.damping < 0.0)
            {
                let root = damping_zero(&amb, w0, omega)?;
                let to = if c.damping > 0.0 {
                    "positive"
                } else {
                    "negative"
                };
                eprintln!("Ib = {ib} A: C_amb turns {to} at ω = {root:.3} rad/s");
            }
            previous = Some((omega, c.damping));
        }
    }
    out.flush()?;
    eprintln!(
        "wrote {} rows ({} bias currents × {POINTS} log-spaced ω in [{OMEGA_MIN}, {OMEGA_MAX}] rad/s)",
        BIAS_CURRENTS.len() * POINTS,
        BIAS_CURRENTS.len()
    );
    Ok(())
}

/// The frequency in [lo, hi] where C_amb changes sign, by bisection.
fn damping_zero(amb: &MagneticBearing, mut lo: f64, mut hi: f64) -> rotordyn::Result<f64> {
    let c = |w: f64| amb.equivalent_coefficients(Axis::X, w).map(|c| c.damping);
    let negative_at_lo = c(lo)? < 0.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if (c(mid)? < 0.0) == negative_at_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}
