//! The paper study of Tang et al. (thermal → mechanical → rotordynamic), end to end.
//!
//! **Work in progress.** The full study (AMB coefficients, Campbell diagram, bias-current,
//! speed and temperature studies with figures) arrives with the later parts of the crate. For
//! now this example builds the paper's shaft–disk model (our reading of Table 1, see
//! docs/theory.md), prints its layout and mass, and its static sag under gravity (g = 10 m/s²
//! as in the paper) with the two AMB nodes held rigidly in place of the bearings.

use rotordyn::{Disk, Material, RotorBuilder, ShaftSegment, Statics};

fn main() -> Result<(), rotordyn::Error> {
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
    let rotor = builder
        .disk(7, Disk::paper())
        .pinned(4)
        .pinned(9)
        .gravity([0.0, -10.0, 0.0])
        .build()?;

    let shaft_mass: f64 = rotor.elements().iter().map(|e| e.mass()).sum();
    println!("rotordyn paper study: work in progress (modal, AMB and response analyses pending).");
    println!(
        "paper rotor: {} nodes, {} elements",
        rotor.n_nodes(),
        rotor.elements().len()
    );
    let z_mm: Vec<String> = rotor
        .node_positions()
        .iter()
        .map(|z| format!("{:.1}", z * 1e3))
        .collect();
    println!("node positions [mm]: {}", z_mm.join(", "));
    println!(
        "shaft mass {shaft_mass:.4} kg, total with disk {:.4} kg",
        rotor.total_mass()
    );

    let sol = Statics::new(&rotor).solve()?;
    println!("static sag with rigid supports at nodes 5 and 10 (1-based):");
    for (node, u) in sol.displacements.iter().enumerate() {
        println!(
            "  node {:2}: y = {:+.4e} m, theta_x = {:+.4e} rad",
            node + 1,
            u[1],
            u[3]
        );
    }
    for r in &sol.constraint_reactions {
        println!(
            "  reaction at node {} along {}: {:.3} N",
            r.node + 1,
            r.dof.name(),
            r.value
        );
    }
    Ok(())
}
