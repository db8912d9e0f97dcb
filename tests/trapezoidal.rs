//! The trapezoidal rule for `E ẏ = A y + f(t)` against its closed forms and against Newmark.

use crate::common::sparse;
use rotordyn::integrate::Trapezoidal;
use rotordyn::{Error, HarmonicLoad, Newmark};

#[test]
fn decay_follows_the_trapezoidal_amplification_factor_exactly() {
    // ẏ = −λ y: y_n = ((1 − λh/2) / (1 + λh/2))^n, a second-order approximation of e^{−λt}.
    let (lambda, h) = (3.0, 0.01);
    let r = Trapezoidal::new(&sparse(1, &[(0, 0, 1.0)]), &sparse(1, &[(0, 0, -lambda)]))
        .unwrap()
        .time_step(h)
        .initial(vec![1.0])
        .run(200, |_t: f64, _f: &mut [f64]| {})
        .unwrap();
    let g: f64 = (1.0 - lambda * h / 2.0) / (1.0 + lambda * h / 2.0);
    for (n, y) in r.states[0].iter().enumerate() {
        assert!((y - g.powi(n as i32)).abs() < 1e-14, "{n}");
    }
    let err = |h: f64| {
        let g: f64 = (1.0 - lambda * h / 2.0) / (1.0 + lambda * h / 2.0);
        (g.powf(1.0 / h) - (-lambda).exp()).abs()
    };
    let order = (err(0.02) / err(0.01)).log2();
    assert!((order - 2.0).abs() < 0.05, "{order}");
}

