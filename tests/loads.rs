//! Load vectors (unbalance, thermal moments) and Rayleigh damping against closed forms.

use crate::common::{assert_rel, steel};
use rotordyn::*;

const L: f64 = 0.8;
const D: f64 = 0.04;

fn ei() -> f64 {
    steel().youngs_modulus * CircularSection::solid(D).second_moment()
}

fn shaft(pieces: &[(f64, usize)]) -> RotorBuilder {
    let total: f64 = pieces.iter().map(|p| p.0).sum();
    pieces.iter().fold(RotorBuilder::new(), |b, &(w, n)| {
        b.shaft(ShaftSegment::solid(L * w / total, D, &steel()).with_elements(n))
    })
}

const MESHES: [&[(f64, usize)]; 3] = [&[(1.0, 2)], &[(1.0, 8)], &[(0.3, 1), (0.2, 3), (0.5, 2)]];

/// Static solution under a global load vector only.
fn solve(rotor: &Rotor, f: &[f64]) -> StaticSolution {
    let loads = f.chunks(5).enumerate().map(|(node, c)| NodalLoad {
        node,
        load: [c[0], c[1], c[2], c[3], c[4]],
    });
    loads
        .fold(Statics::new(rotor).gravity(false), |s, l| s.load(l))
        .solve()
        .unwrap()
}

fn midspan(rotor: &Rotor) -> usize {
    rotor
        .node_positions()
        .iter()
        .position(|z| (z - L / 2.0).abs() < 1e-12)
        .unwrap()
}

#[test]
fn uniform_gradient_bows_toward_the_hot_side_without_support_reactions() {
    // ΔT across D along +y: κ = αΔT/D; free bow between two supports κL²/8 toward +y.
    let (alpha, dt) = (1.2e-5, 50.0);
    let kappa = alpha * dt / D;
    for mesh in [
        &[(1.0, 2)][..],
        &[(1.0, 8)],
        &[(0.25, 1), (0.25, 3), (0.5, 2)],
    ] {
        for k in [1e5, 1e9] {
            let b = shaft(mesh);
            let n = 1 + mesh.iter().map(|p| p.1).sum::<usize>();
            let rotor = b
                .support(0, LinearBearing::isotropic(k, 0.0).unwrap())
                .support(n - 1, LinearBearing::isotropic(k, 0.0).unwrap())
                .build()
                .unwrap();
            let m = vec![ThermalMoment::from_curvature(ei(), 0.0, kappa); n];
            let f = ThermalLoad::at_nodes(&rotor, m)
                .unwrap()
                .vector(&rotor)
                .unwrap();
            let sol = solve(&rotor, &f);
            assert_rel(
                sol.displacements[midspan(&rotor)][1],
                kappa * L * L / 8.0,
                1e-9,
            );
            for force in &sol.support_forces {
                assert!(
                    force[1].abs() < 1e-9 * ei() * kappa / L,
                    "reaction {force:?}"
                );
            }
        }
    }
}

#[test]
fn cantilever_takes_the_free_thermal_curvature() {
    let kappa = 3e-3;
    for mesh in MESHES {
        let rotor = shaft(mesh).clamped(0).build().unwrap();
        let tip = rotor.n_nodes() - 1;
        let m = vec![ThermalMoment::from_curvature(ei(), kappa, kappa); rotor.n_nodes()];
        let sol = solve(
            &rotor,
            &ThermalLoad::at_nodes(&rotor, m)
                .unwrap()
                .vector(&rotor)
                .unwrap(),
        );
        let u = sol.displacements[tip];
        assert_rel(u[1], -kappa * L * L / 2.0, 1e-9); // y'' = −κ
        assert_rel(u[3], kappa * L, 1e-9); // θx = −y'
        assert_rel(u[0], -kappa * L * L / 2.0, 1e-9); // x'' = −κ
        assert_rel(u[4], -kappa * L, 1e-9); // θy = x'
    }
}

