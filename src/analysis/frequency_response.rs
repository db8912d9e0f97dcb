//! Non-synchronous frequency response: receptances at a fixed spin Ω over a list of excitation
//! frequencies ω (docs/theory.md §8).
//!
//! A load `f(t) = Re(F e^{jωt})` at spin Ω has the steady state `q(t) = Re(Q e^{jωt})` with
//!
//! ```text
//! [ K + K_s(ω) − ω² M + jω (C + C_s(ω) − Ω G) ] Q = F
//! ```
//!
//! on the free lateral DOFs: the gyroscopic term follows the spin, the supports the frequency
//! of the motion (errata E6). That is exact for transfer-function supports such as magnetic
//! bearings, whose impedance at jω is `K(ω) + jω C(ω)`. The synchronous response
//! ([`HarmonicResponse`]) is the case ω = Ω; both share one prepared solver, factored once per
//! frequency.
//!
//! The receptance `H(ω)` of an output DOF to an [`Excitation`] is its `Q` under a unit `F`:
//! \[m/N\] for a translation under a force, \[rad/N\] for a rotation under a force, \[m/(N·m)\]
//! and \[rad/(N·m)\] under a moment. A unit excitation `cos ωt` gives the output
//! `|H| cos(ωt + arg H)`: a negative phase lags. A rotating excitation
//! ([`Excitation::Forward`]) is `F_x = 1`, `F_y = −j`, i.e. `f = (cos ωt, sin ωt)` turning
//! about +z from x to y, the sense of a positive spin and of the unbalance force (Eq. 13);
//! [`Excitation::Backward`] is `F_y = +j`, turning the other way. For a speed Ω < 0 (spin
//! about −z) the names keep this meaning about +z.

use super::harmonic::HarmonicResponse;
use crate::error::{Error, Result};
use crate::model::{Dof, GlobalMatrix, Rotor};
use num_complex::Complex64;

/// The unit harmonic excitation of a [`Receptance`]: its amplitudes `F` (global numbering)
/// in `f(t) = Re(F e^{jωt})`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Excitation {
    /// A unit force (translations x, y) or moment (rotations θx, θy), `F = 1`, on one lateral
    /// DOF.
    Dof {
        /// The node.
        node: usize,
        /// The DOF: x, y, θx or θy.
        dof: Dof,
    },
    /// A unit forward-rotating force at `node`: `F_x = 1`, `F_y = −j`, i.e.
    /// `f = (cos ωt, sin ωt)`, turning about +z (with a positive spin, like an unbalance).
    Forward {
        /// The node.
        node: usize,
    },
    /// A unit backward-rotating force at `node`: `F_x = 1`, `F_y = +j`, i.e.
    /// `f = (cos ωt, −sin ωt)`, turning about −z.
    Backward {
        /// The node.
        node: usize,
    },
}

impl Excitation {
    /// The loaded DOFs (global numbering) with their amplitudes.
    fn entries(self) -> impl Iterator<Item = (usize, Complex64)> {
        let one = Complex64::new(1.0, 0.0);
        let (first, second) = match self {
            Excitation::Dof { node, dof } => ((dof.global(node), one), None),
            Excitation::Forward { node } => (
                (Dof::X.global(node), one),
                Some((Dof::Y.global(node), Complex64::new(0.0, -1.0))),
            ),
            Excitation::Backward { node } => (
                (Dof::X.global(node), one),
                Some((Dof::Y.global(node), Complex64::new(0.0, 1.0))),
            ),
        };
        std::iter::once(first).chain(second)
    }

    /// Checks the node and DOF against `rotor`.
    fn check(self, rotor: &Rotor) -> Result<()> {
        for (global, _) in self.entries() {
            let (node, dof) = Dof::of_global(global);
            check_dof(rotor, "receptance input", node, dof)?;
            if rotor.is_constrained(global) {
                return Err(Error::InvalidParameter {
                    field: format!("receptance input: DOF {} of node {node}", dof.name()),
                    value: global as f64,
                    reason: "is constrained: a load there is carried by the constraint",
                });
            }
        }
        Ok(())
    }

