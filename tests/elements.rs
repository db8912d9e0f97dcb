//! Element matrices against the printed equations, the classical Hermite beam and rigid-body
//! kinematics.

use crate::common::{assert_rel, steel};
use rotordyn::{BeamTheory, CircularSection, Disk, ElementEffects, Error, ShaftElement};

fn element(effects: impl Into<ElementEffects>) -> ShaftElement {
    // Short and thick, so that Φ is large and every Φ term matters.
    ShaftElement::new(0.03, CircularSection::solid(0.05), &steel(), effects).unwrap()
}

/// A printed 10×10 element matrix, rows and columns in the DOF order of Eq. 1.
type Printed = [[f64; 10]; 10];

/// Compares two 10×10 matrices entry by entry, relative to the largest entry.
#[track_caller]
fn assert_matrix_eq(a: &rotordyn::element::ElementMatrix, b: &Printed, tol: f64) {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..10 {
        for j in 0..10 {
            let d = (a[(i, j)] - b[i][j]).abs();
            assert!(
                d <= tol * scale,
                "entry ({i},{j}): {} vs {}",
                a[(i, j)],
                b[i][j]
            );
        }
    }
}

/// K_all as printed (Eq. 7) for shear factor `phi`.
fn printed_eq7(e: &ShaftElement, phi: f64) -> Printed {
    let l = e.length;
    let (ei, a, i) = (
        e.youngs_modulus * e.section.second_moment(),
        e.section.area(),
        e.section.second_moment(),
    );
    let s = ei / ((1.0 + phi) * l.powi(3));
    let (k1, k2, k3, k4, k5) = (
        12.0,
        (4.0 + phi) * l * l,
        a / i * (1.0 + phi) * l * l,
        6.0 * l,
        (2.0 - phi) * l * l,
    );
    #[rustfmt::skip]
    let printed = [
        [k1, 0., 0., 0., k4, -k1, 0., 0., 0., k4],
        [0., k1, 0., -k4, 0., 0., -k1, 0., -k4, 0.],
        [0., 0., k3, 0., 0., 0., 0., -k3, 0., 0.],
        [0., -k4, 0., k2, 0., 0., k4, 0., k5, 0.],
        [k4, 0., 0., 0., k2, -k4, 0., 0., 0., k5],
        [-k1, 0., 0., 0., -k4, k1, 0., 0., 0., -k4],
        [0., -k1, 0., k4, 0., 0., k1, 0., k4, 0.],
        [0., 0., -k3, 0., 0., 0., 0., k3, 0., 0.],
        [0., -k4, 0., k5, 0., 0., k4, 0., k2, 0.],
        [k4, 0., 0., 0., k5, -k4, 0., 0., 0., k2],
    ].map(|r| r.map(|v| s * v));
    printed
}

#[test]
fn stiffness_matches_printed_eq7() {
    let e = element(BeamTheory::Timoshenko);
    let phi = e.shear_factor();
    assert!(
        phi > 0.5,
        "the test element must have a large shear factor, Φ = {phi}"
    );
    assert_matrix_eq(&e.stiffness_matrix(), &printed_eq7(&e, phi), 1e-14);
}

/// M_R as printed (Eq. 4) for shear factor `p`.
fn printed_eq4(e: &ShaftElement, p: f64) -> Printed {
    let l = e.length;
    let (a, rho) = (e.section.area(), e.density);
    let r1 = 13. / 35. + 7. / 10. * p + p * p / 3.;
    let r2 = (1. / 105. + p / 60. + p * p / 120.) * l * l;
    let r3 = (1. + p).powi(2) / 3.;
    let r4 = (11. / 210. + 11. / 120. * p + p * p / 24.) * l;
    let r5 = 9. / 70. + 3. / 10. * p + p * p / 6.;
    let r6 = (13. / 420. + 3. / 40. * p + p * p / 24.) * l;
    let r7 = -(1. / 140. + p / 60. + p * p / 120.) * l * l;
    let r8 = (1. + p).powi(2) / 6.;
    #[rustfmt::skip]
    let mr = [
        [r1, 0., 0., 0., r4, r5, 0., 0., 0., -r6],
        [0., r1, 0., -r4, 0., 0., r5, 0., r6, 0.],
        [0., 0., r3, 0., 0., 0., 0., r8, 0., 0.],
        [0., -r4, 0., r2, 0., 0., -r6, 0., r7, 0.],
        [r4, 0., 0., 0., r2, r6, 0., 0., 0., r7],
        [r5, 0., 0., 0., r6, r1, 0., 0., 0., -r4],
        [0., r5, 0., -r6, 0., 0., r1, 0., r4, 0.],
        [0., 0., r8, 0., 0., 0., 0., r3, 0., 0.],
        [0., r6, 0., r7, 0., 0., r4, 0., r2, 0.],
        [-r6, 0., 0., 0., r7, -r4, 0., 0., 0., r2],
    ].map(|r| r.map(|v| rho * a * l / (1. + p).powi(2) * v));
    mr
}

