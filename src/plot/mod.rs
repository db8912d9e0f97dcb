//! Figures as SVG and PNG files (feature `plot`, on by default).
//!
//! A [`Figure`] is a two-dimensional chart: a title, two axis labels and one or more
//! [`Series`] (solid lines, dashed lines or points) on linear or base-10 logarithmic axes
//! ([`Scale`]). [`Figure::save`] writes it as `stem.svg` and `stem.png`; [`save_grid`] puts
//! several figures side by side or in a grid in one image (e.g. the X and Y displacement
//! histories of a node, or an orbit next to its spectrum).
//!
//! ```no_run
//! use rotordyn::plot::{Figure, Scale, Series};
//!
//! let t: Vec<f64> = (0..=200).map(|i| 0.001 * i as f64).collect();
//! let x: Vec<f64> = t.iter().map(|t| 2e-6 * (300.0 * t).sin()).collect();
//! Figure::new("Node 4 response", "time [s]", "X displacement [m]")
//!     .series(Series::line("X", t, x))
//!     .save("node4_x")?; // node4_x.svg and node4_x.png
//! # Ok::<(), rotordyn::Error>(())
//! ```
//!
//! Marks annotate the data without moving the axis ranges: [`Figure::shade_x`] (a grey band,
//! e.g. an operating speed range or a region where a model does not hold), [`Figure::vline`]
//! and [`Figure::hline`] (dashed reference lines with a label), [`Figure::text`] (a label at a
//! data point); [`Figure::note`] adds a caption line under the title, [`Figure::legend`] moves
//! or hides the legend, and [`Series::color`] pins a series to a palette colour (forward whirl
//! always blue, say). A title too wide for the figure is drawn smaller, down to half size.
//!
//! Layout of the module: `figure` (the [`Figure`] and its files), `series`, `axes` (scales,
//! ranges, ticks), `marks`, `grid` ([`save_grid`]), `render` (drawing on plotters), `clip`,
//! `output` (font and PNG encoding); and one file per engineering plot, each a `figure` method
//! of the result it draws (the sensitivity functions of
//! [`SensitivitySolution`](crate::analysis::SensitivitySolution), …).
//!
//! What is drawn, so that a figure reads at a glance: a white background, the title on top,
//! the axis labels exactly as given (units are whatever the caller writes into the labels; the
//! module never converts), a light grey mesh, tick labels with as many digits as the tick step
//! needs (scientific notation for tiny or huge values such as `2.0e-6`), a fixed palette of
//! eight distinct colours in series order, and a legend (top right, white box) when there is
//! more than one series or the one series has a name.
//!
//! Ranges not given are the data's range with 5 % padding (a constant series gets a range
//! around its value). Non-finite points (NaN, ±∞) are skipped, and so are non-positive values on
//! a logarithmic axis; a line is broken where a point is skipped rather than bridged. Points
//! outside a given range are clipped. A logarithmic axis whose range would hold no power of ten
//! is widened to whole decades, so that it always has ticks.
//!
//! No system fonts: plotters renders text with `ab_glyph` and the DejaVu Sans font bundled in
//! the crate (`assets/DejaVuSans.ttf`, Bitstream Vera licence, see
//! `assets/DejaVuSans-LICENSE.txt`), compiled in with `include_bytes!`, so PNGs come out the
//! same on a headless server, in a container or on CI. SVGs name the generic `sans-serif` font
//! family and leave the text as text (searchable, sharp at any zoom); the viewer picks its
//! sans-serif font.
//!
//! Errors: a figure without any drawable point is [`Error::InvalidParameter`](crate::Error::InvalidParameter), as are invalid
//! ranges or sizes; a file that cannot be written (or a drawing failure) is [`Error::Io`](crate::Error::Io) with
//! the path and a message starting with `write: `.

mod axes;
mod clip;
mod figure;
mod grid;
mod marks;
mod output;
mod render;
mod series;

// Engineering plots: one file each, as methods of the results they draw.
mod bode;
mod campbell;
mod critical_speed_map;
mod labels;
mod level_one;
mod mode_shape;
mod polar;
mod sensitivity;
#[cfg(feature = "study")]
mod study;

pub use axes::Scale;
pub use campbell::CampbellFigure;
pub use figure::{DEFAULT_HEIGHT, DEFAULT_WIDTH, Figure, Legend, MAX_SIZE, MIN_SIZE, PlotArea};
pub use grid::save_grid;
pub use series::{Series, Style};
