//! Element switches per segment (shear deformation, rotary inertia, gyroscopic matrix) and the
//! shear coefficient override, against closed forms of the pinned–pinned beam and a hand
//! assembly of the element matrices.

use crate::common::{assert_rel, steel};
use rotordyn::*;
use std::f64::consts::PI;

/// Distinct values of a list, sorted (degenerate x/y pairs of isotropic rotors merged).
fn distinct(mut v: Vec<f64>, tol: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= tol * b.abs());
    v
}

/// A pinned–pinned shaft of one segment.
fn pinned(segment: ShaftSegment) -> Rotor {
    let n = segment.elements;
    RotorBuilder::new()
        .shaft(segment)
        .pinned(0)
        .pinned(n)
        .build()
        .unwrap()
}

/// The lowest distinct undamped natural frequencies \[rad/s\].
fn undamped_frequencies(rotor: &Rotor) -> Vec<f64> {
    let modes = UndampedModal::new(rotor).solve().unwrap();
    distinct(modes.iter().map(|m| m.natural_frequency).collect(), 1e-9)
}

/// Poisson's ratio of [`steel`], which gives E and G.
fn steel_poisson_ratio() -> f64 {
    let s = steel();
    s.youngs_modulus / (2.0 * s.shear_modulus()) - 1.0
}

/// Lower root ω of the Timoshenko (1921) frequency equation of mode `n` of a pinned–pinned
/// beam of length `l`, section `sec` of [`steel`] and shear coefficient `kappa`
/// (e.g. Han, Benaroya & Wei 1999), k = nπ/l:
/// `EI k⁴ − ρA ω² − ρI k² ω² (1 + E/(κG)) + (ρ² I/(κG)) ω⁴ = 0`.
fn timoshenko_1921(l: f64, sec: CircularSection, kappa: f64, n: f64) -> f64 {
    let s = steel();
    let (a, i) = (sec.area(), sec.second_moment());
    let (e, g, rho) = (s.youngs_modulus, s.shear_modulus(), s.density);
    let k = n * PI / l;
    // q2 ω⁴ − q1 ω² + q0 = 0; the lower root in the cancellation-free form 2 q0 / (q1 + √…).
    let q2 = rho * rho * i / (kappa * g);
    let q1 = rho * a + rho * i * k * k * (1.0 + e / (kappa * g));
    let q0 = e * i * k.powi(4);
    (2.0 * q0 / (q1 + (q1 * q1 - 4.0 * q2 * q0).sqrt())).sqrt()
}

#[test]
fn shear_coefficient_override_converges_to_timoshenko_1921() {
    // L/D = 2: shear dominates. κ = 0.5 is far from Cowper's 0.886.
    let (l, d, kappa) = (0.2, 0.1, 0.5);
    let sec = CircularSection::solid(d);
    let exact = [1.0, 2.0].map(|n| timoshenko_1921(l, sec, kappa, n));
    let segment = |n: usize| ShaftSegment::solid(l, d, &steel()).with_elements(n);
    // Measured relative errors (modes 1, 2): 10 elements 1.7e-3, 1.2e-2; 20: 4.19e-4,
    // 2.92e-3; 40: 1.05e-4, 7.29e-4.
    let mut previous: [Vec<f64>; 2] = [vec![], vec![]];
    for n in [10, 20, 40] {
        let f = undamped_frequencies(&pinned(segment(n).with_shear_coefficient(kappa)));
        for m in 0..2 {
            let error = f[m] / exact[m] - 1.0;
            // From above, at second order in the element length: ÷4 per halving.
            assert!(error > 0.0, "mode {m}: {error:e}");
            if let Some(last) = previous[m].last() {
                assert!(
                    (last / error - 4.0).abs() < 0.1,
                    "mode {m}: {last:e} → {error:e}"
                );
            }
            previous[m].push(error);
        }
    }
    assert!(
        previous[0][2] < 1.1e-4 && previous[1][2] < 7.5e-4,
        "{previous:?}"
    );
    // The h² extrapolation of 20 and 40 elements is the closed form (measured 3e-8, 4e-7).
    for (m, e) in previous.iter().enumerate() {
        let extrapolated = (4.0 * e[2] - e[1]) / 3.0;
        assert!(extrapolated.abs() < 1e-6, "mode {m}: {extrapolated:e}");
    }

    // κ matters: Cowper's κ gives its own, higher, frequency equation root.
    let nu = steel_poisson_ratio();
    let cowper = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let default = undamped_frequencies(&pinned(segment(20)));
    assert!(default[0] > 1.05 * exact[0]);
    let error = default[0] / timoshenko_1921(l, sec, cowper, 1.0) - 1.0;
    // Measured 2.84e-4, below the 4.19e-4 of κ = 0.5 at 20 elements (a smaller Φ).
    assert!(error > 0.0 && error < 4.2e-4, "{error:e}");
    // Giving Cowper's value explicitly reproduces the default.
    let explicit = undamped_frequencies(&pinned(segment(20).with_shear_coefficient(cowper)));
    for m in 0..2 {
        assert_rel(explicit[m], default[m], 1e-12);
    }
}

