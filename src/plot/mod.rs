//! SVG plots (plotters' SVG backend: text is SVG `<text>`, no fonts are read). An edge
//! format beside JSON and CSV: a [`Figure`] is panels of series the caller computed, and
//! [`render`] draws every figure the same way (panel size, colours, line widths, legend),
//! so that all the service's plots look alike. It computes nothing itself.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

const PANEL: (u32, u32) = (300, 240);
const TITLE_HEIGHT: u32 = 40;
const MAIN: RGBColor = RGBColor(31, 119, 180);
const REFERENCE: RGBColor = RGBColor(214, 39, 40);
/// Further series (modes, neuron counts): matplotlib's tab10 without its blue and red,
/// then two darker ones, so that ten series stay apart.
const PALETTE: [RGBColor; 10] = [
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 128),
    RGBColor(128, 64, 0),
];
/// Width of the legend strip beside the grid.
const STRIP: u32 = 190;
/// The colours of a panel's vertical markers: the first, then every further one.
const MARKS: [RGBColor; 2] = [RGBColor(0, 0, 0), RGBColor(140, 140, 140)];

/// The colour of a panel's `i`-th marker.
fn mark(i: usize) -> RGBColor {
    MARKS[i.min(MARKS.len() - 1)]
}

/// Drawing failed (plotters reports its backend's errors as text).
#[derive(Debug, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(String);

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// The answer's own values: blue, 2 px.
    Main,
    /// A reference (Theodorsen, a record): red, 1 px.
    Reference,
    /// The i-th of several alike (modes, neuron counts): palette colours, 1 px.
    Palette(usize),
    /// Evaluated points: blue dots joined by a thin line.
    Points,
}

/// One curve; `None` leaves a gap (a mode lost, a value not measured).
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// How it is drawn.
    pub look: Look,
    /// (x, y) points, in drawing order.
    pub points: Vec<Option<(f64, f64)>>,
}

/// A shaded band between two curves on the same x.
#[derive(Debug, Clone)]
pub struct Band {
    /// Legend text.
    pub label: String,
    /// x.
    pub x: Vec<f64>,
    /// Lower and upper y.
    pub lower: Vec<f64>,
    /// Upper y.
    pub upper: Vec<f64>,
}

/// One panel.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the panel.
    pub caption: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// Curves, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// A band under the curves.
    pub band: Option<Band>,
    /// Vertical lines (e.g. U_cr, then the static divergence), each with its label: the
    /// first black, the others grey.
    pub markers: Vec<(f64, String)>,
    /// A shaded vertical span (e.g. U_cr's interval), with its label.
    pub span: Option<([f64; 2], String)>,
    /// Lines of text in the panel's top left corner (metric values).
    pub notes: Vec<String>,
    /// Whether this panel carries the legend.
    pub legend: bool,
}

/// Panels in a grid of `columns`, under a title; at least 600 px wide; the legends of
/// the panels that carry one in a strip on the right, where they hide no data.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title (names the model and version).
    pub title: String,
    /// Panels per row.
    pub columns: usize,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Lines of text under the legend (metric values).
    pub notes: Vec<String>,
}

/// The smallest range holding every finite value, padded by 5 % (a flat set by a unit
/// of its size so the axis is never empty).
fn extent(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    if lo > hi {
        return 0.0..1.0;
    }
    let pad = 0.05 * (hi - lo).max(1e-9 * lo.abs().max(1.0));
    (lo - pad)..(hi + pad)
}

fn ranges(p: &Panel) -> (Range<f64>, Range<f64>) {
    let points = || p.series.iter().flat_map(|s| s.points.iter().flatten());
    let band_x = p.band.iter().flat_map(|b| b.x.iter().copied());
    let band_y = p
        .band
        .iter()
        .flat_map(|b| b.lower.iter().chain(&b.upper).copied());
    let marks = p
        .markers
        .iter()
        .map(|m| m.0)
        .chain(p.span.iter().flat_map(|s| s.0));
    (
        extent(points().map(|q| q.0).chain(band_x).chain(marks)),
        extent(points().map(|q| q.1).chain(band_y)),
    )
}

/// Runs of consecutive `Some` points.
fn segments(points: &[Option<(f64, f64)>]) -> Vec<Vec<(f64, f64)>> {
    points
        .split(Option::is_none)
        .map(|run| run.iter().flatten().copied().collect::<Vec<_>>())
        .filter(|run| !run.is_empty())
        .collect()
}

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
enum Key {
    Line(ShapeStyle),
    Fill(ShapeStyle),
    Dot,
}

fn key(look: Look) -> Key {
    match look {
        Look::Main => Key::Line(MAIN.stroke_width(2)),
        Look::Reference => Key::Line(REFERENCE.stroke_width(1)),
        Look::Palette(i) => Key::Line(PALETTE[i % PALETTE.len()].stroke_width(1)),
        Look::Points => Key::Dot,
    }
}

