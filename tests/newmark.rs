//! Newmark-β integrator against closed-form references.
//!
//! References used below, for `m a + c v + k x = F0 cos ωt`:
//! - exact steady state `x(t) = Re(X e^{iωt})`, `X = F0 / (k − mω² + icω)`;
//! - discrete steady state of average acceleration (γ = 1/2, β = 1/4). The scheme is the
//!   trapezoidal rule on `x' = v`, `v' = a` with the equation of motion enforced at every
//!   `t_n`. Insert `x_n = X zⁿ`, `v_n = V zⁿ`, `a_n = A zⁿ`, `z = e^{iωΔt}`:
//!   `X (z − 1) = Δt/2 (z + 1) V` gives `V = (2/Δt)(z − 1)/(z + 1) X = i ω_h X` with
//!   `ω_h = (2/Δt) tan(ωΔt/2)`, likewise `A = i ω_h V = −ω_h² X`, and the equation of motion
//!   at the samples gives `(k − mω_h² + icω_h) X = F0`: the continuous response at `ω_h`,
//!   sampled at the true times `t_n`. The same holds per DOF for matrices.
//! - free undamped vibration: one step multiplies `(x, v)` by a rotation of angle
//!   `θ = 2 arctan(ωΔt/2)`, so `x_n = x0 cos(nθ)` for `v0 = 0`, the energy is conserved and
//!   `T_num / T = ωΔt / θ`.

#![allow(clippy::needless_range_loop)] // index loops over DOFs read as the formulas

use crate::common::sparse;
use num_complex::Complex64 as C64;
use rotordyn::{Error, GlobalMatrix, HarmonicLoad, Newmark};
use std::f64::consts::PI;

fn scalar(v: f64) -> GlobalMatrix {
    sparse(1, &[(0, 0, v)])
}

fn no_load(_t: f64, _f: &mut [f64]) {}

/// Damped SDOF of the harmonic tests: m = 1, k = 100 (ω_n = 10), ζ = 0.1, ω = 7, F0 = 1.
const SDOF: (f64, f64, f64, f64) = (1.0, 2.0, 100.0, 7.0);

fn sdof_amplitude(w: f64) -> C64 {
    let (m, c, k, _) = SDOF;
    1.0 / C64::new(k - m * w * w, c * w)
}

/// Max error over the last period of a run to t = 40 s (transient e^{-t} gone) from rest.
fn sdof_steady_error(dt: f64) -> f64 {
    let (m, c, k, w) = SDOF;
    let steps = (40.0 / dt).round() as usize;
    let r = Newmark::new(&scalar(m), &scalar(c), &scalar(k))
        .unwrap()
        .time_step(dt)
        .run(steps, move |t: f64, f: &mut [f64]| f[0] = (w * t).cos())
        .unwrap();
    let x = sdof_amplitude(w);
    let period = 2.0 * PI / w;
    r.times
        .iter()
        .zip(&r.displacements[0])
        .filter(|(t, _)| **t >= 40.0 - period)
        .map(|(&t, &xn)| (xn - (x * C64::from_polar(1.0, w * t)).re).abs())
        .fold(0.0, f64::max)
        / x.norm()
}

#[test]
fn harmonic_steady_state_converges_at_second_order() {
    let e: Vec<f64> = [0.02, 0.01, 0.005]
        .into_iter()
        .map(sdof_steady_error)
        .collect();
    let p1 = (e[0] / e[1]).log2();
    let p2 = (e[1] / e[2]).log2();
    println!("SDOF steady-state errors {e:?}, orders {p1:.4} {p2:.4}");
    assert!(e[0] < 1e-2, "{e:?}");
    for p in [p1, p2] {
        assert!((p - 2.0).abs() < 0.2, "order {p}, errors {e:?}");
    }
}

