//! Post-processing: spectra, orbits and orbit ellipses against independent references.

use crate::common::assert_rel;
use num_complex::Complex64;
use proptest::prelude::*;
use rotordyn::post::{Ellipse, Orbit, OrbitWhirl, STRAIGHT_TOLERANCE, Spectrum, Window};
use rotordyn::*;
use std::f64::consts::{FRAC_PI_2, PI};

const J: Complex64 = Complex64::new(0.0, 1.0);

/// `n` samples at step `dt` of `dc + Σ a cos(ω t + φ)` over `(a, ω, φ)`.
fn signal(n: usize, dt: f64, dc: f64, parts: &[(f64, f64, f64)]) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            dc + parts
                .iter()
                .map(|&(a, w, p)| a * (w * t + p).cos())
                .sum::<f64>()
        })
        .collect()
}

/// Asymptotic Hann response at `d` bins from a line, relative to its centre:
/// sinc(d)/(1 − d²) (the DTFT of the periodic Hann window for large N).
fn hann_response(d: f64) -> f64 {
    let sinc = if d == 0.0 {
        1.0
    } else {
        (PI * d).sin() / (PI * d)
    };
    sinc / (1.0 - d * d)
}

// ---------------------------------------------------------------- spectrum

#[test]
fn on_bin_sines_and_dc_are_recovered_exactly_without_a_window() {
    // 1024 samples over 0.5 s: Δω = 4π rad/s; components on bins 10, 37 and 200.
    let (n, dt) = (1024, 0.5 / 1024.0);
    let dw = 2.0 * PI / (n as f64 * dt);
    let parts = [
        (1.5, 10.0 * dw, 0.3),
        (0.25, 37.0 * dw, -2.0),
        (0.8, 200.0 * dw, 1.1),
    ];
    let x = signal(n, dt, 0.7, &parts);
    let s = Spectrum::of(&x, dt, Window::Rectangular).unwrap();
    assert_eq!(s.frequencies.len(), n / 2 + 1);
    assert_eq!(s.amplitudes.len(), n / 2 + 1);
    assert_rel(s.resolution(), dw, 1e-15);
    assert_rel(s.frequencies[37], 37.0 * dw, 1e-15);
    assert!((s.amplitudes[0] - 0.7).abs() < 1e-12);
    assert!((s.mean - 0.7).abs() < 1e-12);
    for &(a, w, _) in &parts {
        assert!((s.amplitude_at(w).unwrap() - a).abs() < 1e-12);
        // The nearest bin is used: a quarter bin off still reads the same line.
        assert_eq!(
            s.amplitude_at(w + 0.25 * dw).unwrap(),
            s.amplitude_at(w).unwrap()
        );
    }
    for (k, a) in s.amplitudes.iter().enumerate() {
        if ![0, 10, 37, 200].contains(&k) {
            assert!(a.abs() < 1e-12, "bin {k}: {a}");
        }
    }
    let p = s.dominant().unwrap();
    assert_eq!(p.bin, 10);
    assert_rel(p.frequency, 10.0 * dw, 1e-15);
    assert!((p.amplitude - 1.5).abs() < 1e-12);
    assert!((p.interpolated_frequency - p.frequency).abs() < 1e-9 * dw);
}

#[test]
fn every_window_reads_on_bin_amplitudes_exactly_and_odd_lengths_work() {
    for window in [
        Window::Rectangular,
        Window::Hann,
        Window::Hamming,
        Window::Blackman,
        Window::FlatTop,
    ] {
        for n in [999, 1000] {
            let dt = 1e-3;
            let dw = 2.0 * PI / (n as f64 * dt);
            // Bins 20 and 60 are farther apart than any window's band.
            let x = signal(n, dt, 0.0, &[(2.0, 20.0 * dw, 0.4), (0.5, 60.0 * dw, 2.5)]);
            let s = Spectrum::of(&x, dt, window).unwrap();
            assert_eq!(s.amplitudes.len(), n / 2 + 1);
            assert!((s.amplitudes[20] - 2.0).abs() < 1e-12, "{window:?} N={n}");
            assert!((s.amplitudes[60] - 0.5).abs() < 1e-12, "{window:?} N={n}");
            assert_eq!(s.dominant().unwrap().bin, 20);
            // The coherent gain is the window's mean.
            let w = Spectrum::of(&vec![1.0; n], dt, window).unwrap();
            assert!((w.amplitudes[0] - 1.0).abs() < 1e-12);
        }
    }
    assert_eq!(Window::Hann.coherent_gain(), 0.5);
    assert_eq!(Window::Hamming.coherent_gain(), 0.54);
    assert_eq!(Window::Blackman.coherent_gain(), 0.42);
    assert_eq!(Window::Rectangular.coherent_gain(), 1.0);
}