#[test]
fn linearly_varying_moment_on_a_simply_supported_shaft() {
    // m_x = M0 z / L: y'' = −M0 z/(L EI), mid-span M0 L²/(16 EI), on any mesh.
    let m0 = 30.0;
    for mesh in [
        &[(1.0, 2)][..],
        &[(1.0, 6)],
        &[(0.5, 1), (0.2, 1), (0.3, 3)],
    ] {
        let b = shaft(mesh);
        let n = 1 + mesh.iter().map(|p| p.1).sum::<usize>();
        let rotor = b.pinned(0).pinned(n - 1).build().unwrap();
        let m: Vec<ThermalMoment> = rotor
            .node_positions()
            .iter()
            .map(|z| ThermalMoment {
                m_x: m0 * z / L,
                m_y: 0.0,
            })
            .collect();
        let sol = solve(
            &rotor,
            &ThermalLoad::at_nodes(&rotor, m)
                .unwrap()
                .vector(&rotor)
                .unwrap(),
        );
        assert_rel(
            sol.displacements[midspan(&rotor)][1],
            m0 * L * L / (16.0 * ei()),
            1e-9,
        );
    }
}

/// Net force and net moment (about the origin) of a load vector in the y–z plane.
fn net_y(rotor: &Rotor, f: &[f64]) -> (f64, f64) {
    let z = rotor.node_positions();
    let force: f64 = (0..rotor.n_nodes()).map(|n| f[5 * n + 1]).sum();
    // Moment about +x of F_y at z: −z F_y; plus the nodal moments on θx.
    let moment: f64 = (0..rotor.n_nodes())
        .map(|n| f[5 * n + 3] - z[n] * f[5 * n + 1])
        .sum();
    (force, moment)
}

#[test]
fn printed_eq16_reproduces_its_formula_and_leaves_a_net_moment() {
    let rotor = shaft(&[(1.0, 5)]).build().unwrap();
    let m: Vec<ThermalMoment> = (0..6)
        .map(|i| ThermalMoment {
            m_x: 10.0 + 3.0 * i as f64,
            m_y: -2.0 * i as f64,
        })
        .collect();
    let paper = ThermalLoad::at_nodes(&rotor, m.clone())
        .unwrap()
        .model(ThermalLoadModel::PaperEq16)
        .vector(&rotor)
        .unwrap();
    assert_eq!(paper[3], 0.0);
    for n in 1..6 {
        assert_eq!(paper[Dof::ThetaX.global(n)], m[n - 1].m_x - m[n].m_x);
        assert_eq!(paper[Dof::ThetaY.global(n)], m[n - 1].m_y - m[n].m_y);
    }
    let (_, net_paper) = net_y(&rotor, &paper);
    assert_rel(net_paper, m[0].m_x - m[5].m_x, 1e-12);
    let consistent = ThermalLoad::at_nodes(&rotor, m)
        .unwrap()
        .vector(&rotor)
        .unwrap();
    let (force, moment) = net_y(&rotor, &consistent);
    assert!(
        force.abs() < 1e-9 && moment.abs() < 1e-9,
        "{force} {moment}"
    );
}

#[test]
fn rotor_fixed_bow_turns_with_the_shaft() {
    let rotor = shaft(&[(1.0, 4)]).build().unwrap();
    let m = vec![ThermalMoment { m_x: 5.0, m_y: 1.0 }; 5];
    let fixed = ThermalLoad::at_nodes(&rotor, m)
        .unwrap()
        .frame(ThermalFrame::RotorFixed);
    let (stat, harm) = fixed.static_and_harmonic(&rotor).unwrap();
    assert!(stat.iter().all(|v| *v == 0.0));
    let speed = 300.0;
    // At t = 0 the load is the stator-fixed one of the same moments.
    let f0: Vec<f64> = harm.iter().map(|h| h.re).collect();
    let reference = fixed.vector(&rotor).unwrap();
    for (a, b) in f0.iter().zip(&reference) {
        assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()));
    }
    // A quarter turn later the moment direction (m_y, m_x) has turned by 90°: (−m_x, m_y).
    let quarter = ThermalLoad::at_nodes(
        &rotor,
        vec![
            ThermalMoment {
                m_x: 1.0,
                m_y: -5.0
            };
            5
        ],
    )
    .unwrap()
    .vector(&rotor)
    .unwrap();
    let t = std::f64::consts::FRAC_PI_2 / speed;
    for (i, h) in harm.iter().enumerate() {
        let v = (h * num_complex::Complex64::from_polar(1.0, speed * t)).re;
        assert!((v - quarter[i]).abs() < 1e-9 * (1.0 + quarter[i].abs()));
    }
}

