//! Hostile input (issue 12): no panic, no hang, no abort, and no non-finite number in any
//! result. Each reproducer of the issue is here with its new behaviour, followed by models at
//! the edges of the plausible ranges of `rotordyn::limits` and random garbage.

use proptest::prelude::*;
use rotordyn::analysis::SupportDynamics;
use rotordyn::limits::{self, MAX_ELEMENTS};
use rotordyn::post::Orbit;
use rotordyn::support::magnetic::{Actuator, Controller, MagneticBearing};
use rotordyn::thermal::SectionField;
use rotordyn::{
    Campbell, CoefficientTable, Disk, EigenSolver, Error, HarmonicResponse, LinearBearing,
    Material, Modal, NodalLoad, Rotor, RotorBuilder, ShaftSegment, ShearProperty, Statics,
    SupportCoefficients, TemperatureTable, ThermalLoad, ThermalMoment, TimeResponse, Unbalance,
    UnbalanceLoad,
};
use std::time::Duration;

/// A 0.5 m steel shaft of `elements` elements on two bearings at its ends.
fn rotor(elements: usize) -> Rotor {
    let steel = Material::paper_steel();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(elements))
        .support(0, LinearBearing::isotropic(1e7, 100.0).unwrap())
        .support(elements, LinearBearing::isotropic(1e7, 100.0).unwrap())
        .build()
        .unwrap()
}

/// Runs `f` on its own thread and fails the test if it does not return within 20 s: the guard
/// against analyses that spin.
fn within_20_s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(20)) {
        Ok(value) => value,
        Err(e) => panic!("the analysis did not return within 20 s ({e})"),
    }
}

