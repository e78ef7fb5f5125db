//! Figures of force histories: predictions, comparisons and harmonic content.

use super::series;
use crate::http::dto::{HarmonicsResponse, MetricsDto, PredictionDto};
use crate::plot::{Band, Figure, Look, Panel, Series};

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
    let widths = p.band_half_widths.map(|b| (b.cl, b.cm));
    for (name, total, from_h, from_a, width) in [
        ("C_L", &p.cl, &c.cl_h, &c.cl_a, widths.map(|w| w.0)),
        ("C_M", &p.cm, &c.cm_h, &c.cm_a, widths.map(|w| w.1)),
    ] {
        let legend = name == "C_L";
        let s = vec![
            series("from heave", Look::Palette(0), trace(from_h)),
            series("from pitch", Look::Palette(1), trace(from_a)),
            series("total", Look::Main, trace(total)),
        ];
        let mut panel = panel(name, &format!("{name} (-)"), s, legend);
        panel.band = width.map(|w| Band {
            label: "total's 90 % band".into(),
            x: (0..total.len()).map(|k| k as f64 * dt).collect(),
            lower: total.iter().map(|v| v - w).collect(),
            upper: total.iter().map(|v| v + w).collect(),
        });
        panels.push(panel);
    }
    Figure {
        title,
        columns: 2,
        panels,
        notes: Vec::new(),
    }
}

/// A record (when given) against the model and the linear model: C_L and C_M against
/// time, and log10 of each harmonic's amplitude against its order.
pub fn harmonics(r: &HarmonicsResponse, title: String) -> Figure {
    let trace = |x: &[f64]| {
        (x.iter().enumerate())
            .map(|(k, y)| (k as f64 * r.dt, *y))
            .collect::<Vec<_>>()
    };
    let orders = |x: &[f64]| {
        (x.iter().enumerate())
            .map(|(k, a)| (a > &0.0).then(|| ((k + 1) as f64, a.log10())))
            .collect::<Vec<_>>()
    };
    // Record, linear, model: the record only when there is one.
    let three = |rec: Option<Series>, linear: Series, model: Series| {
        rec.into_iter().chain([linear, model]).collect::<Vec<_>>()
    };
    let history =
        |name: &str, rec: Option<&Vec<f64>>, model: &[f64], linear: &[f64], legend| Panel {
            caption: name.into(),
            x_label: "t (s)".into(),
            y_label: format!("{name} (-)"),
            series: three(
                rec.map(|x| series("record", Look::Reference, trace(x))),
                series("Scanlan linear", Look::Palette(1), trace(linear)),
                series("model", Look::Main, trace(model)),
            ),
            legend,
            ..Panel::default()
        };
    let spectrum = |label: &str, look, x: &[f64]| Series {
        label: label.into(),
        look,
        points: orders(x),
    };
    let content = |name: &str, rec: Option<&Vec<f64>>, model: &[f64], linear: &[f64]| Panel {
        caption: format!("{name} harmonics"),
        x_label: "harmonic k".into(),
        y_label: "log10 amplitude".into(),
        series: three(
            rec.map(|x| spectrum("record", Look::Reference, x)),
            spectrum("Scanlan linear", Look::Palette(1), linear),
            spectrum("model", Look::Main, model),
        ),
        ..Panel::default()
    };
    let (m, l) = (&r.model, &r.linear);
    let rec = r.record.as_ref();
    let mut notes = vec![format!(
        "v_r {:.2}, amplitude {:.4}",
        r.reduced_velocity, r.amplitude
    )];
    if let (Some(me), Some(le), Some(mm), Some(lm)) =
        (m.nrmse_cm, l.nrmse_cm, &m.metrics_cm, &l.metrics_cm)
    {
        notes.push(format!("NRMSE C_M: model {me:.3}, linear {le:.3}"));
        notes.push(format!("R2 C_M: model {:.3}, linear {:.3}", mm.r2, lm.r2));
    }
    Figure {
        title,
        columns: 2,
        panels: vec![
            history("C_L", r.record_cl.as_ref(), &m.cl, &l.cl, true),
            history("C_M", r.record_cm.as_ref(), &m.cm, &l.cm, false),
            content("C_L", rec.map(|c| &c.cl), &m.harmonics.cl, &l.harmonics.cl),
            content("C_M", rec.map(|c| &c.cm), &m.harmonics.cm, &l.harmonics.cm),
        ],
        notes,
    }
}
