//! Static patch tests and closed-form beam deflections.

use crate::common::{assert_rel, steel};
use rotordyn::*;
use std::f64::consts::PI;

const D: f64 = 0.04;
const L: f64 = 0.8;

fn props() -> (f64, f64, f64) {
    let s = steel();
    let sec = CircularSection::solid(D);
    let ei = s.youngs_modulus * sec.second_moment();
    let kga = sec.shear_coefficient(s.poisson_ratio()) * s.shear_modulus() * sec.area();
    let q = s.density * sec.area() * 9.81;
    (ei, kga, q)
}

/// A uniform shaft of length L split into segments of the given relative lengths.
fn shaft(pieces: &[(f64, usize)]) -> RotorBuilder {
    let total: f64 = pieces.iter().map(|p| p.0).sum();
    pieces.iter().fold(
        RotorBuilder::new().gravity([0.0, -9.81, 0.0]),
        |b, &(w, n)| b.shaft(ShaftSegment::solid(L * w / total, D, &steel()).with_elements(n)),
    )
}

/// Meshes used to show mesh independence: uniform and deliberately uneven.
const MESHES: [&[(f64, usize)]; 4] = [
    &[(1.0, 1)],
    &[(1.0, 2)],
    &[(1.0, 7)],
    &[(0.3, 1), (0.5, 3), (0.2, 2)],
];

/// A cantilever clamped at z = 0 with `load` at its free end: the rotor and the solution.
fn cantilever(mesh: &[(f64, usize)], load: [f64; 5]) -> (Rotor, StaticSolution) {
    let rotor = shaft(mesh).clamped(0).build().unwrap();
    let node = rotor.n_nodes() - 1;
    let sol = Statics::new(&rotor)
        .gravity(false)
        .load(NodalLoad { node, load })
        .solve()
        .unwrap();
    (rotor, sol)
}

#[test]
fn cantilever_tip_force_is_exact_on_any_mesh() {
    let (ei, kga, _) = props();
    let p = 150.0;
    for mesh in MESHES {
        let (rotor, sol) = cantilever(mesh, [p, -p, 0.0, 0.0, 0.0]);
        let tip = rotor.n_nodes() - 1;
        let expected = p * L.powi(3) / (3.0 * ei) + p * L / kga;
        assert_rel(sol.displacements[tip][0], expected, 1e-10);
        assert_rel(sol.displacements[tip][1], -expected, 1e-10);
        // Tip slope PL²/(2EI): θy = +dx/dz, θx = −dy/dz.
        assert_rel(sol.displacements[tip][4], p * L * L / (2.0 * ei), 1e-10);
        assert_rel(sol.displacements[tip][3], p * L * L / (2.0 * ei), 1e-10);
        // The clamp carries the load and the moment P L.
        let reaction = |dof| {
            sol.constraint_reactions
                .iter()
                .find(|r| r.dof == dof)
                .unwrap()
                .value
        };
        assert_rel(reaction(Dof::X), -p, 1e-10);
        assert_rel(reaction(Dof::ThetaY), -p * L, 1e-10);
    }
}

#[test]
fn pure_end_moment_gives_constant_curvature() {
    let (ei, _, _) = props();
    let m = 40.0;
    for mesh in MESHES {
        let (rotor, sol) = cantilever(mesh, [0.0, 0.0, 0.0, m, m]);
        for (node, z) in rotor.node_positions().iter().enumerate().skip(1) {
            let u = sol.displacements[node];
            // x'' = M_y / EI and y'' = −M_x / EI, exactly, with no shear contribution.
            assert_rel(u[0], m * z * z / (2.0 * ei), 1e-10);
            assert_rel(u[4], m * z / ei, 1e-10);
            assert_rel(u[1], -m * z * z / (2.0 * ei), 1e-10);
            assert_rel(u[3], m * z / ei, 1e-10);
        }
    }
}

#[test]
fn self_weight_cantilever_is_exact_with_one_element() {
    // Fails with the printed Eq. 8, whose moments sit on the axial DOFs (errata E2).
    let (ei, kga, q) = props();
    for mesh in MESHES {
        let rotor = shaft(mesh).clamped(0).build().unwrap();
        let tip = rotor.n_nodes() - 1;
        let sol = Statics::new(&rotor).solve().unwrap();
        let expected = q * L.powi(4) / (8.0 * ei) + q * L * L / (2.0 * kga);
        assert_rel(sol.displacements[tip][1], -expected, 1e-10);
        assert_rel(sol.displacements[tip][3], q * L.powi(3) / (6.0 * ei), 1e-10);
    }
}