#[track_caller]
fn assert_invalid<T: std::fmt::Debug>(result: rotordyn::Result<T>, field: &str, text: &[&str]) {
    match result {
        Err(e @ Error::InvalidParameter { .. }) => {
            let Error::InvalidParameter { field: f, .. } = &e else {
                unreachable!()
            };
            assert_eq!(f, field, "{e}");
            for t in text {
                assert!(e.to_string().contains(t), "{e:?} lacks {t:?}");
            }
        }
        other => panic!("expected InvalidParameter for {field}, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Library panics

/// `partition_point(..) − 1` wrapped for NaN (src/interp.rs:17): the tables' accessors are
/// fallible now.
#[test]
fn tables_at_nan_are_errors_not_panics() {
    let t = TemperatureTable::new(vec![0.0, 100.0], vec![200e9, 190e9]).unwrap();
    assert_invalid(t.at(f64::NAN), "temperature table: temperature", &["NaN"]);
    assert_eq!(t.at(50.0), Ok(195e9));
    let one = TemperatureTable::new(vec![20.0], vec![1.0]).unwrap();
    assert!(one.at(f64::NAN).is_err());
    let c = CoefficientTable::new(
        vec![0.0, 100.0],
        vec![SupportCoefficients::isotropic(1e7, 0.0); 2],
    )
    .unwrap();
    assert_invalid(c.at(f64::NAN), "bearing coefficients: frequency", &[]);
    assert!(c.at(f64::INFINITY).is_err());
    assert_eq!(c.at(50.0).unwrap().stiffness[0][0], 1e7);
    let m = Material::paper_steel().with_youngs_modulus_table(t);
    assert_invalid(
        m.youngs_modulus_at(f64::NAN),
        "material steel (Tang et al., Table 1): temperature",
        &[],
    );
    assert_eq!(m.youngs_modulus_at(0.0), Ok(200e9));
    let field = SectionField::new(vec![0.0, 1.0], vec![20.0, 30.0], vec![[0.0; 2]; 2]).unwrap();
    assert!(field.mean_at(f64::NAN).is_err() && field.gradient_at(f64::NAN).is_err());
    // A rotor whose elements are evaluated at a NaN temperature.
    let rotor = rotor(2);
    assert!(rotor.at_element_temperatures(&[20.0, f64::NAN]).is_err());
}

/// Loads built for another rotor indexed out of bounds (src/load/unbalance.rs:72, :83) or
/// silently gave a vector of the wrong length (`ThermalLoad::vector`): size errors naming both
/// sizes.
#[test]
fn loads_of_another_rotor_are_size_errors() {
    let (small, big) = (rotor(2), rotor(6));
    let u = UnbalanceLoad::new(&big, vec![Unbalance::disk(6, 1.0, 1e-4, 0.0)]).unwrap();
    let e = HarmonicResponse::new(&small)
        .unwrap()
        .unbalance(&u, 100.0)
        .unwrap_err();
    assert_eq!(
        e,
        Error::SizeMismatch {
            what: "harmonic response: DOFs of the unbalance load's rotor".into(),
            expected: 15,
            found: 35,
        }
    );
    assert!(e.to_string().contains("35 given, 15 expected"), "{e}");
    let e = u.amplitudes(10, 100.0).unwrap_err();
    assert!(e.to_string().contains("10 given, 35 expected"), "{e}");
    let mut f = vec![0.0; 10];
    let e = u.add_at(100.0, 0.0, &mut f).unwrap_err();
    assert!(e.to_string().contains("10 given, 35 expected"), "{e}");
    assert_eq!(f, vec![0.0; 10]);
    let mut f = vec![0.0; 35];
    u.add_at(100.0, 0.0, &mut f).unwrap();
    assert_eq!(f[30], 1e-4 * 1e4);

    let moments = vec![ThermalMoment { m_x: 1.0, m_y: 0.0 }; 7];
    let t = ThermalLoad::at_nodes(&big, moments).unwrap();
    let e = t.vector(&small).unwrap_err();
    assert!(
        matches!(
            e,
            Error::SizeMismatch {
                expected: 3,
                found: 7,
                ..
            }
        ),
        "{e}"
    );
    assert!(t.static_and_harmonic(&small).is_err());
    assert_eq!(t.vector(&big).unwrap().len(), 35);

    let run = |response: TimeResponse| {
        response
            .support_dynamics(SupportDynamics::Frozen)
            .revolutions(1.0)
            .run()
    };
    let e = run(TimeResponse::new(&small, 100.0).unbalance(u)).unwrap_err();
    assert!(matches!(e, Error::SizeMismatch { found: 35, .. }), "{e}");
    let e = run(TimeResponse::new(&small, 100.0).thermal(t)).unwrap_err();
    assert!(matches!(e, Error::SizeMismatch { found: 7, .. }), "{e}");
}

/// 10⁹ elements aborted the process in an allocation: the builder has the model files' cap.
#[test]
fn a_billion_elements_is_an_error_not_an_abort() {
    #[cfg(feature = "serde")]
    assert_eq!(rotordyn::model_file::MAX_ELEMENTS, MAX_ELEMENTS);
    let steel = Material::paper_steel();
    for elements in [1_000_000_000, usize::MAX, MAX_ELEMENTS + 1] {
        let e = RotorBuilder::new()
            .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(elements))
            .build()
            .unwrap_err();
        let Error::InvalidParameter { field, .. } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(field, "shaft segment 0: elements");
        assert!(e.to_string().contains(&MAX_ELEMENTS.to_string()), "{e}");
    }
    // The cap counts all segments.
    let half = ShaftSegment::solid(0.5, 0.05, &steel).with_elements(MAX_ELEMENTS / 2 + 1);
    let e = RotorBuilder::new()
        .shaft(half.clone())
        .shaft(half)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("shaft segment 1: elements"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// 2. Every number finite, or an error

/// E = 1e-300 Pa was accepted: statics reported a sag of −2.2e307 m and the orbit of a
/// transient had a null centre. Now the modulus is refused up front, with the value and the
/// range in the message.
#[test]
fn a_modulus_of_1e_minus_300_is_refused() {
    let soft = Material::new("soft", 7850.0, 1e-300, ShearProperty::PoissonRatio(0.3));
    let built = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.05, &soft).with_elements(4))
        .build();
    assert_invalid(
        built,
        "shaft segment 0: material: youngs_modulus",
        &["= 1e-300:", "[1e3, 1e15] Pa"],
    );
}

/// A value outside its plausible range is refused where it is given, naming the field.
#[test]
fn implausible_parameters_are_refused_at_construction() {
    let steel = Material::paper_steel();
    let shaft = |segment: ShaftSegment| RotorBuilder::new().shaft(segment).build();
    let with = |density, e, shear| Material::new("m", density, e, shear);
    let nu = ShearProperty::PoissonRatio(0.3);
    let cases: Vec<(rotordyn::Result<Rotor>, &str)> = vec![
        (
            shaft(ShaftSegment::solid(0.5, 1e9, &steel)),
            "shaft segment 0: outer_diameter",
        ),
        (
            shaft(ShaftSegment::hollow(0.5, 0.05, 1e-9, &steel)),
            "shaft segment 0: inner_diameter",
        ),
        (
            shaft(ShaftSegment::solid(1e5, 0.05, &steel)),
            "shaft segment 0: length",
        ),
        (
            shaft(ShaftSegment::solid(0.5, 0.05, &with(1e9, 2e11, nu))),
            "shaft segment 0: material: density",
        ),
        (
            shaft(ShaftSegment::solid(
                0.5,
                0.05,
                &with(7850.0, 2e11, ShearProperty::ShearModulus(1e20)),
            )),
            "shaft segment 0: material: shear_modulus",
        ),
        (
            shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_shear_coefficient(1e-300)),
            "shaft segment 0: shear_coefficient",
        ),
        (
            RotorBuilder::new()
                .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(2))
                .disk(1, Disk::new(1e12, 0.1, 0.1))
                .build(),
            "disk 0: mass",
        ),
        (
            RotorBuilder::new()
                .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(2))
                .disk(1, Disk::new(1.0, 1e-300, 0.1))
                .build(),
            "disk 0: diametral_inertia",
        ),
    ];
    for (result, field) in cases {
        assert_invalid(result, field, &["plausible range"]);
    }
    let table = TemperatureTable::new(vec![0.0, 100.0], vec![2e11, 1e-300]).unwrap();
    let hot = Material::paper_steel().with_youngs_modulus_table(table);
    assert!(hot.validate("m").is_err());
    assert_invalid(
        LinearBearing::isotropic(1e30, 0.0),
        "bearing stiffness",
        &["1e30"],
    );
    assert_invalid(
        LinearBearing::isotropic(1e7, 1e-300),
        "bearing damping",
        &[],
    );
    let coupled = SupportCoefficients {
        stiffness: [[1e7, -1e20], [0.0, 1e7]],
        damping: [[0.0; 2]; 2],
    };
    let e = LinearBearing::constant(coupled).unwrap_err();
    assert!(e.to_string().contains("kxy = -1e20"), "{e}");
    // Magnetic bearings: geometry, current, gains, time constants.
    let actuator = || {
        Actuator::builder()
            .pole_area(2.6e-4)
            .turns(160.0)
            .air_gap(3e-4)
    };
    assert_invalid(
        actuator().air_gap(1e3).build(),
        "magnetic bearing: air_gap",
        &[],
    );
    assert_invalid(
        actuator().pole_area(1e-300).build(),
        "magnetic bearing: pole_area",
        &[],
    );
    assert_invalid(
        actuator().turns(1e300).build(),
        "magnetic bearing: turns",
        &[],
    );
    assert_invalid(
        actuator().permeability(1e3).build(),
        "magnetic bearing: permeability",
        &[],
    );
    assert_invalid(
        MagneticBearing::paper_table1(1e9),
        "magnetic bearing: bias_current",
        &[],
    );
    assert_invalid(
        Controller::builder().amplifier_time_constant(1e9).build(),
        "magnetic bearing: amplifier_time_constant",
        &[],
    );
    assert_invalid(
        Controller::builder().sensor_gain(1e-300).build(),
        "magnetic bearing: sensor_gain",
        &[],
    );
    // And iteration counts.
    let r = rotor(2);
    assert_invalid(
        Modal::new(&r).iteration(1e-8, usize::MAX).solve(),
        "modal analysis: max_iterations",
        &["10000"],
    );
    assert_invalid(
        Campbell::new(&r)
            .speeds(vec![0.0, 100.0])
            .refinement(1e-10, usize::MAX)
            .solve(),
        "campbell: refinement iterations",
        &[],
    );
}

