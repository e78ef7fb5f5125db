//! SVG answers: valid XML, the eight panels with their captions and axis label, the
//! title naming the model and version, small, and the plotted line is the API's numbers
//! (each panel's model polyline maps the JSON values to pixels by one affine, decreasing
//! map: the plot cannot show other values).

use crate::common::server::{config, scratch, start};
use serde_json::json;

fn polylines<'a>(
    doc: &'a roxmltree::Document<'a>,
    stroke: &str,
    width: &str,
) -> Vec<Vec<(f64, f64)>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke") == Some(stroke) && n.attribute("stroke-width") == Some(width)
        })
        .map(|n| {
            n.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .filter(|p: &Vec<(f64, f64)>| p.len() > 2)
        .collect()
}

#[test]
fn derivatives_answer_an_svg_of_the_api_numbers() {
    let dir = scratch("plots");
    std::fs::copy(crate::common::BUNDLED_FILE, dir.join("flat-plate.aeroelm")).unwrap();
    let s = start(&dir, config(None, 1 << 20));
    let v: Vec<f64> = (0..200)
        .map(|i| 2.5 + 13.0 * f64::from(i) / 199.0)
        .collect();
    let body = json!({"reduced_velocities": v, "reference": "flat-plate"});
    let (st, d) = s.json("POST", "/models/flat-plate/derivatives", &body);
    assert_eq!(st, 200, "{d}");
    assert_eq!(d["reference"]["H1"].as_array().unwrap().len(), 200);
    let (st, ct, svg) = s.call(
        "POST",
        "/models/flat-plate/derivatives",
        Some(&body.to_string()),
        &[
            ("content-type", "application/json"),
            ("accept", "image/svg+xml"),
        ],
    );
    assert_eq!((st, ct.as_str()), (200, "image/svg+xml"));
    assert!(svg.len() < 300_000, "{} bytes", svg.len());
    let doc = roxmltree::Document::parse(&svg).expect("valid XML");
    assert!(doc.root_element().has_tag_name("svg"));
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    assert!(
        texts.iter().any(|t| t.contains("flat-plate v1")),
        "no title naming the model"
    );
    for name in ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"] {
        assert!(
            texts.contains(&format!("{name}*").as_str()),
            "no panel {name}*"
        );
    }
    assert_eq!(texts.iter().filter(|t| **t == "v_r = U/(fB)").count(), 8);
    let lines = polylines(&doc, "#1F77B4", "2");
    assert_eq!(
        lines.len(),
        8,
        "one model line per panel: {:?}",
        lines.iter().map(|l| (l.len(), l[0])).collect::<Vec<_>>()
    );
    for (line, name) in lines
        .iter()
        .zip(["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"])
    {
        let values: Vec<f64> = serde_json::from_value::<Vec<f64>>(d[name].clone()).unwrap();
        check_affine(line, &values, name);
    }
    // For people to look at (README shows a copy).
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/plots");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("flat-plate-derivatives.svg"), &svg).unwrap();
    // A reference table (no bands) plots too.
    let (st, _, svg) = s.call(
        "POST",
        "/reference/flat-plate/derivatives",
        Some(r#"{"reduced_velocities": [2, 4, 6, 8, 10]}"#),
        &[
            ("content-type", "application/json"),
            ("accept", "image/svg+xml"),
        ],
    );
    assert_eq!(st, 200);
    roxmltree::Document::parse(&svg).expect("valid XML");
}

fn svg(
    s: &crate::common::server::Server,
    name: &str,
    method: &str,
    path: &str,
    body: Option<&str>,
) -> String {
    let (st, ct, svg) = s.call(
        method,
        path,
        body,
        &[
            ("content-type", "application/json"),
            ("accept", "image/svg+xml"),
        ],
    );
    assert_eq!((st, ct.as_str()), (200, "image/svg+xml"), "{path}: {svg}");
    assert!(svg.len() < 300_000, "{path}: {} bytes", svg.len());
    // For people to look at.
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/plots");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(format!("{name}.svg")), &svg).unwrap();
    svg
}

fn texts<'a>(doc: &'a roxmltree::Document<'a>) -> Vec<&'a str> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect()
}