#[test]
fn simply_supported_midspan_load_and_self_weight() {
    let (ei, kga, q) = props();
    let p = 500.0;
    for mesh in [
        &[(1.0, 2)][..],
        &[(1.0, 8)],
        &[(0.2, 1), (0.3, 2), (0.5, 3)],
    ] {
        let rotor = shaft(mesh).build().unwrap();
        let mid = rotor
            .node_positions()
            .iter()
            .position(|z| (z - L / 2.0).abs() < 1e-12)
            .expect("mesh has a midspan node");
        let last = rotor.n_nodes() - 1;
        let rotor = shaft(mesh).pinned(0).pinned(last).build().unwrap();
        let point = Statics::new(&rotor)
            .gravity(false)
            .load(NodalLoad {
                node: mid,
                load: [0.0, -p, 0.0, 0.0, 0.0],
            })
            .solve()
            .unwrap();
        assert_rel(
            point.displacements[mid][1],
            -(p * L.powi(3) / (48.0 * ei) + p * L / (4.0 * kga)),
            1e-10,
        );
        let weight = Statics::new(&rotor).solve().unwrap();
        let expected = 5.0 * q * L.powi(4) / (384.0 * ei) + q * L * L / (8.0 * kga);
        assert_rel(weight.displacements[mid][1], -expected, 1e-10);
        // Each pin carries half the weight.
        for r in weight
            .constraint_reactions
            .iter()
            .filter(|r| r.dof == Dof::Y)
        {
            assert_rel(r.value, q * L / 2.0, 1e-10);
        }
    }
}

#[test]
fn shear_deformation_matters_for_a_stubby_shaft() {
    // L/D = 2: the shear term is a large part of the deflection, so dropping it is visible.
    let s = steel();
    let (l, d) = (0.1, 0.05);
    let build = |theory| {
        RotorBuilder::new()
            .beam_theory(theory)
            .shaft(ShaftSegment::solid(l, d, &s).with_elements(3))
            .clamped(0)
            .build()
            .unwrap()
    };
    let tip = |r: &Rotor| {
        Statics::new(r)
            .gravity(false)
            .load(NodalLoad {
                node: 3,
                load: [1e3, 0.0, 0.0, 0.0, 0.0],
            })
            .solve()
            .unwrap()
            .displacements[3][0]
    };
    let sec = CircularSection::solid(d);
    let ei = s.youngs_modulus * sec.second_moment();
    let kga = sec.shear_coefficient(s.poisson_ratio()) * s.shear_modulus() * sec.area();
    assert_rel(
        tip(&build(BeamTheory::Timoshenko)),
        1e3 * l.powi(3) / (3.0 * ei) + 1e3 * l / kga,
        1e-10,
    );
    assert_rel(
        tip(&build(BeamTheory::EulerBernoulli)),
        1e3 * l.powi(3) / (3.0 * ei),
        1e-10,
    );
}

#[test]
fn springs_and_disks_in_equilibrium() {
    let k = 2e7;
    let disk = Disk::new(12.0, 0.02, 0.04);
    let rotor = shaft(&[(1.0, 6)])
        .disk(2, disk)
        .point_mass(Location::Position(L / 2.0), PointMass::new(1.5))
        .support(0, LinearBearing::isotropic(k, 0.0).unwrap())
        .support(6, LinearBearing::isotropic(k, 0.0).unwrap())
        .build()
        .unwrap();
    let sol = Statics::new(&rotor).solve().unwrap();
    let weight = rotor.total_mass() * 9.81;
    let carried: f64 = sol.support_forces.iter().map(|f| f[1]).sum();
    assert_rel(carried, weight, 1e-10);
    // Lever rule: the disk sits at L/3, the point mass at L/2.
    let (_, _, q) = props();
    let right = q * L / 2.0 + 12.0 * 9.81 / 3.0 + 1.5 * 9.81 / 2.0;
    assert_rel(sol.support_forces[1][1], right, 1e-10);
    assert_rel(sol.displacements[6][1], -right / k, 1e-10);
    assert_eq!(sol.support_forces[0][0], 0.0);
}

/// A support that holds its sensor at zero, like an integral-action controller.
#[derive(Debug)]
struct Holding;

impl Support for Holding {
    fn coefficients(&self, _omega: f64) -> Result<SupportCoefficients> {
        Ok(SupportCoefficients::isotropic(1e6, 0.0))
    }
    fn is_frequency_dependent(&self) -> bool {
        false
    }
    fn static_behaviour(&self) -> Result<StaticBehaviour> {
        Ok(StaticBehaviour::holds_position())
    }
}

