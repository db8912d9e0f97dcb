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
//! Errors: a figure without any drawable point is [`Error::InvalidParameter`], as are invalid
//! ranges or sizes; a file that cannot be written (or a drawing failure) is [`Error::Io`] with
//! the path and a message starting with `write: `.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::coord::combinators::{IntoLogRange, LogCoord};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontStyle, RGBColor};

use crate::error::{Error, Result};

/// The bundled font (DejaVu Sans), registered with plotters at first use.
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// The family name the bundled font is registered under (the generic family in SVGs).
const FONT: &str = "sans-serif";

/// The series colours, in order (a colour-blind-friendly "tab10"-like palette without grey).
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),  // blue
    RGBColor(255, 127, 14),  // orange
    RGBColor(44, 160, 44),   // green
    RGBColor(214, 39, 40),   // red
    RGBColor(148, 103, 189), // purple
    RGBColor(140, 86, 75),   // brown
    RGBColor(227, 119, 194), // pink
    RGBColor(23, 190, 207),  // cyan
];
const MESH_BOLD: RGBColor = RGBColor(218, 218, 218);
const MESH_LIGHT: RGBColor = RGBColor(243, 243, 243);
const LEGEND_BORDER: RGBColor = RGBColor(150, 150, 150);

/// Default figure width \[px\].
pub const DEFAULT_WIDTH: u32 = 900;
/// Default figure height \[px\].
pub const DEFAULT_HEIGHT: u32 = 600;
/// Smallest width or height accepted \[px\]: below it labels cannot fit.
pub const MIN_SIZE: u32 = 120;
/// Largest width or height accepted \[px\], of a figure and of a grid of figures: a PNG is drawn
/// at twice its size in memory (12 bytes per pixel, 805 MB at the limit), so that a typo cannot
/// ask for more memory than a machine has.
pub const MAX_SIZE: u32 = 8192;

/// Scale of an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis; non-positive values are not drawn.
    Log10,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A solid line through the points, in order.
    #[default]
    Line,
    /// A dashed line through the points, in order.
    Dashed,
    /// A filled circle at each point, no line.
    Points,
}

/// One data series: points `(x[i], y[i])` with a name (the legend entry; empty for none).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty name has no entry.
    pub name: String,
    /// Abscissae, in the units of the figure's x label.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`, in the units of the figure's y label.
    pub y: Vec<f64>,
    /// Line, dashed line or points.
    pub style: Style,
}

impl Series {
    /// A solid line through the points.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self::with_style(name, x, y, Style::Line)
    }

    /// A dashed line through the points (e.g. a reference or a bound).
    pub fn dashed(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self::with_style(name, x, y, Style::Dashed)
    }

    /// Markers at the points, no line (e.g. computed eigenvalues, measured values).
    pub fn points(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self::with_style(name, x, y, Style::Points)
    }

    /// A series drawn in `style`.
    pub fn with_style(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: Style) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            style,
        }
    }
}

/// A chart: title, axis labels, series, scales, optional ranges and the image size.
///
/// Built by chaining: `Figure::new(..).series(..).y_scale(Scale::Log10).save("stem")`.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    x_scale: Scale,
    y_scale: Scale,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    equal_aspect: bool,
    width: u32,
    height: u32,
}

/// Where the data goes in a rendered figure: the final axis ranges (after padding and
/// [`Figure::equal_aspect`]) and the size of the plotting area inside the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotArea {
    /// The x axis range, in data units.
    pub x_range: (f64, f64),
    /// The y axis range, in data units.
    pub y_range: (f64, f64),
    /// Width of the plotting area \[px\].
    pub width_px: u32,
    /// Height of the plotting area \[px\].
    pub height_px: u32,
}

