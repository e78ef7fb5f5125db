//! The figure of each answer (what [`crate::plot::render`] draws for `Accept:
//! image/svg+xml`): the same numbers the JSON answer carries, laid out as the field
//! reads them.

use crate::aero::derivatives::{Bands, DerivativeTable, Extraction};
use crate::elm::select::SelectionReport;
use crate::http::dto::{
    FlutterResponse, LimitCyclesResponse, MetricsDto, PredictionDto, ResponseDto,
};
use crate::plot::{Band, Figure, Look, Panel, Series};
use crate::store::StoredModel;

fn series(label: &str, look: Look, points: impl IntoIterator<Item = (f64, f64)>) -> Series {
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

/// A flutter answer: each mode's frequency and damping ratio against U (a V-f / V-g
/// diagram) or, for a search, the evaluated growth rates and frequencies; U_cr marked and
/// its interval shaded.
pub fn flutter(r: &FlutterResponse, title: String) -> Figure {
    let marker = r
        .critical_wind_speed
        .map(|u| (u, format!("U_cr = {u:.2} m/s")));
    let span = r
        .critical_wind_speed_interval
        .map(|i| (i, format!("90 % interval [{:.2}, {:.2}]", i[0], i[1])));
    let panel = |caption: &str, y_label: &str, series: Vec<Series>, legend: bool| Panel {
        caption: caption.into(),
        x_label: "U (m/s)".into(),
        y_label: y_label.into(),
        series,
        marker: marker.clone(),
        span: span.clone(),
        legend,
        ..Panel::default()
    };
    let panels = match &r.diagram {
        Some(d) => {
            let curves = |pick: fn(usize, &crate::http::dto::ModeCurveDto) -> Option<f64>| {
                (d.modes.iter().enumerate())
                    .map(|(i, m)| Series {
                        label: format!("mode {i}"),
                        look: Look::Palette(i),
                        points: (0..d.wind_speeds.len())
                            .map(|k| pick(k, m).map(|y| (d.wind_speeds[k], y)))
                            .collect(),
                    })
                    .collect()
            };
            vec![
                panel("V-f", "f (Hz)", curves(|k, m| m.frequency[k]), true),
                panel(
                    "V-g",
                    "damping ratio (-)",
                    curves(|k, m| m.damping_ratio[k]),
                    false,
                ),
            ]
        }
        None => {
            let mut it = r.iterations.clone();
            it.sort_by(|a, b| a.wind_speed.total_cmp(&b.wind_speed));
            let growth = it.iter().map(|i| Some((i.wind_speed, i.growth_rate)));
            let freq = it
                .iter()
                .map(|i| i.frequency.map(|f| (i.wind_speed, f)))
                .collect();
            vec![
                panel(
                    "growth rate of the least stable mode",
                    "sigma (1/s)",
                    vec![Series {
                        label: "evaluated".into(),
                        look: Look::Points,
                        points: growth.collect(),
                    }],
                    true,
                ),
                panel(
                    "its frequency",
                    "f (Hz)",
                    vec![Series {
                        label: "evaluated".into(),
                        look: Look::Points,
                        points: freq,
                    }],
                    false,
                ),
            ]
        }
    };
    Figure {
        title,
        columns: 2,
        panels,
        notes: Vec::new(),
    }
}

/// The selection's validation error against lambda, one line per neuron count, the
/// chosen cell marked: per motion and target.
pub fn selection(m: &StoredModel) -> Figure {
    let motions = [("heave", &m.model.heave), ("pitch", &m.model.pitch)];
    let mut panels = Vec::new();
    for (motion, mm) in motions {
        let Some(report) = &mm.selection else {
            continue;
        };
        for (j, target) in ["C_L", "C_M"].iter().enumerate() {
            let caption = format!("{target} from {motion}");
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
        ],
        legend,
        ..Panel::default()
    }
}

/// Two histories against time, with their seven metric values.
pub fn compare(reference: &[f64], candidate: &[f64], dt: f64, m: &MetricsDto) -> Figure {
    let t = |k: usize| k as f64 * dt;
    let notes = [
        ("rms", m.rms),
        ("peak", m.peak),
        ("phase", m.phase),
        ("correlation", m.correlation),
        ("r2", m.r2),
        ("wavelet", m.wavelet),
        ("magnitude", m.magnitude),
    ]
    .iter()
    .map(|(k, v)| format!("{k} {v:.3}"))
    .collect();
    let trace = |x: &[f64]| {
        x.iter()
            .enumerate()
            .map(|(k, y)| (t(k), *y))
            .collect::<Vec<_>>()
    };
    Figure {
        title: "comparison metrics (Kavrakov-Kareem-Morgenthal)".into(),
        columns: 1,
        panels: vec![Panel {
            caption: "reference and candidate".into(),
            x_label: "t (s)".into(),
            y_label: "value".into(),
            series: vec![
                series("reference", Look::Reference, trace(reference)),
                series("candidate", Look::Main, trace(candidate)),
            ],
            legend: true,
            ..Panel::default()
        }],
        notes,
    }
}

/// A prediction: the motions given and the predicted C_L and C_M (with their heave and
/// pitch components) against time.
pub fn prediction(
    motion: [(&str, Option<&[f64]>); 2],
    dt: f64,
    p: &PredictionDto,
    title: String,
) -> Figure {
    let trace = |x: &[f64]| {
        (x.iter().enumerate())
            .map(|(k, y)| (k as f64 * dt, *y))
            .collect::<Vec<_>>()
    };
    let panel = |caption: &str, y_label: &str, series: Vec<Series>, legend: bool| Panel {
        caption: caption.into(),
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        series,
        legend,
        ..Panel::default()
    };
    let mut panels: Vec<Panel> = motion
        .iter()
        .filter_map(|(name, x)| {
            x.map(|x| {
                panel(
                    name,
                    name,
                    vec![series("motion", Look::Reference, trace(x))],
                    false,
                )
            })
        })
        .collect();
    let c = &p.components;
    for (name, total, from_h, from_a) in [
        ("C_L", &p.cl, &c.cl_h, &c.cl_a),
        ("C_M", &p.cm, &c.cm_h, &c.cm_a),
    ] {
        let legend = name == "C_L";
        let s = vec![
            series("from heave", Look::Palette(0), trace(from_h)),
            series("from pitch", Look::Palette(1), trace(from_a)),
            series("total", Look::Main, trace(total)),
        ];
        panels.push(panel(name, &format!("{name} (-)"), s, legend));
    }
    Figure {
        title,
        columns: 2,
        panels,
        notes: Vec::new(),
    }
}

/// A response history: heave, pitch, lift and moment against time, the limit cycle's
/// envelope (+- its amplitudes) marked on the motions.
pub fn response(r: &ResponseDto, title: String) -> Figure {
    let trace = |x: &[f64]| {
        r.time
            .iter()
            .zip(x)
            .map(|(t, y)| (*t, *y))
            .collect::<Vec<_>>()
    };
    let (t0, t1) = (
        r.time.first().copied().unwrap_or(0.0),
        r.time.last().copied().unwrap_or(0.0),
    );
    let envelope = |a: f64| Series {
        label: "limit-cycle envelope".into(),
        look: Look::Reference,
        points: vec![
            Some((t0, a)),
            Some((t1, a)),
            None,
            Some((t0, -a)),
            Some((t1, -a)),
        ],
    };
    let lc = r.limit_cycle.as_ref();
    let panel = |caption: &str, x: &[f64], env: Option<f64>, legend: bool| {
        let mut series = vec![series("model forces", Look::Main, trace(x))];
        series.extend(env.map(envelope));
        Panel {
            caption: caption.into(),
            x_label: "t (s)".into(),
            y_label: caption.into(),
            series,
            legend,
            ..Panel::default()
        }
    };
    Figure {
        title,
        columns: 2,
        panels: vec![
            panel("h (m)", &r.heave, lc.map(|c| c.heave_amplitude), false),
            panel("alpha (rad)", &r.pitch, lc.map(|c| c.pitch_amplitude), true),
            panel("L (N/m)", &r.lift, None, false),
            panel("M (N m/m)", &r.moment, None, false),
        ],
        notes: vec![
            format!("growth rate {:.3e} 1/s", r.growth_rate),
            match lc {
                Some(c) => format!(
                    "limit cycle: pitch {:.4} rad, heave {:.3} m",
                    c.pitch_amplitude, c.heave_amplitude
                ),
                None => "no limit cycle".into(),
            },
        ],
    }
}

/// The bifurcation diagram: steady pitch and heave amplitudes against wind speed.
pub fn limit_cycles(r: &LimitCyclesResponse, title: String) -> Figure {
    let pts = |pick: fn(&crate::http::dto::CycleRowDto) -> Option<f64>| {
        r.limit_cycles
            .iter()
            .map(|c| pick(c).map(|y| (c.wind_speed, y)))
            .collect()
    };
    let panel = |caption: &str, points, legend| Panel {
        caption: caption.into(),
        x_label: "U (m/s)".into(),
        y_label: caption.into(),
        series: vec![Series {
            label: "steady amplitude (model)".into(),
            look: Look::Points,
            points,
        }],
        legend,
        ..Panel::default()
    };
    Figure {
        title,
        columns: 2,
        panels: vec![
            panel("pitch amplitude (rad)", pts(|c| c.pitch_amplitude), true),
            panel("heave amplitude (m)", pts(|c| c.heave_amplitude), false),
        ],
        notes: r.warnings.clone(),
    }
}
