//! The `[rayleigh_damping]` table: Rayleigh damping C = ηM + βK (Section 2.4, errata E12),
//! given directly or by damping ratios.

use super::source::{FileError, KeyPath};
use super::{both, needs};
use crate::damping::{RayleighBasis, RayleighDamping};
use crate::error::{Compact, non_negative};
use crate::model::{GlobalMatrix, Rotor};
use serde::{Deserialize, Serialize};

/// The `[rayleigh_damping]` table: [`RayleighDamping`] on a [`RayleighBasis`].
///
/// The coefficients are given directly (`eta` and `beta`) or by the damping ratios `xi1`,
/// `xi2` at `omega1`, `omega2` ([`RayleighDamping::from_ratios`]); without `omega1`, `omega2`
/// at the rotor's first two distinct undamped natural frequencies, its supports evaluated at
/// `support_frequency` ([`RayleighDamping::from_rotor`]). The β term multiplies the structural
/// stiffness, or with `with_supports_at` also the supports' stiffness at that frequency.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RayleighDampingEntry {
    /// Mass coefficient η \[1/s\] (with `beta`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eta: Option<f64>,
    /// Stiffness coefficient β \[s\] (with `eta`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// Damping ratio ξ₁ \[-\] at ω₁ (with `xi2`, instead of `eta` and `beta`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xi1: Option<f64>,
    /// Damping ratio ξ₂ \[-\] at ω₂.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xi2: Option<f64>,
    /// ω₁ \[rad/s\] (with `omega2`); default: the first undamped natural frequency.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega1: Option<f64>,
    /// ω₂ \[rad/s\] (with `omega1`); default: the second distinct undamped natural frequency.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega2: Option<f64>,
    /// Frequency \[rad/s\] at which the supports enter the undamped modal analysis that gives
    /// ω₁, ω₂ when they are not given; default `with_supports_at`, else 0 (a magnetic bearing
    /// needs > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support_frequency: Option<f64>,
    /// The basis of the β term, `"structural"` (the default; the other basis is given by
    /// `with_supports_at`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub basis: Option<DampingBasis>,
    /// β multiplies K + K_s(ω) with the supports at this frequency \[rad/s\]
    /// ([`RayleighBasis::WithSupportsAt`], the paper's form), instead of `basis`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub with_supports_at: Option<f64>,
}

/// The named bases of the `basis` key, written `"structural"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingBasis {
    /// β K with the structural K only ([`RayleighBasis::Structural`]).
    Structural,
}

