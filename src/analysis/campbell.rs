//! Campbell diagram: modal analyses over a speed range, with modes tracked across speeds.
//!
//! Each speed is solved independently (in parallel with the `rayon` feature). Branches start as
//! the lowest modes at the first speed and are continued from speed to speed by the modal
//! assurance criterion (MAC) of the complex shapes' translations, less a penalty on the relative
//! frequency change: the pair (branch, new mode) with the best score is matched first, then the
//! next, so that crossing branches keep their identity instead of being re-sorted by frequency.
//!
//! A **critical speed** is where a branch crosses an excitation line ω = s·Ω (s = 1 for
//! unbalance): a sign change of `ω_d(Ω) − sΩ` between two speeds, located by linear
//! interpolation. The **stability threshold** is the lowest speed at which some eigenvalue has a
//! positive real part beyond [`STABILITY_MARGIN`](super::modal::STABILITY_MARGIN), interpolated
//! on the largest real part between the last stable and the first unstable speed.

use super::modal::{
    EigenSolver, Modal, ModalSolution, Mode, PreparedModal, SupportPolicy, Whirl, mac,
};
use crate::error::{Error, Result, finite};
use crate::model::{GlobalMatrix, Rotor};

/// One tracked mode across the speed range.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The whirl direction at most speeds.
    pub whirl: Whirl,
    /// Whirl direction per speed.
    pub whirl_per_speed: Vec<Whirl>,
    /// Damped frequency per speed \[rad/s\].
    pub damped_frequency: Vec<f64>,
    /// Logarithmic decrement per speed \[-\].
    pub log_dec: Vec<f64>,
    /// Damping ratio per speed \[-\].
    pub damping_ratio: Vec<f64>,
}

/// A crossing of a branch with an excitation line ω = order·Ω.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalSpeed {
    /// Index into [`CampbellDiagram::branches`].
    pub branch: usize,
    /// Excitation order s of the line ω = s·Ω.
    pub order: f64,
    /// Critical speed Ω \[rad/s\].
    pub speed: f64,
    /// Frequency of the mode there, s·Ω \[rad/s\].
    pub frequency: f64,
    /// Whirl direction of the branch at the crossing.
    pub whirl: Whirl,
}

/// The result of a speed sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellDiagram {
    /// Spin speeds \[rad/s\], as given.
    pub speeds: Vec<f64>,
    /// Tracked branches, ordered by their frequency at the first speed.
    pub branches: Vec<Branch>,
    /// Crossings with the excitation lines, sorted by speed.
    pub critical_speeds: Vec<CriticalSpeed>,
    /// Largest real part of all eigenvalues per speed \[1/s\].
    pub max_real_part: Vec<f64>,
    /// Whether the system is stable at each speed.
    pub stable: Vec<bool>,
    /// Lowest unstable speed \[rad/s\], if any (the first speed if unstable there already).
    pub stability_threshold: Option<f64>,
    /// The eigensolver used at every speed ([`EigenSolver::Auto`] resolved); with
    /// [`EigenSolver::ShiftInvert`] the stability covers the computed modes only.
    pub solver: EigenSolver,
}

/// A Campbell-diagram sweep.
///
/// ```
/// # use rotordyn::*;
/// # let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(10))
///     .disk(3, Disk::new(20.0, 0.1, 0.2))
///     .support(0, LinearBearing::isotropic(1e7, 1e3)?)
///     .support(10, LinearBearing::isotropic(1e7, 1e3)?)
///     .build()?;
/// let speeds: Vec<f64> = (0..=20).map(|i| 100.0 * i as f64).collect();
/// let diagram = Campbell::new(&rotor).speeds(speeds).modes(4).solve()?;
/// assert!(diagram.critical_speeds.iter().any(|c| c.whirl == Whirl::Forward));
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Campbell<'a> {
    modal: Modal<'a>,
    speeds: Vec<f64>,
    modes: usize,
    orders: Vec<f64>,
}

impl<'a> Campbell<'a> {
    /// 6 branches, excitation order 1, [`SupportPolicy::Exact`], no speeds yet.
    pub fn new(rotor: &'a Rotor) -> Self {
        Self {
            modal: Modal::new(rotor),
            speeds: Vec::new(),
            modes: 6,
            orders: vec![1.0],
        }
    }

    /// Spin speeds \[rad/s\], in increasing order.
    pub fn speeds(mut self, speeds: Vec<f64>) -> Self {
        self.speeds = speeds;
        self
    }