impl Figure {
    /// An empty figure with a title and axis labels (write the units into the labels, e.g.
    /// `"speed [rad/s]"`), linear axes, automatic ranges and the default size 900 × 600 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            equal_aspect: false,
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
        }
    }

    /// Adds a series; series take the palette's colours in the order they are added.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Sets the x axis scale (default linear).
    pub fn x_scale(mut self, s: Scale) -> Self {
        self.x_scale = s;
        self
    }

    /// Sets the y axis scale (default linear).
    pub fn y_scale(mut self, s: Scale) -> Self {
        self.y_scale = s;
        self
    }

    /// Fixes the x axis range (default: the data with 5 % padding). Needs `lo < hi`, both
    /// finite (and > 0 on a log axis); checked when the figure is drawn.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fixes the y axis range; as [`Figure::x_range`].
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Same data units per pixel on x and y, so that circles look round (orbits). The axis
    /// with fewer units per pixel is widened about its centre, given ranges included. Applies
    /// when both axes are linear; ignored otherwise.
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// Sets the image size in pixels (default 900 × 600; from [`MIN_SIZE`] to [`MAX_SIZE`]
    /// each, checked when drawn). Fonts and lines scale with the size.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Writes the figure as an SVG file at `path` (as given: no extension is added).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a figure with nothing to draw or an invalid range or
    /// size; [`Error::Io`] if the file cannot be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let svg = self.to_svg_string()?;
        std::fs::write(path, svg).map_err(|e| io_error(path, e))
    }

    /// Writes the figure as a PNG file at `path`, which must end in `.png`.
    ///
    /// # Errors
    /// As [`Figure::save_svg`]; a path not ending in `.png` is [`Error::Io`].
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let layout = self.prepare()?;
        check_png_path(path)?;
        ensure_font(path)?;
        write_png(path, (self.width, self.height), |root| {
            draw_figure(root, self, &layout, PNG)
        })
    }

    /// Writes `stem.svg` and `stem.png` (the extensions are appended to `stem`).
    ///
    /// # Errors
    /// As [`Figure::save_svg`] and [`Figure::save_png`].
    pub fn save(&self, stem: impl AsRef<Path>) -> Result<()> {
        let stem = stem.as_ref();
        self.save_svg(with_suffix(stem, "svg"))?;
        self.save_png(with_suffix(stem, "png"))
    }

    /// The figure as SVG text.
    ///
    /// # Errors
    /// As [`Figure::save_svg`], without the file.
    pub fn to_svg_string(&self) -> Result<String> {
        let layout = self.prepare()?;
        let place = Path::new("<svg>");
        ensure_font(place)?;
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (self.width, self.height)).into_drawing_area();
            draw_figure(&root, self, &layout, SVG).map_err(|m| draw_error(place, m))?;
            root.present()
                .map_err(|e| draw_error(place, e.to_string()))?;
        }
        Ok(svg)
    }

    /// The final axis ranges and the plotting area's size when the figure is drawn at its size.
    ///
    /// # Errors
    /// As [`Figure::save_svg`], without the file.
    pub fn plot_area(&self) -> Result<PlotArea> {
        let layout = self.prepare()?;
        ensure_font(Path::new("<layout>"))?;
        let frame = frame(self, &layout, self.width, self.height, SVG)
            .map_err(|m| draw_error(Path::new("<layout>"), m))?;
        Ok(PlotArea {
            x_range: frame.x,
            y_range: frame.y,
            width_px: frame.plot_w,
            height_px: frame.plot_h,
        })
    }

    /// Checks the figure and sorts its points into drawable polylines, with padded ranges.
    fn prepare(&self) -> Result<Prepared> {
        let what = format!("figure \"{}\"", self.title);
        for (field, v) in [("width [px]", self.width), ("height [px]", self.height)] {
            if v < MIN_SIZE {
                return Err(Error::InvalidParameter {
                    field: format!("{what}: {field}"),
                    value: f64::from(v),
                    reason: "must be at least 120 px",
                });
            }
            if v > MAX_SIZE {
                return Err(Error::InvalidParameter {
                    field: format!("{what}: {field}"),
                    value: f64::from(v),
                    reason: "must be at most 8192 px (plot::MAX_SIZE)",
                });
            }
        }
        for (field, range, scale) in [
            ("x range", self.x_range, self.x_scale),
            ("y range", self.y_range, self.y_scale),
        ] {
            if let Some((lo, hi)) = range {
                check_range(&what, field, lo, hi, scale)?;
            }
        }
        let mut series = Vec::with_capacity(self.series.len());
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for (k, s) in self.series.iter().enumerate() {
            if s.x.len() != s.y.len() {
                return Err(Error::InvalidParameter {
                    field: format!("{what}: series {k} \"{}\": number of y values", s.name),
                    value: s.y.len() as f64,
                    reason: "must equal the number of x values",
                });
            }
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if valid(x, self.x_scale) && valid(y, self.y_scale) {
                    xs.push(x);
                    ys.push(y);
                    if let Some(run) = runs.last_mut() {
                        run.push((x, y));
                    }
                } else if runs.last().is_some_and(|r| !r.is_empty()) {
                    runs.push(Vec::new());
                }
            }
            runs.retain(|r| !r.is_empty());
            series.push(runs);
        }
        if xs.is_empty() {
            return Err(Error::InvalidParameter {
                field: format!("{what}: number of drawable points"),
                value: 0.0,
                reason: "must be > 0: add a series with finite points (> 0 on a log axis)",
            });
        }
        let x = match self.x_range {
            Some(r) => r,
            None => auto_range(&xs, self.x_scale),
        };
        let y = match self.y_range {
            Some(r) => r,
            None => auto_range(&ys, self.y_scale),
        };
        Ok(Prepared { series, x, y })
    }
}

