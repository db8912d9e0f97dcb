//! Single-sided amplitude spectrum of a sampled signal (real FFT, `realfft`).

use super::check_samples;
use crate::error::{Error, Result, positive};
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// Window applied to the samples before the FFT.
///
/// All windows are the periodic ("DFT-even") generalized cosine windows of N samples,
/// `w[n] = Σ_m (−1)^m a_m cos(2π m n / N)`, n = 0 … N−1. Their mean over the N samples, the
/// *coherent gain*, is exactly `a_0` when N ≥ 2M + 1 (M the highest term), which
/// [`Spectrum::of`] requires. The amplitudes are divided by `Σ w[n]`, so a sinusoid on a bin
/// shows its true amplitude with every window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Window {
    /// No window, w = 1 (coherent gain 1). Exact amplitudes for components on a bin (whole
    /// periods in the record), strong leakage otherwise (scalloping down to 2/π = 0.637,
    /// −3.92 dB, half-way between bins).
    #[default]
    Rectangular,
    /// Hann, a = (0.5, 0.5) (coherent gain 0.5). Scalloping down to 8/(3π) = 0.849 (−1.42 dB)
    /// half-way between bins; main lobe ±2 bins.
    Hann,
    /// Hamming, a = (0.54, 0.46) (coherent gain 0.54). Scalloping down to about 0.82 (−1.75 dB).
    Hamming,
    /// Blackman, a = (0.42, 0.5, 0.08) (coherent gain 0.42). Scalloping down to about 0.88
    /// (−1.10 dB); main lobe ±3 bins.
    Blackman,
    /// Flat top (the five-term window of MATLAB's `flattopwin`), a = (0.21557895, 0.41663158,
    /// 0.277263158, 0.083578947, 0.006947368) (coherent gain 0.2156). Scalloping about
    /// 0.01 dB (0.11 %): accurate amplitudes of components between bins, at the price of a main lobe of
    /// ±5 bins.
    FlatTop,
}

impl Window {
    /// The cosine coefficients `a_0 … a_M`.
    fn coefficients(self) -> &'static [f64] {
        match self {
            Window::Rectangular => &[1.0],
            Window::Hann => &[0.5, 0.5],
            Window::Hamming => &[0.54, 0.46],
            Window::Blackman => &[0.42, 0.5, 0.08],
            Window::FlatTop => &[
                0.215_578_95,
                0.416_631_58,
                0.277_263_158,
                0.083_578_947,
                0.006_947_368,
            ],
        }
    }

    /// Coherent gain: the window's mean `a_0`, by which a windowed sinusoid's spectral line is
    /// reduced (and which [`Spectrum`] divides out).
    pub fn coherent_gain(self) -> f64 {
        self.coefficients()[0]
    }

    /// The highest cosine term M (0 for rectangular, 1 for Hann and Hamming, 2 for Blackman, 4
    /// for flat top). A sinusoid on bin k spreads over bins k − M … k + M exactly; off a bin,
    /// most of its power stays within these bins around the nearest one. [`Spectrum::ratio`]
    /// sums this band.
    pub fn half_width(self) -> usize {
        self.coefficients().len() - 1
    }

    /// Fewest samples the window accepts: 2M + 1.
    pub fn min_samples(self) -> usize {
        2 * self.half_width() + 1
    }

    /// `w[n]` of an N-sample periodic window.
    fn value(self, n: usize, len: usize) -> f64 {
        let x = 2.0 * PI * n as f64 / len as f64;
        self.coefficients()
            .iter()
            .enumerate()
            .map(|(m, a)| {
                let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
                sign * a * (m as f64 * x).cos()
            })
            .sum()
    }
}

/// The largest non-DC line of a [`Spectrum`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Index of the bin.
    pub bin: usize,
    /// Frequency of the bin, k Δω \[rad/s\].
    pub frequency: f64,
    /// Single-sided amplitude of the bin (signal units): the component's amplitude if it lies
    /// on the bin, reduced by the window's scalloping otherwise.
    pub amplitude: f64,
    /// Frequency refined by a parabola through the amplitudes of bins k − 1, k, k + 1,
    /// (k + p) Δω with p = ½(a₋ − a₊)/(a₋ − 2a₀ + a₊) clamped to ±½ \[rad/s\]. Equal to
    /// `frequency` for a component on a bin (symmetric neighbours); off a bin with the Hann
    /// window its error is below 0.1 Δω (tests).
    pub interpolated_frequency: f64,
}

