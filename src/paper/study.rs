//! The parameter studies of the paper's Section 4, one case at a time: bias current, speed and
//! ambient temperature, each as a full time response of the paper rotor at the disk node, in
//! two variants (`examples/paper_study.rs` runs them all, in parallel, with figures).
//!
//! Per case ([`run_case`]):
//!
//! 1. the steady temperature field of the AMB–rotor at the case's ambient
//!    ([`thermal_problem`](super::thermal_problem)), its element mean temperatures setting E(T)
//!    of every shaft element ([`Rotor::at_element_temperatures`]), and its restrained thermal
//!    moments ([`ThermalSections`], T_ref = 20 °C) as a stator-fixed thermal load;
//! 2. Rayleigh damping with ξ₁ = ξ₂ = [`StudySettings::damping_ratio`] at the first two distinct
//!    undamped frequencies of the rotor with its bearings frozen at the running speed;
//! 3. the time response ([`TimeResponse`], Δt = 2π/(1024 Ω)) under gravity, the disk unbalance
//!    and the thermal load, from rest, transient discarded; the disk-node orbit, its spectra and
//!    the 1X share;
//! 4. the exact harmonic steady state ([`HarmonicResponse`]) for comparison, and the exact
//!    closed loop's stability ([`Modal`], errata E14).
//!
//! The two variants ([`Variant`]):
//!
//! | | `Paper` (the printed model) | `Consistent` (the crate's defaults, errata) |
//! |---|---|---|
//! | static loads | K_amb(Ω) frozen: sag W/K_amb | integral action holds the sensors (E13) |
//! | thermal field | rotor at standstill (hot spot fixed under the hot coils) | spinning rotor in the stator frame: the hot spot is smeared (E11) |
//! | thermal load | Eq. 16 as printed (E9) | consistent element load |
//! | damping | β (K_all + K_AMB(Ω)) (E12) | β K_all |
//! | dynamics | K_amb(Ω), C_amb(Ω) frozen | the same (see below) |
//!
//! Both variants integrate with the bearings' coefficients at the running speed: with the
//! errata's delay defaults (E7) the exact AMB closed loop of this rotor is unstable at every
//! studied speed (a mode near 6.2e3 rad/s, ζ ≈ −0.11), so an exact time response diverges; the
//! summary reports the exact loop's largest Re λ for every case instead. For the synchronous
//! steady state the frozen coefficients are exact (E6).

use crate::analysis::{
    HarmonicResponse, Modal, StaticSupportModel, SupportDynamics, TimeHistory, TimeResponse,
};
use crate::damping::{RayleighBasis, RayleighDamping};
use crate::error::Result;
use crate::load::ThermalLoadModel;
use crate::model::{Dof, Rotor};
use crate::post::Window;
use crate::thermal::{Frame, ThermalSections};
use std::time::Instant;

/// Which model a case uses (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The printed model.
    Paper,
    /// The crate's defaults from the errata.
    Consistent,
}

impl Variant {
    /// `"paper"` or `"consistent"`.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Consistent => "consistent",
        }
    }
}

/// One operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Model variant.
    pub variant: Variant,
    /// AMB bias current \[A\].
    pub bias_current: f64,
    /// Spin speed Ω \[rad/s\].
    pub speed: f64,
    /// Ambient temperature \[°C\].
    pub ambient: f64,
}

/// Time-response settings of the studies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudySettings {
    /// Revolutions integrated (default 60).
    pub revolutions: f64,
    /// Revolutions of transient discarded (default 40: the slowest mode, ξ = 1 % at
    /// ~1350 rad/s, decays by e^{-5} in ~35 revolutions at 628 rad/s).
    pub discard: f64,
    /// Steps per revolution (default 1024, the paper's).
    pub steps_per_revolution: usize,
    /// Rayleigh damping ratio ξ₁ = ξ₂ (default 0.01, typical of the material damping of a
    /// steel shaft without joints; the paper does not state its values).
    pub damping_ratio: f64,
}

impl Default for StudySettings {
    fn default() -> Self {
        Self {
            revolutions: 60.0,
            discard: 40.0,
            steps_per_revolution: 1024,
            damping_ratio: 0.01,
        }
    }
}

/// The summary of one case (SI units; per direction `[x, y]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseSummary {
    /// The case.
    pub case: Case,
    /// Peak-to-peak displacement of the disk node \[m\].
    pub peak_to_peak: [f64; 2],
    /// Orbit centre (mean position) of the disk node \[m\].
    pub orbit_centre: [f64; 2],
    /// Dominant frequency of the fluctuation (Hann window) \[rad/s\].
    pub dominant_frequency: [f64; 2],
    /// 1X amplitude (at Ω) \[m\].
    pub amplitude_1x: [f64; 2],
    /// Share of 1X in the fluctuation ([`Spectrum::ratio`](crate::post::Spectrum::ratio)).
    pub ratio_1x: [f64; 2],
    /// 1X amplitude of the exact harmonic steady state \[m\].
    pub harmonic_amplitude: [f64; 2],
    /// Static part of the disk-node displacement \[m\].
    pub static_displacement: [f64; 2],
    /// Largest Re λ of the exact AMB closed loop at this operating point \[1/s\] (> 0: unstable).
    pub exact_max_real_part: f64,
    /// Mean rotor temperature of the thermal field \[°C\].
    pub mean_rotor_temperature: f64,
    /// Restrained thermal moment m_x at the disk node \[N·m\].
    pub disk_thermal_moment: f64,
    /// Wall-clock time of the case \[s\].
    pub run_time: f64,
}