#[test]
fn it_is_newmark_average_acceleration_on_the_first_order_form() {
    // Two masses, springs and dampers: [x; v] with E = diag(I, M), A = [0, I; −K, −C].
    let m = sparse(2, &[(0, 0, 2.0), (1, 1, 1.0)]);
    let k = sparse(2, &[(0, 0, 3e4), (0, 1, -1e4), (1, 0, -1e4), (1, 1, 1e4)]);
    let c = sparse(2, &[(0, 0, 3.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 1.0)]);
    let e = sparse(4, &[(0, 0, 1.0), (1, 1, 1.0), (2, 2, 2.0), (3, 3, 1.0)]);
    let a = sparse(
        4,
        &[
            (0, 2, 1.0),
            (1, 3, 1.0),
            (2, 0, -3e4),
            (2, 1, 1e4),
            (3, 0, 1e4),
            (3, 1, -1e4),
            (2, 2, -3.0),
            (2, 3, 1.0),
            (3, 2, 1.0),
            (3, 3, -1.0),
        ],
    );
    let force = |t: f64| 10.0 * (40.0 * t).sin();
    let dt = 1e-3;
    let newmark = Newmark::new(&m, &c, &k)
        .unwrap()
        .time_step(dt)
        .initial(vec![1e-3, 0.0], vec![0.0, 0.1])
        .record_velocities(true)
        .run(2000, |t: f64, f: &mut [f64]| f[1] = force(t))
        .unwrap();
    let trapezoidal = Trapezoidal::new(&e, &a)
        .unwrap()
        .time_step(dt)
        .initial(vec![1e-3, 0.0, 0.0, 0.1])
        .output_states(vec![0, 1, 3])
        .run(2000, |t: f64, f: &mut [f64]| f[3] = force(t))
        .unwrap();
    for (i, dof) in [(0, 0), (1, 1)] {
        for (a, b) in trapezoidal.states[i]
            .iter()
            .zip(&newmark.displacements[dof])
        {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }
    for (a, b) in trapezoidal.states[2].iter().zip(&newmark.velocities[1]) {
        assert!((a - b).abs() < 1e-11, "{a} vs {b}");
    }
}

#[test]
fn the_discrete_steady_state_is_kept_to_round_off() {
    // ẏ = −y + cos ωt from the discrete steady state: the exact response at ω_h.
    let (w, h) = (2.0, 0.05);
    let load = HarmonicLoad {
        omega: w,
        cos: vec![1.0],
        sin: vec![0.0],
    };
    let r = Trapezoidal::new(&sparse(1, &[(0, 0, 1.0)]), &sparse(1, &[(0, 0, -1.0)]))
        .unwrap()
        .time_step(h)
        .steady_state(&load, true)
        .run(400, load.clone())
        .unwrap();
    let wh = 2.0 / h * (w * h / 2.0).tan();
    for (t, y) in r.times.iter().zip(&r.states[0]) {
        // Re(e^{iωt} / (1 + iω_h))
        let exact = ((w * t).cos() + wh * (w * t).sin()) / (1.0 + wh * wh);
        assert!((y - exact).abs() < 1e-13, "{t}: {y} vs {exact}");
    }
}

#[test]
fn algebraic_states_of_a_singular_e_are_allowed() {
    // ẏ1 = −y1, 0 = y1 − y2: y2 follows y1 at every step.
    let r = Trapezoidal::new(
        &sparse(2, &[(0, 0, 1.0)]),
        &sparse(2, &[(0, 0, -1.0), (1, 0, 1.0), (1, 1, -1.0)]),
    )
    .unwrap()
    .time_step(0.1)
    .initial(vec![1.0, 1.0])
    .run(50, |_t: f64, _f: &mut [f64]| {})
    .unwrap();
    for (a, b) in r.states[0].iter().zip(&r.states[1]) {
        assert!((a - b).abs() < 1e-15);
    }
}

#[test]
fn growth_past_the_bound_is_a_located_divergence() {
    // ẏ = y from 1: y_n = ((1 + h/2)/(1 − h/2))^n passes 1e3 at n = ⌈ln 1e3 / ln g⌉.
    let h = 0.01;
    let g: f64 = (1.0 + h / 2.0) / (1.0 - h / 2.0);
    let expected = (1e3f64.ln() / g.ln()).ceil() as usize;
    let err = Trapezoidal::new(&sparse(1, &[(0, 0, 1.0)]), &sparse(1, &[(0, 0, 1.0)]))
        .unwrap()
        .time_step(h)
        .initial(vec![1.0])
        .divergence_bound(1e3, 0..1)
        .run(10_000, |_t: f64, _f: &mut [f64]| {})
        .unwrap_err();
    let Error::Diverged {
        step,
        dof,
        value,
        time,
    } = err
    else {
        panic!("{err}")
    };
    assert_eq!((step, dof), (expected, 0));
    assert!(value > 1e3 && (time - expected as f64 * h).abs() < 1e-12);
}

#[test]
fn bad_input_is_a_named_error() {
    let one = sparse(1, &[(0, 0, 1.0)]);
    let base = || Trapezoidal::new(&one, &one).unwrap().time_step(0.1);
    let none = |_t: f64, _f: &mut [f64]| {};
    let field = |r: rotordyn::Result<rotordyn::integrate::StateHistory>| match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert!(field(base().time_step(0.0).run(1, none)).contains("time step"));
    assert!(field(base().time_step(f64::NAN).run(1, none)).contains("time step"));
    assert!(field(Trapezoidal::new(&one, &one).unwrap().run(1, none)).contains("time step"));
    assert!(field(base().decimation(0).run(1, none)).contains("decimation"));
    assert!(field(base().output_states(vec![1]).run(1, none)).contains("output"));
    assert!(field(base().divergence_bound(1.0, 0..2).run(1, none)).contains("bounded"));
    assert!(field(base().divergence_bound(0.0, 0..1).run(1, none)).contains("bound"));
    assert!(field(base().initial(vec![1.0, 2.0]).run(1, none)).contains("initial"));
    assert!(field(base().initial(vec![f64::NAN]).run(1, none)).contains("initial"));
    assert!(matches!(
        Trapezoidal::new(&one, &sparse(2, &[])),
        Err(Error::InvalidParameter { .. })
    ));
    // E − Δt/2 A = 0: no dynamics, no constraint.
    let zero = sparse(1, &[]);
    assert!(matches!(
        Trapezoidal::new(&zero, &zero)
            .unwrap()
            .time_step(0.1)
            .run(1, none),
        Err(Error::Singular { .. })
    ));
}