/// Single-sided amplitude spectrum of a real signal sampled at a constant time step.
///
/// For samples `x[n]`, n = 0 … N−1, time step Δt and window `w`, with the DFT
/// `X_k = Σ_n w[n] x[n] e^{−2πj kn/N}`:
///
/// - bins k = 0 … ⌊N/2⌋ at `ω_k = k Δω`, `Δω = 2π/(N Δt)` \[rad/s\];
/// - amplitudes `a_k = c_k |X_k| / Σ_n w[n]`, with `c_k = 2` except `c_0 = 1` (DC) and, for
///   even N, `c_{N/2} = 1` (Nyquist).
///
/// So `A cos(ω_k t + φ)` with ω_k on a bin (a whole number k of periods in the record, 0 < k <
/// N/2) shows exactly A at bin k with every window, a constant c shows c at bin 0, and a cosine
/// at the Nyquist frequency shows its amplitude there (a sine there is sampled as zeros).
/// Off a bin the line is lowered by the window's scalloping and leaks into neighbouring bins
/// (see [`Window`]).
///
/// ```
/// # use rotordyn::post::{Spectrum, Window};
/// let dt = 1e-3; // 1000 samples over 1 s: Δω = 2π rad/s
/// let omega = 2.0 * std::f64::consts::PI * 50.0; // bin 50
/// let x: Vec<f64> = (0..1000).map(|n| 0.3 * (omega * n as f64 * dt).sin()).collect();
/// let s = Spectrum::of(&x, dt, Window::Rectangular)?;
/// assert!((s.amplitude_at(omega)? - 0.3).abs() < 1e-12);
/// assert_eq!(s.dominant().map(|p| p.bin), Some(50));
/// assert!((s.ratio(omega)? - 1.0).abs() < 1e-12);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies ω_k = k Δω, k = 0 … ⌊N/2⌋ \[rad/s\].
    pub frequencies: Vec<f64>,
    /// Single-sided amplitudes a_k (units of the signal), one per bin.
    pub amplitudes: Vec<f64>,
    /// Arithmetic mean of the samples as given (before any mean removal).
    pub mean: f64,
    /// Number of samples N.
    pub samples: usize,
    /// Time step Δt \[s\].
    pub time_step: f64,
    /// Window applied.
    pub window: Window,
}

impl Spectrum {
    /// Spectrum of `signal` sampled every `time_step` seconds, DC kept: bin 0 holds the
    /// windowed mean (the plain mean with [`Window::Rectangular`]).
    ///
    /// Errors ([`Error::InvalidParameter`]): no samples, a non-finite sample, a time step that
    /// is not finite and > 0, fewer samples than [`Window::min_samples`].
    pub fn of(signal: &[f64], time_step: f64, window: Window) -> Result<Spectrum> {
        Self::compute(signal, time_step, window, false)
    }

    /// As [`Spectrum::of`], with the mean subtracted before windowing, so that a large DC
    /// offset does not leak through the window into the lowest bins (bins 1 … M): use it for
    /// [`Spectrum::dominant`] and [`Spectrum::ratio`] of a response about a static deflection.
    /// [`Spectrum::mean`] still reports the mean removed.
    pub fn of_zero_mean(signal: &[f64], time_step: f64, window: Window) -> Result<Spectrum> {
        Self::compute(signal, time_step, window, true)
    }

    fn compute(
        signal: &[f64],
        time_step: f64,
        window: Window,
        remove_mean: bool,
    ) -> Result<Spectrum> {
        check_samples("signal", signal)?;
        let time_step = positive("time step", time_step)?;
        let n = signal.len();
        if n < window.min_samples() {
            return Err(Error::InvalidParameter {
                field: format!("signal: number of samples for the {window:?} window"),
                value: n as f64,
                reason: "too few: the window needs at least 2M + 1 samples (M its highest cosine term)",
            });
        }
        // Work in units of the largest sample so that sums cannot overflow.
        let scale = signal.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let bins = n / 2 + 1;
        let resolution = 2.0 * PI / (n as f64 * time_step);
        let frequencies: Vec<f64> = (0..bins).map(|k| k as f64 * resolution).collect();
        if scale == 0.0 {
            return Ok(Spectrum {
                frequencies,
                amplitudes: vec![0.0; bins],
                mean: 0.0,
                samples: n,
                time_step,
                window,
            });
        }
        let mean_scaled = signal.iter().map(|v| v / scale).sum::<f64>() / n as f64;
        let offset = if remove_mean { mean_scaled } else { 0.0 };
        let weights: Vec<f64> = (0..n).map(|i| window.value(i, n)).collect();
        let weight_sum: f64 = weights.iter().sum();
        let mut input: Vec<f64> = signal
            .iter()
            .zip(&weights)
            .map(|(v, w)| w * (v / scale - offset))
            .collect();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        let mut output = fft.make_output_vec();
        fft.process(&mut input, &mut output)
            .map_err(|e| Error::Numerical {
                what: "real FFT of the signal",
                reason: e.to_string(),
            })?;
        let amplitudes = output
            .iter()
            .enumerate()
            .map(|(k, x)| {
                let single = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
                single * x.norm() / weight_sum * scale
            })
            .collect();
        Ok(Spectrum {
            frequencies,
            amplitudes,
            mean: mean_scaled * scale,
            samples: n,
            time_step,
            window,
        })
    }

    /// Frequency resolution Δω = 2π/(N Δt) \[rad/s\].
    pub fn resolution(&self) -> f64 {
        2.0 * PI / (self.samples as f64 * self.time_step)
    }

