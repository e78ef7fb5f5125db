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
