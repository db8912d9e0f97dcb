//! Figures of a parameter study (features `plot` and `study`): percentile bands of curves
//! across the cases (Campbell diagram, unbalance response), as ROSS draws its stochastic
//! rotors, and histograms of one column.

use super::{Figure, Scale, Series};
use crate::error::{Error, Result};
use crate::study::{ColumnSummary, Output, StudyTable};

impl StudyTable {
    /// Percentile bands of a family of curves across the cases: curve k has, at `x[i]`, the
    /// values of column `curves[k].1[i]`; drawn are its median (solid) and its 5th and 95th
    /// percentiles (dashed), in one colour per curve. A point where no case has a value is
    /// left out.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] if a curve has not one column per x; [`Error::InvalidTable`]
    /// for an unknown column.
    pub fn band_figure(
        &self,
        title: &str,
        x_label: &str,
        y_label: &str,
        x: &[f64],
        curves: &[(String, Vec<String>)],
    ) -> Result<Figure> {
        let mut figure = Figure::new(title, x_label, y_label).note(format!(
            "median (solid), 5 % and 95 % (dashed) of {} cases",
            self.records().len()
        ));
        for (k, (label, columns)) in curves.iter().enumerate() {
            if columns.len() != x.len() {
                return Err(Error::SizeMismatch {
                    what: format!("columns of curve {label:?}"),
                    found: columns.len(),
                    expected: x.len(),
                });
            }
            let mut bands = [Vec::new(), Vec::new(), Vec::new()];
            for name in columns {
                let values = self.column(name).ok_or_else(|| Error::InvalidTable {
                    field: "study figure".into(),
                    reason: format!("the table has no column {name:?}"),
                })?;
                let values: Vec<f64> = values.into_iter().flatten().collect();
                let s = ColumnSummary::of(&values);
                for (band, v) in
                    bands
                        .iter_mut()
                        .zip([s.map(|s| s.p05), s.map(|s| s.p50), s.map(|s| s.p95)])
                {
                    band.push(v.unwrap_or(f64::NAN));
                }
            }
            let [p05, p50, p95] = bands;
            figure = figure
                .series(Series::line(label.clone(), x.to_vec(), p50).color(k))
                .series(Series::dashed("", x.to_vec(), p05).color(k))
                .series(Series::dashed("", x.to_vec(), p95).color(k));
        }
        Ok(figure)
    }

    /// A histogram of a column over the cases with a value: `bins` equal bins from its
    /// smallest to its largest value, drawn as a step outline of the counts, with its median
    /// and 5 % / 95 % percentiles marked.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] for an unknown column or one without values;
    /// [`Error::InvalidParameter`] for no bins.
    pub fn histogram(&self, column: &str, bins: usize) -> Result<Figure> {
        let unknown = |reason: String| Error::InvalidTable {
            field: "study histogram".into(),
            reason,
        };
        let values: Vec<f64> = self
            .column(column)
            .ok_or_else(|| unknown(format!("the table has no column {column:?}")))?
            .into_iter()
            .flatten()
            .collect();
        let s = ColumnSummary::of(&values)
            .ok_or_else(|| unknown(format!("column {column:?} has no values")))?;
        if bins == 0 {
            return Err(Error::InvalidParameter {
                field: "study histogram: bins".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let width = if s.max > s.min {
            (s.max - s.min) / bins as f64
        } else {
            1.0
        };
        let mut counts = vec![0_usize; bins];
        for v in &values {
            let bin = (((v - s.min) / width) as usize).min(bins - 1);
            counts[bin] += 1;
        }
        let (mut x, mut y) = (vec![s.min], vec![0.0]);
        for (i, &c) in counts.iter().enumerate() {
            let left = s.min + width * i as f64;
            x.extend([left, left + width]);
            y.extend([c as f64, c as f64]);
        }
        x.push(s.min + width * bins as f64);
        y.push(0.0);
        Ok(
            Figure::new(format!("Histogram of {column}"), column, "cases per bin")
                .note(format!(
                    "{} cases, mean {:.4e}, standard deviation {:.3e}",
                    s.count, s.mean, s.std
                ))
                .series(Series::line("", x, y))
                .vline(s.p50, "median")
                .vline(s.p05, "5 %")
                .vline(s.p95, "95 %"),
        )
    }

    /// The study's standard figures, as (file stem, figure): per [`Output::Modal`] its
    /// Campbell bands (`campbell_bands_I`, damped frequency per mode against the speed, with
    /// the 1X line), per [`Output::Unbalance`] its response bands (`unbalance_bands_I`, one
    /// curve per probe, log amplitude), and a histogram (`histogram_COLUMN`, √n bins, 10 to
    /// 50) of each of `histograms`.
    ///
    /// # Errors
    /// As [`band_figure`](Self::band_figure) and [`histogram`](Self::histogram).
    pub fn figures(
        &self,
        outputs: &[Output],
        histograms: &[String],
    ) -> Result<Vec<(String, Figure)>> {
        let mut figures = Vec::new();
        for (i, output) in outputs.iter().enumerate() {
            match output {
                Output::Modal { speeds, modes, .. } => {
                    let curves: Vec<_> = (1..=*modes)
                        .map(|k| {
                            let columns = speeds
                                .iter()
                                .map(|w| format!("damped_frequency_{k}@{w}"))
                                .collect();
                            (format!("mode {k}"), columns)
                        })
                        .collect();
                    let figure = self
                        .band_figure(
                            "Campbell diagram across the cases",
                            "spin speed Ω [rad/s]",
                            "damped natural frequency ω_d [rad/s]",
                            speeds,
                            &curves,
                        )?
                        .series(Series::dashed("1X", speeds.clone(), speeds.clone()).color(7));
                    figures.push((format!("campbell_bands_{i}"), figure));
                }
                Output::Unbalance { speeds, probes } => {
                    let curves: Vec<_> = (0..probes.len())
                        .map(|j| {
                            let columns = speeds
                                .iter()
                                .map(|w| format!("amplitude_p{j}@{w}"))
                                .collect();
                            let p = &probes[j];
                            let label =
                                format!("probe {j}: node {}, {:.0}°", p.node, p.angle.to_degrees());
                            (label, columns)
                        })
                        .collect();
                    let figure = self
                        .band_figure(
                            "Unbalance response across the cases",
                            "spin speed Ω [rad/s]",
                            "1X amplitude [m]",
                            speeds,
                            &curves,
                        )?
                        .y_scale(Scale::Log10);
                    figures.push((format!("unbalance_bands_{i}"), figure));
                }
                Output::CriticalSpeeds { .. } | Output::Sensitivity { .. } => {}
            }
        }
        for column in histograms {
            let n = self
                .column(column)
                .map_or(0, |c| c.iter().flatten().count());
            let bins = ((n as f64).sqrt().round() as usize).clamp(10, 50);
            let stem: String = column
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            figures.push((format!("histogram_{stem}"), self.histogram(column, bins)?));
        }
        Ok(figures)
    }
}