/// M_T as printed (Eq. 5) for shear factor `p`.
fn printed_eq5(e: &ShaftElement, p: f64) -> Printed {
    let l = e.length;
    let (i, rho) = (e.section.second_moment(), e.density);
    let t1 = 6. / 5.;
    let t2 = (2. / 15. + p / 6. + p * p / 3.) * l * l;
    let t3 = -(1. / 30. + p / 6. - p * p / 6.) * l * l;
    let t4 = (1. / 10. - p / 2.) * l;
    #[rustfmt::skip]
    let mt = [
        [t1, 0., 0., 0., t4, -t1, 0., 0., 0., t4],
        [0., t1, 0., -t4, 0., 0., -t1, 0., -t4, 0.],
        [0.; 10],
        [0., -t4, 0., t2, 0., 0., t4, 0., t3, 0.],
        [t4, 0., 0., 0., t2, -t4, 0., 0., 0., t3],
        [-t1, 0., 0., 0., -t4, t1, 0., 0., 0., -t4],
        [0., -t1, 0., t4, 0., 0., t1, 0., t4, 0.],
        [0.; 10],
        [0., -t4, 0., t3, 0., 0., t4, 0., t2, 0.],
        [t4, 0., 0., 0., t3, -t4, 0., 0., 0., t2],
    ].map(|r| r.map(|v| rho * i / (l * (1. + p).powi(2)) * v));
    mt
}

#[test]
fn masses_match_printed_eqs_4_and_5() {
    let e = element(BeamTheory::Timoshenko);
    let p = e.shear_factor();
    assert_matrix_eq(&e.translational_mass_matrix(), &printed_eq4(&e, p), 1e-14);
    assert_matrix_eq(&e.rotary_mass_matrix(), &printed_eq5(&e, p), 1e-14);
}

/// G_all as printed (Eq. 6) for shear factor `p`.
fn printed_eq6(e: &ShaftElement, p: f64) -> Printed {
    let l = e.length;
    let (g1, g2, g3, g4) = (
        36.0,
        (3. - 15. * p) * l,
        (1. + 5. * p - 5. * p * p) * l * l,
        (4. + 5. * p + 10. * p * p) * l * l,
    );
    #[rustfmt::skip]
    let printed = [
        [0., -g1, 0., g2, 0., 0., g1, 0., g2, 0.],
        [g1, 0., 0., 0., g2, -g1, 0., 0., 0., g2],
        [0.; 10],
        [-g2, 0., 0., 0., -g4, g2, 0., 0., 0., g3],
        [0., -g2, 0., g4, 0., 0., g2, 0., -g3, 0.],
        [0., g1, 0., -g2, 0., 0., -g1, 0., -g2, 0.],
        [-g1, 0., 0., 0., -g2, g1, 0., 0., 0., -g2],
        [0.; 10],
        [-g2, 0., 0., 0., g3, g2, 0., 0., 0., -g4],
        [0., -g2, 0., -g3, 0., 0., g2, 0., g4, 0.],
    ].map(|r| r.map(|v| e.density * e.section.second_moment() / (15. * l * (1. + p).powi(2)) * v));
    printed
}

#[test]
fn gyroscopic_matches_printed_eq6() {
    let e = element(BeamTheory::Timoshenko);
    assert_matrix_eq(
        &e.gyroscopic_matrix(),
        &printed_eq6(&e, e.shear_factor()),
        1e-14,
    );
}

/// Φ = 12 EI/(κ G A L²) of Eq. 2 (errata E1) for the test element's geometry and [`steel`].
fn eq2_shear_factor(e: &ShaftElement, kappa: f64) -> f64 {
    let s = steel();
    12.0 * s.youngs_modulus * e.section.second_moment()
        / (kappa * s.shear_modulus() * e.section.area() * e.length.powi(2))
}

/// Cowper's κ of a solid circle, 6 (1 + ν)/(7 + 6ν), for [`steel`] (ν = E/(2G) − 1).
fn cowper_solid() -> f64 {
    let s = steel();
    let nu = s.youngs_modulus / (2.0 * s.shear_modulus()) - 1.0;
    6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
}