/// Loads that overflow the displacements: an error, not a sag of −inf or 1e307.
#[test]
fn statics_that_overflow_are_errors() {
    let steel = Material::paper_steel();
    let soft = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.5, 0.05, &steel).with_elements(2))
        .support(0, LinearBearing::isotropic(1e-2, 0.0).unwrap())
        .support(2, LinearBearing::isotropic(1e-2, 0.0).unwrap())
        .build()
        .unwrap();
    let load = NodalLoad {
        node: 1,
        load: [0.0, -1e307, 0.0, 0.0, 0.0],
    };
    let e = Statics::new(&soft).load(load).solve().unwrap_err();
    assert!(matches!(e, Error::Numerical { .. }), "{e:?}");
    let twice = Statics::new(&soft)
        .load(NodalLoad {
            node: 1,
            load: [0.0, -f64::MAX, 0.0, 0.0, 0.0],
        })
        .load(NodalLoad {
            node: 1,
            load: [0.0, -f64::MAX, 0.0, 0.0, 0.0],
        });
    assert!(matches!(twice.load_vector(), Err(Error::Numerical { .. })));
}

/// `Orbit::from_samples` overflowed in its sums: samples near the largest float give their
/// centre, and a peak-to-peak beyond it is an error.
#[test]
fn orbits_do_not_overflow() {
    let y = vec![-2.2e307; 16];
    let orbit = Orbit::from_samples(&[0.0; 16], &y).unwrap();
    assert_eq!(orbit.centre[0], 0.0);
    assert!((orbit.centre[1] / -2.2e307 - 1.0).abs() < 1e-15);
    assert!(orbit.max_radius < 1e-14 * 2.2e307);
    let alternating: Vec<f64> = (0..16).map(|i| [1e308, -1e308][i % 2]).collect();
    assert!(Orbit::from_samples(&alternating, &[0.0; 16]).is_err());
}

