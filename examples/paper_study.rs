//! The paper study of Tang et al. (thermal → mechanical → rotordynamic), end to end.
//!
//! **Work in progress.** The full study (Campbell diagram, bias-current, speed and temperature
//! studies with figures) arrives with the later parts of the crate. For now this example builds
//! the paper's rotor (our reading of Table 1, see docs/theory.md and shared notes: 16 nodes,
//! disk at node 8, AMBs at nodes 5 and 10, counted from 1) on two Table 1 magnetic bearings,
//! prints the bearing coefficients at the study speeds, and the static state under gravity
//! (g = 10 m/s² as in the paper) both ways: with integral action holding the sensors (the
//! consistent model, errata E13) and with K_amb frozen at 838 rad/s (the paper's).

use rotordyn::support::magnetic::Axis;
use rotordyn::{
    Disk, MagneticBearing, Material, Rotor, RotorBuilder, ShaftSegment, StaticSupportModel, Statics,
};

/// The paper rotor at bias current `ib` \[A\].
fn paper_rotor(ib: f64) -> rotordyn::Result<Rotor> {
    let steel = Material::paper_steel();
    // (length, diameter, elements) of L1..L6 [m]; 15 elements, 16 nodes.
    let segments = [
        (0.015, 0.020, 1),
        (0.008, 0.025, 1),
        (0.060, 0.035, 4),
        (0.070, 0.035, 5),
        (0.020, 0.030, 2),
        (0.027, 0.050, 2),
    ];
    let builder = segments.iter().fold(RotorBuilder::new(), |b, &(l, d, n)| {
        b.shaft(ShaftSegment::solid(l, d, &steel).with_elements(n))
    });
    builder
        .disk(7, Disk::paper())
        .support(4, MagneticBearing::paper_table1(ib)?)
        .support(9, MagneticBearing::paper_table1(ib)?)
        .gravity([0.0, -10.0, 0.0])
        .build()
}

fn main() -> Result<(), rotordyn::Error> {
    let ib = 3.0;
    let rotor = paper_rotor(ib)?;
    let amb = MagneticBearing::paper_table1(ib)?;
    let shaft_mass: f64 = rotor.elements().iter().map(|e| e.mass()).sum();
    println!("rotordyn paper study: work in progress (modal and response analyses pending).");
    println!(
        "paper rotor: {} nodes, {} elements, shaft mass {shaft_mass:.4} kg, total {:.4} kg",
        rotor.n_nodes(),
        rotor.elements().len(),
        rotor.total_mass()
    );
    println!(
        "AMB (Table 1, Ib = {ib} A): k_x = {:.5e} N/m, k_i = {:.5} N/A",
        amb.displacement_stiffness(),
        amb.current_stiffness()
    );
    for omega in [628.0, 838.0, 1047.0, 1257.0] {
        let c = amb.equivalent_coefficients(Axis::X, omega)?;
        println!(
            "  omega = {omega:6.0} rad/s: K_amb = {:.4e} N/m, C_amb = {:.4e} N s/m",
            c.stiffness, c.damping
        );
    }

    let consistent = Statics::new(&rotor).solve()?;
    let frozen = Statics::new(&rotor)
        .support_model(StaticSupportModel::FrozenAt { frequency: 838.0 })
        .solve()?;
    println!("static state under gravity (node numbers from 1):");
    println!("  node   y consistent [m]   y frozen at 838 rad/s [m]");
    for (node, (a, b)) in consistent
        .displacements
        .iter()
        .zip(&frozen.displacements)
        .enumerate()
    {
        println!("  {:4}   {:+.4e}        {:+.4e}", node + 1, a[1], b[1]);
    }
    for (s, at) in rotor.supports().iter().enumerate() {
        let force = consistent.support_forces[s][1];
        let current = amb.control_current(Axis::Y, -force, 0.0)?;
        println!(
            "  AMB at node {}: carries {force:.3} N with coil control current {current:+.4} A \
             (bias {ib} A); frozen model sags {:.3} um there",
            at.node + 1,
            -frozen.displacements[at.node][1] * 1e6
        );
    }
    Ok(())
}
