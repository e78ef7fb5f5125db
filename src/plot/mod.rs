//! SVG plots of analysis results (plotters' SVG backend: text is SVG `<text>`, no fonts
//! are read). An edge format beside JSON and CSV: it draws what the domain computed and
//! computes nothing itself.

use crate::aero::derivatives::{Bands, DerivativeTable};
use plotters::prelude::*;

/// One look for every plot: panel size, colours, line widths.
const PANEL: (u32, u32) = (300, 240);
const VALUE: RGBColor = RGBColor(31, 119, 180);
const BAND: RGBColor = RGBColor(31, 119, 180);
const REFERENCE: RGBColor = RGBColor(214, 39, 40);

/// Drawing failed (plotters reports its backend's errors as text).
#[derive(Debug, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(String);

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

/// The eight derivatives against v_r in a 2 x 4 grid: the values, their 90 % band
/// (shaded) when given and a reference table (e.g. Theodorsen's) when given.
pub fn derivatives(
    table: &DerivativeTable,
    bands: Option<&Bands>,
    reference: Option<&DerivativeTable>,
    title: &str,
) -> Result<String, PlotError> {
    let mut out = String::new();
    {
        let size = (4 * PANEL.0, 2 * PANEL.1 + 40);
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
        let v = &table.reduced_velocity;
        let x_range = v.iter().copied().fold(f64::INFINITY, f64::min)
            ..v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let columns = table.columns();
        for (k, panel) in root.split_evenly((2, 4)).iter().enumerate() {
            let (name, values) = columns[k];
            let band = bands.map(|b| (b.lower.columns()[k].1, b.upper.columns()[k].1));
            let refs = reference.map(|r| (r.reduced_velocity.as_slice(), r.columns()[k].1));
            let mut all: Vec<f64> = values.clone();
            if let Some((lo, hi)) = band {
                all.extend(lo.iter().chain(hi));
            }
            if let Some((_, r)) = refs {
                all.extend(r);
            }
            let (lo, hi) = all
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
                    (a.min(y), b.max(y))
                });
            let pad = 0.05 * (hi - lo).max(1e-12);
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{name}*"), ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(30)
                .y_label_area_size(46)
                .build_cartesian_2d(x_range.clone(), (lo - pad)..(hi + pad))
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_labels(5)
                .y_labels(5)
                .light_line_style(WHITE)
                .x_desc("v_r = U/(fB)")
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(err)?;
            if let Some((lo, hi)) = band {
                let outline: Vec<(f64, f64)> = v
                    .iter()
                    .zip(lo)
                    .map(|(x, y)| (*x, *y))
                    .chain(v.iter().zip(hi).rev().map(|(x, y)| (*x, *y)))
                    .collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        outline,
                        BAND.mix(0.2).filled(),
                    )))
                    .map_err(err)?
                    .label("90 % band")
                    .legend(|(x, y)| {
                        Rectangle::new([(x, y - 4), (x + 16, y + 4)], BAND.mix(0.2).filled())
                    });
            }
            if let Some((x, r)) = refs {
                chart
                    .draw_series(LineSeries::new(
                        x.iter().zip(r).map(|(a, b)| (*a, *b)),
                        REFERENCE.stroke_width(1),
                    ))
                    .map_err(err)?
                    .label("flat plate (Theodorsen)")
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], REFERENCE));
            }
            chart
                .draw_series(LineSeries::new(
                    v.iter().zip(values).map(|(a, b)| (*a, *b)),
                    VALUE.stroke_width(2),
                ))
                .map_err(err)?
                .label("model")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], VALUE.stroke_width(2)));
            if k == 0 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 11))
                    .draw()
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    Ok(out)
}