#[test]
fn each_switch_removes_exactly_its_matrix() {
    let zero = [[0.0; 10]; 10];
    let add = |a: Printed, b: Printed| -> Printed {
        std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
    };
    for bits in 0..8u8 {
        let effects = ElementEffects {
            shear_deformation: bits & 1 != 0,
            rotary_inertia: bits & 2 != 0,
            gyroscopic: bits & 4 != 0,
        };
        let e = element(effects);
        let phi = if effects.shear_deformation {
            eq2_shear_factor(&e, cowper_solid())
        } else {
            0.0
        };
        assert_rel(e.shear_factor() + 1e-300, phi + 1e-300, 1e-14);
        let rotary = if effects.rotary_inertia {
            printed_eq5(&e, phi)
        } else {
            zero
        };
        // G keeps the rotary-inertia plane matrix (and Φ) when M_T is off.
        let gyroscopic = if effects.gyroscopic {
            printed_eq6(&e, phi)
        } else {
            zero
        };
        assert_matrix_eq(&e.stiffness_matrix(), &printed_eq7(&e, phi), 1e-14);
        assert_matrix_eq(&e.mass_matrix(), &add(printed_eq4(&e, phi), rotary), 1e-14);
        assert_matrix_eq(&e.gyroscopic_matrix(), &gyroscopic, 1e-14);
    }
}

#[test]
fn presets_are_their_switches() {
    let presets = [
        (BeamTheory::Timoshenko, (true, true, true)),
        (BeamTheory::Rayleigh, (false, true, true)),
        (BeamTheory::EulerBernoulli, (false, false, false)),
    ];
    for (theory, (shear_deformation, rotary_inertia, gyroscopic)) in presets {
        let switches = ElementEffects {
            shear_deformation,
            rotary_inertia,
            gyroscopic,
        };
        assert_eq!(ElementEffects::from(theory), switches);
        assert_eq!(element(theory).effects, switches);
    }
    assert_eq!(ElementEffects::default(), BeamTheory::Timoshenko.into());
}

#[test]
fn shear_coefficient_override_enters_phi_only() {
    let cowper = element(BeamTheory::Timoshenko);
    assert_rel(cowper.shear_coefficient, cowper_solid(), 1e-15);
    let e = cowper.with_shear_coefficient(0.5).unwrap();
    let phi = eq2_shear_factor(&e, 0.5);
    assert_rel(e.shear_factor(), phi, 1e-14);
    assert!(phi > 1.7 * cowper.shear_factor());
    assert_matrix_eq(&e.stiffness_matrix(), &printed_eq7(&e, phi), 1e-14);
    assert_matrix_eq(&e.gyroscopic_matrix(), &printed_eq6(&e, phi), 1e-14);
    // Without shear deformation κ does not matter.
    let rayleigh = element(BeamTheory::Rayleigh);
    assert_eq!(
        rayleigh
            .with_shear_coefficient(0.5)
            .unwrap()
            .stiffness_matrix(),
        rayleigh.stiffness_matrix()
    );
    for bad in [0.0, -0.5, f64::NAN, f64::INFINITY] {
        match cowper.with_shear_coefficient(bad) {
            Err(Error::InvalidParameter { field, .. }) => {
                assert_eq!(field, "shaft element: shear_coefficient")
            }
            other => panic!("κ = {bad}: {other:?}"),
        }
    }
}

#[test]
fn euler_bernoulli_limit_is_the_hermite_beam() {
    let e = element(BeamTheory::EulerBernoulli);
    let l = e.length;
    let ei = e.youngs_modulus * e.section.second_moment();
    let rho_a = e.density * e.section.area();
    // Classical Hermite matrices of the x–z plane, DOFs (x_a, θy_a, x_b, θy_b).
    let k = [
        [12., 6. * l, -12., 6. * l],
        [6. * l, 4. * l * l, -6. * l, 2. * l * l],
        [-12., -6. * l, 12., -6. * l],
        [6. * l, 2. * l * l, -6. * l, 4. * l * l],
    ];
    let m = [
        [156., 22. * l, 54., -13. * l],
        [22. * l, 4. * l * l, 13. * l, -3. * l * l],
        [54., 13. * l, 156., -22. * l],
        [-13. * l, -3. * l * l, -22. * l, 4. * l * l],
    ];
    let xz = [0, 4, 5, 9];
    let (ke, me) = (e.stiffness_matrix(), e.mass_matrix());
    for i in 0..4 {
        for j in 0..4 {
            assert_rel(
                ke[(xz[i], xz[j])] + 1e-300,
                ei / l.powi(3) * k[i][j] + 1e-300,
                1e-13,
            );
            assert_rel(
                me[(xz[i], xz[j])] + 1e-300,
                rho_a * l / 420. * m[i][j] + 1e-300,
                1e-13,
            );
        }
    }
    assert_eq!(e.gyroscopic_matrix().abs().max(), 0.0);
    assert_eq!(e.rotary_mass_matrix().abs().max(), 0.0);
}