/// Writes `figures` into one image, `columns` per row (rows as needed, filled left to right),
/// as `stem.svg` and `stem.png`. Each cell is as large as the largest figure's size, so the
/// image is `columns × cell width` by `rows × cell height`.
///
/// # Errors
/// [`Error::InvalidParameter`] for no figures, `columns == 0` or a figure that cannot be
/// drawn; [`Error::Io`] if a file cannot be written.
pub fn save_grid(figures: &[Figure], columns: usize, stem: impl AsRef<Path>) -> Result<()> {
    let stem = stem.as_ref();
    if figures.is_empty() || columns == 0 {
        return Err(Error::InvalidParameter {
            field: if figures.is_empty() {
                "grid: number of figures".to_string()
            } else {
                "grid: columns".to_string()
            },
            value: 0.0,
            reason: "must be > 0",
        });
    }
    let columns = columns.min(figures.len());
    let rows = figures.len().div_ceil(columns);
    let layouts = figures
        .iter()
        .map(Figure::prepare)
        .collect::<Result<Vec<_>>>()?;
    let cell_w = figures
        .iter()
        .map(|f| f.width)
        .max()
        .unwrap_or(DEFAULT_WIDTH);
    let cell_h = figures
        .iter()
        .map(|f| f.height)
        .max()
        .unwrap_or(DEFAULT_HEIGHT);
    let side = |n: usize, cell: u32| {
        u32::try_from(n)
            .ok()
            .and_then(|n| n.checked_mul(cell))
            .filter(|&side| side <= MAX_SIZE)
    };
    let (Some(w), Some(h)) = (side(columns, cell_w), side(rows, cell_h)) else {
        return Err(Error::InvalidParameter {
            field: "grid: image size [px]".to_string(),
            value: figures.len() as f64,
            reason: "must be at most 8192 px (plot::MAX_SIZE) each way",
        });
    };

    let svg_path = with_suffix(stem, "svg");
    ensure_font(&svg_path)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        draw_grid(&root, figures, &layouts, rows, columns, SVG)
            .map_err(|m| draw_error(&svg_path, m))?;
        root.present()
            .map_err(|e| draw_error(&svg_path, e.to_string()))?;
    }
    std::fs::write(&svg_path, svg).map_err(|e| io_error(&svg_path, e))?;

    let png_path = with_suffix(stem, "png");
    write_png(&png_path, (w, h), |root| {
        draw_grid(root, figures, &layouts, rows, columns, PNG)
    })
}

/// Draws at [`PNG`]'s zoom into memory, averages down to `size` and writes the PNG file.
fn write_png(
    path: &Path,
    (w, h): (u32, u32),
    draw: impl Fn(&DrawingArea<BitMapBackend<'_>, Shift>) -> std::result::Result<(), String>,
) -> Result<()> {
    let z = PNG.zoom as usize;
    let (wz, hz) = (w as usize * z, h as usize * z);
    // Sizes are at most MAX_SIZE (checked by the callers); the memory is asked for, not assumed.
    let mut big = Vec::new();
    big.try_reserve_exact(wz * hz * 3)
        .map_err(|e| draw_error(path, e.to_string()))?;
    big.resize(wz * hz * 3, 255u8);
    {
        let root =
            BitMapBackend::with_buffer(&mut big, (w * PNG.zoom, h * PNG.zoom)).into_drawing_area();
        draw(&root).map_err(|m| draw_error(path, m))?;
        root.present()
            .map_err(|e| draw_error(path, e.to_string()))?;
    }
    let (wu, hu) = (w as usize, h as usize);
    let mut small = vec![0u8; wu * hu * 3];
    let n = (z * z) as u32;
    for row in 0..hu {
        for col in 0..wu {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..z {
                    let base = ((row * z + dy) * wz + col * z) * 3 + c;
                    for dx in 0..z {
                        sum += u32::from(big[base + dx * 3]);
                    }
                }
                small[(row * wu + col) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    let mut backend = BitMapBackend::new(path, (w, h));
    backend
        .blit_bitmap((0, 0), (w, h), &small)
        .map_err(|e| draw_error(path, e.to_string()))?;
    backend
        .present()
        .map_err(|e| draw_error(path, e.to_string()))
}

/// The drawable polylines of each series and the axis ranges before the aspect correction.
struct Prepared {
    /// Per series, its runs of consecutive drawable points.
    series: Vec<Vec<Vec<(f64, f64)>>>,
    x: (f64, f64),
    y: (f64, f64),
}

/// Registers the bundled font once; `place` names the output in the error.
fn ensure_font(place: &Path) -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(draw_error(
            place,
            "the bundled font cannot be loaded".to_string(),
        ))
    }
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    draw_error(path, e.to_string())
}

fn draw_error(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: format!("write: {message}"),
    }
}

fn check_png_path(path: &Path) -> Result<()> {
    let png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png {
        Ok(())
    } else {
        Err(draw_error(
            path,
            "a PNG file name must end in .png".to_string(),
        ))
    }
}

/// `stem` with `.ext` appended (not replacing an extension: `run.v2` → `run.v2.svg`).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn valid(v: f64, scale: Scale) -> bool {
    v.is_finite() && (scale == Scale::Linear || v > 0.0)
}

