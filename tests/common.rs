//! Shared helpers of the test suite.

use rotordyn::{Material, ShearProperty};

/// Relative difference |a − b| / max(|a|, |b|, floor).
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

/// Asserts `|a − b| <= tol · max(|a|, |b|)`.
#[track_caller]
pub fn assert_rel(a: f64, b: f64, tol: f64) {
    let r = rel(a, b, f64::MIN_POSITIVE);
    assert!(r <= tol, "{a} vs {b}: relative difference {r:e} > {tol:e}");
}

/// Steel with E = 211 GPa, G = 81.2 GPa, ρ = 7810 kg/m³.
pub fn steel() -> Material {
    Material::new("steel", 7810.0, 211e9, ShearProperty::ShearModulus(81.2e9))
}
