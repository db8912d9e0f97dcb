//! The design of a study: its parameters and the values each case gives them.
//!
//! A [`Design`] is a list of [`Parameter`]s and one [`Plan`]:
//!
//! - [`Plan::Grid`]: the full factorial of every parameter's [`Values`]; case i takes them in
//!   row-major order (the last parameter varies fastest), `n = Π nⱼ` cases;
//! - [`Plan::List`]: the parameters' values side by side, case i takes the i-th of each (all
//!   lists of one length n);
//! - [`Plan::Random`]: `samples` cases, each parameter drawn from its [`Distribution`].
//!
//! # Random cases are reproducible one by one
//!
//! Case i of a random plan draws from its own stream of a ChaCha8 generator seeded with the
//! plan's seed (`ChaCha8Rng::seed_from_u64(seed)`, stream i): its values depend on the seed
//! and i alone, never on which other cases ran, in which order or on which machine. A study
//! split over threads, processes or a cluster's job array gives the rows of the whole study,
//! bit for bit. Parameters draw in their order within a case.

use crate::error::{Error, Result};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution as _, StandardNormal};

/// Draws a truncated distribution may reject per value before the case is an error. With at
/// least [`MIN_TRUNCATED_MASS`] of the probability inside, that happens with probability
/// below (1 − 10⁻³)^{10⁵} ≈ e^{−100}.
pub const MAX_REJECTIONS: usize = 100_000;

/// Least probability a truncation interval must hold.
pub const MIN_TRUNCATED_MASS: f64 = 1e-3;

/// Largest number of cases a design may have.
pub const MAX_CASES: usize = 100_000_000;

/// A probability distribution of a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal (Gaussian) with mean μ and standard deviation σ > 0.
    Normal {
        /// Mean μ.
        mean: f64,
        /// Standard deviation σ.
        std: f64,
    },
    /// Uniform on [low, high), low < high.
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// Log-normal: ln x is normal with mean μ and standard deviation σ > 0 (median e^μ, mean
    /// e^{μ+σ²/2}).
    LogNormal {
        /// Mean μ of ln x.
        mu: f64,
        /// Standard deviation σ of ln x.
        sigma: f64,
    },
    /// A normal or log-normal distribution truncated to [low, high]: drawn from `base` and
    /// redrawn (from the case's own stream) until inside, at most [`MAX_REJECTIONS`] times.
    Truncated {
        /// The distribution truncated: [`Normal`](Self::Normal) or
        /// [`LogNormal`](Self::LogNormal).
        base: Base,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
}

/// The distribution a [`Distribution::Truncated`] truncates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Base {
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean μ.
        mean: f64,
        /// Standard deviation σ.
        std: f64,
    },
    /// Log-normal with μ and σ of ln x.
    LogNormal {
        /// Mean μ of ln x.
        mu: f64,
        /// Standard deviation σ of ln x.
        sigma: f64,
    },
}

impl Base {
    /// Probability of [low, high]: Φ(b) − Φ(a) of the standardized ends (of ln x for the
    /// log-normal), Φ(z) = erfc(−z/√2)/2.
    fn probability(self, low: f64, high: f64) -> f64 {
        let (centre, scale, a, b) = match self {
            Base::Normal { mean, std } => (mean, std, low, high),
            Base::LogNormal { mu, sigma } => {
                if high <= 0.0 {
                    return 0.0;
                }
                let a = if low > 0.0 {
                    low.ln()
                } else {
                    f64::NEG_INFINITY
                };
                (mu, sigma, a, high.ln())
            }
        };
        let phi = |x: f64| 0.5 * libm::erfc(-(x - centre) / (scale * std::f64::consts::SQRT_2));
        phi(b) - phi(a)
    }

    fn untruncated(self) -> Distribution {
        match self {
            Base::Normal { mean, std } => Distribution::Normal { mean, std },
            Base::LogNormal { mu, sigma } => Distribution::LogNormal { mu, sigma },
        }
    }
}