fn check_range(what: &str, field: &str, lo: f64, hi: f64, scale: Scale) -> Result<()> {
    let bad = |value: f64, reason: &'static str| {
        Err(Error::InvalidParameter {
            field: format!("{what}: {field}"),
            value,
            reason,
        })
    };
    if !lo.is_finite() {
        return bad(lo, "lower end must be finite");
    }
    if !hi.is_finite() || hi <= lo {
        return bad(hi, "upper end must be finite and above the lower end");
    }
    if scale == Scale::Log10 && lo <= 0.0 {
        return bad(lo, "lower end must be > 0 on a log axis");
    }
    Ok(())
}

/// The values' range with 5 % padding (in log10 on a log axis, widened to whole decades when
/// it would hold no power of ten).
fn auto_range(values: &[f64], scale: Scale) -> (f64, f64) {
    let t = |v: f64| match scale {
        Scale::Linear => v,
        Scale::Log10 => v.log10(),
    };
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(t(v)), hi.max(t(v)))
        });
    let span = hi - lo;
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()) && span.is_finite() {
        0.05 * span
    } else {
        match scale {
            Scale::Linear if lo != 0.0 => 0.05 * lo.abs(),
            Scale::Linear => 1.0,
            Scale::Log10 => 0.05,
        }
    };
    let (mut lo, mut hi) = (lo - pad, hi + pad);
    match scale {
        Scale::Linear => (lo, hi),
        Scale::Log10 => {
            if lo.ceil() > hi {
                lo = lo.floor();
                hi = hi.ceil();
            }
            (10f64.powf(lo), 10f64.powf(hi))
        }
    }
}

/// Pixel sizes of one drawing, scaled with the cell size.
struct Metrics {
    title: f64,
    label: f64,
    tick: f64,
    legend: f64,
    line: u32,
    marker: u32,
    margin: u32,
    /// Mesh, axis and legend-box line width.
    thin: u32,
    /// Tick mark length; plotters leaves twice this between an axis and its tick labels.
    tick_mark: u32,
    /// Downward shift of vertically centred text, in font sizes: plotters' `ab_glyph` text
    /// sits about a quarter of the font size high on bitmaps (SVG viewers place it right).
    text_dy: f64,
}

/// What a drawing is for: device pixels per figure pixel, and whether it is a bitmap.
#[derive(Debug, Clone, Copy)]
struct Target {
    zoom: u32,
    bitmap: bool,
}

/// SVG: text stays text; one device pixel per pixel.
const SVG: Target = Target {
    zoom: 1,
    bitmap: false,
};
/// PNG: drawn at twice the size and averaged down 2 × 2 (anti-aliased lines).
const PNG: Target = Target {
    zoom: 2,
    bitmap: true,
};

impl Metrics {
    /// Sizes for a cell of `w × h` device pixels drawn for `target`.
    fn new(w: u32, h: u32, target: Target) -> Self {
        let zoom = f64::from(target.zoom);
        let s = (f64::from(w) / zoom / 900.0)
            .min(f64::from(h) / zoom / 600.0)
            .clamp(0.55, 3.0)
            * zoom;
        Self {
            title: 24.0 * s,
            label: 19.0 * s,
            tick: 16.0 * s,
            legend: 16.0 * s,
            line: (2.0 * s).round().max(1.0) as u32,
            marker: (3.5 * s).round().max(2.0) as u32,
            margin: (14.0 * s).round() as u32,
            thin: s.round().max(1.0) as u32,
            tick_mark: (5.0 * s).round().max(2.0) as u32,
            text_dy: if target.bitmap { 0.27 } else { 0.0 },
        }
    }
}

/// The final layout of one chart in a cell of `w × h` pixels.
struct Frame {
    metrics: Metrics,
    title_h: u32,
    x: (f64, f64),
    y: (f64, f64),
    x_area: u32,
    y_area: u32,
    margin_right: u32,
    x_ticks: usize,
    y_ticks: usize,
    plot_w: u32,
    plot_h: u32,
}

