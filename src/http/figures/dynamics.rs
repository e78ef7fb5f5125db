//! Figures of the dynamics answers: flutter, response histories, limit cycles.

use super::series;
use crate::http::dto::{FlutterResponse, LimitCyclesResponse, ModeCurveDto, ResponseDto};
use crate::plot::{Band, Figure, Look, Panel, Series};

/// A diagram curve's intervals per wind speed, as the answer gives them.
type CurveBand = Option<Vec<Option<[f64; 2]>>>;

/// A flutter answer: each mode's frequency and damping ratio against U (a V-f / V-g
/// diagram, the critical mode's 90 % band shaded when the answer has one) or, for a
/// search, the evaluated growth rates and frequencies; U_cr marked and its interval
/// shaded, and the static divergence marked when there is no U_cr or it lies
/// among the plotted wind speeds (beyond them it would squeeze the curves into a corner;
/// the answer gives it either way).
pub fn flutter(r: &FlutterResponse, title: String) -> Figure {
    let plotted = match &r.diagram {
        Some(d) => d.wind_speeds.clone(),
        None => r.iterations.iter().map(|i| i.wind_speed).collect(),
    };
    let within = |u: f64| plotted.iter().any(|&w| w >= u) && plotted.iter().any(|&w| w <= u);
    let critical = (r.critical_wind_speed).map(|u| (u, format!("U_cr = {u:.2} m/s")));
    let divergence = (r.divergence_wind_speed)
        .filter(|&u| critical.is_none() || within(u))
        .map(|u| (u, format!("static divergence {u:.2} m/s")));
    let markers: Vec<(f64, String)> = critical.into_iter().chain(divergence).collect();
    let span = r
        .critical_wind_speed_interval
        .map(|i| (i, format!("90 % interval [{:.2}, {:.2}]", i[0], i[1])));
    let panel = |caption: &str, y_label: &str, series: Vec<Series>, legend: bool| Panel {
        caption: caption.into(),
        x_label: "U (m/s)".into(),
        y_label: y_label.into(),
        series,
        markers: markers.clone(),
        span: span.clone(),
        legend,
        ..Panel::default()
    };
    let panels = match &r.diagram {
        Some(d) => {
            let curves = |pick: fn(usize, &ModeCurveDto) -> Option<f64>| {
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
            // The critical mode's 90 % band from the derivatives' bands, when drawn.
            let band = |pick: fn(&ModeCurveDto) -> &CurveBand| {
                let mode = r.critical_mode?;
                let iv = pick(d.modes.get(mode)?).as_ref()?;
                let at: Vec<(f64, [f64; 2])> = (d.wind_speeds.iter().zip(iv))
                    .filter_map(|(&u, iv)| Some((u, (*iv)?)))
                    .collect();
                Some(Band {
                    label: format!("90 % band, mode {mode}"),
                    x: at.iter().map(|p| p.0).collect(),
                    lower: at.iter().map(|p| p.1[0]).collect(),
                    upper: at.iter().map(|p| p.1[1]).collect(),
                })
            };
            let mut vf = panel("V-f", "f (Hz)", curves(|k, m| m.frequency[k]), true);
            vf.band = band(|m| &m.frequency_interval);
            let mut vg = panel(
                "V-g",
                "damping ratio (-)",
                curves(|k, m| m.damping_ratio[k]),
                false,
            );
            vg.band = band(|m| &m.damping_ratio_interval);
            vec![vf, vg]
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
                Some(c) => {
                    let within = |iv: Option<[f64; 2]>, digits: usize| {
                        iv.map_or(String::new(), |[lo, hi]| {
                            format!(" in [{lo:.digits$}, {hi:.digits$}]")
                        })
                    };
                    format!(
                        "limit cycle: pitch {:.4} rad{}, heave {:.3} m{}",
                        c.pitch_amplitude,
                        within(c.pitch_amplitude_interval, 4),
                        c.heave_amplitude,
                        within(c.heave_amplitude_interval, 3)
                    )
                }
                None => match r.static_deflection {
                    Some(d) => format!(
                        "static deflection: pitch {:.4} rad, heave {:.3} m",
                        d.pitch, d.heave
                    ),
                    None => "no limit cycle".into(),
                },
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
    let dots = |points| Series {
        label: "steady amplitude (time domain)".into(),
        look: Look::Points,
        points,
    };
    // The time domain's amplitude within the bands, over the speeds that have one (in
    // speed order: a request may list its speeds in any).
    let mut with: Vec<_> = (r.limit_cycles.iter())
        .filter_map(|c| c.pitch_amplitude_interval.map(|iv| (c.wind_speed, iv)))
        .collect();
    with.sort_by(|a, b| a.0.total_cmp(&b.0));
    let band = (with.len() >= 2).then(|| Band {
        label: "time domain within the 90 % bands".into(),
        x: with.iter().map(|w| w.0).collect(),
        lower: with.iter().map(|w| w.1[0]).collect(),
        upper: with.iter().map(|w| w.1[1]).collect(),
    });
    let panel = |caption: &str, series: Vec<Series>, legend| Panel {
        caption: caption.into(),
        x_label: "U (m/s)".into(),
        y_label: caption.into(),
        series,
        legend,
        ..Panel::default()
    };
    Figure {
        title,
        columns: 2,
        panels: vec![
            Panel {
                band,
                ..panel(
                    "pitch amplitude (rad)",
                    vec![
                        Series {
                            label: "describing function (derivatives per amplitude)".into(),
                            look: Look::Reference,
                            points: pts(|c| c.describing_function_pitch_amplitude),
                        },
                        dots(pts(|c| c.pitch_amplitude)),
                    ],
                    true,
                )
            },
            panel(
                "heave amplitude (m)",
                vec![dots(pts(|c| c.heave_amplitude))],
                false,
            ),
        ],
        notes: r.warnings.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::dto::{CycleRowDto, LimitCycleDto};

    fn row(wind_speed: f64, interval: Option<[f64; 2]>) -> CycleRowDto {
        CycleRowDto {
            wind_speed,
            pitch_amplitude: Some(0.05),
            pitch_amplitude_interval: interval,
            heave_amplitude: Some(1.0),
            heave_amplitude_interval: None,
            frequency: Some(0.19),
            converged: true,
            describing_function_pitch_amplitude: Some(0.055),
            describing_function_pitch_interval: None,
        }
    }

    /// The pitch panel shades the rows' intervals in speed order, whatever the request's.
    #[test]
    fn the_diagram_shades_the_time_domain_intervals_in_speed_order() {
        let r = LimitCyclesResponse {
            limit_cycles: vec![
                row(84.0, Some([0.06, 0.08])),
                row(80.0, Some([0.02, 0.04])),
                row(82.0, None),
                row(81.0, Some([0.03, 0.05])),
            ],
            describing_function: Vec::new(),
            warnings: Vec::new(),
        };
        let f = limit_cycles(&r, "t".into());
        let band = f.panels[0].band.as_ref().expect("a band");
        assert_eq!(band.x, [80.0, 81.0, 84.0]);
        assert_eq!(band.lower, [0.02, 0.03, 0.06]);
        assert_eq!(band.upper, [0.04, 0.05, 0.08]);
        assert!(f.panels[1].band.is_none(), "no heave interval");
        let one = LimitCyclesResponse {
            limit_cycles: vec![row(80.0, Some([0.02, 0.04])), row(81.0, None)],
            ..r
        };
        assert!(limit_cycles(&one, "t".into()).panels[0].band.is_none());
    }

    /// The response's note gives the limit cycle's intervals where it has them.
    #[test]
    fn the_response_notes_its_limit_cycles_intervals() {
        let cycle = LimitCycleDto {
            heave_amplitude: 1.962,
            heave_amplitude_interval: None,
            pitch_amplitude: 0.0822,
            pitch_amplitude_interval: Some([0.0742, 0.0911]),
            frequency: Some(0.19),
        };
        let r = ResponseDto {
            time: vec![0.0, 1.0],
            heave: vec![0.0, 0.1],
            pitch: vec![0.01, 0.0],
            lift: vec![0.0; 2],
            moment: vec![0.0; 2],
            growth_rate: 0.0,
            frequency: Some(0.19),
            limit_cycle: Some(cycle),
            static_deflection: None,
            warnings: Vec::new(),
        };
        let f = response(&r, "t".into());
        assert_eq!(
            f.notes[1],
            "limit cycle: pitch 0.0822 rad in [0.0742, 0.0911], heave 1.962 m"
        );
    }
}