#[test]
fn discrete_steady_state_is_kept_to_round_off() {
    let (m, c, k, w) = SDOF;
    let dt = 0.05; // ωΔt = 0.35: ω_h differs from ω by 1 %
    let wh = 2.0 / dt * (w * dt / 2.0).tan();
    let x = sdof_amplitude(wh);
    let v = C64::new(0.0, wh) * x;
    let r = Newmark::new(&scalar(m), &scalar(c), &scalar(k))
        .unwrap()
        .time_step(dt)
        .initial(vec![x.re], vec![v.re])
        .record_velocities(true)
        .run(4000, move |t: f64, f: &mut [f64]| f[0] = (w * t).cos())
        .unwrap();
    let mut worst = 0.0f64;
    for (i, &t) in r.times.iter().enumerate() {
        let z = C64::from_polar(1.0, w * t);
        worst = worst.max((r.displacements[0][i] - (x * z).re).abs() / x.norm());
        worst = worst.max((r.velocities[0][i] - (v * z).re).abs() / v.norm());
    }
    assert!(worst < 1e-10, "relative deviation {worst:e}");
    // the exact steady state is not kept: the test can tell them apart
    let exact = sdof_amplitude(w);
    assert!((exact - x).norm() / x.norm() > 1e-3);

    // the library's own discrete steady-state start is the same state
    let load = HarmonicLoad {
        omega: w,
        cos: vec![1.0],
        sin: vec![0.0],
    };
    let nm = Newmark::new(&scalar(m), &scalar(c), &scalar(k))
        .unwrap()
        .time_step(dt)
        .steady_state(&load, true);
    let s = nm.start(load.clone()).unwrap();
    assert!((s.displacement()[0] - x.re).abs() < 1e-13 * x.norm());
    assert!((s.velocity()[0] - v.re).abs() < 1e-13 * v.norm());
    assert!((s.acceleration()[0] - (-wh * wh * x).re).abs() < 1e-12 * wh * wh * x.norm());
    let r2 = nm.run(400, load).unwrap();
    for (a, b) in r2.displacements[0].iter().zip(&r.displacements[0]) {
        assert!((a - b).abs() < 1e-12 * x.norm());
    }
}