impl Distribution {
    /// Checks the distribution's parameters; `field` names it in the error.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite parameters, σ ≤ 0, low ≥ high, or a
    /// truncation interval with less than [`MIN_TRUNCATED_MASS`] of the base's probability.
    pub fn validate(&self, field: &str) -> Result<()> {
        let check = |name: &str, v: f64| crate::error::finite(format!("{field}: {name}"), v);
        let spread = |name: &str, v: f64| crate::error::positive(format!("{field}: {name}"), v);
        match *self {
            Distribution::Normal { mean, std } => {
                check("mean", mean)?;
                spread("std", std)?;
            }
            Distribution::LogNormal { mu, sigma } => {
                check("mu", mu)?;
                spread("sigma", sigma)?;
            }
            Distribution::Uniform { low, high } => {
                check("low", low)?;
                check("high", high)?;
                ordered(field, low, high)?;
            }
            Distribution::Truncated { base, low, high } => {
                base.untruncated().validate(field)?;
                // Either end may be infinite (one-sided truncation), neither NaN.
                ordered(field, low, high)?;
                let mass = base.probability(low, high);
                if mass < MIN_TRUNCATED_MASS {
                    return Err(Error::InvalidParameter {
                        field: format!("{field}: low"),
                        value: low,
                        reason: "the truncation interval [low, high] holds less than 1e-3 of \
                                 the distribution's probability",
                    });
                }
            }
        }
        Ok(())
    }

    /// One value, drawn from `rng`.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if a truncated distribution rejects [`MAX_REJECTIONS`] draws.
    pub fn sample(&self, rng: &mut ChaCha8Rng) -> Result<f64> {
        let normal = |rng: &mut ChaCha8Rng| -> f64 { StandardNormal.sample(rng) };
        Ok(match *self {
            Distribution::Normal { mean, std } => mean + std * normal(rng),
            Distribution::LogNormal { mu, sigma } => (mu + sigma * normal(rng)).exp(),
            Distribution::Uniform { low, high } => low + (high - low) * rng.random::<f64>(),
            Distribution::Truncated { base, low, high } => {
                let base = base.untruncated();
                for _ in 0..MAX_REJECTIONS {
                    let x = base.sample(rng)?;
                    if (low..=high).contains(&x) {
                        return Ok(x);
                    }
                }
                return Err(Error::NotConverged {
                    what: format!("truncated sampling on [{low}, {high}] (draws rejected)"),
                    iterations: MAX_REJECTIONS,
                    change: 1.0,
                });
            }
        })
    }
}

fn ordered(field: &str, low: f64, high: f64) -> Result<()> {
    if low < high {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            field: format!("{field}: high"),
            value: high,
            reason: "must be greater than low",
        })
    }
}

/// What a parameter takes: explicit values (grid and list plans) or a distribution (random
/// plans).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// The values, in order.
    List(Vec<f64>),
    /// A distribution.
    Random(Distribution),
}

/// `n` values evenly spaced from `start` to `stop` inclusive (`n = 1`: `start`).
pub fn linspace(start: f64, stop: f64, n: usize) -> Vec<f64> {
    let step = if n > 1 {
        (stop - start) / (n - 1) as f64
    } else {
        0.0
    };
    (0..n).map(|i| start + step * i as f64).collect()
}

/// `n` values evenly spaced in log from `start` to `stop` inclusive (both > 0).
pub fn logspace(start: f64, stop: f64, n: usize) -> Vec<f64> {
    linspace(start.ln(), stop.ln(), n)
        .into_iter()
        .map(f64::exp)
        .collect()
}

/// A parameter of a study: its name (a column of the table) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name, unique within the study.
    pub name: String,
    /// Its values.
    pub values: Values,
}

impl Parameter {
    /// A parameter taking the listed values.
    pub fn list(name: impl Into<String>, values: impl Into<Vec<f64>>) -> Self {
        Self {
            name: name.into(),
            values: Values::List(values.into()),
        }
    }

    /// A parameter drawn from a distribution.
    pub fn random(name: impl Into<String>, distribution: Distribution) -> Self {
        Self {
            name: name.into(),
            values: Values::Random(distribution),
        }
    }
}

/// How the cases are made of the parameters' values (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    /// Full factorial, row-major (the last parameter fastest).
    Grid,
    /// The i-th value of every parameter.
    List,
    /// Random samples.
    Random {
        /// Number of cases.
        samples: usize,
        /// Seed of the generator.
        seed: u64,
    },
}

/// The parameters of a study and the plan that makes its cases (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    plan: Plan,
    parameters: Vec<Parameter>,
    n_cases: usize,
}

