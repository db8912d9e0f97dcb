//! Builder validation: every invalid input is a typed error, garbage never panics.

use crate::common::steel;
use proptest::prelude::*;
use rotordyn::*;

fn ok_shaft() -> RotorBuilder {
    RotorBuilder::new().shaft(ShaftSegment::solid(0.5, 0.05, &steel()).with_elements(5))
}

fn field_of(e: Error) -> String {
    match e {
        Error::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_geometry_and_material_are_named() {
    let s = steel();
    let cases: Vec<(ShaftSegment, &str)> = vec![
        (
            ShaftSegment::solid(-0.1, 0.05, &s),
            "shaft segment 0: length",
        ),
        (
            ShaftSegment::solid(0.0, 0.05, &s),
            "shaft segment 0: length",
        ),
        (
            ShaftSegment::solid(f64::NAN, 0.05, &s),
            "shaft segment 0: length",
        ),
        (
            ShaftSegment::solid(0.1, 0.0, &s),
            "shaft segment 0: outer_diameter",
        ),
        (
            ShaftSegment::solid(0.1, f64::INFINITY, &s),
            "shaft segment 0: outer_diameter",
        ),
        (
            ShaftSegment::hollow(0.1, 0.05, -0.01, &s),
            "shaft segment 0: inner_diameter",
        ),
        (
            ShaftSegment::solid(0.1, 0.05, &s).with_elements(0),
            "shaft segment 0: elements",
        ),
        (
            ShaftSegment::solid(
                0.1,
                0.05,
                &Material {
                    density: -1.0,
                    ..s.clone()
                },
            ),
            "shaft segment 0: material: density",
        ),
        (
            ShaftSegment::solid(
                0.1,
                0.05,
                &Material {
                    youngs_modulus: 0.0,
                    ..s.clone()
                },
            ),
            "shaft segment 0: material: youngs_modulus",
        ),
        (
            ShaftSegment::solid(
                0.1,
                0.05,
                &Material {
                    shear: ShearProperty::PoissonRatio(0.5),
                    ..s.clone()
                },
            ),
            "shaft segment 0: material: poisson_ratio",
        ),
        (
            ShaftSegment::solid(
                0.1,
                0.05,
                &Material {
                    shear: ShearProperty::ShearModulus(-3.0),
                    ..s.clone()
                },
            ),
            "shaft segment 0: material: shear_modulus",
        ),
    ];
    let kappa = |k: f64| ShaftSegment::solid(0.1, 0.05, &s).with_shear_coefficient(k);
    let cases = cases.into_iter().chain(
        [0.0, -0.5, f64::NAN, f64::INFINITY]
            .map(|k| (kappa(k), "shaft segment 0: shear_coefficient")),
    );
    for (segment, field) in cases {
        let err = RotorBuilder::new().shaft(segment).build().unwrap_err();
        assert_eq!(field_of(err), field);
    }
    let err = RotorBuilder::new()
        .shaft(ShaftSegment::hollow(0.1, 0.05, 0.05, &s))
        .build()
        .unwrap_err();
    assert!(
        matches!(err, Error::InnerDiameterTooLarge { inner, outer, .. } if inner == 0.05 && outer == 0.05)
    );
    assert_eq!(RotorBuilder::new().build().unwrap_err(), Error::EmptyModel);
}

#[test]
fn attachments_must_be_at_nodes() {
    let err = ok_shaft().disk(6, Disk::paper()).build().unwrap_err();
    assert!(matches!(
        err,
        Error::NodeOutOfRange {
            node: 6,
            n_nodes: 6,
            ..
        }
    ));
    let err = ok_shaft()
        .support(9, LinearBearing::isotropic(1.0, 0.0).unwrap())
        .build()
        .unwrap_err();
    assert!(matches!(err, Error::NodeOutOfRange { node: 9, .. }));
    let err = ok_shaft()
        .support_with_sensor(1, 17, LinearBearing::isotropic(1.0, 0.0).unwrap())
        .build()
        .unwrap_err();
    assert!(
        matches!(err, Error::NodeOutOfRange { node: 17, ref what, .. } if what == "support 0 sensor")
    );
    let err = ok_shaft().pinned(42).build().unwrap_err();
    assert!(matches!(err, Error::NodeOutOfRange { node: 42, .. }));
    let err = ok_shaft()
        .point_mass(Location::Position(0.23), PointMass::new(1.0))
        .build()
        .unwrap_err();
    assert!(matches!(err, Error::NotANode { nearest: 2, .. }), "{err:?}");
    let err = ok_shaft()
        .disk(Location::Position(f64::NAN), Disk::paper())
        .build()
        .unwrap_err();
    assert_eq!(field_of(err), "disk 0: position");
    let rotor = ok_shaft()
        .disk(Location::Position(0.3), Disk::paper())
        .build()
        .unwrap();
    assert_eq!(rotor.disks()[0].node, 3);
}

#[test]
fn invalid_masses_and_gravity_are_errors() {
    assert_eq!(
        field_of(
            ok_shaft()
                .disk(0, Disk::new(0.0, 1.0, 1.0))
                .build()
                .unwrap_err()
        ),
        "disk 0: mass"
    );
    assert_eq!(
        field_of(
            ok_shaft()
                .disk(0, Disk::new(1.0, -1.0, 1.0))
                .build()
                .unwrap_err()
        ),
        "disk 0: diametral_inertia"
    );
    assert_eq!(
        field_of(
            ok_shaft()
                .point_mass(0, PointMass::new(f64::NAN))
                .build()
                .unwrap_err()
        ),
        "point mass 0: mass"
    );
    assert_eq!(
        field_of(
            ok_shaft()
                .gravity([0.0, f64::NAN, 0.0])
                .build()
                .unwrap_err()
        ),
        "gravity[1]"
    );
    assert!(LinearBearing::isotropic(-1.0, 0.0).is_err());
    assert!(LinearBearing::isotropic(1.0, f64::NAN).is_err());
}

#[test]
fn duplicate_constraints_are_rejected() {
    let err = ok_shaft().pinned(0).clamped(0).build().unwrap_err();
    assert_eq!(err, Error::DuplicateConstraint { node: 0, dof: "x" });
    assert!(
        ok_shaft()
            .pinned(0)
            .constrain(0, &[Dof::ThetaX])
            .build()
            .is_ok()
    );
}

#[test]
fn tabulated_bearing_interpolates_and_holds() {
    let c = |k: f64| SupportCoefficients {
        stiffness: [[k, 0.1 * k], [-0.1 * k, 2.0 * k]],
        damping: [[k / 1e4, 0.0], [0.0, k / 1e4]],
    };
    let table = CoefficientTable::new(vec![100.0, 300.0], vec![c(1e6), c(3e6)]).unwrap();
    let b = LinearBearing::tabulated(table);
    assert!(b.is_frequency_dependent());
    assert_eq!(b.coefficients(200.0).unwrap(), c(2e6));
    assert_eq!(b.coefficients(10.0).unwrap(), c(1e6));
    assert_eq!(b.coefficients(1e4).unwrap(), c(3e6));
    assert!(CoefficientTable::new(vec![1.0, 1.0], vec![c(1.0), c(2.0)]).is_err());
    assert!(CoefficientTable::new(vec![1.0], vec![]).is_err());
    assert!(CoefficientTable::new(vec![], vec![]).is_err());
    assert!(CoefficientTable::new(vec![1.0], vec![c(f64::NAN)]).is_err());
    assert!(b.coefficients(f64::NAN).is_err());
}

#[test]
fn temperature_tables_interpolate() {
    let t = TemperatureTable::new(vec![20.0, 220.0, 520.0], vec![200e9, 190e9, 160e9]).unwrap();
    assert_eq!(t.at(120.0).unwrap(), 195e9);
    assert_eq!(t.at(-50.0).unwrap(), 200e9);
    assert_eq!(t.at(900.0).unwrap(), 160e9);
    assert!(TemperatureTable::new(vec![20.0, 10.0], vec![1.0, 2.0]).is_err());
    let bad =
        steel().with_youngs_modulus_table(TemperatureTable::new(vec![0.0], vec![-1.0]).unwrap());
    assert!(bad.validate("m").is_err());
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1.0f64..2.0,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-f64::INFINITY),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any builder input either builds or returns an error; a built rotor's statics never
    /// panic either.
    #[test]
    fn garbage_never_panics(
        segs in prop::collection::vec((any_f64(), any_f64(), any_f64(), 0usize..4), 0..4),
        nodes in prop::collection::vec((0usize..12, any_f64()), 0..4),
        rho in any_f64(),
        e in any_f64(),
        nu in any_f64(),
        k in any_f64(),
    ) {
        let m = Material::new("m", rho * 1e4, e * 1e11, ShearProperty::PoissonRatio(nu));
        let mut b = RotorBuilder::new();
        for (l, od, id, n) in &segs {
            b = b.shaft(ShaftSegment::hollow(*l, *od, *id, &m).with_elements(*n));
        }
        for (i, (node, x)) in nodes.iter().enumerate() {
            b = match i % 4 {
                0 => b.disk(*node, Disk::new(*x, *x, *x)),
                1 => b.point_mass(Location::Position(*x), PointMass::new(*x)),
                2 => match LinearBearing::isotropic(k * 1e7, *x) {
                    Ok(s) => b.support(*node, s),
                    Err(_) => b,
                },
                _ => b.pinned(*node),
            };
        }
        if let Ok(rotor) = b.build() {
            let _ = Statics::new(&rotor).solve();
        }
    }
}