// ---------------------------------------------------------------------------------------------
// 3. No unbounded runs

/// `outer_diameter = 1e9` on line 52 of overhung_rotor.toml made `rotordyn modal` spin in
/// faer's Schur iteration: now the model file is refused at that line, at once.
#[cfg(feature = "serde")]
#[test]
fn a_diameter_of_1e9_m_is_refused_at_its_line() {
    let text = std::fs::read_to_string("examples/models/overhung_rotor.toml").unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[51], "outer_diameter = 0.03");
    let hostile = text.replacen("outer_diameter = 0.03", "outer_diameter = 1e9", 1);
    let result = within_20_s(move || {
        rotordyn::ModelFile::from_toml_str(&hostile)
            .and_then(|file| file.build())
            .and_then(|rotor| Modal::new(&rotor).speed(1000.0).solve().map(|_| ()))
    });
    match result {
        Err(Error::ModelFile {
            line: 52,
            column: 18,
            message,
        }) => assert_eq!(
            message,
            "shaft[2].outer_diameter: invalid shaft segment 2: outer_diameter = 1e9: must lie in the plausible \
             range [1e-6, 1e4] m"
        ),
        other => panic!("{other:?}"),
    }
}

/// Models at the edges of the plausible ranges: every analysis returns within the time guard,
/// with finite numbers or an error.
#[test]
fn models_at_the_edges_of_the_ranges_return_finite_results_or_errors() {
    type Edge = (f64, f64, f64, f64, f64, f64);
    // (density, E, length, diameter, disk mass, bearing stiffness)
    let edges: [Edge; 6] = [
        (1e-6, 1e15, 1e4, 1e4, 1e9, 1e15),
        (1e6, 1e3, 1e-6, 1e-6, 1e-9, 1e-6),
        (1e-6, 1e15, 1e-6, 1e4, 1e-9, 1e15),
        (1e6, 1e3, 1e4, 1e-6, 1e9, 1e-6),
        (1e6, 1e15, 1e-6, 1e-6, 1e9, 1e15),
        (1e-6, 1e3, 1e4, 1e4, 1e-9, 1e-6),
    ];
    for edge in edges {
        let report = within_20_s(move || analyse_edge(edge));
        println!("{edge:?}: {report}");
    }
}

