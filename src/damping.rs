//! Rayleigh (proportional) damping, Section 2.4 of the paper with errata E12.
//!
//! `C = η M + β K` with η, β chosen so that the modal damping ratio `ξ(ω) = η/(2ω) + βω/2`
//! equals ξ₁ at ω₁ and ξ₂ at ω₂:
//!
//! ```text
//! η = 2 ω₁ ω₂ (ξ₁ ω₂ − ξ₂ ω₁) / (ω₂² − ω₁²),   β = 2 (ξ₂ ω₂ − ξ₁ ω₁) / (ω₂² − ω₁²)
//! ```
//!
//! (the paper's η = 2(ξ₂/ω₂ − ξ₁/ω₁)/(1/ω₂² − 1/ω₁²) is the same). The paper multiplies β by
//! `K_all + K_AMB`; that makes the structural damping depend on the controller and turn negative
//! where K_AMB does, so the crate's default is the structural K ([`RayleighBasis::Structural`]),
//! with the paper's form as [`RayleighBasis::WithSupportsAt`].

use crate::analysis::UndampedModal;
use crate::error::{Error, Result, finite, positive};
use crate::model::{GlobalMatrix, Rotor};
use faer::sparse::Triplet;

/// Which stiffness the β term multiplies (errata E12).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RayleighBasis {
    /// `β K_all`: the structural stiffness only (default).
    #[default]
    Structural,
    /// `β (K_all + K_s(ω))`: with the support stiffness at `frequency` \[rad/s\] (the paper's
    /// `K_AMB`).
    WithSupportsAt {
        /// Frequency at which the supports are evaluated \[rad/s\].
        frequency: f64,
    },
}

/// Rayleigh damping coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayleighDamping {
    /// Mass coefficient η \[1/s\].
    pub eta: f64,
    /// Stiffness coefficient β \[s\].
    pub beta: f64,
}

impl RayleighDamping {
    /// η \[1/s\] and β \[s\] given directly.
    ///
    /// # Errors
    /// A non-finite coefficient.
    pub fn new(eta: f64, beta: f64) -> Result<Self> {
        finite("rayleigh damping: eta", eta)?;
        finite("rayleigh damping: beta", beta)?;
        Ok(Self { eta, beta })
    }

    /// η, β from two (ω \[rad/s\], ξ \[-\]) pairs.
    ///
    /// # Errors
    /// Non-finite or non-positive frequencies, equal frequencies, or ratios that are neither 0
    /// nor of a magnitude within [`limits::DAMPING_RATIO`](crate::limits::DAMPING_RATIO).
    pub fn from_ratios(omega1: f64, xi1: f64, omega2: f64, xi2: f64) -> Result<Self> {
        positive("rayleigh damping: omega1", omega1)?;
        positive("rayleigh damping: omega2", omega2)?;
        crate::limits::DAMPING_RATIO.check_magnitude("rayleigh damping: xi1", xi1)?;
        crate::limits::DAMPING_RATIO.check_magnitude("rayleigh damping: xi2", xi2)?;
        if (omega2 - omega1).abs() <= 1e-9 * omega1.max(omega2) {
            return Err(Error::InvalidParameter {
                field: "rayleigh damping: omega2".into(),
                value: omega2,
                reason: "must differ from omega1",
            });
        }
        let d = omega2 * omega2 - omega1 * omega1;
        Ok(Self {
            eta: 2.0 * omega1 * omega2 * (xi1 * omega2 - xi2 * omega1) / d,
            beta: 2.0 * (xi2 * omega2 - xi1 * omega1) / d,
        })
    }

    /// η, β with ξ₁, ξ₂ at the first two distinct undamped natural frequencies of `rotor`, its
    /// supports' stiffness evaluated at `support_frequency` \[rad/s\]. Returns the coefficients and
    /// the two frequencies.
    ///
    /// # Errors
    /// Those of [`UndampedModal`], fewer than two distinct positive frequencies, and those of
    /// [`RayleighDamping::from_ratios`].
    pub fn from_rotor(
        rotor: &Rotor,
        support_frequency: f64,
        xi1: f64,
        xi2: f64,
    ) -> Result<(Self, [f64; 2])> {
        // The lowest modes, more of them while rigid-body zeros and degenerate pairs leave
        // fewer than two distinct positive frequencies.
        let n = rotor.free_lateral_dofs().len();
        let mut count = 12;
        let distinct = loop {
            let modes = UndampedModal::new(rotor)
                .support_frequency(support_frequency)
                .modes(count.min(n))
                .solve()?;
            let mut distinct: Vec<f64> = Vec::new();
            for w in modes
                .iter()
                .map(|m| m.natural_frequency)
                .filter(|w| *w > 0.0)
            {
                if distinct.last().is_none_or(|&last| w > last * (1.0 + 1e-6)) {
                    distinct.push(w);
                }
                if distinct.len() == 2 {
                    break;
                }
            }
            if distinct.len() == 2 || count >= n {
                break distinct;
            }
            count *= 4;
        };
        let [w1, w2] = distinct[..] else {
            return Err(Error::Numerical {
                what: "rayleigh damping",
                reason: "the rotor has fewer than two distinct positive natural frequencies".into(),
            });
        };
        Ok((Self::from_ratios(w1, xi1, w2, xi2)?, [w1, w2]))
    }

    /// The damping ratio ξ(ω) = η/(2ω) + βω/2 this damping gives at `omega` \[rad/s\].
    pub fn ratio_at(&self, omega: f64) -> f64 {
        self.eta / (2.0 * omega) + self.beta * omega / 2.0
    }

    /// The global damping matrix `η M + β K` (K per `basis`).
    ///
    /// # Errors
    /// Support errors at the basis frequency; allocation failure.
    pub fn matrix(&self, rotor: &Rotor, basis: RayleighBasis) -> Result<GlobalMatrix> {
        let mut t = Vec::new();
        let mut add = |a: &GlobalMatrix, s: f64| {
            for j in 0..a.ncols() {
                for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                    t.push(Triplet::new(i, j, s * v));
                }
            }
        };
        add(&rotor.mass_matrix()?, self.eta);
        add(&rotor.stiffness_matrix()?, self.beta);
        if let RayleighBasis::WithSupportsAt { frequency } = basis {
            add(&rotor.support_matrices(frequency)?.0, self.beta);
        }
        crate::linalg::from_triplets(rotor.n_dofs(), &t)
    }
}