#[test]
fn free_vibration_conserves_energy_and_elongates_the_period() {
    let (m, k) = (2.0, 2.0 * (2.0 * PI).powi(2)); // ω = 2π, T = 1 s
    let w = (k / m).sqrt();
    for wdt in [0.3, 1.0] {
        let dt = wdt / w;
        let periods = 1000.0;
        let steps = (periods / dt).ceil() as usize;
        let r = Newmark::new(&scalar(m), &sparse(1, &[]), &scalar(k))
            .unwrap()
            .time_step(dt)
            .initial(vec![0.01], vec![0.0])
            .record_velocities(true)
            .run(steps, no_load)
            .unwrap();
        let (x, v) = (&r.displacements[0], &r.velocities[0]);
        let e0 = 0.5 * k * x[0] * x[0];
        let drift = x
            .iter()
            .zip(v)
            .map(|(x, v)| ((0.5 * k * x * x + 0.5 * m * v * v) / e0 - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(drift < 1e-12, "ωΔt = {wdt}: energy drift {drift:e}");
        // zero crossings by linear interpolation
        let crossings: Vec<f64> = (1..x.len())
            .filter(|&i| x[i - 1].signum() != x[i].signum())
            .map(|i| r.times[i - 1] + dt * x[i - 1] / (x[i - 1] - x[i]))
            .collect();
        // least-squares slope of crossing time against crossing index: half the period
        let nc = crossings.len() as f64;
        let kbar = (nc - 1.0) / 2.0;
        let tbar = crossings.iter().sum::<f64>() / nc;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (i, t) in crossings.iter().enumerate() {
            sxy += (i as f64 - kbar) * (t - tbar);
            sxx += (i as f64 - kbar).powi(2);
        }
        let t_num = 2.0 * sxy / sxx;
        let ratio = t_num / (2.0 * PI / w);
        let expected = wdt / (2.0 * (wdt / 2.0).atan());
        println!("ωΔt = {wdt}: T_num/T = {ratio:.8}, predicted {expected:.8}, drift {drift:e}");
        assert!(
            (ratio - expected).abs() < 5e-6,
            "ωΔt = {wdt}: {ratio} vs {expected}"
        );
        assert!(ratio - 1.0 > 5e-3);
    }
}

/// Fixed–fixed chain of 3 equal masses and 4 equal springs, optional dampers in the
/// springs' places: ω_j = 2√(k/m) sin(jπ/8), φ_j = [sin(jπ/4), sin(2jπ/4), sin(3jπ/4)].
fn chain(m: f64, k: f64, c: f64) -> (GlobalMatrix, GlobalMatrix, GlobalMatrix) {
    let tri = |s: f64| {
        let mut e = Vec::new();
        for i in 0..3 {
            e.push((i, i, 2.0 * s));
            if i + 1 < 3 {
                e.push((i, i + 1, -s));
                e.push((i + 1, i, -s));
            }
        }
        sparse(3, &e)
    };
    let mm = sparse(3, &[(0, 0, m), (1, 1, m), (2, 2, m)]);
    (mm, if c == 0.0 { sparse(3, &[]) } else { tri(c) }, tri(k))
}

#[test]
fn three_mass_chain_free_modes_follow_the_discrete_closed_form() {
    let (m, k) = (0.5, 800.0);
    let (mm, cc, kk) = chain(m, k, 0.0);
    let dt = 2e-3;
    for j in 1..=3 {
        let wj = 2.0 * (k / m).sqrt() * (j as f64 * PI / 8.0).sin();
        let phi: Vec<f64> = (1..=3)
            .map(|i| (i as f64 * j as f64 * PI / 4.0).sin())
            .collect();
        let r = Newmark::new(&mm, &cc, &kk)
            .unwrap()
            .time_step(dt)
            .initial(phi.clone(), vec![0.0; 3])
            .run(1000, no_load)
            .unwrap();
        let theta = 2.0 * (wj * dt / 2.0).atan();
        let (mut discrete, mut continuous) = (0.0f64, 0.0f64);
        for (n, &t) in r.times.iter().enumerate() {
            for i in 0..3 {
                let x = r.displacements[i][n];
                discrete = discrete.max((x - phi[i] * (n as f64 * theta).cos()).abs());
                continuous = continuous.max((x - phi[i] * (wj * t).cos()).abs());
            }
        }
        // global phase error after N steps ≈ N (ωΔt)³/12
        let phase = 1000.0 * (wj * dt).powi(3) / 12.0;
        assert!(discrete < 1e-10, "mode {j}: {discrete:e}");
        assert!(
            continuous < 1.02 * phase && continuous > 0.3 * phase,
            "mode {j}: {continuous:e} vs {phase:e}"
        );
    }
}

/// Dense complex Gaussian elimination with partial pivoting, for the references.
fn solve_complex(mut a: Vec<Vec<C64>>, mut b: Vec<C64>) -> Vec<C64> {
    let n = b.len();
    for p in 0..n {
        let piv = (p..n)
            .max_by(|&i, &j| a[i][p].norm().total_cmp(&a[j][p].norm()))
            .unwrap();
        a.swap(p, piv);
        b.swap(p, piv);
        for i in p + 1..n {
            let f = a[i][p] / a[p][p];
            for j in p..n {
                let apj = a[p][j];
                a[i][j] -= f * apj;
            }
            let bp = b[p];
            b[i] -= f * bp;
        }
    }
    for p in (0..n).rev() {
        let s: C64 = (p + 1..n).map(|j| a[p][j] * b[j]).sum();
        b[p] = (b[p] - s) / a[p][p];
    }
    b
}

#[test]
fn three_mass_chain_harmonic_response() {
    let (m, k, c) = (0.5, 800.0, 1.5);
    let (mm, cc, kk) = chain(m, k, c);
    let (w, dt) = (45.0, 4e-3);
    let (fc, fs) = (vec![1.0, 0.0, -0.5], vec![0.0, 2.0, 0.0]);
    let amplitude = |s: f64| {
        let d = |mv: f64, kv: f64, cv: f64| C64::new(kv - s * s * mv, s * cv);
        let mut a = vec![vec![C64::new(0.0, 0.0); 3]; 3];
        for i in 0..3 {
            a[i][i] = d(m, 2.0 * k, 2.0 * c);
            if i + 1 < 3 {
                a[i][i + 1] = d(0.0, -k, -c);
                a[i + 1][i] = d(0.0, -k, -c);
            }
        }
        let f: Vec<C64> = (0..3).map(|i| C64::new(fc[i], -fs[i])).collect();
        solve_complex(a, f)
    };
    let load = HarmonicLoad {
        omega: w,
        cos: fc.clone(),
        sin: fs.clone(),
    };
    // discrete steady state from the independent reference: kept to round-off
    let wh = 2.0 / dt * (w * dt / 2.0).tan();
    let xh = amplitude(wh);
    let x0: Vec<f64> = xh.iter().map(|x| x.re).collect();
    let v0: Vec<f64> = xh.iter().map(|x| (C64::new(0.0, wh) * x).re).collect();
    let scale = xh.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let r = Newmark::new(&mm, &cc, &kk)
        .unwrap()
        .time_step(dt)
        .initial(x0.clone(), v0.clone())
        .run(3000, load.clone())
        .unwrap();
    for (n, &t) in r.times.iter().enumerate() {
        let z = C64::from_polar(1.0, w * t);
        for i in 0..3 {
            let e = (r.displacements[i][n] - (xh[i] * z).re).abs();
            assert!(e < 1e-10 * scale, "DOF {i} at t = {t}: {e:e}");
        }
    }
    // the library's discrete steady-state start agrees with the reference
    let s = Newmark::new(&mm, &cc, &kk)
        .unwrap()
        .time_step(dt)
        .steady_state(&load, true);
    let s = s.start(load.clone()).unwrap();
    for i in 0..3 {
        assert!((s.displacement()[i] - x0[i]).abs() < 1e-12 * scale);
        assert!((s.velocity()[i] - v0[i]).abs() < 1e-12 * scale * wh);
    }
    // from the exact steady state, the run stays within the O(Δt²) frequency shift of it
    let xe = amplitude(w);
    let r = Newmark::new(&mm, &cc, &kk)
        .unwrap()
        .time_step(dt)
        .steady_state(&load, false)
        .run(3000, load)
        .unwrap();
    let shift = xe
        .iter()
        .zip(&xh)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    for (n, &t) in r.times.iter().enumerate() {
        let z = C64::from_polar(1.0, w * t);
        for i in 0..3 {
            let e = (r.displacements[i][n] - (xe[i] * z).re).abs();
            assert!(
                e < 3.0 * shift,
                "DOF {i} at t = {t}: {e:e} vs shift {shift:e}"
            );
        }
    }
    assert!(shift < 2e-2 * scale);
}

#[test]
fn static_start_stays_at_rest() {
    let (mm, cc, kk) = chain(0.5, 800.0, 1.5);
    let f = [3.0, -1.0, 2.0];
    let r = Newmark::new(&mm, &cc, &kk)
        .unwrap()
        .time_step(1e-3)
        .static_start()
        .run(200, move |_t: f64, out: &mut [f64]| out.copy_from_slice(&f))
        .unwrap();
    // K x = f for the chain (k = 800): x = K⁻¹ f by hand
    // (K = 800 tridiag(−1, 2, −1), whose inverse is tridiag's (1/4)[[3,2,1],[2,4,2],[1,2,3]])
    let x = [9.0 / 3200.0, 6.0 / 3200.0, 7.0 / 3200.0];
    for i in 0..3 {
        for &xn in &r.displacements[i] {
            assert!((xn - x[i]).abs() < 1e-12 * x[i], "{xn} vs {}", x[i]);
        }
    }
}

#[test]
fn decimation_and_output_selection_give_the_same_numbers() {
    let (mm, cc, kk) = chain(0.5, 800.0, 1.5);
    let nm = Newmark::new(&mm, &cc, &kk)
        .unwrap()
        .time_step(1e-3)
        .initial(vec![0.01, 0.0, -0.02], vec![0.0, 1.0, 0.0])
        .record_velocities(true)
        .record_accelerations(true);
    let load = |t: f64, f: &mut [f64]| f[1] = (30.0 * t).sin();
    let full = nm.run(100, load).unwrap();
    // By default only the displacements are kept, the same numbers.
    let lean = nm
        .clone()
        .record_velocities(false)
        .record_accelerations(false)
        .run(100, load)
        .unwrap();
    assert_eq!(lean.displacements, full.displacements);
    assert!(lean.velocities.is_empty() && lean.accelerations.is_empty());
    assert_eq!(full.velocities.len(), 3);
    let part = nm
        .clone()
        .output_dofs(vec![2, 0])
        .decimation(7)
        .run(100, load)
        .unwrap();
    assert_eq!(full.dofs, vec![0, 1, 2]);
    assert_eq!(part.dofs, vec![2, 0]);
    assert_eq!(part.times.len(), 100 / 7 + 1);
    for (s, &i) in part.times.iter().enumerate() {
        let n = 7 * s;
        assert_eq!(i, full.times[n]);
        for (k, &d) in part.dofs.iter().enumerate() {
            assert_eq!(part.displacements[k][s], full.displacements[d][n]);
            assert_eq!(part.velocities[k][s], full.velocities[d][n]);
            assert_eq!(part.accelerations[k][s], full.accelerations[d][n]);
        }
    }
    // the stepping API is the same integration
    let mut s = nm.start(load).unwrap();
    for _ in 0..100 {
        s.step().unwrap();
    }
    assert_eq!(s.step_count(), 100);
    assert_eq!(s.displacement()[1], full.displacements[1][100]);
}

#[test]
fn hook_forces_enter_the_step() {
    // a state-independent hook is the same as a load
    let (mm, cc, kk) = chain(0.5, 800.0, 1.5);
    let nm = Newmark::new(&mm, &cc, &kk).unwrap().time_step(1e-3);
    let a = nm
        .run(300, |t: f64, f: &mut [f64]| f[0] = (20.0 * t).cos())
        .unwrap();
    let b = nm
        .run_with_hook(
            300,
            no_load,
            |t: f64, _x: &[f64], _v: &[f64], f: &mut [f64]| f[0] += (20.0 * t).cos(),
        )
        .unwrap();
    assert_eq!(a, b);
    // half of the SDOF stiffness moved into an explicit hook: close to the full system
    let (m, k) = (1.0, 100.0);
    let dt = 1e-3;
    let full = Newmark::new(&scalar(m), &sparse(1, &[]), &scalar(k))
        .unwrap()
        .time_step(dt)
        .initial(vec![1.0], vec![0.0])
        .run(1000, no_load)
        .unwrap();
    let split = Newmark::new(&scalar(m), &sparse(1, &[]), &scalar(k / 2.0))
        .unwrap()
        .time_step(dt)
        .initial(vec![1.0], vec![0.0])
        .run_with_hook(
            1000,
            no_load,
            |_t: f64, x: &[f64], _v: &[f64], f: &mut [f64]| f[0] -= k / 2.0 * x[0],
        )
        .unwrap();
    let e = (split.displacements[0][1000] - full.displacements[0][1000]).abs();
    assert!(e < 1e-2 && e > 0.0, "{e}");
}

#[test]
fn invalid_inputs_are_rejected() {
    let (mm, cc, kk) = chain(0.5, 800.0, 1.5);
    let nm = Newmark::new(&mm, &cc, &kk).unwrap();
    let param = |r: rotordyn::Result<rotordyn::Response>| match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert!(param(nm.clone().run(1, no_load)).contains("time step")); // unset
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(param(nm.clone().time_step(dt).run(1, no_load)).contains("time step"));
    }
    let nm = nm.time_step(1e-3);
    assert!(param(nm.clone().beta(0.0).run(1, no_load)).contains("beta"));
    assert!(param(nm.clone().gamma(-0.1).run(1, no_load)).contains("gamma"));
    assert!(param(nm.clone().gamma(f64::NAN).run(1, no_load)).contains("gamma"));
    assert!(param(nm.clone().decimation(0).run(1, no_load)).contains("decimation"));
    assert!(param(nm.clone().divergence_bound(f64::NAN).run(1, no_load)).contains("bound"));
    assert!(param(nm.clone().output_dofs(vec![0, 3]).run(1, no_load)).contains("output DOF"));
    let nan = nm
        .clone()
        .initial(vec![0.0, f64::NAN, 0.0], vec![0.0; 3])
        .run(1, no_load);
    assert!(param(nan).contains("initial displacement: DOF 1"));
    let short = nm
        .clone()
        .initial(vec![0.0; 3], vec![0.0; 2])
        .run(1, no_load);
    assert!(param(short).contains("initial velocity"));
    assert!(
        param(Newmark::new(&mm, &cc, &sparse(2, &[])).map(|_| Default::default())).contains("K")
    );
    // a DOF with no mass, damping or stiffness: singular effective matrix
    let z = sparse(2, &[(0, 0, 1.0)]);
    let r = Newmark::new(&z, &z, &z)
        .unwrap()
        .time_step(1e-3)
        .run(1, no_load);
    assert!(matches!(r, Err(Error::Singular { .. })), "{r:?}");
    // massless DOF without a given initial acceleration; fine with one
    let m = sparse(2, &[(0, 0, 1.0)]);
    let k = sparse(2, &[(0, 0, 1.0), (1, 1, 1.0)]);
    let nm = Newmark::new(&m, &sparse(2, &[]), &k)
        .unwrap()
        .time_step(1e-3);
    assert!(matches!(nm.run(1, no_load), Err(Error::Singular { .. })));
    assert!(
        nm.initial_acceleration(vec![0.0; 2])
            .run(1, no_load)
            .is_ok()
    );
}

#[test]
fn divergence_says_when_and_where() {
    // x'' = x: x = cosh t from x0 = 1 passes 1e3 at t = acosh(1e3) = 7.6 s
    let (m, k) = (
        sparse(2, &[(0, 0, 1.0), (1, 1, 1.0)]),
        sparse(2, &[(0, 0, 1.0), (1, 1, -1.0)]),
    );
    let dt = 1e-3;
    let r = Newmark::new(&m, &sparse(2, &[]), &k)
        .unwrap()
        .time_step(dt)
        .divergence_bound(1e3)
        .initial(vec![1.0, 1.0], vec![0.0; 2])
        .run(100_000, no_load);
    match r {
        Err(Error::Diverged {
            time,
            step,
            dof,
            value,
        }) => {
            assert_eq!(dof, 1);
            assert!(value > 1e3 && value < 1.01e3, "{value}");
            assert!((time - 1e3f64.acosh()).abs() < 2.0 * dt, "{time}");
            assert!((time - step as f64 * dt).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // a non-finite value from a hook stops the run as well, without a bound
    let r = Newmark::new(&m, &sparse(2, &[]), &sparse(2, &[(0, 0, 1.0), (1, 1, 1.0)]))
        .unwrap()
        .time_step(dt)
        .run_with_hook(
            10,
            no_load,
            |t: f64, _x: &[f64], _v: &[f64], f: &mut [f64]| {
                if t > 4.5e-3 {
                    f[0] = f64::INFINITY
                }
            },
        );
    match r {
        Err(Error::Diverged {
            step, dof, value, ..
        }) => {
            assert_eq!((step, dof), (5, 0));
            assert!(!value.is_finite());
        }
        other => panic!("{other:?}"),
    }
}

/// A damped chain of `n` masses with springs to the `b` nearest neighbours (banded, SPD):
/// `(M, C, K)` with the DOFs numbered through `p`.
fn permuted_chain(n: usize, b: usize, p: impl Fn(usize) -> usize) -> [GlobalMatrix; 3] {
    let band = |d: f64, o: f64| {
        let mut e = Vec::new();
        for i in 0..n {
            e.push((p(i), p(i), d));
            for k in 1..=b.min(n - 1 - i) {
                let v = -o / k as f64;
                e.extend([(p(i), p(i + k), v), (p(i + k), p(i), v)]);
            }
        }
        sparse(n, &e)
    };
    [band(1.0, 0.05), band(40.0, 10.0), band(8e6, 1e6)]
}

#[test]
fn band_and_sparse_factorizations_integrate_alike() {
    // Node order is banded (banded LU); the scrambled order is not (sparse LU, general
    // products). The responses agree DOF by DOF.
    let n = 60;
    let scramble = |i: usize| (37 * i) % n;
    let run = |[m, c, k]: [GlobalMatrix; 3], p: &dyn Fn(usize) -> usize| {
        let x0: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 * 0.3).sin()).collect();
        let mut x = vec![0.0; n];
        for i in 0..n {
            x[p(i)] = x0[i];
        }
        let r = Newmark::new(&m, &c, &k)
            .unwrap()
            .time_step(1e-4)
            .initial(x, vec![0.0; n])
            .run(300, |t: f64, f: &mut [f64]| f[p(7)] = (2e3 * t).sin())
            .unwrap();
        (0..n)
            .map(|i| r.displacements[p(i)].clone())
            .collect::<Vec<_>>()
    };
    let banded = run(permuted_chain(n, 3, |i| i), &|i| i);
    let scrambled = run(permuted_chain(n, 3, scramble), &scramble);
    let scale = banded
        .iter()
        .flatten()
        .fold(0.0, |a: f64, v| a.max(v.abs()));
    for (a, b) in banded.iter().flatten().zip(scrambled.iter().flatten()) {
        assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
    }
}