/// Runs statics, modal (both solvers), Campbell, harmonic and transient analyses on the model
/// of `edge`; panics on a non-finite number in a result.
fn analyse_edge((density, e, length, diameter, mass, k): (f64, f64, f64, f64, f64, f64)) -> String {
    let m = Material::new("edge", density, e, ShearProperty::PoissonRatio(0.3));
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(length, diameter, &m).with_elements(4))
        .disk(2, Disk::new(mass, 0.0, 0.0))
        .support(0, LinearBearing::isotropic(k, k * 1e-3).unwrap())
        .support(4, LinearBearing::isotropic(k, 0.0).unwrap())
        .build()
        .unwrap();
    let mut report = Vec::new();
    let mut note = |name: &str, numbers: rotordyn::Result<Vec<f64>>| match numbers {
        Ok(v) => {
            assert!(v.iter().all(|x| x.is_finite()), "{name}: {v:?}");
            report.push(format!("{name} ok"));
        }
        Err(e) => report.push(format!("{name}: {e}")),
    };
    note(
        "statics",
        Statics::new(&rotor)
            .solve()
            .map(|s| s.displacements.into_iter().flatten().collect()),
    );
    for solver in [EigenSolver::Dense, EigenSolver::ShiftInvert] {
        note(
            solver.name(),
            Modal::new(&rotor)
                .speed(100.0)
                .modes(4)
                .solver(solver)
                .solve()
                .map(|s| s.modes.iter().map(|m| m.natural_frequency).collect()),
        );
    }
    note(
        "campbell",
        Campbell::new(&rotor)
            .speeds(vec![0.0, 100.0, 200.0])
            .modes(2)
            .solve()
            .map(|c| c.max_real_part),
    );
    let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(2, mass, 1e-5, 0.0)]);
    note(
        "harmonic",
        unbalance.clone().and_then(|u| {
            HarmonicResponse::new(&rotor)?
                .unbalance(&u, 100.0)
                .map(|q| q.iter().map(|v| v.norm()).collect())
        }),
    );
    note(
        "transient",
        unbalance.and_then(|u| {
            let history = TimeResponse::new(&rotor, 100.0)
                .unbalance(u)
                .support_dynamics(SupportDynamics::Frozen)
                .revolutions(2.0)
                .steps_per_revolution(64)
                .output_nodes(vec![2])
                .run()?;
            let orbit = history.orbit(2)?;
            Ok(orbit.centre.into_iter().chain([orbit.max_radius]).collect())
        }),
    );
    report.join("; ")
}

// ---------------------------------------------------------------------------------------------
// Garbage in: an error or finite numbers out, never a panic or a hang.

fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-12.0f64..12.0).prop_map(|e| 10f64.powf(e)),
        1 => (-320.0f64..309.0).prop_map(|e| 10f64.powf(e)),
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random magnitudes over 600 decades for every parameter of a small rotor: it is refused,
    /// or its statics and modes are finite or errors, and they return within the guard.
    #[test]
    fn wild_parameters_give_errors_or_finite_results(
        density in wild(), e in wild(), length in wild(), diameter in wild(), mass in wild(),
        k in wild(), c in wild(), speed in wild(),
    ) {
        let m = Material::new("wild", density, e, ShearProperty::PoissonRatio(0.3));
        let built = RotorBuilder::new()
            .shaft(ShaftSegment::solid(length, diameter, &m).with_elements(3))
            .disk(1, Disk::new(mass, 0.0, 0.0))
            .support(0, LinearBearing::isotropic(k, c).unwrap_or_else(|_| {
                LinearBearing::isotropic(1e7, 0.0).unwrap()
            }))
            .support(3, LinearBearing::isotropic(1e7, 0.0).unwrap())
            .build();
        if let Ok(rotor) = built {
            let numbers = within_20_s(move || {
                let mut numbers = Vec::new();
                if let Ok(s) = Statics::new(&rotor).solve() {
                    numbers.extend(s.displacements.into_iter().flatten());
                }
                if let Ok(s) = Modal::new(&rotor).speed(speed).modes(3).solve() {
                    numbers.extend(s.modes.iter().flat_map(|m| [m.eigenvalue.re, m.eigenvalue.im]));
                    numbers.push(s.stability.max_real_part);
                }
                numbers
            });
            prop_assert!(numbers.iter().all(|v| v.is_finite()), "{:?}", numbers);
        }
    }
}

#[test]
fn the_limits_are_exported_with_their_documented_values() {
    assert_eq!(
        (limits::YOUNGS_MODULUS.min, limits::YOUNGS_MODULUS.max),
        (1e3, 1e15)
    );
    assert_eq!((limits::DENSITY.min, limits::DENSITY.max), (1e-6, 1e6));
    assert_eq!((limits::LENGTH.min, limits::LENGTH.max), (1e-6, 1e4));
    assert!(limits::LENGTH.contains(0.05) && !limits::LENGTH.contains(1e9));
    assert_eq!(limits::MAX_ITERATIONS, 10_000);
}

/// A figure of 10⁵ × 10⁵ px asked for 120 GB of PNG buffer (an abort): refused before
/// drawing, as is a grid beyond the same size.
#[cfg(feature = "plot")]
#[test]
fn huge_figures_are_refused() {
    use rotordyn::plot::{Figure, MAX_SIZE, Series, save_grid};
    let figure =
        || Figure::new("f", "x", "y").series(Series::line("s", vec![0.0, 1.0], vec![0.0, 1.0]));
    let dir = std::env::temp_dir().join(format!("rotordyn-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let huge = figure().size(100_000, 100_000);
    let e = huge.save_png(dir.join("huge.png")).unwrap_err();
    assert!(e.to_string().contains(&MAX_SIZE.to_string()), "{e}");
    assert!(huge.to_svg_string().is_err());
    assert!(figure().size(MAX_SIZE, 200).to_svg_string().is_ok());
    let many = vec![figure(); 10];
    let e = save_grid(&many, 10, dir.join("grid")).unwrap_err();
    assert!(e.to_string().contains("grid: image size"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A cell size a thousand times too small asked for 10¹⁰ grid cells (an allocation abort):
/// refused with the cap.
#[test]
fn thermal_grids_beyond_the_cell_cap_are_refused() {
    use rotordyn::thermal::{AxialSection, RotorGeometry, SteadyConduction, ThermalMaterial};
    let geometry = RotorGeometry::new(vec![AxialSection::solid(0.0, 1.0, 0.05)]).unwrap();
    let e = SteadyConduction::new(geometry, ThermalMaterial::paper_rotor())
        .cell_size(1e-6, 1e-5)
        .solve()
        .unwrap_err();
    assert!(
        e.to_string()
            .contains(&limits::MAX_THERMAL_CELLS.to_string()),
        "{e}"
    );
}