    /// Number of branches to track.
    pub fn modes(mut self, n: usize) -> Self {
        self.modes = n;
        self
    }

    /// Excitation orders s of the lines ω = s·Ω (default `[1]`).
    pub fn orders(mut self, orders: &[f64]) -> Self {
        self.orders = orders.to_vec();
        self
    }

    /// How frequency-dependent supports are evaluated.
    pub fn policy(mut self, policy: SupportPolicy) -> Self {
        self.modal = self.modal.policy(policy);
        self
    }

    /// An extra global damping matrix (e.g. Rayleigh damping).
    pub fn damping(mut self, c: &'a GlobalMatrix) -> Self {
        self.modal = self.modal.damping(c);
        self
    }

    /// The eigensolver of every speed (default [`EigenSolver::Auto`]).
    pub fn solver(mut self, solver: EigenSolver) -> Self {
        self.modal = self.modal.solver(solver);
        self
    }

    /// Pairs with a damping ratio above `zeta` are no branches (default
    /// [`DEFAULT_MAX_DAMPING_RATIO`](super::modal::DEFAULT_MAX_DAMPING_RATIO); see
    /// [`Modal::max_damping_ratio`]).
    pub fn max_damping_ratio(mut self, zeta: f64) -> Self {
        self.modal = self.modal.max_damping_ratio(zeta);
        self
    }

    /// Runs the sweep.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no speeds, speeds that are not finite and strictly
    /// increasing, no branches or a non-finite order; errors of the modal analysis at any speed.
    pub fn solve(&self) -> Result<CampbellDiagram> {
        if self.speeds.is_empty() || self.modes == 0 {
            return Err(Error::InvalidParameter {
                field: "campbell: speeds and modes".into(),
                value: 0.0,
                reason: "need at least one speed and one mode",
            });
        }
        for (i, w) in self.speeds.iter().enumerate() {
            finite(format!("campbell: speeds[{i}]"), *w)?;
        }
        if let Some(w) = self.speeds.windows(2).find(|w| w[1] <= w[0]) {
            return Err(Error::InvalidParameter {
                field: "campbell: speeds".into(),
                value: w[1],
                reason: "must be strictly increasing",
            });
        }
        for o in &self.orders {
            finite("campbell: orders", *o)?;
        }
        // Extra candidate modes so that a branch can be followed past a crossing.
        let prepared = self.modal.clone().modes(2 * self.modes + 4).prepare()?;
        let solutions = solve_all(&prepared, &self.speeds)?;
        let branches = track(&solutions, self.modes);
        let critical_speeds = crossings(&self.speeds, &branches, &self.orders);
        let max_real_part: Vec<f64> = solutions
            .iter()
            .map(|s| s.stability.max_real_part)
            .collect();
        let stable: Vec<bool> = solutions.iter().map(|s| s.stability.stable).collect();
        let stability_threshold = threshold(&self.speeds, &max_real_part, &stable);
        Ok(CampbellDiagram {
            speeds: self.speeds.clone(),
            branches,
            critical_speeds,
            max_real_part,
            stable,
            stability_threshold,
            solver: prepared.solver(),
        })
    }
}

#[cfg(feature = "rayon")]
fn solve_all(prepared: &PreparedModal<'_>, speeds: &[f64]) -> Result<Vec<ModalSolution>> {
    use rayon::prelude::*;
    speeds.par_iter().map(|&w| prepared.solve_at(w)).collect()
}

#[cfg(not(feature = "rayon"))]
fn solve_all(prepared: &PreparedModal<'_>, speeds: &[f64]) -> Result<Vec<ModalSolution>> {
    speeds.iter().map(|&w| prepared.solve_at(w)).collect()
}

/// Weight of the relative frequency change against the MAC in the tracking score: a candidate
/// 10 % away in frequency loses 0.2 of MAC. It separates a degenerate pair's partner (close in
/// frequency, MAC ≈ 0.5) from an unrelated mode of similar shape far away in frequency.
const FREQUENCY_WEIGHT: f64 = 2.0;

/// The lateral translations (x, y of every node) of a shape: the MAC compares those only, so that
/// rotations \[rad\] and translations \[m\] are not weighed against each other.
fn translations(shape: &[num_complex::Complex64]) -> Vec<num_complex::Complex64> {
    shape
        .chunks(crate::model::DOF_PER_NODE)
        .flat_map(|node| [node[0], node[1]])
        .collect()
}