#[test]
fn the_nyquist_line_is_not_doubled() {
    let x: Vec<f64> = (0..64)
        .map(|i| 0.3 * if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let s = Spectrum::of(&x, 0.01, Window::Rectangular).unwrap();
    assert!((s.amplitudes[32] - 0.3).abs() < 1e-14);
    assert_rel(s.frequencies[32], s.nyquist(), 1e-15);
    assert!((s.ratio(s.nyquist()).unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn off_bin_hann_lines_follow_the_hann_scalloping() {
    // Bound: the nearest bin reads A·sinc(d)/(1 − d²) for an offset d ≤ ½ bin (≥ 0.8488 A,
    // −1.42 dB, at d = ½), to 1e-3 A for N = 4096 and a line 200 bins from DC and Nyquist.
    let (n, dt) = (4096, 1e-3);
    let dw = 2.0 * PI / (n as f64 * dt);
    for d in [0.1, 0.25, 0.4, 0.5] {
        let w = (300.0 + d) * dw;
        let x = signal(n, dt, 0.0, &[(1.0, w, 0.7)]);
        let s = Spectrum::of(&x, dt, Window::Hann).unwrap();
        let read = s.amplitude_at(w).unwrap();
        let expected = hann_response(d);
        assert!(
            (read - expected).abs() < 1e-3,
            "d = {d}: {read} vs {expected}"
        );
        assert!((8.0 / (3.0 * PI) - 1e-3..=1.0).contains(&read));
        let p = s.dominant().unwrap();
        assert!((p.interpolated_frequency - w).abs() < 0.1 * dw, "d = {d}");
        // Off a bin most of the power stays in the Hann band of ±1 bin.
        assert!(s.ratio(w).unwrap() > 0.98, "d = {d}");
    }
    // Flat top: amplitudes half-way between bins to 0.2 % (its scalloping is 0.11 %).
    let w = 300.5 * dw;
    let x = signal(n, dt, 0.0, &[(1.0, w, 0.7)]);
    let flat = Spectrum::of(&x, dt, Window::FlatTop).unwrap();
    let peak = flat.dominant().unwrap().amplitude;
    assert!((peak - 1.0).abs() < 2e-3, "flat top {peak}");
    // The rectangular window loses up to 2/π half-way between bins.
    let rect = Spectrum::of(&x, dt, Window::Rectangular).unwrap();
    assert!((rect.amplitude_at(w).unwrap() - 2.0 / PI).abs() < 1e-3);
}

#[test]
fn ratio_of_1x_is_one_for_a_pure_1x_and_the_rms_share_otherwise() {
    let (n, dt) = (2000, 5e-4);
    let dw = 2.0 * PI / (n as f64 * dt);
    let omega = 25.0 * dw;
    for window in [Window::Rectangular, Window::Hann, Window::FlatTop] {
        let pure = signal(n, dt, 3.0, &[(0.02, omega, 0.1)]);
        let s = Spectrum::of_zero_mean(&pure, dt, window).unwrap();
        assert!((s.ratio(omega).unwrap() - 1.0).abs() < 1e-12, "{window:?}");
        assert!((s.mean - 3.0).abs() < 1e-12);
        let mixed = signal(
            n,
            dt,
            3.0,
            &[(0.02, omega, 0.1), (0.002, 2.0 * omega, -1.0)],
        );
        let s = Spectrum::of_zero_mean(&mixed, dt, window).unwrap();
        let expected = 1.0 / 1.01f64.sqrt();
        assert!(
            (s.ratio(omega).unwrap() - expected).abs() < 1e-12,
            "{window:?}"
        );
        assert!((s.ratio(2.0 * omega).unwrap() - 0.1 / 1.01f64.sqrt()).abs() < 1e-12);
        assert!(s.ratio(omega).unwrap() >= 0.95);
        assert_eq!(s.dominant().unwrap().bin, 25);
    }
    // A 1X of 1 with 0.4 of 3X is not dominated by 1X at 95 %.
    let x = signal(n, dt, 0.0, &[(1.0, omega, 0.0), (0.4, 3.0 * omega, 0.0)]);
    let s = Spectrum::of(&x, dt, Window::Hann).unwrap();
    assert!(s.ratio(omega).unwrap() < 0.95);
    // Nothing above DC: ratio 0, no dominant line.
    let s = Spectrum::of_zero_mean(&vec![2.0; 100], 0.1, Window::Hann).unwrap();
    assert_eq!(s.ratio(1.0).unwrap(), 0.0);
    assert_eq!(s.dominant(), None);
}

#[test]
fn rectangular_band_powers_sum_to_the_variance() {
    // Parseval: Σ_{k≥1} P_k equals the variance of the samples, so the ratios of all bins
    // squared sum to 1.
    let x: Vec<f64> = (0..301)
        .map(|i| ((i * i) % 17) as f64 - 0.3 * (i as f64).sqrt())
        .collect();
    let s = Spectrum::of(&x, 0.01, Window::Rectangular).unwrap();
    let sum: f64 = s.frequencies[1..]
        .iter()
        .map(|&w| s.ratio(w).unwrap().powi(2))
        .sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
}

#[test]
fn spectrum_errors() {
    use Error::InvalidParameter;
    let bad = |r: Result<Spectrum>| matches!(r, Err(InvalidParameter { .. }));
    assert!(bad(Spectrum::of(&[], 0.1, Window::Rectangular)));
    assert!(bad(Spectrum::of(
        &[1.0, f64::NAN, 2.0],
        0.1,
        Window::Rectangular
    )));
    assert!(bad(Spectrum::of(
        &[1.0, f64::INFINITY],
        0.1,
        Window::Rectangular
    )));
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(
            bad(Spectrum::of(&[1.0, 2.0, 3.0], dt, Window::Rectangular)),
            "{dt}"
        );
    }
    // Too short for the window: Hann needs 3 samples, flat top 9.
    assert!(bad(Spectrum::of(&[1.0, 2.0], 0.1, Window::Hann)));
    assert!(Spectrum::of(&[1.0, 2.0, 3.0], 0.1, Window::Hann).is_ok());
    assert!(bad(Spectrum::of(&[1.0; 8], 0.1, Window::FlatTop)));
    assert!(Spectrum::of(&[1.0; 9], 0.1, Window::FlatTop).is_ok());
    match Spectrum::of(&[1.0, 2.0, f64::NAN], 0.1, Window::Rectangular) {
        Err(InvalidParameter { field, .. }) => assert_eq!(field, "signal[2]"),
        other => panic!("{other:?}"),
    }
    // Frequencies outside the spectrum.
    let s = Spectrum::of(&[1.0, 2.0, 3.0, 4.0], 0.1, Window::Rectangular).unwrap();
    let nyquist = s.nyquist();
    assert!(s.amplitude_at(nyquist).is_ok());
    for w in [-1.0, f64::NAN, 1.6 * nyquist] {
        assert!(
            matches!(s.amplitude_at(w), Err(InvalidParameter { .. })),
            "{w}"
        );
        assert!(matches!(s.ratio(w), Err(InvalidParameter { .. })), "{w}");
    }
    // One sample: DC only.
    let one = Spectrum::of(&[5.0], 1.0, Window::Rectangular).unwrap();
    assert_eq!(one.amplitudes, vec![5.0]);
    assert_eq!(one.dominant(), None);
}

// ---------------------------------------------------------------- orbits

#[test]
fn orbit_of_a_sampled_ellipse_over_whole_periods() {
    // x = 1e-3 + 4e-5 cos θ, y = −2e-3 + 1e-5 sin θ over 3 periods in 300 samples.
    let n = 300;
    let theta = |i: usize| 2.0 * PI * 3.0 * i as f64 / n as f64;
    let x: Vec<f64> = (0..n).map(|i| 1e-3 + 4e-5 * theta(i).cos()).collect();
    let y: Vec<f64> = (0..n).map(|i| -2e-3 + 1e-5 * theta(i).sin()).collect();
    let o = Orbit::from_samples(&x, &y).unwrap();
    assert!((o.centre[0] - 1e-3).abs() < 1e-17);
    assert!((o.centre[1] + 2e-3).abs() < 1e-17);
    // θ passes through 0 and π (x extremes) and π/2, 3π/2 (y extremes): 100 samples a period.
    assert!((o.peak_to_peak[0] - 8e-5).abs() < 1e-18);
    assert!((o.peak_to_peak[1] - 2e-5).abs() < 1e-18);
    assert!((o.max_radius - 4e-5).abs() < 1e-18);
}

#[test]
fn orbit_errors() {
    use Error::InvalidParameter;
    let bad = |r: Result<Orbit>| matches!(r, Err(InvalidParameter { .. }));
    assert!(bad(Orbit::from_samples(&[], &[])));
    assert!(bad(Orbit::from_samples(&[1.0, 2.0], &[1.0])));
    assert!(bad(Orbit::from_samples(&[1.0, f64::NAN], &[1.0, 2.0])));
    assert!(bad(Orbit::from_samples(
        &[1.0, 2.0],
        &[1.0, f64::NEG_INFINITY]
    )));
    let one = Orbit::from_samples(&[1.0], &[2.0]).unwrap();
    assert_eq!(
        (one.centre, one.peak_to_peak, one.max_radius),
        ([1.0, 2.0], [0.0, 0.0], 0.0)
    );
}

/// The point of the orbit x = Re(X e^{jθ}), y = Re(Y e^{jθ}).
fn point(x: Complex64, y: Complex64, theta: f64) -> (f64, f64) {
    let e = Complex64::from_polar(1.0, theta);
    ((x * e).re, (y * e).re)
}

/// Brute force: the extremes of the radius over θ, by a fine grid refined by bisection on
/// the zero of d(r²)/dθ / 2 = x x' + y y' (the curve's own derivative); (largest radius, its
/// angle, smallest radius).
fn brute_force_axes(x: Complex64, y: Complex64) -> (f64, f64, f64) {
    let r = |t: f64| {
        let (a, b) = point(x, y, t);
        a.hypot(b)
    };
    let slope = |t: f64| {
        let (a, b) = point(x, y, t);
        let (da, db) = point(J * x, J * y, t);
        a * da + b * db
    };
    let extreme = |sign: f64| {
        let m = 3600;
        let step = 2.0 * PI / m as f64;
        let best = (0..m)
            .map(|i| i as f64 * step)
            .max_by(|a, b| (sign * r(*a)).total_cmp(&(sign * r(*b))))
            .unwrap();
        // sign·slope goes from + to − through the extreme.
        let (mut lo, mut hi) = (best - step, best + step);
        assert!(sign * slope(lo) >= 0.0 && sign * slope(hi) <= 0.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if sign * slope(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let t_max = extreme(1.0);
    let (a, b) = point(x, y, t_max);
    let mut angle = b.atan2(a);
    if angle > FRAC_PI_2 {
        angle -= PI;
    } else if angle <= -FRAC_PI_2 {
        angle += PI;
    }
    (r(t_max), angle, r(extreme(-1.0)))
}

/// Sense of travel by sampling: the sign of the area swept, ∮ (x dy − y dx) / 2.
fn swept_area(x: Complex64, y: Complex64) -> f64 {
    let m = 1000;
    (0..m)
        .map(|i| {
            let (t0, t1) = (
                2.0 * PI * i as f64 / m as f64,
                2.0 * PI * (i + 1) as f64 / m as f64,
            );
            let (a, b) = (point(x, y, t0), point(x, y, t1));
            0.5 * (a.0 * b.1 - a.1 * b.0)
        })
        .sum()
}

#[test]
fn ellipse_of_circles_and_a_straight_line() {
    let one = Complex64::new(1.0, 0.0);
    // X = 1, Y = −j: x = cos θ, y = sin θ, counter-clockwise.
    let f = Ellipse::from_amplitudes(2.0 * one, -2.0 * J);
    assert_eq!((f.major, f.minor, f.orientation), (2.0, 2.0, 0.0));
    assert_eq!((f.forward_radius, f.backward_radius), (2.0, 0.0));
    assert_eq!(f.whirl, OrbitWhirl::Forward);
    assert!(swept_area(2.0 * one, -2.0 * J) > 0.0);
    // X = 1, Y = +j: x = cos θ, y = −sin θ, clockwise.
    let b = Ellipse::from_amplitudes(one, J);
    assert_eq!((b.major, b.minor, b.orientation), (1.0, 1.0, 0.0));
    assert_eq!((b.forward_radius, b.backward_radius), (0.0, 1.0));
    assert_eq!(b.whirl, OrbitWhirl::Backward);
    assert!(swept_area(one, J) < 0.0);
    // In-phase x and y: a straight line at atan(0.5) from +x, semi-axis |(2, 1)|·0.7.
    let (x, y) = (
        Complex64::from_polar(1.4, 0.3),
        Complex64::from_polar(0.7, 0.3),
    );
    let l = Ellipse::from_amplitudes(x, y);
    assert!(l.minor.abs() < 1e-15);
    assert!((l.major - 0.7 * 5f64.sqrt()).abs() < 1e-15);
    assert!((l.orientation - 0.5f64.atan()).abs() < 1e-15);
    assert_eq!(l.whirl, OrbitWhirl::Straight);
    // Along y: orientation π/2 (the axis, not −π/2).
    let v = Ellipse::from_amplitudes(Complex64::new(0.0, 0.0), Complex64::from_polar(1.0, 2.0));
    assert!((v.orientation - FRAC_PI_2).abs() < 1e-15 && v.minor < 1e-15);
    // A point.
    let zero = Complex64::new(0.0, 0.0);
    let p = Ellipse::from_amplitudes(zero, zero);
    assert_eq!(
        (p.major, p.minor, p.whirl),
        (0.0, 0.0, OrbitWhirl::Straight)
    );
}

#[test]
fn ellipses_match_a_brute_force_sampling_of_the_curve() {
    let cases = [
        (
            Complex64::from_polar(3.0, 0.2),
            Complex64::from_polar(1.0, -1.1),
        ),
        (
            Complex64::from_polar(1.0, 2.5),
            Complex64::from_polar(2.0, 0.4),
        ),
        (
            Complex64::from_polar(0.5, -0.7),
            Complex64::from_polar(0.6, 2.2),
        ),
        (Complex64::new(1.0, 0.0), Complex64::new(0.3, -0.9)),
    ];
    for (x, y) in cases {
        let e = Ellipse::from_amplitudes(x, y);
        let (major, angle, minor) = brute_force_axes(x, y);
        assert!(
            (e.major - major).abs() < 1e-9,
            "{x} {y}: {} vs {major}",
            e.major
        );
        assert!(
            (e.minor - minor).abs() < 1e-9,
            "{x} {y}: {} vs {minor}",
            e.minor
        );
        let d = (e.orientation - angle).rem_euclid(PI);
        assert!(
            d.min(PI - d) < 1e-9,
            "{x} {y}: {} vs {angle}",
            e.orientation
        );
        assert!(e.orientation > -FRAC_PI_2 && e.orientation <= FRAC_PI_2);
        // Sense against the swept area and the modal analysis's h = Im(X conj Y).
        let area = swept_area(x, y);
        let h = (x * y.conj()).im;
        assert!(h.abs() > STRAIGHT_TOLERANCE * (x.norm_sqr() + y.norm_sqr()));
        let expected = if area > 0.0 {
            OrbitWhirl::Forward
        } else {
            OrbitWhirl::Backward
        };
        assert_eq!(e.whirl, expected, "{x} {y}");
        assert_eq!(h > 0.0, area > 0.0);
        // R_f² − R_b² = Im(X conj Y); the swept area is π a b with the sign of the sense.
        assert!((e.forward_radius.powi(2) - e.backward_radius.powi(2) - h).abs() < 1e-12);
        assert!((area.abs() - PI * e.major * e.minor).abs() < 1e-4 * area.abs());
    }
}

#[test]
fn ellipse_whirl_agrees_with_the_modal_whirl() {
    let steel = Material::paper_steel();
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(10))
        .disk(5, Disk::new(20.0, 0.1, 0.2))
        .support(0, LinearBearing::isotropic(1e7, 1e3).unwrap())
        .support(10, LinearBearing::isotropic(1e7, 1e3).unwrap())
        .build()
        .unwrap();
    let sol = Modal::new(&rotor).speed(500.0).modes(4).solve().unwrap();
    let mut seen = (false, false);
    for mode in &sol.modes {
        let nodes = Ellipse::per_node(&mode.shape).unwrap();
        assert_eq!(nodes.len(), 11);
        let largest = nodes.iter().map(|e| e.major).fold(0.0, f64::max);
        for e in nodes.iter().filter(|e| e.major > 1e-3 * largest) {
            match mode.whirl {
                Whirl::Forward => assert_eq!(e.whirl, OrbitWhirl::Forward),
                Whirl::Backward => assert_eq!(e.whirl, OrbitWhirl::Backward),
                Whirl::Mixed => {}
            }
            assert_eq!(Whirl::from(e.whirl), mode.whirl);
        }
        match mode.whirl {
            Whirl::Forward => seen.0 = true,
            Whirl::Backward => seen.1 = true,
            Whirl::Mixed => {}
        }
    }
    assert!(seen.0 && seen.1, "expected forward and backward modes");
}

#[test]
fn ellipse_per_node_errors() {
    use Error::InvalidParameter;
    let z = Complex64::new(0.0, 0.0);
    assert!(matches!(
        Ellipse::per_node(&[z; 7]),
        Err(InvalidParameter { .. })
    ));
    let mut shape = vec![z; 10];
    shape[6] = Complex64::new(0.0, f64::NAN);
    assert!(matches!(
        Ellipse::per_node(&shape),
        Err(InvalidParameter { .. })
    ));
    // NaN in an unused DOF (θx) is ignored; an empty shape has no nodes.
    shape[6] = z;
    shape[3] = Complex64::new(f64::NAN, 0.0);
    assert_eq!(Ellipse::per_node(&shape).unwrap().len(), 2);
    assert!(Ellipse::per_node(&[]).unwrap().is_empty());
}

// ---------------------------------------------------------------- properties

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_single_on_bin_sine_is_recovered(
        amplitude in 1e-6f64..1e3,
        phase in -PI..PI,
        bin in 1usize..100,
        n in 200usize..600,
        dt in 1e-5f64..1.0,
        offset in -1e3f64..1e3,
        hann in any::<bool>(),
    ) {
        let window = if hann { Window::Hann } else { Window::Rectangular };
        let w = 2.0 * PI * bin as f64 / (n as f64 * dt);
        let x = signal(n, dt, offset, &[(amplitude, w, phase)]);
        let s = Spectrum::of_zero_mean(&x, dt, window).unwrap();
        let scale = amplitude + offset.abs();
        prop_assert!((s.amplitude_at(w).unwrap() - amplitude).abs() <= 1e-11 * scale);
        prop_assert!((s.mean - offset).abs() <= 1e-11 * scale);
        let p = s.dominant().unwrap();
        prop_assert_eq!(p.bin, bin);
        prop_assert!((p.frequency - w).abs() <= 1e-12 * w);
        prop_assert!(s.ratio(w).unwrap() > 1.0 - 1e-9 * scale / amplitude);
    }

    #[test]
    fn arbitrary_finite_input_never_panics(
        x in prop::collection::vec(-1e300f64..1e300, 0..40),
        y in prop::collection::vec(-1e300f64..1e300, 0..40),
        dt in prop_oneof![Just(0.0), Just(-1.0), 1e-300f64..1e300],
        window in prop_oneof![
            Just(Window::Rectangular), Just(Window::Hann), Just(Window::Hamming),
            Just(Window::Blackman), Just(Window::FlatTop)
        ],
        f in -1e10f64..1e10,
        re in -1e300f64..1e300,
        im in -1e300f64..1e300,
    ) {
        if let Ok(s) = Spectrum::of(&x, dt, window) {
            let _ = (s.dominant(), s.amplitude_at(f), s.ratio(f));
            prop_assert_eq!(s.amplitudes.len(), x.len() / 2 + 1);
        }
        let _ = Spectrum::of_zero_mean(&x, dt, window);
        let _ = Orbit::from_samples(&x, &y);
        let _ = Ellipse::from_amplitudes(Complex64::new(re, im), Complex64::new(im, -re));
        let shape: Vec<Complex64> = x.iter().map(|v| Complex64::new(*v, re)).collect();
        let _ = Ellipse::per_node(&shape);
    }
}