/// Centres of the filled circles (evaluated points) in a colour.
fn dots(doc: &roxmltree::Document<'_>, fill: &str) -> Vec<(f64, f64)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some(fill))
        .map(|n| {
            let c = |k: &str| n.attribute(k).unwrap().parse::<f64>().unwrap();
            (c("cx"), c("cy"))
        })
        .collect()
}

/// Flutter (search and V-f / V-g), the selection, forces and /compare as SVG: titled, labelled,
/// U_cr marked, and the plotted points the JSON answer's numbers.
#[test]
fn flutter_selection_predict_and_compare_answer_svgs_of_the_api_numbers() {
    let dir = scratch("plots-flutter");
    std::fs::copy(crate::common::BUNDLED_FILE, dir.join("flat-plate.aeroelm")).unwrap();
    let s = start(&dir, config(None, 1 << 20));
    let structure = json!({"mass": 22740.0, "inertia": 2.47e6, "heave_frequency": 0.1,
        "pitch_frequency": 0.278, "damping_ratio": 0.01});
    // The frequency-domain search: its evaluated growth rates as dots.
    let body = json!({"structure": structure, "method": "frequency-domain"}).to_string();
    let (st, d) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &serde_json::from_str(&body).unwrap(),
    );
    assert_eq!(st, 200, "{d}");
    let doc_text = svg(
        &s,
        "flutter-search",
        "POST",
        "/models/flat-plate/flutter",
        Some(&body),
    );
    let doc = roxmltree::Document::parse(&doc_text).expect("valid XML");
    let t = texts(&doc);
    assert!(
        t.iter().any(|x| x.contains("flat-plate v1: flutter")),
        "{t:?}"
    );
    let u = d["critical_wind_speed"].as_f64().unwrap();
    assert!(t.contains(&format!("U_cr = {u:.2} m/s").as_str()), "{t:?}");
    assert!(t.iter().any(|x| x.starts_with("90 % interval")), "{t:?}");
    assert_eq!(t.iter().filter(|x| **x == "U (m/s)").count(), 2);
    let mut it: Vec<(f64, f64)> = d["iterations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| {
            (
                i["wind_speed"].as_f64().unwrap(),
                i["growth_rate"].as_f64().unwrap(),
            )
        })
        .collect();
    it.sort_by(|a, b| a.0.total_cmp(&b.0));
    let points = dots(&doc, "#1F77B4");
    // Two panels of dots: growth rates, then frequencies.
    let growth = &points[..it.len()];
    check_affine(
        growth,
        &it.iter().map(|p| p.1).collect::<Vec<_>>(),
        "growth rate",
    );

    // A V-f / V-g diagram: a line per mode and panel, its frequencies the JSON's.
    let speeds: Vec<f64> = (0..40).map(|i| 10.0 + 2.0 * f64::from(i)).collect();
    let body = json!({"structure": structure, "diagram": {"wind_speeds": speeds}}).to_string();
    let (st, d) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &serde_json::from_str(&body).unwrap(),
    );
    assert_eq!(st, 200, "{d}");
    let doc_text = svg(
        &s,
        "flutter-diagram",
        "POST",
        "/models/flat-plate/flutter",
        Some(&body),
    );
    let doc = roxmltree::Document::parse(&doc_text).expect("valid XML");
    let t = texts(&doc);
    assert!(
        t.contains(&"V-f") && t.contains(&"V-g") && t.contains(&"mode 1"),
        "{t:?}"
    );
    let f0: Vec<f64> = d["diagram"]["modes"][0]["frequency"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let lines = polylines(&doc, "#2CA02C", "1");
    assert_eq!(lines.len(), 2, "mode 0 in V-f and V-g");
    check_affine(&lines[0], &f0, "mode 0 frequency");

    // The selection: a panel per motion and target, the choice in the legend.
    let doc_text = svg(
        &s,
        "selection",
        "GET",
        "/models/flat-plate/selection.svg",
        None,
    );
    let doc = roxmltree::Document::parse(&doc_text).expect("valid XML");
    let t = texts(&doc);
    let (_, _, m) = s.call("GET", "/models/flat-plate", None, &[]);
    let m: serde_json::Value = serde_json::from_str(&m).unwrap();
    for c in [
        "C_L from heave",
        "C_M from heave",
        "C_L from pitch",
        "C_M from pitch",
    ] {
        assert!(t.contains(&c), "no panel {c}: {t:?}");
    }
    let n = m["components"]["cl_h"]["neurons"].as_u64().unwrap();
    assert!(
        t.contains(&format!("chosen: {n} neurons").as_str()),
        "{t:?}"
    );
    assert_eq!(
        dots(&doc, "#1F77B4").len(),
        5,
        "one chosen cell per panel, and the legend's"
    );

    // Forces: the motions and C_L, C_M against time, the totals the JSON's.
    let h: Vec<f64> = (0..300)
        .map(|k| 0.5 * (0.06 * f64::from(k)).sin())
        .collect();
    let body = json!({"wind_speed": 40.0, "dt": 0.05, "heave": h}).to_string();
    let (st, p) = s.json(
        "POST",
        "/models/flat-plate/predict",
        &serde_json::from_str(&body).unwrap(),
    );
    assert_eq!(st, 200, "{p}");
    let doc_text = svg(
        &s,
        "predict",
        "POST",
        "/models/flat-plate/predict",
        Some(&body),
    );
    let doc = roxmltree::Document::parse(&doc_text).expect("valid XML");
    let t = texts(&doc);
    assert!(
        t.contains(&"h (m)") && t.contains(&"C_L") && !t.contains(&"alpha (rad)"),
        "{t:?}"
    );
    let totals = polylines(&doc, "#1F77B4", "2");
    assert_eq!(totals.len(), 2, "C_L and C_M totals");
    for (line, k) in totals.iter().zip(["cl", "cm"]) {
        let v: Vec<f64> = serde_json::from_value(p[k].clone()).unwrap();
        check_affine(line, &v, k);
    }

    // /compare: both histories and the seven metric values the JSON answer gives.
    let x: Vec<f64> = (0..200).map(|k| (0.1 * f64::from(k)).sin()).collect();
    let y: Vec<f64> = x.iter().map(|v| 0.9 * v).collect();
    let body = json!({"reference": x, "candidate": y, "dt": 0.05}).to_string();
    let (st, metrics) = s.json("POST", "/compare", &serde_json::from_str(&body).unwrap());
    assert_eq!(st, 200, "{metrics}");
    let doc_text = svg(&s, "compare", "POST", "/compare", Some(&body));
    let doc = roxmltree::Document::parse(&doc_text).expect("valid XML");
    let t = texts(&doc);
    let rms = metrics["rms"].as_f64().unwrap();
    assert!(t.contains(&format!("rms {rms:.3}").as_str()), "{t:?}");
    check_affine(&polylines(&doc, "#1F77B4", "2")[0], &y, "candidate");
}

/// The pixel y of each point is a + b * value with b < 0 (up is larger), to a pixel.
fn check_affine(line: &[(f64, f64)], values: &[f64], name: &str) {
    assert_eq!(line.len(), values.len(), "{name}: points");
    let n = values.len() as f64;
    let (mx, my) = (
        values.iter().sum::<f64>() / n,
        line.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = values
        .iter()
        .zip(line)
        .map(|(v, p)| (v - mx) * (p.1 - my))
        .sum();
    let sxx: f64 = values.iter().map(|v| (v - mx).powi(2)).sum();
    let b = sxy / sxx;
    assert!(b < 0.0, "{name}: y grows downward in SVG");
    let worst = values
        .iter()
        .zip(line)
        .map(|(v, p)| (my + b * (v - mx) - p.1).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1.0,
        "{name}: a point is {worst} px off the affine map of the values"
    );
    // x increases with v_r.
    assert!(line.windows(2).all(|w| w[1].0 >= w[0].0), "{name}: x order");
}