/// A case's results: the disk-node history and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    /// Summary.
    pub summary: CaseSummary,
    /// The disk-node history after the discarded transient.
    pub history: TimeHistory,
}

/// Runs one case (module docs).
///
/// # Errors
/// Any error of the thermal solve, the damping, the time response or the harmonic solution.
pub fn run_case(case: &Case, settings: &StudySettings) -> Result<CaseResult> {
    let started = Instant::now();
    let node = super::DISK_NODE;
    let speed = case.speed;
    let nominal = super::rotor(case.bias_current)?;
    let frame = match case.variant {
        Variant::Paper => Frame::Rotor,
        Variant::Consistent => Frame::Stator { speed },
    };
    let field = super::thermal_problem(&nominal, case.ambient, frame)?.solve()?;
    let sections = ThermalSections::new(super::REFERENCE_TEMPERATURE);
    let rotor: Rotor =
        nominal.at_element_temperatures(&sections.element_temperatures(&nominal, &field)?)?;
    let mut thermal = sections.thermal_load(&rotor, &field)?;
    let (static_model, basis) = match case.variant {
        Variant::Paper => {
            thermal = thermal.model(ThermalLoadModel::PaperEq16);
            (
                StaticSupportModel::FrozenAt { frequency: speed },
                RayleighBasis::WithSupportsAt { frequency: speed },
            )
        }
        Variant::Consistent => (StaticSupportModel::Consistent, RayleighBasis::Structural),
    };
    let xi = settings.damping_ratio;
    let (rayleigh, _) = RayleighDamping::from_rotor(&rotor, speed, xi, xi)?;
    let c = rayleigh.matrix(&rotor, basis)?;
    let unbalance = super::unbalance(&rotor)?;
    let history = TimeResponse::new(&rotor, speed)
        .support_dynamics(SupportDynamics::Frozen)
        .static_support_model(static_model)
        .damping(c.clone())
        .unbalance(unbalance.clone())
        .thermal(thermal.clone())
        .steps_per_revolution(settings.steps_per_revolution)
        .revolutions(settings.revolutions)
        .discard_revolutions(settings.discard)
        .output_nodes(vec![node])
        .run()?;
    let q = HarmonicResponse::new(&rotor)?
        .damping(&c)?
        .unbalance(&unbalance, speed)?;
    let orbit = history.orbit(node)?;
    let mut summary = CaseSummary {
        case: *case,
        peak_to_peak: orbit.peak_to_peak,
        orbit_centre: orbit.centre,
        dominant_frequency: [0.0; 2],
        amplitude_1x: [0.0; 2],
        ratio_1x: [0.0; 2],
        harmonic_amplitude: [q[Dof::X.global(node)].norm(), q[Dof::Y.global(node)].norm()],
        static_displacement: history.static_displacement[0],
        exact_max_real_part: Modal::new(&rotor)
            .speed(speed)
            .solve()?
            .stability
            .max_real_part,
        mean_rotor_temperature: field.mean_temperature(),
        disk_thermal_moment: thermal.moments()[node].m_x,
        run_time: 0.0,
    };
    for (k, dof) in [Dof::X, Dof::Y].into_iter().enumerate() {
        let s = history.spectrum(node, dof, Window::Hann)?;
        summary.dominant_frequency[k] = s.dominant().map_or(f64::NAN, |p| p.frequency);
        summary.amplitude_1x[k] = s.amplitude_at(speed.abs())?;
        summary.ratio_1x[k] = s.ratio(speed.abs())?;
    }
    summary.run_time = started.elapsed().as_secs_f64();
    Ok(CaseResult { summary, history })
}

/// The cases of Section 4 for `variant`: bias current 2.0–3.5 A (838 rad/s, 100 °C), speed
/// 628–1257 rad/s (3 A, 100 °C), ambient 100–700 °C (838 rad/s, 3 A), as
/// `(study name, cases)`.
pub fn section4_cases(variant: Variant) -> Vec<(&'static str, Vec<Case>)> {
    let case = |bias_current, speed, ambient| Case {
        variant,
        bias_current,
        speed,
        ambient,
    };
    vec![
        (
            "bias_current",
            [2.0, 2.5, 3.0, 3.5]
                .map(|ib| case(ib, 838.0, 100.0))
                .to_vec(),
        ),
        (
            "speed",
            [628.0, 838.0, 1047.0, 1257.0]
                .map(|w| case(3.0, w, 100.0))
                .to_vec(),
        ),
        (
            "ambient",
            [100.0, 300.0, 500.0, 700.0]
                .map(|t| case(3.0, 838.0, t))
                .to_vec(),
        ),
    ]
}