#[test]
fn held_support_with_collocated_sensor_acts_as_a_pin() {
    let pinned = shaft(&[(1.0, 4)]).pinned(0).pinned(4).build().unwrap();
    let held = shaft(&[(1.0, 4)])
        .support(0, Holding)
        .support(4, Holding)
        .build()
        .unwrap();
    let a = Statics::new(&pinned).solve().unwrap();
    let b = Statics::new(&held).solve().unwrap();
    assert_rel(b.displacements[2][1], a.displacements[2][1], 1e-10);
    assert!(b.displacements[0][1].abs() < 1e-16 && b.displacements[4][1].abs() < 1e-16);
    let (_, _, q) = props();
    assert_rel(b.support_forces[0][1], q * L / 2.0, 1e-10);
    // The frozen alternative sags on the springs instead.
    let frozen = Statics::new(&held)
        .support_model(StaticSupportModel::FrozenAt { frequency: 100.0 })
        .solve()
        .unwrap();
    assert_rel(frozen.displacements[0][1], -q * L / 2.0 / 1e6, 1e-10);
}

#[test]
fn held_support_with_non_collocated_sensor_matches_superposition() {
    // Actuator at node 1, sensor at node 2, on a shaft pinned at both ends... by one pin and
    // the held support: the held support must null the sensor displacement.
    let base = || shaft(&[(1.0, 6)]).pinned(0).pinned(6);
    let rotor = base().support_with_sensor(1, 2, Holding).build().unwrap();
    let sol = Statics::new(&rotor).solve().unwrap();
    assert!(
        sol.displacements[2][1].abs() < 1e-15,
        "sensor held: {}",
        sol.displacements[2][1]
    );
    // Superposition on the plain shaft: u_s(gravity) + F u_s(unit load at the actuator) = 0.
    let plain = base().build().unwrap();
    let g = Statics::new(&plain).solve().unwrap();
    let unit = Statics::new(&plain)
        .gravity(false)
        .load(NodalLoad {
            node: 1,
            load: [0.0, 1.0, 0.0, 0.0, 0.0],
        })
        .solve()
        .unwrap();
    let f = -g.displacements[2][1] / unit.displacements[2][1];
    assert_rel(sol.support_forces[0][1], f, 1e-9);
    assert_rel(
        sol.displacements[3][1],
        g.displacements[3][1] + f * unit.displacements[3][1],
        1e-9,
    );
}

#[test]
fn unsupported_rotors_are_singular() {
    let cases = [
        shaft(&[(1.0, 4)]).build().unwrap(),
        shaft(&[(1.0, 4)]).pinned(0).build().unwrap(),
        // Only x is supported at the ends: y is free.
        shaft(&[(1.0, 4)])
            .constrain(0, &[Dof::X])
            .constrain(4, &[Dof::X])
            .build()
            .unwrap(),
        shaft(&[(1.0, 4)])
            .support(
                0,
                LinearBearing::constant(SupportCoefficients {
                    stiffness: [[1e7, 0.0], [0.0, 0.0]],
                    damping: [[0.0; 2]; 2],
                })
                .unwrap(),
            )
            .support(4, LinearBearing::isotropic(1e7, 0.0).unwrap())
            .build()
            .unwrap(),
    ];
    for rotor in &cases {
        match Statics::new(rotor).solve() {
            Err(Error::Singular { condition, .. }) => assert!(condition >= 1e14),
            other => panic!("expected a singular system, got {other:?}"),
        }
    }
    // An axial load without an axial constraint is singular too; with one it is fine.
    let load = NodalLoad {
        node: 4,
        load: [0.0, 0.0, 1e3, 0.0, 0.0],
    };
    let free = shaft(&[(1.0, 4)]).pinned(0).pinned(4).build().unwrap();
    assert!(matches!(
        Statics::new(&free).load(load).solve(),
        Err(Error::Singular { .. })
    ));
    let fixed = shaft(&[(1.0, 4)])
        .pinned(0)
        .pinned(4)
        .constrain(0, &[Dof::Z])
        .build()
        .unwrap();
    let sol = Statics::new(&fixed).load(load).solve().unwrap();
    let ea = steel().youngs_modulus * PI * D * D / 4.0;
    assert_rel(sol.displacements[4][2], 1e3 * L / ea, 1e-10);
}

#[test]
fn soft_supports_are_not_mistaken_for_singular() {
    // A long fine mesh on springs 1e-6 of the shaft's bending stiffness scale still solves.
    let rotor = shaft(&[(1.0, 200)])
        .support(0, LinearBearing::isotropic(1e2, 0.0).unwrap())
        .support(200, LinearBearing::isotropic(1e2, 0.0).unwrap())
        .build()
        .unwrap();
    let sol = Statics::new(&rotor).solve().unwrap();
    let (_, _, q) = props();
    assert_rel(
        sol.support_forces[0][1] + sol.support_forces[1][1],
        q * L,
        1e-6,
    );
}
