//! The paper's AMB–rotor from heat to bending (issue "thermal"): steady temperature fields at
//! ambient 100, 300, 500 and 700 °C from Table 1's coil losses and heat-transfer coefficients,
//! the heat flowing into the rotor, and the restrained thermal moments at the AMB sections.
//!
//! Each case is solved twice: with the rotor at standstill (the field the paper's FE model
//! describes, a hot spot fixed under the hot coils A1, A2) and spinning at 838 rad/s in the
//! stator frame (the spin smears the hot spot: thermal skin depth √(2a/Ω) ≈ 0.16 mm).
//!
//! Writes to `target/thermal_field/` (or the directory given as the first argument):
//! `field_<T>C.csv` (cells r, z, T0, Re T1, Im T1 of the standstill field) and
//! `moments_<T>C.csv` (z, m_x, m_y per node, both frames).
//!
//! ```text
//! cargo run --release --example thermal_field [-- OUT_DIR]
//! ```

use rotordyn::thermal::{Frame, ThermalSections, ThermalSolution};
use rotordyn::{Rotor, paper};
use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

fn moments(rotor: &Rotor, field: &ThermalSolution) -> rotordyn::Result<Vec<[f64; 2]>> {
    let load = ThermalSections::new(paper::REFERENCE_TEMPERATURE).thermal_load(rotor, field)?;
    Ok(load.moments().iter().map(|m| [m.m_x, m.m_y]).collect())
}

fn main() -> Result<(), Box<dyn Error>> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/thermal_field"), PathBuf::from);
    std::fs::create_dir_all(&out)?;
    let rotor = paper::rotor(3.0)?;
    let speed = 838.0;
    println!(
        "paper AMB-rotor, Table 1 losses (A1, A2: 4.1e6 W/m^3; A3-A8: 1.65e5 W/m^3), rotor h = {} W/(m^2 K)",
        paper::ROTOR_CONVECTION
    );
    println!(
        "{:>7} {:>11} | {:>9} {:>9} {:>8} {:>10} | moments at the AMB nodes {:?}, m_x [N m]",
        "ambient",
        "frame",
        "mean [C]",
        "max [C]",
        "Q [W]",
        "|Q1| [W]",
        paper::AMB_NODES
    );
    for ambient in [100.0, 300.0, 500.0, 700.0] {
        let mut csv = String::from("z,m_x_standstill,m_y_standstill,m_x_spinning,m_y_spinning\n");
        let mut per_frame = Vec::new();
        for (name, frame) in [
            ("standstill", Frame::Rotor),
            ("838 rad/s", Frame::Stator { speed }),
        ] {
            let field = paper::thermal_problem(&rotor, ambient, frame)?.solve()?;
            let q = field.heat_into_rotor();
            let m = moments(&rotor, &field)?;
            println!(
                "{ambient:>7} {name:>11} | {:>9.2} {:>9.2} {:>8.3} {:>10.3} | {:>10.4} {:>10.4}",
                field.mean_temperature(),
                field.max_temperature(),
                q.mean,
                q.first.norm(),
                m[paper::AMB_NODES[0]][0],
                m[paper::AMB_NODES[1]][0],
            );
            if matches!(frame, Frame::Rotor) {
                let cells = field.cells();
                let mut text = String::from("r,z,t0,t1_re,t1_im\n");
                for i in 0..cells.r.len() {
                    writeln!(
                        text,
                        "{},{},{},{},{}",
                        cells.r[i], cells.z[i], cells.t0[i], cells.t1_re[i], cells.t1_im[i]
                    )?;
                }
                std::fs::write(out.join(format!("field_{ambient}C.csv")), text)?;
            }
            per_frame.push(m);
        }
        for (k, z) in rotor.node_positions().iter().enumerate() {
            let [a, b] = [&per_frame[0][k], &per_frame[1][k]];
            writeln!(csv, "{z},{},{},{},{}", a[0], a[1], b[0], b[1])?;
        }
        std::fs::write(out.join(format!("moments_{ambient}C.csv")), csv)?;
    }
    println!("CSV written to {}", out.display());
    Ok(())
}