    /// Nyquist frequency π/Δt \[rad/s\] (the last bin for even N; half a bin above it for odd N).
    pub fn nyquist(&self) -> f64 {
        PI / self.time_step
    }

    /// The bin nearest to `frequency` \[rad/s\], round(ω/Δω).
    ///
    /// Errors ([`Error::InvalidParameter`]): a frequency that is not finite, negative, or more
    /// than half a bin above the last bin.
    pub fn bin(&self, frequency: f64) -> Result<usize> {
        let k = (frequency / self.resolution()).round();
        if frequency.is_finite() && frequency >= 0.0 && k < self.amplitudes.len() as f64 {
            Ok(k as usize)
        } else {
            Err(Error::InvalidParameter {
                field: "spectrum frequency".into(),
                value: frequency,
                reason: "must be finite, >= 0 and within the spectrum (up to the Nyquist frequency)",
            })
        }
    }

    /// Amplitude at `frequency` \[rad/s\], e.g. the 1X component at the spin speed: the
    /// amplitude of the nearest bin, exact for a component on a bin and lowered by the window's
    /// scalloping off a bin (use [`Window::FlatTop`] for accurate amplitudes between bins).
    ///
    /// Errors as [`Spectrum::bin`].
    pub fn amplitude_at(&self, frequency: f64) -> Result<f64> {
        Ok(self.amplitudes[self.bin(frequency)?])
    }

    /// Largest line above DC (bins 1 … ⌊N/2⌋, the first of equal ones); `None` if there is
    /// no such bin (N ≤ 1) or the signal has no content above DC.
    ///
    /// With a window and the DC kept ([`Spectrum::of`]), a DC offset leaks into bins 1 … M:
    /// use [`Spectrum::of_zero_mean`].
    pub fn dominant(&self) -> Option<Peak> {
        let a = &self.amplitudes;
        let (bin, &amplitude) = a
            .iter()
            .enumerate()
            .skip(1)
            .reduce(|best, cur| if cur.1 > best.1 { cur } else { best })?;
        if amplitude <= 0.0 {
            return None;
        }
        let mut offset = 0.0;
        if bin + 1 < a.len() {
            let (lo, hi) = (a[bin - 1], a[bin + 1]);
            let curvature = lo - 2.0 * amplitude + hi;
            if curvature < 0.0 {
                offset = (0.5 * (lo - hi) / curvature).clamp(-0.5, 0.5);
            }
        }
        let resolution = self.resolution();
        Some(Peak {
            bin,
            frequency: bin as f64 * resolution,
            amplitude,
            interpolated_frequency: (bin as f64 + offset) * resolution,
        })
    }

    /// Mean-square content of bin k: a²/2 for a sinusoid's line, a² for DC and Nyquist.
    fn power(&self, k: usize) -> f64 {
        let a = self.amplitudes[k];
        if k == 0 || 2 * k == self.samples {
            a * a
        } else {
            0.5 * a * a
        }
    }

    /// Share of the component at `frequency` \[rad/s\] in the signal's fluctuation, as a ratio
    /// of RMS values:
    ///
    /// `ratio(ω) = sqrt( Σ_{k ∈ B(ω)} P_k / Σ_{k=1}^{⌊N/2⌋} P_k )`,
    ///
    /// with `P_k = a_k²/2` (a_k² at the Nyquist bin) and B(ω) the bins k₀ − M … k₀ + M around the
    /// nearest bin k₀ (M = [`Window::half_width`]), DC excluded. With the rectangular window the
    /// denominator is exactly the variance of the signal (Parseval), so the ratio is the RMS of
    /// the component over the RMS of the signal about its mean. A pure sinusoid on a bin gives 1
    /// with every window; `A₁ cos ω t + A₂ cos 2ωt` gives `A₁/sqrt(A₁² + A₂²)` (0.995 for
    /// A₂ = 0.1 A₁). A check "dominated by 1X (≥ 95 %)" is `ratio(Ω) >= 0.95`: the other
    /// components together have at most sqrt(1 − 0.95²) = 31 % of the 1X amplitude.
    ///
    /// Components closer than M + 1 bins to ω count as part of it. A spectrum with all a_k = 0
    /// above DC gives 0; note that a constant signal with its DC kept ([`Spectrum::of`]) has
    /// rounding noise of order 1e-16 × its mean in those bins, which this ratio does not
    /// ignore. Off a bin with the rectangular window the leakage lowers the ratio markedly:
    /// use a window (Hann) unless the record holds whole periods.
    ///
    /// Errors as [`Spectrum::bin`].
    pub fn ratio(&self, frequency: f64) -> Result<f64> {
        let k0 = self.bin(frequency)?;
        let h = self.window.half_width();
        let last = self.amplitudes.len() - 1;
        let total: f64 = (1..=last).map(|k| self.power(k)).sum();
        if total <= 0.0 {
            return Ok(0.0);
        }
        let band: f64 = (k0.saturating_sub(h).max(1)..=(k0 + h).min(last))
            .map(|k| self.power(k))
            .sum();
        Ok((band / total).sqrt().min(1.0))
    }
}