#[test]
fn cowper_shear_coefficients() {
    // Solid circle, ν = 0.3: 6(1.3)/(8.8).
    assert_rel(
        CircularSection::solid(0.1).shear_coefficient(0.3),
        7.8 / 8.8,
        1e-15,
    );
    // Thin-walled tube limit: 2(1 + ν)/(4 + 3ν) (Cowper 1966).
    let tube = CircularSection::hollow(0.1, 0.1 * (1.0 - 1e-7));
    assert_rel(tube.shear_coefficient(0.3), 2.6 / 4.9, 1e-6);
    // The printed μ of Eq. 2 is the reciprocal (errata E1).
    let mu = (7.0 + 6.0 * 0.3) / (6.0 * 1.3);
    assert_rel(
        CircularSection::solid(0.1).shear_coefficient(0.3),
        1.0 / mu,
        1e-15,
    );
}

/// Rigid-body vectors of one element of length l: x, y, z translations, tilt about x (θx = 1,
/// y = −z) and about y (θy = 1, x = z).
fn rigid_modes(l: f64) -> [rotordyn::element::ElementVector; 5] {
    let mut v = [rotordyn::element::ElementVector::zeros(); 5];
    for d in 0..3 {
        v[d][d] = 1.0;
        v[d][d + 5] = 1.0;
    }
    v[3][3] = 1.0;
    v[3][8] = 1.0;
    v[3][6] = -l;
    v[4][4] = 1.0;
    v[4][9] = 1.0;
    v[4][5] = l;
    v
}

#[test]
fn rigid_body_kinetic_energy_is_exact() {
    for theory in [BeamTheory::Timoshenko, BeamTheory::Rayleigh] {
        let e = element(theory);
        let (l, m) = (e.length, e.mass_matrix());
        let r = rigid_modes(l);
        let mass = e.density * e.section.area() * l;
        for v in r.iter().take(3) {
            assert_rel((v.transpose() * m * v)[0], mass, 1e-13);
        }
        // Tilt about the left node: ρA ∫ z² dz + ρ I ∫ θ² dz.
        let inertia = e.density * e.section.area() * l.powi(3) / 3.0
            + e.density * e.section.second_moment() * l;
        assert_rel((r[3].transpose() * m * r[3])[0], inertia, 1e-13);
        assert_rel((r[4].transpose() * m * r[4])[0], inertia, 1e-13);
        // Gyroscopic coupling of the two tilts: −ρ J L, the sign of the disk's −J_p (E3).
        let g = e.gyroscopic_matrix();
        let polar = e.density * e.section.polar_moment() * l;
        assert_rel((r[3].transpose() * g * r[4])[0], -polar, 1e-13);
        let disk = Disk::new(1.0, 0.5, polar);
        assert_eq!(disk.gyroscopic_matrix()[(3, 4)], -polar);
    }
}

#[test]
fn self_weight_vector_is_corrected_eq8() {
    let e = element(BeamTheory::Timoshenko);
    let (l, g) = (e.length, 9.81);
    let q = e.density * e.section.area() * g * l;
    let f = e.self_weight_vector([0.0, -g, 0.0]);
    let expected = [
        0.0,
        -0.5,
        0.0,
        l / 12.0,
        0.0,
        0.0,
        -0.5,
        0.0,
        -l / 12.0,
        0.0,
    ];
    for i in 0..10 {
        assert!((f[i] - q * expected[i]).abs() <= 1e-15 * q, "entry {i}");
    }
}

#[test]
fn disk_from_geometry_matches_closed_form() {
    let d = Disk::from_geometry(7800.0, 0.3, 0.05, 0.02);
    let m = 7800.0 * std::f64::consts::PI * (0.09 - 0.0025) / 4.0 * 0.02;
    assert_rel(d.mass, m, 1e-14);
    assert_rel(d.polar_inertia, m * (0.09 + 0.0025) / 8.0, 1e-14);
    assert_rel(
        d.diametral_inertia,
        d.polar_inertia / 2.0 + m * 0.0004 / 12.0,
        1e-14,
    );
}
