//! The test suite, one binary (fewer link steps on small machines).

mod amb;
mod amb_loop;
mod amb_rotor;
mod builder;
mod campbell;
#[cfg(feature = "cli")]
mod cli;
#[cfg(feature = "cli")]
mod cli_report;
#[cfg(feature = "cli")]
mod cli_study;
#[cfg(feature = "cli")]
mod cli_ucs_stability;
mod common;
mod critical_speed_map;
mod element_effects;
mod elements;
mod export;
mod fast_paths;
mod frequency_response;
mod harmonic;
mod hostile_input;
#[cfg(feature = "serde")]
mod hostile_input_files;
mod level_one;
mod loads;
mod modal;
mod modal_trust;
mod mode_shape;
#[cfg(feature = "serde")]
mod model_file;
mod newmark;
mod nonlinear_force;
mod nonlinear_response;
mod paper_study;
mod pinned_outputs;
#[cfg(feature = "plot")]
mod plot;
mod post;
mod properties;
mod sampled_control;
mod statics;
#[cfg(feature = "study")]
mod study;
mod tapered;
mod thermal_bow;
mod thermal_losses;
mod thermal_moments;
mod thermal_nonlinear;
mod thermal_solver;
mod thermal_transient;
mod transient;
mod trapezoidal;
mod unbalance_report;