fn text_size(text: &str, px: f64) -> std::result::Result<(u32, u32), String> {
    if text.is_empty() {
        return Ok((0, 0));
    }
    FontDesc::new(FontFamily::Name(FONT), px, FontStyle::Normal)
        .box_size(text)
        .map_err(|e| format!("text layout: {e}"))
}

/// The tick values plotters will label on an axis, and their maximum label size.
fn ticks(
    range: (f64, f64),
    scale: Scale,
    n: usize,
    px: f64,
) -> std::result::Result<(u32, u32), String> {
    let fmt = formatter(range, scale, n);
    let mut size = (0, 0);
    for v in tick_values(range, scale, n) {
        let (w, h) = text_size(&fmt(v), px)?;
        size = (size.0.max(w), size.1.max(h));
    }
    Ok(size)
}

fn frame(
    fig: &Figure,
    prep: &Prepared,
    w: u32,
    h: u32,
    target: Target,
) -> std::result::Result<Frame, String> {
    let m = Metrics::new(w, h, target);
    let title_h = if fig.title.is_empty() {
        m.margin
    } else {
        text_size(&fig.title, m.title)?.1 + m.margin * 3 / 2
    };
    let x_ticks = ((f64::from(w) / (9.0 * m.tick)) as usize).clamp(3, 10);
    let y_ticks = ((f64::from(h) / (4.0 * m.tick)) as usize).clamp(3, 10);
    let tick_gap = 2 * m.tick_mark;
    let x_desc_h = text_size(&fig.x_label, m.label)?.1;
    let y_desc_h = text_size(&fig.y_label, m.label)?.1;
    let (mut x, mut y) = (prep.x, prep.y);
    let mut frame = None;
    // The y tick labels' width sets the plotting width, which (with equal aspect) sets the
    // ranges, which set the labels: iterate to a fixed point (two or three passes).
    let mut y_area_min = 0;
    for _ in 0..4 {
        let (xw, xh) = ticks(x, fig.x_scale, x_ticks, m.tick)?;
        let (yw, _) = ticks(y, fig.y_scale, y_ticks, m.tick)?;
        let x_area = tick_gap + xh + m.margin + x_desc_h + m.margin / 2;
        let y_area = (tick_gap + yw + m.margin + y_desc_h + m.margin / 2).max(y_area_min);
        let margin_right = m.margin.max(xw / 2 + 4);
        let plot_w = w.saturating_sub(m.margin + margin_right + y_area).max(1);
        let plot_h = h.saturating_sub(title_h + m.margin + x_area).max(1);
        let aspect =
            fig.equal_aspect && fig.x_scale == Scale::Linear && fig.y_scale == Scale::Linear;
        let stable = y_area == y_area_min || !aspect;
        y_area_min = y_area;
        if aspect {
            (x, y) = equalize(prep.x, prep.y, plot_w, plot_h);
        }
        frame = Some(Frame {
            title_h,
            x,
            y,
            x_area,
            y_area,
            margin_right,
            x_ticks,
            y_ticks,
            plot_w,
            plot_h,
            metrics: Metrics::new(w, h, target),
        });
        if stable {
            break;
        }
    }
    frame.ok_or_else(|| "layout failed".to_string())
}

/// Widens one of the ranges about its centre so that both have the same units per pixel.
fn equalize(x: (f64, f64), y: (f64, f64), pw: u32, ph: u32) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(pw), f64::from(ph));
    let ux = (x.1 - x.0) / pw;
    let uy = (y.1 - y.0) / ph;
    let u = ux.max(uy);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * u * px, c + 0.5 * u * px)
    };
    (widen(x, pw), widen(y, ph))
}

/// The tick values plotters labels on an axis asked for `n` labels.
fn tick_values(range: (f64, f64), scale: Scale, n: usize) -> Vec<f64> {
    match scale {
        Scale::Linear => RangedCoordf64::from(range.0..range.1).key_points(n),
        Scale::Log10 => LogCoord::from((range.0..range.1).log_scale()).key_points(n),
    }
}

/// The fewest decimals (up to 9) that write every value to within a millionth of `step`.
fn decimals_for(values: &[f64], step: f64) -> usize {
    (0..=9)
        .find(|&d| {
            let k = 10f64.powi(d as i32);
            values
                .iter()
                .all(|v| ((v * k).round() / k - v).abs() <= 1e-6 * step)
        })
        .unwrap_or(9)
}