    /// The amplitudes `F` of the unit excitation on `rotor` (global numbering), e.g. for
    /// [`FrequencyResponse::solve`].
    ///
    /// # Errors
    /// [`Error::NodeOutOfRange`] for a node beyond the rotor's, [`Error::InvalidParameter`]
    /// for the axial DOF z or a constrained DOF.
    pub fn amplitudes(self, rotor: &Rotor) -> Result<Vec<Complex64>> {
        self.check(rotor)?;
        let mut f = vec![Complex64::new(0.0, 0.0); rotor.n_dofs()];
        for (i, v) in self.entries() {
            f[i] = v;
        }
        Ok(f)
    }
}

/// Rejects a node beyond the rotor's and the axial DOF.
fn check_dof(rotor: &Rotor, what: &str, node: usize, dof: Dof) -> Result<()> {
    if node >= rotor.n_nodes() {
        return Err(Error::NodeOutOfRange {
            what: what.into(),
            node,
            n_nodes: rotor.n_nodes(),
        });
    }
    if dof == Dof::Z {
        return Err(Error::InvalidParameter {
            field: format!("{what}: DOF z of node {node}"),
            value: dof.offset() as f64,
            reason: "is axial, not part of the lateral model (x, y, theta_x, theta_y)",
        });
    }
    Ok(())
}

/// Frequency response at a fixed spin speed: the steady response to a load at any excitation
/// frequency, and receptances; see the [module docs](self).
///
/// ```
/// # use rotordyn::*;
/// use rotordyn::analysis::Excitation;
/// let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
///     .disk(3, Disk::new(10.0, 0.05, 0.1))
///     .support(0, LinearBearing::isotropic(1e7, 500.0)?)
///     .support(6, LinearBearing::isotropic(1e7, 500.0)?)
///     .build()?;
/// let frequencies: Vec<f64> = (1..=50).map(|i| 20.0 * i as f64).collect();
/// let h = FrequencyResponse::new(&rotor, 300.0)?.receptance(
///     Excitation::Dof { node: 3, dof: Dof::X },
///     &[(3, Dof::X), (3, Dof::ThetaY)],
///     &frequencies,
/// )?;
/// let amplitude = h.amplitude(3, Dof::X)?; // m/N
/// assert!(amplitude.iter().all(|&a| a > 0.0));
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug)]
pub struct FrequencyResponse<'a> {
    harmonic: HarmonicResponse<'a>,
    speed: f64,
}

/// Result of [`FrequencyResponse::receptance`]: complex receptances of the output DOFs to one
/// unit excitation, plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct Receptance {
    /// Spin speed Ω \[rad/s\].
    pub speed: f64,
    /// Excitation frequencies ω \[rad/s\].
    pub frequencies: Vec<f64>,
    /// The unit excitation.
    pub input: Excitation,
    /// The output DOFs `(node, dof)`, in the order of `values`.
    pub outputs: Vec<(usize, Dof)>,
    /// `values[k][i]`: receptance `H` of output `outputs[k]` at `frequencies[i]` (\[m/N\],
    /// \[rad/N\], \[m/(N·m)\] or \[rad/(N·m)\]); exactly zero at a constrained output.
    pub values: Vec<Vec<Complex64>>,
}

impl Receptance {
    /// The receptances of output `(node, dof)`, one per frequency.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `(node, dof)` is not an output.
    pub fn output(&self, node: usize, dof: Dof) -> Result<&[Complex64]> {
        self.outputs
            .iter()
            .position(|&o| o == (node, dof))
            .and_then(|k| self.values.get(k))
            .map(Vec::as_slice)
            .ok_or(Error::InvalidParameter {
                field: format!("receptance: output DOF {} of node {node}", dof.name()),
                value: node as f64,
                reason: "is not an output of the receptance",
            })
    }

    /// The amplitudes `|H|` of output `(node, dof)`, one per frequency.
    ///
    /// # Errors
    /// As [`Receptance::output`].
    pub fn amplitude(&self, node: usize, dof: Dof) -> Result<Vec<f64>> {
        Ok(self.output(node, dof)?.iter().map(|h| h.norm()).collect())
    }

    /// The phases `arg H` \[rad\] in (−π, π] of output `(node, dof)`, one per frequency:
    /// the output is `|H| cos(ωt + arg H)` under a unit `cos ωt`, so negative is a lag.
    ///
    /// # Errors
    /// As [`Receptance::output`].
    pub fn phase(&self, node: usize, dof: Dof) -> Result<Vec<f64>> {
        Ok(self.output(node, dof)?.iter().map(|h| h.arg()).collect())
    }
}