/// Follows the `n` lowest modes of the first speed through all speeds by MAC and frequency.
fn track(solutions: &[ModalSolution], n: usize) -> Vec<Branch> {
    let first = &solutions[0].modes;
    let n = n.min(first.len());
    let mut last: Vec<Mode> = first[..n].to_vec();
    let mut branches: Vec<Branch> = last
        .iter()
        .map(|m| Branch {
            whirl: m.whirl,
            whirl_per_speed: vec![m.whirl],
            damped_frequency: vec![m.damped_frequency],
            log_dec: vec![m.log_dec],
            damping_ratio: vec![m.damping_ratio],
        })
        .collect();
    for sol in &solutions[1..] {
        let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * sol.modes.len());
        for (b, prev) in last.iter().enumerate() {
            let shape = translations(&prev.shape);
            for (c, cand) in sol.modes.iter().enumerate() {
                let relative = (cand.damped_frequency - prev.damped_frequency).abs()
                    / prev.damped_frequency.max(f64::MIN_POSITIVE);
                let score = mac(&shape, &translations(&cand.shape)) - FREQUENCY_WEIGHT * relative;
                pairs.push((score, b, c));
            }
        }
        pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
        let mut taken_branch = vec![false; n];
        let mut taken_mode = vec![false; sol.modes.len()];
        let mut assignment: Vec<Option<usize>> = vec![None; n];
        for (_, b, c) in pairs {
            if !taken_branch[b] && !taken_mode[c] {
                taken_branch[b] = true;
                taken_mode[c] = true;
                assignment[b] = Some(c);
            }
        }
        for (b, a) in assignment.into_iter().enumerate() {
            // With fewer modes than branches (modes turned overdamped) the branch holds NaN.
            let (mode, next) = match a {
                Some(c) => (Some(&sol.modes[c]), sol.modes[c].clone()),
                None => (None, last[b].clone()),
            };
            let br = &mut branches[b];
            let value = |f: fn(&Mode) -> f64| mode.map_or(f64::NAN, f);
            br.damped_frequency.push(value(|m| m.damped_frequency));
            br.log_dec.push(value(|m| m.log_dec));
            br.damping_ratio.push(value(|m| m.damping_ratio));
            br.whirl_per_speed
                .push(mode.map_or(Whirl::Mixed, |m| m.whirl));
            last[b] = next;
        }
    }
    for br in &mut branches {
        br.whirl = majority(&br.whirl_per_speed);
    }
    branches
}

fn majority(whirls: &[Whirl]) -> Whirl {
    let count = |w| whirls.iter().filter(|&&x| x == w).count();
    [Whirl::Forward, Whirl::Backward, Whirl::Mixed]
        .into_iter()
        .max_by_key(|&w| count(w))
        .unwrap_or(Whirl::Mixed)
}

fn crossings(speeds: &[f64], branches: &[Branch], orders: &[f64]) -> Vec<CriticalSpeed> {
    let mut out = Vec::new();
    for (b, br) in branches.iter().enumerate() {
        for &order in orders {
            for i in 1..speeds.len() {
                let g0 = br.damped_frequency[i - 1] - order * speeds[i - 1];
                let g1 = br.damped_frequency[i] - order * speeds[i];
                if !(g0.is_finite() && g1.is_finite()) {
                    continue;
                }
                // Strict sign changes, exact hits at the right end, and at the very first speed.
                if g0 * g1 < 0.0 || (g1 == 0.0 && g0 != 0.0) || (i == 1 && g0 == 0.0) {
                    let speed = speeds[i - 1] - g0 * (speeds[i] - speeds[i - 1]) / (g1 - g0);
                    out.push(CriticalSpeed {
                        branch: b,
                        order,
                        speed,
                        frequency: order * speed,
                        whirl: br.whirl_per_speed[i],
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    out
}

fn threshold(speeds: &[f64], max_re: &[f64], stable: &[bool]) -> Option<f64> {
    let first = stable.iter().position(|s| !s)?;
    if first == 0 {
        return Some(speeds[0]);
    }
    let (r0, r1) = (max_re[first - 1], max_re[first]);
    let (w0, w1) = (speeds[first - 1], speeds[first]);
    if r1 > r0 && r0 < 0.0 {
        Some(w0 - r0 * (w1 - w0) / (r1 - r0))
    } else {
        Some(w1)
    }
}