/// Tick label text for an axis. Linear: plain decimals when the largest tick is within
/// [1e-3, 1e5), else a common exponent (`-1.5e-6 … 0.5e-6`), in both cases with as many
/// decimals as the ticks need, and `0` for zero. Log: 3 significant digits, plain
/// (`0.01 … 1000`) or all scientific (`1e-7 … 1e2`) when a tick is outside [1e-3, 1e5).
fn formatter(range: (f64, f64), scale: Scale, n: usize) -> impl Fn(f64) -> String {
    let ticks = tick_values(range, scale, n);
    let span = (range.1 - range.0).abs();
    let step = ticks
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|d| *d > 1e-12 * span)
        .fold(span, f64::min);
    let mag = ticks
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(if ticks.is_empty() {
            range.0.abs().max(range.1.abs())
        } else {
            0.0
        });
    let min_tick = ticks.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()));
    let plain = (1e-3..1e5).contains(&mag) && (scale == Scale::Linear || min_tick >= 1e-3);
    let exp = if mag > 0.0 {
        mag.log10().floor() as i32
    } else {
        0
    };
    let unit = 10f64.powi(exp);
    let decimals = if plain {
        decimals_for(&ticks, step)
    } else {
        let mantissas: Vec<f64> = ticks.iter().map(|v| v / unit).collect();
        decimals_for(&mantissas, step / unit)
    };
    move |v: f64| {
        if scale == Scale::Log10 {
            return if plain { compact(v) } else { compact_sci(v) };
        }
        if v.abs() <= 1e-9 * span {
            "0".to_string()
        } else if plain {
            format!("{v:.decimals$}")
        } else {
            format!("{:.decimals$}e{exp}", v / unit)
        }
    }
}

/// Three significant digits, trailing zeros dropped: `0.001`, `250`, `2.5e-6`, `1e6`.
fn compact(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".to_string();
    }
    if (1e-3..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        trim_zeros(format!("{v:.decimals$}"))
    } else {
        compact_sci(v)
    }
}