/// Forward and backward first-mode frequencies of a spinning pinned–pinned shaft of [`steel`]
/// at spin `speed` Ω, the roots ω > 0 of
///
/// * Rayleigh (rotary inertia and G): `EI k⁴ − ρA ω² − ρI k² ω² ± 2ρI k² Ω ω = 0`,
/// * Euler–Bernoulli with G: `EI k⁴ − ρA ω² ± 2ρI k² Ω ω = 0`,
/// * Euler–Bernoulli: `EI k⁴ − ρA ω² = 0`,
///
/// k = π/l, J = 2I. The forward root has the plus sign: the gyroscopic moment stiffens the
/// whirl that turns with the spin (errata E3).
fn spinning_closed_form(
    l: f64,
    sec: CircularSection,
    effects: ElementEffects,
    speed: f64,
) -> (f64, f64) {
    let s = steel();
    let on = |switch: bool| if switch { 1.0 } else { 0.0 };
    let k = PI / l;
    let (ra, ri) = (s.density * sec.area(), s.density * sec.second_moment());
    // a ω² ∓ b Ω ω − c = 0.
    let a = ra + on(effects.rotary_inertia) * ri * k * k;
    let b = on(effects.gyroscopic) * 2.0 * ri * k * k;
    let c = s.youngs_modulus * sec.second_moment() * k.powi(4);
    let root = (b * b * speed * speed + 4.0 * a * c).sqrt();
    (
        (b * speed + root) / (2.0 * a),
        (-b * speed + root) / (2.0 * a),
    )
}

#[test]
fn spinning_shaft_whirls_as_its_closed_form_for_each_switch() {
    let (l, d_out, d_in, n) = (0.5, 0.1, 0.06, 24);
    let sec = CircularSection::hollow(d_out, d_in);
    let eb = BeamTheory::EulerBernoulli.effects();
    let eb_g = ElementEffects {
        gyroscopic: true,
        ..eb
    };
    for effects in [BeamTheory::Rayleigh.effects(), eb_g, eb] {
        // Segment switches over the builder's default (Timoshenko).
        let rotor = pinned(
            ShaftSegment::hollow(l, d_out, d_in, &steel())
                .with_elements(n)
                .with_effects(effects),
        );
        let mut last = spinning_closed_form(l, sec, effects, 0.0);
        let mut standstill = None;
        for speed in [0.0, 3000.0, 10000.0] {
            let sol = Modal::new(&rotor).speed(speed).modes(4).solve().unwrap();
            let (forward, backward) = spinning_closed_form(l, sec, effects, speed);
            // Measured at 24 elements, every case and speed: 1.9e-7 to 2.2e-7.
            let tolerance = 5e-7;
            if !effects.gyroscopic {
                // No G: a degenerate pair at the standstill frequency, whatever the speed.
                let (f0, f1) = (sol.modes[0].damped_frequency, sol.modes[1].damped_frequency);
                assert_rel(f0, forward, tolerance);
                assert_rel(f1, f0, 1e-9);
                assert_rel(f0, *standstill.get_or_insert(f0), 1e-12);
                continue;
            }
            let lowest = |whirl: Whirl| {
                sol.modes
                    .iter()
                    .filter(|m| speed == 0.0 || m.whirl == whirl)
                    .map(|m| m.damped_frequency)
                    .fold(f64::INFINITY, f64::min)
            };
            let (fw, bw) = (lowest(Whirl::Forward), lowest(Whirl::Backward));
            assert_rel(fw, forward, tolerance);
            assert_rel(bw, backward, tolerance);
            // Forward whirl rises with speed, backward falls (errata E3).
            if speed > 0.0 {
                assert!(fw > last.0 && bw < last.1, "{effects:?} at {speed}");
            }
            last = (fw, bw);
        }
    }
}