const SPAN_FILL: RGBAColor = RGBAColor(0, 0, 0, 0.12);
const BAND_FILL: RGBAColor = RGBAColor(31, 119, 180, 0.2);

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A line per run of points; evaluated points as dots only (a search's points, or the
/// least stable of several modes, are not one curve).
fn draw_series(chart: &mut Chart<'_, '_>, s: &Series) -> Result<(), PlotError> {
    for run in segments(&s.points) {
        match key(s.look) {
            Key::Line(st) | Key::Fill(st) => {
                chart.draw_series(LineSeries::new(run, st)).map_err(err)?;
            }
            Key::Dot => {
                let dots = run.into_iter().map(|p| Circle::new(p, 3, MAIN.filled()));
                chart.draw_series(dots).map_err(err)?;
            }
        }
    }
    Ok(())
}

fn draw_panel(area: &DrawingArea<SVGBackend<'_>, Shift>, p: &Panel) -> Result<(), PlotError> {
    let (xr, yr) = ranges(p);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.caption, ("sans-serif", 16))
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(54)
        .build_cartesian_2d(xr, yr.clone())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(5)
        .y_labels(5)
        .light_line_style(WHITE)
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    if let Some(([a, b], _)) = &p.span {
        let rect = Rectangle::new([(*a, yr.start), (*b, yr.end)], SPAN_FILL.filled());
        chart.draw_series(std::iter::once(rect)).map_err(err)?;
    }
    if let Some(b) = &p.band {
        let lower = b.x.iter().zip(&b.lower);
        let outline: Vec<(f64, f64)> = (lower.chain(b.x.iter().zip(&b.upper).rev()))
            .map(|(x, y)| (*x, *y))
            .collect();
        let polygon = Polygon::new(outline, BAND_FILL.filled());
        chart.draw_series(std::iter::once(polygon)).map_err(err)?;
    }
    for (i, (u, _)) in p.markers.iter().enumerate() {
        let line = LineSeries::new([(*u, yr.start), (*u, yr.end)], mark(i).stroke_width(1));
        chart.draw_series(line).map_err(err)?;
    }
    for s in &p.series {
        draw_series(&mut chart, s)?;
    }
    // Under the caption, right-aligned, clear of the y labels.
    let right = area.dim_in_pixel().0 as i32 - 12;
    let font = ("sans-serif", 11)
        .into_text_style(area)
        .pos(Pos::new(HPos::Right, VPos::Top));
    for (i, note) in p.notes.iter().enumerate() {
        let y = 30 + 14 * i as i32;
        area.draw(&Text::new(note.as_str(), (right, y), font.clone()))
            .map_err(err)?;
    }
    Ok(())
}

/// A panel's legend entries in drawing order.
fn entries(p: &Panel) -> impl Iterator<Item = (&str, Key)> {
    let span = p
        .span
        .iter()
        .map(|s| (s.1.as_str(), Key::Fill(SPAN_FILL.filled())));
    let band = p
        .band
        .iter()
        .map(|b| (b.label.as_str(), Key::Fill(BAND_FILL.filled())));
    let marker = (p.markers.iter().enumerate())
        .map(|(i, m)| (m.1.as_str(), Key::Line(mark(i).stroke_width(1))));
    let series = p.series.iter().map(|s| (s.label.as_str(), key(s.look)));
    span.chain(band).chain(marker).chain(series)
}

/// The legend strip: the entries of every panel that carries a legend, top down.
fn draw_strip(area: &DrawingArea<SVGBackend<'_>, Shift>, fig: &Figure) -> Result<(), PlotError> {
    let font = ("sans-serif", 11)
        .into_text_style(area)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let all: Vec<_> = fig
        .panels
        .iter()
        .filter(|p| p.legend)
        .flat_map(entries)
        .collect();
    for (i, (label, k)) in all.iter().copied().enumerate() {
        let y = 40 + 16 * i as i32;
        match k {
            Key::Line(st) => area.draw(&PathElement::new([(8, y), (24, y)], st)),
            Key::Fill(st) => area.draw(&Rectangle::new([(8, y - 4), (24, y + 4)], st)),
            Key::Dot => area.draw(&Circle::new((16, y), 3, MAIN.filled())),
        }
        .map_err(err)?;
        area.draw(&Text::new(label, (30, y), font.clone()))
            .map_err(err)?;
    }
    for (i, note) in fig.notes.iter().enumerate() {
        let y = 40 + 16 * (all.len() + 1 + i) as i32;
        area.draw(&Text::new(note.as_str(), (8, y), font.clone()))
            .map_err(err)?;
    }
    Ok(())
}

/// The figure as an SVG document.
pub fn render(fig: &Figure) -> Result<String, PlotError> {
    let columns = fig.columns.clamp(1, fig.panels.len().max(1));
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let mut out = String::new();
    {
        // At least 600 px wide: a one-panel figure (a time history) gets the room.
        let width = PANEL.0.max(600 / columns as u32);
        let grid = columns as u32 * width;
        let size = (grid + STRIP, rows as u32 * PANEL.1 + TITLE_HEIGHT);
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&fig.title, ("sans-serif", 20)).map_err(err)?;
        let (panels, legend) = root.split_horizontally(grid);
        for (area, p) in panels.split_evenly((rows, columns)).iter().zip(&fig.panels) {
            draw_panel(area, p)?;
        }
        draw_strip(&legend, fig)?;
        root.present().map_err(err)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_a_series_and_empty_panels_still_draw() {
        let pts = [
            Some((0.0, 1.0)),
            None,
            Some((1.0, 2.0)),
            Some((2.0, 3.0)),
            None,
        ];
        assert_eq!(
            segments(&pts),
            vec![vec![(0.0, 1.0)], vec![(1.0, 2.0), (2.0, 3.0)]]
        );
        assert_eq!(extent([f64::NAN].into_iter()), 0.0..1.0);
        let r = extent([2.0, 2.0].into_iter());
        assert!(r.start < 2.0 && r.end > 2.0);
        let fig = Figure {
            title: "t".into(),
            columns: 2,
            panels: vec![Panel::default()],
            notes: vec!["n".into()],
        };
        let svg = render(&fig).unwrap();
        assert!(svg.starts_with("<svg"));
    }
}