/// Three significant digits in scientific notation, trailing zeros dropped: `2.5e-6`, `1e0`.
fn compact_sci(v: f64) -> String {
    let s = format!("{v:.2e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa.to_string())),
        None => s,
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn draw_grid<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figures: &[Figure],
    layouts: &[Prepared],
    rows: usize,
    columns: usize,
    target: Target,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let cells = root.split_evenly((rows, columns));
    for ((fig, prep), cell) in figures.iter().zip(layouts).zip(cells) {
        draw_figure(&cell, fig, prep, target)?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    prep: &Prepared,
    target: Target,
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(err)?;
    let (w, h) = area.dim_in_pixel();
    let f = frame(fig, prep, w, h, target)?;
    let m = &f.metrics;
    let (title_area, chart_area) = area.split_vertically(f.title_h);
    if !fig.title.is_empty() {
        let style = TextStyle::from((FONT, m.title).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        // Centred over the plotting area rather than the whole cell.
        let cx = (m.margin + f.y_area) as i32 + (f.plot_w / 2) as i32;
        title_area
            .draw_text(
                &fig.title,
                &style,
                (
                    cx,
                    (f.title_h / 2 + m.margin / 4) as i32 + (m.text_dy * m.title).round() as i32,
                ),
            )
            .map_err(err)?;
    }
    let (x, y) = (f.x.0..f.x.1, f.y.0..f.y.1);
    match (fig.x_scale, fig.y_scale) {
        (Scale::Linear, Scale::Linear) => draw_chart::<_, RangedCoordf64, RangedCoordf64>(
            &chart_area,
            fig,
            prep,
            &f,
            x.into(),
            y.into(),
        ),
        (Scale::Linear, Scale::Log10) => draw_chart::<_, RangedCoordf64, LogCoord<f64>>(
            &chart_area,
            fig,
            prep,
            &f,
            x.into(),
            y.log_scale().into(),
        ),
        (Scale::Log10, Scale::Linear) => draw_chart::<_, LogCoord<f64>, RangedCoordf64>(
            &chart_area,
            fig,
            prep,
            &f,
            x.log_scale().into(),
            y.into(),
        ),
        (Scale::Log10, Scale::Log10) => draw_chart::<_, LogCoord<f64>, LogCoord<f64>>(
            &chart_area,
            fig,
            prep,
            &f,
            x.log_scale().into(),
            y.log_scale().into(),
        ),
    }
}

fn draw_chart<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    prep: &Prepared,
    f: &Frame,
    x: X,
    y: Y,
) -> std::result::Result<(), String>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let m = &f.metrics;
    let mut chart = ChartBuilder::on(area)
        .margin_left(m.margin)
        .margin_right(f.margin_right)
        .margin_bottom(m.margin)
        .margin_top(0)
        .x_label_area_size(f.x_area)
        .y_label_area_size(f.y_area)
        .build_cartesian_2d(x, y)
        .map_err(err)?;

    let fx = formatter(f.x, fig.x_scale, f.x_ticks);
    let fy = formatter(f.y, fig.y_scale, f.y_ticks);
    let fxr = |v: &f64| fx(*v);
    let fyr = |v: &f64| fy(*v);
    chart
        .configure_mesh()
        .x_labels(f.x_ticks)
        .y_labels(f.y_ticks)
        .x_label_formatter(&fxr)
        .y_label_formatter(&fyr)
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style((FONT, m.tick).into_font().color(&BLACK))
        .axis_desc_style((FONT, m.label).into_font().color(&BLACK))
        .bold_line_style(MESH_BOLD.stroke_width(m.thin))
        .light_line_style(MESH_LIGHT.stroke_width(m.thin))
        .x_max_light_lines(light_lines(fig.x_scale))
        .y_max_light_lines(light_lines(fig.y_scale))
        .set_all_tick_mark_size(m.tick_mark)
        .y_label_offset((m.text_dy * m.tick).round() as i32)
        .axis_style(BLACK.stroke_width(m.thin))
        .draw()
        .map_err(err)?;

    // Clip in the axes' linear space (log10 on a log axis), where lines are straight.
    let tx = Transform::new(fig.x_scale, f.x);
    let ty = Transform::new(fig.y_scale, f.y);
    let named = fig.series.iter().filter(|s| !s.name.is_empty()).count();
    let legend = named > 0;
    for (k, (s, runs)) in fig.series.iter().zip(&prep.series).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let line = color.stroke_width(m.line);
        let mut labelled = !legend || s.name.is_empty();
        match s.style {
            Style::Points => {
                let pts: Vec<(f64, f64)> = runs
                    .iter()
                    .flatten()
                    .copied()
                    .filter(|&(x, y)| tx.inside(x) && ty.inside(y))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let series = PointSeries::of_element(pts, m.marker, color.filled(), &|c, r, st| {
                    EmptyElement::at(c) + Circle::new((0, 0), r, st)
                });
                let anno = chart.draw_series(series).map_err(err)?;
                if !labelled {
                    labelled = true;
                    legend_entry(anno, s, color, m);
                }
            }
            Style::Line | Style::Dashed => {
                for run in runs {
                    for piece in clip_polyline(run, &tx, &ty) {
                        let anno = if s.style == Style::Line {
                            chart
                                .draw_series(LineSeries::new(piece, line))
                                .map_err(err)?
                        } else {
                            let dash = (4 * m.line + 2) as i32;
                            chart
                                .draw_series(DashedLineSeries::new(piece, dash, dash * 2 / 3, line))
                                .map_err(err)?
                        };
                        if !labelled {
                            labelled = true;
                            legend_entry(anno, s, color, m);
                        }
                    }
                }
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(m.margin)
            .label_font((FONT, m.legend).into_font().color(&BLACK))
            .background_style(WHITE.filled())
            .border_style(LEGEND_BORDER.stroke_width(m.thin))
            .legend_area_size(legend_len(m) + (0.6 * m.legend) as i32)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Adds the legend entry of `s` to the series just drawn.
fn legend_entry<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    s: &Series,
    color: RGBColor,
    m: &Metrics,
) {
    let marker = m.marker as i32;
    let lw = m.line;
    let len = legend_len(m);
    let style = s.style;
    let dy = (m.text_dy * m.legend).round() as i32;
    anno.label(s.name.as_str()).legend(move |(x0, y0)| {
        // The marker goes where the bitmap text actually is (see `Metrics::text_dy`).
        let y0 = y0 - dy;
        match style {
            Style::Line => {
                PathElement::new(vec![(x0, y0), (x0 + len, y0)], color.stroke_width(lw)).into_dyn()
            }
            Style::Dashed => {
                let d = 2 * lw as i32 + 3;
                DashedPathElement::new(
                    vec![(x0, y0), (x0 + len, y0)],
                    d,
                    d * 2 / 3,
                    color.stroke_width(lw),
                )
                .into_dyn()
            }
            Style::Points => Circle::new((x0 + len / 2, y0), marker, color.filled()).into_dyn(),
        }
    });
}

/// Length of a legend entry's line sample \[px\].
fn legend_len(m: &Metrics) -> i32 {
    (2.2 * m.legend) as i32
}

/// Light mesh lines: none on a linear axis (bold lines at the labels suffice), the 2…9
/// multiples of each decade on a log axis.
fn light_lines(scale: Scale) -> usize {
    match scale {
        Scale::Linear => 0,
        Scale::Log10 => 10,
    }
}

/// An axis's map to its linear space (identity or log10) and its range there.
struct Transform {
    log: bool,
    lo: f64,
    hi: f64,
}

impl Transform {
    fn new(scale: Scale, range: (f64, f64)) -> Self {
        let log = scale == Scale::Log10;
        let t = |v: f64| if log { v.log10() } else { v };
        Self {
            log,
            lo: t(range.0),
            hi: t(range.1),
        }
    }
    fn to(&self, v: f64) -> f64 {
        if self.log { v.log10() } else { v }
    }
    fn from(&self, v: f64) -> f64 {
        if self.log { 10f64.powf(v) } else { v }
    }
    fn inside(&self, v: f64) -> bool {
        let t = self.to(v);
        let tol = 1e-9 * (self.hi - self.lo);
        t >= self.lo - tol && t <= self.hi + tol
    }
}

/// Cuts a polyline to the axes' rectangle (Liang–Barsky per segment), in linear space.
fn clip_polyline(run: &[(f64, f64)], tx: &Transform, ty: &Transform) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let pts: Vec<(f64, f64)> = run.iter().map(|&(x, y)| (tx.to(x), ty.to(y))).collect();
    let back = |(x, y): (f64, f64)| (tx.from(x), ty.from(y));
    if pts.len() == 1 {
        if tx.inside(run[0].0) && ty.inside(run[0].1) {
            pieces.push(vec![run[0]]);
        }
        return pieces;
    }
    for seg in pts.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        match clip_segment(a, b, (tx.lo, tx.hi), (ty.lo, ty.hi)) {
            Some((p, q, p_cut, q_cut)) => {
                if current.is_empty() || p_cut {
                    if !current.is_empty() {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.push(back(p));
                }
                current.push(back(q));
                if q_cut {
                    pieces.push(std::mem::take(&mut current));
                }
            }
            None => {
                if !current.is_empty() {
                    pieces.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// A segment's part inside the box: its ends, and whether each end was cut.
type ClippedSegment = ((f64, f64), (f64, f64), bool, bool);

/// The part of segment a–b inside the box, and whether each end was cut.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<ClippedSegment> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_compact() {
        let labels = |range, scale, n| {
            let f = formatter(range, scale, n);
            tick_values(range, scale, n)
                .into_iter()
                .map(f)
                .collect::<Vec<_>>()
        };
        // Common exponent and the decimals the step needs.
        assert_eq!(
            labels((-2.2e-6, 2.4e-6), Scale::Linear, 9),
            [
                "-2.0e-6", "-1.5e-6", "-1.0e-6", "-0.5e-6", "0", "0.5e-6", "1.0e-6", "1.5e-6",
                "2.0e-6"
            ]
        );
        assert_eq!(
            labels((0.0, 5e-6), Scale::Linear, 6),
            ["0", "1e-6", "2e-6", "3e-6", "4e-6", "5e-6"]
        );
        assert_eq!(
            labels((-50.0, 1050.0), Scale::Linear, 6),
            ["0", "200", "400", "600", "800", "1000"]
        );
        assert_eq!(
            labels((4.75, 5.25), Scale::Linear, 6),
            ["4.8", "4.9", "5.0", "5.1", "5.2"]
        );
        assert_eq!(labels((0.5, 20.0), Scale::Log10, 6), ["1", "10"]);
        assert_eq!(
            labels((0.05, 2e5), Scale::Log10, 10),
            ["1e-1", "1e0", "1e1", "1e2", "1e3", "1e4", "1e5"]
        );
        assert_eq!(compact(2.5e-6), "2.5e-6");
        assert_eq!(compact(0.001), "0.001");
        assert_eq!(compact(300.0), "300");
    }

    #[test]
    fn auto_ranges_pad_and_handle_constants() {
        let (lo, hi) = auto_range(&[0.0, 10.0], Scale::Linear);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
        assert_eq!(auto_range(&[0.0, 0.0], Scale::Linear), (-1.0, 1.0));
        let (lo, hi) = auto_range(&[2.0, 2.0], Scale::Linear);
        assert!(lo < 2.0 && hi > 2.0);
        // 2..8 holds no power of ten: widened to 1..10.
        let (lo, hi) = auto_range(&[2.0, 8.0], Scale::Log10);
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 10.0).abs() < 1e-9);
    }

    #[test]
    fn clipping_cuts_at_the_box() {
        let t = Transform::new(Scale::Linear, (0.0, 1.0));
        let pieces = clip_polyline(&[(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5)], &t, &t);
        assert_eq!(pieces, vec![vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)]]);
        let pieces = clip_polyline(&[(0.5, 0.5), (0.5, 2.0), (0.6, 0.5)], &t, &t);
        assert_eq!(pieces.len(), 2);
    }
}