#[test]
fn unbalance_forces_follow_eq13() {
    let rotor = shaft(&[(1.0, 4)]).build().unwrap();
    let u = Unbalance::disk(2, 4.8, 5e-5, 0.3);
    let load = UnbalanceLoad::new(&rotor, vec![u]).unwrap();
    let (speed, t) = (838.0, 1.234e-3);
    let mut f = vec![0.0; rotor.n_dofs()];
    load.add_at(speed, t, &mut f).unwrap();
    let a = 4.8 * 5e-5 * speed * speed;
    assert_rel(f[Dof::X.global(2)], a * (speed * t + 0.3).cos(), 1e-14);
    assert_rel(f[Dof::Y.global(2)], a * (speed * t + 0.3).sin(), 1e-14);
    let amp = load.amplitudes(rotor.n_dofs(), speed).unwrap();
    let e = num_complex::Complex64::from_polar(1.0, speed * t);
    for (fi, ai) in f.iter().zip(&amp) {
        assert!((fi - (ai * e).re).abs() < 1e-9);
    }
    assert!(UnbalanceLoad::new(&rotor, vec![Unbalance::disk(9, 1.0, 1e-4, 0.0)]).is_err());
    assert!(UnbalanceLoad::new(&rotor, vec![Unbalance::disk(1, f64::NAN, 1e-4, 0.0)]).is_err());
}

#[test]
fn rayleigh_coefficients_give_the_requested_ratios() {
    let (w1, x1, w2, x2) = (1352.5, 0.02, 2199.4, 0.03);
    let r = RayleighDamping::from_ratios(w1, x1, w2, x2).unwrap();
    assert_rel(r.ratio_at(w1), x1, 1e-13);
    assert_rel(r.ratio_at(w2), x2, 1e-13);
    // The paper's form of η (Section 2.4).
    let eta_paper = 2.0 * (x2 / w2 - x1 / w1) / (1.0 / (w2 * w2) - 1.0 / (w1 * w1));
    assert_rel(r.eta, eta_paper, 1e-12);
    assert!(RayleighDamping::from_ratios(w1, x1, w1, x2).is_err());
    assert!(RayleighDamping::from_ratios(-1.0, x1, w2, x2).is_err());
    // From the paper rotor's first two distinct undamped frequencies (AMB at 838 rad/s).
    let rotor = paper::rotor(3.0).unwrap();
    let (r, [f1, f2]) = RayleighDamping::from_rotor(&rotor, 838.0, 0.02, 0.03).unwrap();
    assert!(
        (f1 - 1352.54).abs() < 0.01 && (f2 - 2199.38).abs() < 0.01,
        "{f1} {f2}"
    );
    let c = r
        .matrix(&rotor, RayleighBasis::Structural)
        .unwrap()
        .to_dense();
    let (m, k) = (
        rotor.mass_matrix().unwrap().to_dense(),
        rotor.stiffness_matrix().unwrap().to_dense(),
    );
    let i = Dof::X.global(paper::DISK_NODE);
    assert_rel(c[(i, i)], r.eta * m[(i, i)] + r.beta * k[(i, i)], 1e-12);
    let paper_c = r
        .matrix(&rotor, RayleighBasis::WithSupportsAt { frequency: 838.0 })
        .unwrap()
        .to_dense();
    let j = Dof::X.global(paper::AMB_NODES[0]);
    let k_amb = MagneticBearing::paper_table1(3.0)
        .unwrap()
        .coefficients(838.0)
        .unwrap();
    assert_rel(
        paper_c[(j, j)] - c[(j, j)],
        r.beta * k_amb.stiffness[0][0],
        1e-9,
    );
}
