//! The figure of each answer (what [`crate::plot::render`] draws for `Accept:
//! image/svg+xml`): the same numbers the JSON answer carries, laid out as the field
//! reads them.

use crate::aero::derivatives::{Bands, DerivativeTable, Extraction};
use crate::elm::probe::Criterion;
use crate::elm::select::SelectionReport;
use crate::plot::{Band, Figure, Look, Panel, Series};
use crate::store::StoredModel;

mod dynamics;
mod histories;

pub use dynamics::{flutter, limit_cycles, response};
pub use histories::{compare, harmonics, prediction};

pub(super) fn series(
    label: &str,
    look: Look,
    points: impl IntoIterator<Item = (f64, f64)>,
) -> Series {
    Series {
        label: label.into(),
        look,
        points: points.into_iter().map(Some).collect(),
    }
}

/// The eight derivatives against v_r in a 2 x 4 grid: the values, their 90 % band
/// (shaded) when given and a reference table (Theodorsen's) when given.
pub fn derivatives(
    table: &DerivativeTable,
    bands: Option<&Bands>,
    reference: Option<&DerivativeTable>,
    title: String,
) -> Figure {
    let v = &table.reduced_velocity;
    let panels = table
        .columns()
        .iter()
        .enumerate()
        .map(|(k, (name, values))| {
            let mut s = Vec::new();
            if let Some(r) = reference {
                let refs = r.reduced_velocity.iter().zip(r.columns()[k].1);
                s.push(series(
                    "flat plate (Theodorsen)",
                    Look::Reference,
                    refs.map(|(a, b)| (*a, *b)),
                ));
            }
            s.push(series(
                "model",
                Look::Main,
                v.iter().zip(*values).map(|(a, b)| (*a, *b)),
            ));
            Panel {
                caption: format!("{name}*"),
                x_label: "v_r = U/(fB)".into(),
                y_label: format!("{name}* (-)"),
                series: s,
                band: bands.map(|b| Band {
                    label: "90 % band".into(),
                    x: v.clone(),
                    lower: b.lower.columns()[k].1.clone(),
                    upper: b.upper.columns()[k].1.clone(),
                }),
                legend: k == 0,
                ..Panel::default()
            }
        })
        .collect();
    Figure {
        title,
        columns: 4,
        panels,
        notes: Vec::new(),
    }
}

/// The eight derivatives at several amplitudes, a line each (the reference too, when
/// given); no bands, which would hide each other.
pub fn amplitude_derivatives(
    tables: &[Extraction],
    reference: Option<&DerivativeTable>,
    title: String,
) -> Figure {
    let mut fig = derivatives(&tables[0].table, None, reference, title);
    for (k, panel) in fig.panels.iter_mut().enumerate() {
        panel.series.retain(|s| s.look == Look::Reference);
        for (i, e) in tables.iter().enumerate() {
            let label = format!(
                "h = {:.3} m, a = {:.2} deg",
                e.heave_amplitude,
                e.pitch_amplitude.to_degrees()
            );
            let v = e.table.reduced_velocity.iter();
            let pts = v.zip(e.table.columns()[k].1).map(|(a, b)| (*a, *b));
            panel.series.push(series(&label, Look::Palette(i), pts));
        }
    }
    fig
}

/// The selection's validation error against lambda, one line per neuron count, the
/// chosen cell marked: per network (a motion's, or the coupled one) and target.
pub fn selection(m: &StoredModel) -> Figure {
    let mut panels = Vec::new();
    for (name, networks) in m.model.form.networks() {
        let Some(report) = &networks.selection else {
            continue;
        };
        for (j, target) in ["C_L", "C_M"].iter().enumerate() {
            let caption = match name {
                "coupled" => format!("{target}, coupled network"),
                motion => format!("{target} from {motion}"),
            };
            let first = panels.is_empty();
            panels.push(selection_panel(report, j, caption, first));
        }
    }
    Figure {
        title: format!(
            "{} v{}: selection (validation MSE over held-out v_r)",
            m.id, m.version
        ),
        columns: 2,
        panels,
        notes: Vec::new(),
    }
}

fn selection_panel(r: &SelectionReport, j: usize, caption: String, legend: bool) -> Panel {
    let t = &r.targets[j];
    let lg = |x: f64| x.max(1e-300).log10();
    let mut series: Vec<Series> = (r.neuron_grid.iter().enumerate())
        .map(|(i, n)| Series {
            label: format!("{n} neurons"),
            look: Look::Palette(i),
            points: (r.regularization_grid.iter().zip(&t.mean_mse[i]))
                .map(|(l, e)| e.is_finite().then(|| (lg(*l), lg(*e))))
                .collect(),
        })
        .collect();
    series.push(Series {
        label: "chosen".into(),
        look: Look::Points,
        points: vec![Some((lg(t.regularization), lg(t.validation_mse)))],
    });
    Panel {
        caption,
        x_label: "log10 lambda".into(),
        y_label: "log10 validation MSE (standardised)".into(),
        series,
        notes: vec![
            format!("chosen: {} neurons", t.neurons),
            format!("lambda {:.0e}", t.regularization),
            // The chosen cell is the MSE's minimum only under the `forces` criterion.
            match r.criterion {
                Criterion::Mse => "by the forces' MSE".into(),
                Criterion::Probe => "by the held-out derivatives".into(),
                Criterion::Sum => "by the MSE and the held-out derivatives".into(),
            },
        ],
        legend,
        ..Panel::default()
    }
}