impl Design {
    /// Checks the parameters against the plan and counts the cases.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite listed value or an invalid distribution;
    /// [`Error::SizeMismatch`] for lists of different lengths in a list plan, or no
    /// parameters; [`Error::InvalidTable`] for a duplicate name, a distribution in a grid or
    /// list plan, a list in a random plan, an empty list; [`Error::TooLarge`] beyond
    /// [`MAX_CASES`] cases.
    pub fn new(plan: Plan, parameters: Vec<Parameter>) -> Result<Self> {
        let bad = |reason: String| Error::InvalidTable {
            field: "study parameters".into(),
            reason,
        };
        if parameters.is_empty() {
            return Err(bad("a study needs at least one parameter".into()));
        }
        for (i, p) in parameters.iter().enumerate() {
            if p.name.is_empty() {
                return Err(bad(format!("parameter {i} has an empty name")));
            }
            if parameters[..i].iter().any(|q| q.name == p.name) {
                return Err(bad(format!("parameter name {:?} is given twice", p.name)));
            }
            match (&p.values, plan) {
                (Values::List(v), Plan::Grid | Plan::List) => {
                    if v.is_empty() {
                        return Err(bad(format!("parameter {:?} has no values", p.name)));
                    }
                    for (j, &x) in v.iter().enumerate() {
                        crate::error::finite(format!("parameter {:?} value {j}", p.name), x)?;
                    }
                }
                (Values::Random(d), Plan::Random { .. }) => d.validate(&p.name)?,
                (Values::List(_), Plan::Random { .. }) => {
                    return Err(bad(format!(
                        "parameter {:?} lists values, but the plan is random: give it a \
                         distribution",
                        p.name
                    )));
                }
                (Values::Random(_), _) => {
                    return Err(bad(format!(
                        "parameter {:?} has a distribution, but the plan is not random: give \
                         it values",
                        p.name
                    )));
                }
            }
        }
        let mut lengths = parameters.iter().map(|p| match &p.values {
            Values::List(v) => v.len(),
            Values::Random(_) => 0,
        });
        let n_cases = match plan {
            Plan::Grid => lengths.try_fold(1_usize, |n, l| n.checked_mul(l)),
            Plan::List => {
                let first = parameters[0].name.clone();
                let n = lengths.clone().next().unwrap_or(0);
                if let Some((p, l)) = parameters.iter().zip(lengths).find(|(_, l)| *l != n) {
                    return Err(Error::SizeMismatch {
                        what: format!(
                            "values of parameter {:?} (a list plan takes as many values of \
                             every parameter as of {first:?})",
                            p.name
                        ),
                        found: l,
                        expected: n,
                    });
                }
                Some(n)
            }
            Plan::Random { samples, .. } => {
                if samples == 0 {
                    return Err(bad("a random plan needs samples >= 1".into()));
                }
                Some(samples)
            }
        };
        let n_cases = n_cases
            .filter(|&n| n <= MAX_CASES)
            .ok_or_else(|| bad(format!("the design has more than {MAX_CASES} cases")))?;
        Ok(Self {
            plan,
            parameters,
            n_cases,
        })
    }

    /// The plan.
    pub fn plan(&self) -> Plan {
        self.plan
    }

    /// The parameters, in order.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// Number of cases.
    pub fn n_cases(&self) -> usize {
        self.n_cases
    }

    /// The parameter values of case `index` (module docs), in parameter order.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for an index beyond the cases; a truncated distribution's
    /// [`Error::NotConverged`].
    pub fn case(&self, index: usize) -> Result<Vec<f64>> {
        if index >= self.n_cases {
            return Err(Error::SizeMismatch {
                what: "study case index (one past the last case given)".into(),
                found: index + 1,
                expected: self.n_cases,
            });
        }
        let listed = |p: &Parameter, j: usize| match &p.values {
            Values::List(v) => v[j],
            Values::Random(_) => f64::NAN, // excluded by `new`
        };
        match self.plan {
            Plan::List => Ok(self.parameters.iter().map(|p| listed(p, index)).collect()),
            Plan::Grid => {
                let mut rest = index;
                let mut values = vec![0.0; self.parameters.len()];
                for (value, p) in values.iter_mut().zip(&self.parameters).rev() {
                    let n = match &p.values {
                        Values::List(v) => v.len(),
                        Values::Random(_) => 1,
                    };
                    *value = listed(p, rest % n);
                    rest /= n;
                }
                Ok(values)
            }
            Plan::Random { seed, .. } => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(index as u64);
                self.parameters
                    .iter()
                    .map(|p| match &p.values {
                        Values::Random(d) => d.sample(&mut rng),
                        Values::List(_) => Ok(f64::NAN), // excluded by `new`
                    })
                    .collect()
            }
        }
    }
}