/// How the table gives the coefficients.
enum Given {
    /// η, β.
    Coefficients(f64, f64),
    /// ξ₁, ξ₂ at ω₁, ω₂.
    Ratios([f64; 2], [f64; 2]),
    /// ξ₁, ξ₂ at the rotor's frequencies, its supports at the frequency of the key.
    RatiosOfRotor([f64; 2], f64, &'static str),
}

/// Both values of two keys that go together, or neither.
fn pair(
    path: &KeyPath,
    (a, first): (&'static str, Option<f64>),
    (b, second): (&'static str, Option<f64>),
) -> Result<Option<[f64; 2]>, FileError> {
    match (first, second) {
        (Some(x), Some(y)) => Ok(Some([x, y])),
        (None, None) => Ok(None),
        (Some(_), None) => Err(needs(path, a, b)),
        (None, Some(_)) => Err(needs(path, b, a)),
    }
}

/// The supports of `rotor` evaluate at the frequency of `key`.
fn supports_at(
    rotor: &Rotor,
    frequency: f64,
    path: &KeyPath,
    key: &'static str,
) -> Result<(), FileError> {
    rotor.support_matrices(frequency).map(|_| ()).map_err(|e| {
        FileError::at(
            path.key(key),
            format!("the supports at {key} = {} rad/s: {e}", Compact(frequency)),
        )
    })
}

impl RayleighDampingEntry {
    /// The keys of the ratio form, with whether the table has them.
    fn ratio_keys(&self) -> [(&'static str, bool); 5] {
        [
            ("xi1", self.xi1.is_some()),
            ("xi2", self.xi2.is_some()),
            ("omega1", self.omega1.is_some()),
            ("omega2", self.omega2.is_some()),
            ("support_frequency", self.support_frequency.is_some()),
        ]
    }

    fn given(&self, path: &KeyPath) -> Result<Given, FileError> {
        let coefficients = pair(path, ("eta", self.eta), ("beta", self.beta))?;
        let ratio_key = self.ratio_keys().into_iter().find(|(_, has)| *has);
        if let (Some(_), Some((key, _))) = (coefficients, ratio_key) {
            return Err(FileError::at(
                path.key(key),
                "give `eta` and `beta`, or `xi1` and `xi2`, not both",
            ));
        }
        let xi = pair(path, ("xi1", self.xi1), ("xi2", self.xi2))?;
        let omega = pair(path, ("omega1", self.omega1), ("omega2", self.omega2))?;
        match (coefficients, xi, omega, self.support_frequency) {
            (Some([eta, beta]), ..) => Ok(Given::Coefficients(eta, beta)),
            (None, Some(_), Some(_), Some(_)) => Err(both(path, "omega1", "support_frequency")),
            (None, Some(xi), Some(omega), None) => Ok(Given::Ratios(xi, omega)),
            (None, Some(xi), None, Some(w)) => Ok(Given::RatiosOfRotor(xi, w, "support_frequency")),
            (None, Some(xi), None, None) => Ok(match self.with_supports_at {
                Some(w) => Given::RatiosOfRotor(xi, w, "with_supports_at"),
                None => Given::RatiosOfRotor(xi, 0.0, "support_frequency"),
            }),
            (None, None, ..) => match ratio_key {
                Some((key, _)) => Err(needs(path, key, "xi1")),
                None => Err(FileError::at(
                    path.clone(),
                    "needs `eta` and `beta`, or `xi1` and `xi2`",
                )),
            },
        }
    }

    /// The basis of the β term, its supports checked at its frequency.
    pub(super) fn basis(&self, rotor: &Rotor, path: &KeyPath) -> Result<RayleighBasis, FileError> {
        match (self.basis, self.with_supports_at) {
            (Some(_), Some(_)) => Err(both(path, "basis", "with_supports_at")),
            (_, Some(frequency)) => {
                supports_at(rotor, frequency, path, "with_supports_at")?;
                Ok(RayleighBasis::WithSupportsAt { frequency })
            }
            (_, None) => Ok(RayleighBasis::Structural),
        }
    }

    /// The coefficients on `rotor`. With `solve` false, the modal analysis that gives ω₁, ω₂
    /// (when they are not in the table) is left out: everything else is checked, the ratios as
    /// [`RayleighDamping::from_ratios`] checks them, at stand-in frequencies.
    pub(super) fn coefficients(
        &self,
        rotor: &Rotor,
        path: &KeyPath,
        solve: bool,
    ) -> Result<RayleighDamping, FileError> {
        let error = |e: crate::Error| FileError::from_error(path, &e);
        match self.given(path)? {
            Given::Coefficients(eta, beta) => RayleighDamping::new(eta, beta).map_err(error),
            Given::Ratios([xi1, xi2], [w1, w2]) => {
                RayleighDamping::from_ratios(w1, xi1, w2, xi2).map_err(error)
            }
            Given::RatiosOfRotor([xi1, xi2], frequency, key) => {
                non_negative(format!("rayleigh damping: {key}"), frequency).map_err(error)?;
                supports_at(rotor, frequency, path, key)?;
                if solve {
                    RayleighDamping::from_rotor(rotor, frequency, xi1, xi2)
                        .map(|(damping, _)| damping)
                        .map_err(|e| {
                            let mut file_error = error(e.clone());
                            // A failure of the modal analysis is about the rotor, not the
                            // table: say so (the ratios themselves were checked on reading).
                            if !matches!(e, crate::Error::InvalidParameter { .. }) {
                                file_error.note(format!(
                                    "in the undamped modal analysis of the rotor, its supports \
                                     at {key} = {} rad/s, that gives ω₁, ω₂ for xi1 and xi2: \
                                     check the rotor's values",
                                    Compact(frequency)
                                ));
                            }
                            file_error
                        })
                } else {
                    RayleighDamping::from_ratios(1.0, xi1, 2.0, xi2).map_err(error)
                }
            }
        }
    }
}

/// The damping and its basis on `rotor`; with `solve` false, as [`RayleighDampingEntry::coefficients`].
pub(super) fn rayleigh_damping(
    entry: Option<&RayleighDampingEntry>,
    rotor: &Rotor,
    solve: bool,
) -> Result<Option<(RayleighDamping, RayleighBasis)>, FileError> {
    let Some(entry) = entry else { return Ok(None) };
    let path = KeyPath::root().key("rayleigh_damping");
    let basis = entry.basis(rotor, &path)?;
    let damping = entry.coefficients(rotor, &path, solve)?;
    Ok(Some((damping, basis)))
}

/// The damping matrix of `damping` on `basis`, errors at the table.
pub(super) fn matrix(
    rotor: &Rotor,
    (damping, basis): (RayleighDamping, RayleighBasis),
) -> Result<GlobalMatrix, FileError> {
    damping
        .matrix(rotor, basis)
        .map_err(|e| FileError::from_error(&KeyPath::root().key("rayleigh_damping"), &e))
}
