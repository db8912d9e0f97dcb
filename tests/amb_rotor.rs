//! Magnetic bearings in a rotor model: assembly with (non-)collocated sensors and statics under
//! integral action (errata E13).

use crate::common::assert_rel;
use rotordyn::support::magnetic::Axis;
use rotordyn::*;

const G: f64 = 10.0;

/// A 0.2 m shaft of 10 elements, a disk at node 5, AMBs (Table 1, 3 A) at nodes 2 and 8, or
/// pins there.
fn rotor(amb: bool, sensor_of_first: usize) -> Rotor {
    let b = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.2, 0.035, &Material::paper_steel()).with_elements(10))
        .disk(5, Disk::paper())
        .gravity([0.0, -G, 0.0]);
    let bearing = || MagneticBearing::paper_table1(3.0).unwrap();
    if amb {
        b.support_with_sensor(2, sensor_of_first, bearing())
            .support(8, bearing())
    } else {
        b.pinned(2).pinned(8)
    }
    .build()
    .unwrap()
}

#[test]
fn integral_action_holds_the_sensors_and_carries_the_pin_reactions() {
    let amb = rotor(true, 2);
    let sol = Statics::new(&amb).solve().unwrap();
    let pins = Statics::new(&rotor(false, 2)).solve().unwrap();
    for (s, node) in [(0, 2), (1, 8)] {
        assert!(sol.displacements[node][1].abs() < 1e-15);
        let pin = pins
            .constraint_reactions
            .iter()
            .find(|r| r.node == node && r.dof == Dof::Y);
        assert_rel(sol.support_forces[s][1], pin.unwrap().value, 1e-9);
        // The coil current carries the load W = −F: i_c = W / k_i.
        let bearing = MagneticBearing::paper_table1(3.0).unwrap();
        let i_c = bearing
            .control_current(Axis::Y, -sol.support_forces[s][1], 0.0)
            .unwrap();
        assert_rel(
            i_c,
            -sol.support_forces[s][1] / bearing.current_stiffness(),
            1e-14,
        );
        assert!(i_c < 0.0 && i_c.abs() < bearing.bias_current());
    }
    assert_rel(sol.displacements[5][1], pins.displacements[5][1], 1e-9);
}

#[test]
fn frozen_coefficients_sag_by_the_load_over_k_amb() {
    // The paper's treatment: K_amb(838) ≈ 1.434e7 N/m, so ≈ 2.8 µm per 40 N (errata E13).
    let amb = rotor(true, 2);
    let frozen = Statics::new(&amb)
        .support_model(StaticSupportModel::FrozenAt { frequency: 838.0 })
        .solve()
        .unwrap();
    let k = MagneticBearing::paper_table1(3.0)
        .unwrap()
        .coefficients(838.0)
        .unwrap();
    for (s, node) in [(0, 2), (1, 8)] {
        let f = frozen.support_forces[s][1];
        assert_rel(frozen.displacements[node][1], -f / k.stiffness[1][1], 1e-10);
        assert!(frozen.displacements[node][1] < -1e-6);
    }
    let carried: f64 = frozen.support_forces.iter().map(|f| f[1]).sum();
    assert_rel(carried, amb.total_mass() * G, 1e-10);
}

#[test]
fn non_collocated_sensor_is_held_and_the_force_acts_at_the_actuator() {
    // Sensor of the first bearing at node 1, actuator at node 2.
    let amb = rotor(true, 1);
    let sol = Statics::new(&amb).solve().unwrap();
    assert!(sol.displacements[1][1].abs() < 1e-15, "sensor held");
    assert!(sol.displacements[2][1].abs() > 1e-9, "actuator moves");
    // Two forces at z = 0.04 m and 0.16 m carry the weight: equilibrium alone fixes them.
    let z = amb.node_positions();
    let weight = amb.total_mass() * G;
    let moment: f64 = amb
        .elements()
        .iter()
        .enumerate()
        .map(|(e, el)| el.mass() * G * (z[e] + z[e + 1]) / 2.0)
        .sum::<f64>()
        + Disk::paper().mass * G * z[5];
    let f2 = (moment - weight * z[2]) / (z[8] - z[2]);
    assert_rel(sol.support_forces[1][1], f2, 1e-9);
    assert_rel(sol.support_forces[0][1], weight - f2, 1e-9);
}

#[test]
fn support_matrices_put_k_x_on_the_actuator_and_the_rest_on_the_sensor() {
    let amb = rotor(true, 1);
    let bearing = MagneticBearing::paper_table1(3.0).unwrap();
    let c = bearing.equivalent_coefficients(Axis::X, 1047.0).unwrap();
    let (k, d) = amb.support_matrices(1047.0).unwrap();
    let (k, d) = (k.to_dense(), d.to_dense());
    let x = |node: usize| Dof::X.global(node);
    assert_rel(k[(x(2), x(2))], bearing.displacement_stiffness(), 1e-14);
    assert_rel(
        k[(x(2), x(1))],
        c.stiffness - bearing.displacement_stiffness(),
        1e-14,
    );
    assert_rel(d[(x(2), x(1))], c.damping, 1e-14);
    assert_eq!(d[(x(2), x(2))], 0.0);
    // Collocated: Eq. 12, K_amb and C_amb on the node's x and y.
    let y = |node: usize| Dof::Y.global(node);
    assert_rel(k[(x(8), x(8))], c.stiffness, 1e-14);
    assert_rel(k[(y(8), y(8))], c.stiffness, 1e-14);
    assert_rel(d[(y(8), y(8))], c.damping, 1e-14);
    assert!(
        amb.support_matrices(0.0).is_err(),
        "C_amb is undefined at ω = 0"
    );
}
