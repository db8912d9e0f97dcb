//! The paper study of Tang et al. (thermal → mechanical → rotordynamic), end to end.
//!
//! **Work in progress.** The forced responses (bias-current, speed and temperature studies) and
//! the figures arrive with the later parts of the crate. For now this example runs, on the
//! paper's rotor (our reading of Table 1: 16 nodes, disk at node 8, AMBs at nodes 5 and 10,
//! counted from 1; see `rotordyn::paper`) on two Table 1 magnetic bearings at 3 A:
//!
//! 1. the bearing coefficients at the study speeds (the content of Fig. 8 is in the
//!    `amb_coefficients` example);
//! 2. the static state under gravity (g = 10 m/s²) with integral action holding the sensors
//!    (the consistent model, errata E13) and with K_amb frozen at 838 rad/s (the paper's);
//! 3. the modes at 0 and 838 rad/s with the exact AMB closed loop and with the paper's frozen
//!    coefficients, and the stability verdicts of both (errata E14).

use rotordyn::support::magnetic::Axis;
use rotordyn::{MagneticBearing, Modal, StaticSupportModel, Statics, SupportPolicy, paper};

fn main() -> Result<(), rotordyn::Error> {
    let ib = 3.0;
    let rotor = paper::rotor(ib)?;
    let amb = MagneticBearing::paper_table1(ib)?;
    let shaft_mass: f64 = rotor.elements().iter().map(|e| e.mass()).sum();
    println!("rotordyn paper study: work in progress (forced responses and figures pending).");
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
    println!("static state under gravity at the disk (node 8):");
    println!(
        "  consistent (sensors held): y = {:+.4e} m; frozen K_amb(838): y = {:+.4e} m",
        consistent.displacements[paper::DISK_NODE][1],
        frozen.displacements[paper::DISK_NODE][1]
    );
    for (s, at) in rotor.supports().iter().enumerate() {
        let force = consistent.support_forces[s][1];
        let current = amb.control_current(Axis::Y, -force, 0.0)?;
        println!(
            "  AMB at node {}: carries {force:.3} N with coil control current {current:+.4} A; \
             the frozen model sags {:.3} um there",
            at.node + 1,
            -frozen.displacements[at.node][1] * 1e6
        );
    }

    for (speed, policy, label) in [
        (0.0, SupportPolicy::Exact, "exact closed loop"),
        (838.0, SupportPolicy::Exact, "exact closed loop"),
        (
            838.0,
            SupportPolicy::RunningSpeed,
            "frozen K_amb, C_amb (paper)",
        ),
    ] {
        let sol = Modal::new(&rotor)
            .speed(speed)
            .modes(40)
            .policy(policy)
            .solve()?;
        println!(
            "modes at {speed} rad/s, {label}: largest Re(lambda) = {:.1} 1/s, {}",
            sol.stability.max_real_part,
            if sol.stability.stable {
                "stable"
            } else {
                "UNSTABLE"
            }
        );
        for m in sol.modes.iter().take(6) {
            println!(
                "  {:10.2} rad/s  zeta {:+.4}  log dec {:+.4}  {}",
                m.damped_frequency,
                m.damping_ratio,
                m.log_dec,
                m.whirl.name()
            );
        }
        if let Some(i) = sol.stability.least_damped {
            let m = &sol.modes[i];
            println!(
                "  least damped: {:.2} rad/s, zeta {:+.4} ({})",
                m.damped_frequency,
                m.damping_ratio,
                m.whirl.name()
            );
        }
    }
    Ok(())
}