impl<'a> FrequencyResponse<'a> {
    /// Prepares the structural matrices of `rotor` at spin `speed` \[rad/s\] (about +z;
    /// negative about −z).
    ///
    /// # Errors
    /// A non-finite speed; allocation failure of the sparse matrices.
    pub fn new(rotor: &'a Rotor, speed: f64) -> Result<Self> {
        Ok(Self {
            speed: crate::limits::SPEED.check_magnitude("frequency response: speed", speed)?,
            harmonic: HarmonicResponse::new(rotor)?,
        })
    }

    /// An extra global damping matrix C (e.g. Rayleigh damping).
    ///
    /// # Errors
    /// A matrix of the wrong size.
    pub fn damping(self, c: &GlobalMatrix) -> Result<Self> {
        Ok(Self {
            harmonic: self.harmonic.damping(c)?,
            ..self
        })
    }

    /// The spin speed Ω \[rad/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The complex amplitudes `Q` (global numbering) of the steady response to the load
    /// amplitudes `load` at the excitation `frequency` ω \[rad/s\]:
    /// [`HarmonicResponse::solve_at`] at this spin.
    ///
    /// # Errors
    /// As [`HarmonicResponse::solve_at`].
    pub fn solve(&mut self, frequency: f64, load: &[Complex64]) -> Result<Vec<Complex64>> {
        self.harmonic.solve_at(self.speed, frequency, load)
    }

    /// The receptances of `outputs` (`(node, dof)` with dof x, y, θx or θy; constrained ones
    /// are zero) to the unit `input` at each of `frequencies` ω \[rad/s\]. One refill and
    /// factorization of the dynamic stiffness and one solve per frequency; the storage is
    /// allocated once.
    ///
    /// # Errors
    /// - [`Error::InvalidParameter`]: no output or no frequency; a frequency that is not
    ///   finite and > 0 (a backward excitation is [`Excitation::Backward`], not ω < 0); an
    ///   input or output on the axial DOF z; an input on a constrained DOF;
    /// - [`Error::NodeOutOfRange`]: an input or output node;
    /// - as [`HarmonicResponse::solve_at`] at any frequency: support errors, a singular
    ///   dynamic stiffness (an undamped resonance).
    pub fn receptance(
        &mut self,
        input: Excitation,
        outputs: &[(usize, Dof)],
        frequencies: &[f64],
    ) -> Result<Receptance> {
        let rotor = self.harmonic.rotor();
        input.check(rotor)?;
        for (what, len) in [
            ("outputs", outputs.len()),
            ("frequencies", frequencies.len()),
        ] {
            if len == 0 {
                return Err(Error::InvalidParameter {
                    field: format!("receptance: {what}"),
                    value: 0.0,
                    reason: "must not be empty",
                });
            }
        }
        for &(node, dof) in outputs {
            check_dof(rotor, "receptance output", node, dof)?;
        }
        for (i, &w) in frequencies.iter().enumerate() {
            crate::error::positive(format!("receptance: frequency {i}"), w)?;
        }
        let free = self.harmonic.free();
        let load: Vec<(usize, Complex64)> = input
            .entries()
            .filter_map(|(g, v)| Some((free.local_index(g)?, v)))
            .collect();
        let rows: Vec<Option<usize>> = outputs
            .iter()
            .map(|&(node, dof)| free.local_index(dof.global(node)))
            .collect();
        let mut x = vec![Complex64::new(0.0, 0.0); free.len()];
        let mut values = vec![Vec::with_capacity(frequencies.len()); outputs.len()];
        for &w in frequencies {
            x.fill(Complex64::new(0.0, 0.0));
            for &(i, v) in &load {
                x[i] = v;
            }
            self.harmonic.solve_free(self.speed, w, &mut x)?;
            for (h, row) in values.iter_mut().zip(&rows) {
                h.push(row.map_or(Complex64::new(0.0, 0.0), |i| x[i]));
            }
        }
        Ok(Receptance {
            speed: self.speed,
            frequencies: frequencies.to_vec(),
            input,
            outputs: outputs.to_vec(),
            values,
        })
    }
}
