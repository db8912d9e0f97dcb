//! Invariants of element and global matrices over random valid geometry and material.

use proptest::prelude::*;
use rotordyn::element::{ElementMatrix, ElementVector};
use rotordyn::*;

/// Any combination of the three switches (the presets among them).
fn effects() -> impl Strategy<Value = ElementEffects> {
    any::<(bool, bool, bool)>().prop_map(|(shear_deformation, rotary_inertia, gyroscopic)| {
        ElementEffects {
            shear_deformation,
            rotary_inertia,
            gyroscopic,
        }
    })
}

prop_compose! {
    /// Elements with slenderness L/D from 0.1 to 30, any bore, steel to light alloys, any
    /// switches, Cowper's or another shear coefficient.
    fn element()(
        d in 0.005f64..0.5,
        slenderness in 0.1f64..30.0,
        bore in 0.0f64..0.9,
        e in 5e10f64..4e11,
        nu in 0.0f64..0.49,
        rho in 1500.0f64..20000.0,
        effects in effects(),
        kappa in prop::option::of(0.3f64..1.2),
    ) -> ShaftElement {
        let m = Material::new("m", rho, e, ShearProperty::PoissonRatio(nu));
        let el = ShaftElement::new(d * slenderness, CircularSection::hollow(d, bore * d), &m, effects);
        match kappa {
            Some(k) => el.unwrap().with_shear_coefficient(k).unwrap(),
            None => el.unwrap(),
        }
    }
}

fn max_abs(m: &ElementMatrix) -> f64 {
    m.iter().fold(0.0, |a, v| a.max(v.abs()))
}

/// The matrix in the variables (x, y, z, L θx, L θy), which all carry one unit:
/// S M S with S = diag(1, 1, 1, 1/L, 1/L).
fn unit_scaled(m: &ElementMatrix, l: f64) -> ElementMatrix {
    let s = ElementVector::from_fn(|i, _| if i % 5 >= 3 { 1.0 / l } else { 1.0 });
    ElementMatrix::from_fn(|i, j| s[i] * m[(i, j)] * s[j])
}

fn rigid_modes(l: f64) -> Vec<ElementVector> {
    let mut v = vec![ElementVector::zeros(); 5];
    for d in 0..3 {
        v[d][d] = 1.0;
        v[d][d + 5] = 1.0;
    }
    (v[3][3], v[3][8], v[3][6]) = (1.0, 1.0, -l);
    (v[4][4], v[4][9], v[4][5]) = (1.0, 1.0, l);
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn element_matrices_have_the_right_structure(e in element()) {
        let (m, k, g) = (e.mass_matrix(), e.stiffness_matrix(), e.gyroscopic_matrix());
        prop_assert!(max_abs(&(m - m.transpose())) <= 1e-14 * max_abs(&m));
        prop_assert!(max_abs(&(k - k.transpose())) <= 1e-14 * max_abs(&k));
        prop_assert!(max_abs(&(g + g.transpose())) <= 1e-14 * max_abs(&g).max(f64::MIN_POSITIVE));
        // M positive definite.
        prop_assert!(unit_scaled(&m, e.length).cholesky().is_some());
        // K positive semi-definite with exactly the five rigid-body modes as null space.
        let ks = unit_scaled(&k, e.length);
        let eig = ks.symmetric_eigen().eigenvalues;
        let top = eig.max();
        let zero = eig.iter().filter(|v| v.abs() <= 1e-11 * top).count();
        prop_assert_eq!(zero, 5, "eigenvalues {:?}", eig);
        prop_assert!(eig.iter().all(|&v| v >= -1e-11 * top));
        for r in rigid_modes(e.length) {
            prop_assert!((k * r).norm() <= 1e-12 * max_abs(&k) * r.norm());
        }
    }

    /// Assembled rotors keep symmetry, skew-symmetry and the free–free null space, whatever
    /// the switches of each segment.
    #[test]
    fn assembled_matrices_keep_the_properties(
        pieces in prop::collection::vec(
            (0.01f64..0.3, 0.01f64..0.1, 1usize..4, prop::option::of(effects())),
            1..5,
        ),
        disk_at in 0usize..4,
        default in effects(),
    ) {
        let steel = Material::paper_steel();
        let builder = pieces.iter().fold(RotorBuilder::new().beam_theory(default), |b, &(l, d, n, effects)| {
            let segment = ShaftSegment::solid(l, d, &steel).with_elements(n);
            b.shaft(match effects {
                Some(e) => segment.with_effects(e),
                None => segment,
            })
        });
        let n_nodes = 1 + pieces.iter().map(|p| p.2).sum::<usize>();
        let rotor = builder.disk(disk_at % n_nodes, Disk::new(3.0, 0.01, 0.02)).build().unwrap();
        let m = rotor.mass_matrix().unwrap().to_dense();
        let k = rotor.stiffness_matrix().unwrap().to_dense();
        let g = rotor.gyroscopic_matrix().unwrap().to_dense();
        let n = rotor.n_dofs();
        let to_na = |a: &faer::Mat<f64>| nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
        let (m, k, g) = (to_na(&m), to_na(&k), to_na(&g));
        let scale = |a: &nalgebra::DMatrix<f64>| a.amax();
        prop_assert!((&m - m.transpose()).amax() <= 1e-14 * scale(&m));
        prop_assert!((&k - k.transpose()).amax() <= 1e-14 * scale(&k));
        prop_assert!((&g + g.transpose()).amax() <= 1e-14 * scale(&g).max(f64::MIN_POSITIVE));
        prop_assert!(m.clone().cholesky().is_some());
        // Null space of the free–free rotor: the five rigid-body motions, nothing else.
        let z = rotor.node_positions();
        let mut rigid = nalgebra::DMatrix::<f64>::zeros(n, 5);
        for (node, &zn) in z.iter().enumerate() {
            for d in 0..3 { rigid[(5 * node + d, d)] = 1.0; }
            rigid[(5 * node + 3, 3)] = 1.0;
            rigid[(5 * node + 1, 3)] = -zn;
            rigid[(5 * node + 4, 4)] = 1.0;
            rigid[(5 * node, 4)] = zn;
        }
        prop_assert!((&k * &rigid).amax() <= 1e-11 * scale(&k));
        // Rotations times the mean element length: a unit-consistent spectrum.
        let h = rotor.length() / rotor.elements().len() as f64;
        let s = nalgebra::DVector::from_fn(n, |i, _| if i % 5 >= 3 { 1.0 / h } else { 1.0 });
        let ks = nalgebra::DMatrix::from_fn(n, n, |i, j| s[i] * k[(i, j)] * s[j]);
        let eig = ks.symmetric_eigen().eigenvalues;
        let top = eig.max();
        let zero = eig.iter().filter(|v| v.abs() <= 1e-10 * top).count();
        prop_assert_eq!(zero, 5);
        // Total mass from the rigid translation.
        let ux = rigid.column(0);
        let mass = (ux.transpose() * &m * ux)[0];
        prop_assert!((mass - rotor.total_mass()).abs() <= 1e-12 * mass);
    }
}
