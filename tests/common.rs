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

/// Coefficients (a, b, c) of the first-mode frequency equation of a pinned–pinned spinning
/// Rayleigh shaft of length `l` and diameter `d` of [`steel`]:
/// (ρA + ρIk²) ω² ∓ 2ρIk² Ω ω − EIk⁴ = a ω² ∓ b Ω ω − c = 0, k = π/l.
pub fn rayleigh_shaft_coefficients(l: f64, d: f64) -> (f64, f64, f64) {
    let s = steel();
    let sec = rotordyn::CircularSection::solid(d);
    let (ra, ri, ei) = (
        s.density * sec.area(),
        s.density * sec.second_moment(),
        s.youngs_modulus * sec.second_moment(),
    );
    let k = std::f64::consts::PI / l;
    (ra + ri * k * k, 2.0 * ri * k * k, ei * k.powi(4))
}

/// A nearly rigid, light shaft 0.4 m long (E = 2e14 Pa, ρ = 10 kg/m³, 0.1 m diameter, 4
/// elements) with `disk` at its centre (node 2) and `support()` at both ends (nodes 0 and 4).
pub fn rigid_rotor<S: rotordyn::Support + 'static>(
    disk: rotordyn::Disk,
    support: impl Fn() -> S,
) -> rotordyn::Rotor {
    use rotordyn::{Material, RotorBuilder, ShaftSegment, ShearProperty};
    let stiff = Material::new("stiff", 10.0, 2e14, ShearProperty::PoissonRatio(0.3));
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.4, 0.1, &stiff).with_elements(4))
        .disk(2, disk)
        .support(0, support())
        .support(4, support())
        .build()
        .unwrap()
}

/// A square sparse matrix of order `n` from `(row, column, value)` entries.
pub fn sparse(n: usize, entries: &[(usize, usize, f64)]) -> rotordyn::GlobalMatrix {
    let t: Vec<_> = entries
        .iter()
        .map(|&(i, j, v)| faer::sparse::Triplet::new(i, j, v))
        .collect();
    faer::sparse::SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}