/// The global matrix of order `n` with the element matrices `blocks[e]` added at DOFs
/// 5e..5e+10 (element e joins nodes e and e + 1).
fn hand_assembled(n: usize, blocks: &[element::ElementMatrix]) -> nalgebra::DMatrix<f64> {
    let mut a = nalgebra::DMatrix::zeros(n, n);
    for (e, b) in blocks.iter().enumerate() {
        let mut view = a.view_mut((5 * e, 5 * e), (10, 10));
        view += b;
    }
    a
}

fn dense(m: &GlobalMatrix) -> nalgebra::DMatrix<f64> {
    let m = m.to_dense();
    nalgebra::DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

#[test]
fn segments_with_different_switches_assemble_their_own_elements() {
    let s = steel();
    let eb_g = ElementEffects {
        gyroscopic: true,
        ..BeamTheory::EulerBernoulli.effects()
    };
    let no_gyroscopic = ElementEffects {
        gyroscopic: false,
        ..ElementEffects::default()
    };
    let no_rotary = ElementEffects {
        rotary_inertia: false,
        ..ElementEffects::default()
    };
    // (segment, its elements' effects and κ)
    let segments = [
        (
            ShaftSegment::solid(0.3, 0.05, &s)
                .with_elements(3)
                .with_shear_coefficient(0.6),
            no_rotary,
            Some(0.6),
        ),
        (
            ShaftSegment::hollow(0.2, 0.06, 0.02, &s)
                .with_elements(2)
                .with_effects(no_gyroscopic),
            no_gyroscopic,
            None,
        ),
        (
            ShaftSegment::solid(0.1, 0.03, &s).with_effects(eb_g),
            eb_g,
            None,
        ),
    ];
    // The builder's default applies to the first segment only.
    let rotor = segments
        .iter()
        .fold(
            RotorBuilder::new().beam_theory(no_rotary),
            |b, (seg, ..)| b.shaft(seg.clone()),
        )
        .build()
        .unwrap();
    let mut elements = Vec::new();
    for (seg, effects, kappa) in &segments {
        for _ in 0..seg.elements {
            let el = ShaftElement::new(seg.length / seg.elements as f64, seg.section, &s, *effects)
                .unwrap();
            elements.push(match kappa {
                Some(k) => el.with_shear_coefficient(*k).unwrap(),
                None => el,
            });
        }
    }
    let n = rotor.n_dofs();
    let expected = |f: fn(&ShaftElement) -> element::ElementMatrix| {
        hand_assembled(n, &elements.iter().map(f).collect::<Vec<_>>())
    };
    let close =
        |a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>| (a - b).amax() <= 1e-14 * a.amax();
    let m = dense(&rotor.mass_matrix().unwrap());
    let k = dense(&rotor.stiffness_matrix().unwrap());
    let g = dense(&rotor.gyroscopic_matrix().unwrap());
    assert!(close(&m, &expected(ShaftElement::mass_matrix)));
    assert!(close(&k, &expected(ShaftElement::stiffness_matrix)));
    assert!(close(&g, &expected(ShaftElement::gyroscopic_matrix)));

    // Independently: the segment without G (elements 3, 4) adds nothing to G, so the rows of
    // node 4, inside it, are zero, and those of its end nodes 3 and 5 are not.
    assert_eq!(g.rows(20, 5).amax(), 0.0);
    assert!(g.rows(15, 5).amax() > 0.0 && g.rows(25, 5).amax() > 0.0);
    // Φ of Eq. 2 with κ = 0.6 in segment 0, none in segment 2 (Euler–Bernoulli + G).
    let (sec, l) = (CircularSection::solid(0.05), 0.1);
    let phi = 12.0 * s.youngs_modulus * sec.second_moment()
        / (0.6 * s.shear_modulus() * sec.area() * l * l);
    assert_rel(rotor.elements()[0].shear_factor(), phi, 1e-14);
    assert_eq!(rotor.elements()[5].shear_factor(), 0.0);

    // Temperatures rebuild the elements with the segment's switches and κ.
    let t = vec![20.0; rotor.elements().len()];
    let hot = rotor.at_element_temperatures(&t).unwrap();
    assert_eq!(hot.elements(), rotor.elements());
}
