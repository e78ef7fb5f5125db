//! The read and analysis routes over a real listener (127.0.0.1:0) on the bundled model:
//! each one's answer, the metrics it leaves and the contract it serves.

use crate::common::server::{config, scratch, start};
use crate::common::structure_json;
use serde_json::{Value, json};

#[test]
fn reads_and_analyses_on_the_bundled_model() {
    let dir = scratch("reads");
    let s = start(&dir, config(None, 1 << 20));
    assert_eq!(s.call("GET", "/health/live", None, &[]).0, 200);
    assert_eq!(s.call("GET", "/health/ready", None, &[]).0, 200);
    let (st, list) = s.json("GET", "/models", &Value::Null);
    assert_eq!(st, 200);
    assert_eq!(list["models"][0]["id"], "flat-plate");
    assert!(
        list["models"][0]["components"]["cm_a"]["neurons"]
            .as_u64()
            .unwrap()
            >= 10
    );
    // The bundled model is the default training: two members, the first on the chosen cell.
    let summary = &list["models"][0];
    assert_eq!(summary["ensemble"], 2);
    let cm_a = &summary["components"]["cm_a"];
    assert_eq!(cm_a["members"].as_array().unwrap().len(), 2);
    assert_eq!(cm_a["members"][0]["neurons"], cm_a["neurons"]);
    assert_eq!(cm_a["members"][0]["regularization"], cm_a["regularization"]);

    // Prediction equals the domain's, bit for bit.
    let heave: Vec<f64> = (0..64).map(|i| 0.5 * (i as f64 * 0.3).sin()).collect();
    let (st, p) = s.json(
        "POST",
        "/models/flat-plate/predict",
        &json!({"wind_speed": 40.0, "dt": 0.2, "heave": heave}),
    );
    assert_eq!(st, 200, "{p}");
    let direct = crate::common::bundled()
        .predict(
            &aeroelm::aero::model::PredictionInput {
                wind_speed: 40.0,
                dt: 0.2,
                heave: Some(heave),
                pitch: None,
            },
            faer::Par::Seq,
        )
        .unwrap();
    let lift: Vec<f64> = serde_json::from_value(p["lift"].clone()).unwrap();
    assert_eq!(lift, direct.lift);
    // Its bands too (tests/it/force_bands.rs checks them against Theodorsen).
    let b = direct.bands.expect("force bands");
    let hw = &p["band_half_widths"];
    for (key, want) in [
        ("cl", b.cl),
        ("cm", b.cm),
        ("lift", b.lift),
        ("moment", b.moment),
    ] {
        assert_eq!(hw[key].as_f64(), Some(want), "{key}: {p}");
    }
    assert!(
        p["components"]["cl_a"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v == 0.0)
    );

    let (st, d) = s.json(
        "POST",
        "/models/flat-plate/derivatives",
        &json!({"reduced_velocities": [4.0, 8.0]}),
    );
    assert_eq!(st, 200);
    assert_eq!(d["H1"].as_array().unwrap().len(), 2);
    // The 90 % bands hold each value; the CSV carries the same numbers.
    for name in ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"] {
        let b = &d["bands"][name];
        for i in 0..2 {
            let (lo, v, hi) = (
                b["lower"][i].as_f64().unwrap(),
                d[name][i].as_f64().unwrap(),
                b["upper"][i].as_f64().unwrap(),
            );
            assert!(lo < v && v < hi, "{name}[{i}]: {v} not inside [{lo}, {hi}]");
        }
    }
    let (st, ct, csv) = s.call(
        "POST",
        "/models/flat-plate/derivatives",
        Some(r#"{"reduced_velocities": [4.0, 8.0]}"#),
        &[("content-type", "application/json"), ("accept", "text/csv")],
    );
    assert_eq!((st, ct.as_str()), (200, "text/csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..9],
        [
            "reduced_velocity",
            "H1",
            "H2",
            "H3",
            "H4",
            "A1",
            "A2",
            "A3",
            "A4"
        ]
    );
    assert_eq!(header.len(), 9 + 16, "{header:?}");
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    for (j, name) in header.iter().enumerate().skip(9) {
        let (d_name, side) = name.split_once('_').unwrap();
        let want = d["bands"][d_name][side].as_array().unwrap()[0]
            .as_f64()
            .unwrap();
        assert!(
            (row[j] - want).abs() <= 1e-9 * want.abs(),
            "{name}: {} vs {want}",
            row[j]
        );
    }
    assert_eq!(lines.count(), 1);

    let (st, f) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"structure": structure_json(0.01)}),
    );
    assert_eq!(st, 200, "{f}");
    let u = f["critical_wind_speed"].as_f64().unwrap();
    assert!((u - 79.078).abs() / 79.078 < 0.01, "{u}");
    assert_eq!(f["method"], "time-domain");
    // The runs start in the frequency-domain flutter mode at the reference pitch, unlowered.
    let said = f["warnings"].to_string();
    assert!(
        said.contains("in the shape of the frequency-domain flutter mode")
            && !said.contains("lowered"),
        "{said}"
    );
    // Intervals from the bands: around the answer, and holding Theodorsen's flutter point.
    let iv = |k: &str| -> [f64; 2] { serde_json::from_value(f[k].clone()).unwrap() };
    let ([lo, hi], [flo, fhi]) = (
        iv("critical_wind_speed_interval"),
        iv("flutter_frequency_interval"),
    );
    let fc = f["flutter_frequency"].as_f64().unwrap();
    assert!(
        lo < u && u < hi && lo < 79.078 && 79.078 < hi,
        "{u} in [{lo}, {hi}]"
    );
    assert!(
        flo < fc && fc < fhi && flo < 0.1903 && 0.1903 < fhi,
        "{fc} in [{flo}, {fhi}]"
    );

    // The table form of /flutter on the Theodorsen table from the reference route.
    let v: Vec<f64> = (0..=150).map(|i| 2.0 + 0.1 * i as f64).collect();
    let (_, table) = s.json(
        "POST",
        "/reference/flat-plate/derivatives",
        &json!({"reduced_velocities": v}),
    );
    // The answer as it is (its `warnings` are accepted and not read).
    let (st, f) = s.json(
        "POST",
        "/flutter",
        &json!({"section": {"width": 31.0, "air_density": 1.2}, "structure": structure_json(0.01), "derivatives": table}),
    );
    assert_eq!(st, 200, "{f}");
    assert!((f["critical_wind_speed"].as_f64().unwrap() - 79.078).abs() < 0.08);
    assert_eq!(f["method"], "frequency-domain");
    assert!(
        f.get("critical_wind_speed_interval").is_none(),
        "no bands, no interval"
    );

    // A model's /derivatives answer sent as it is (bands, fit_r2, warnings): the model's
    // own frequency-domain U_cr and intervals, when read on the grid that flutter reads
    // (61 points over the trained range: the same table, the same bands, the same code).
    let d = s.flutter_table("flat-plate");
    assert!(d["bands"].is_object() && d["fit_r2"].is_object(), "{d}");
    let section = json!({"width": 31.0, "air_density": 1.2});
    let body = json!({"section": section, "structure": structure_json(0.01), "derivatives": d});
    let (st, from_table) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{from_table}");
    let (st, own) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"structure": structure_json(0.01), "method": "frequency-domain"}),
    );
    assert_eq!(st, 200, "{own}");
    for key in [
        "critical_wind_speed",
        "critical_wind_speed_interval",
        "flutter_frequency_interval",
    ] {
        assert_eq!(
            from_table[key], own[key],
            "{key}: {from_table} against {own}"
        );
    }
    // Bands that do not bound their table are refused by name.
    let refused = |bad: &Value, pointer: &str| {
        let body =
            json!({"section": section, "structure": structure_json(0.01), "derivatives": bad});
        let (st, p) = s.json("POST", "/flutter", &body);
        assert_eq!(
            (st, p["errors"][0]["pointer"].as_str()),
            (422, Some(pointer)),
            "{p}"
        );
    };
    let mut bad = d.clone();
    bad["bands"]["A2"]["lower"][3] = json!(d["A2"][3].as_f64().unwrap() + 1.0);
    refused(&bad, "/derivatives/bands/A2/lower/3");
    bad["bands"]["A2"]["lower"] = json!([1.0, 2.0]);
    refused(&bad, "/derivatives/bands/A2/lower");
    // With a diagram the multimode solver (p-k on the section's two modes) answers, with
    // intervals by the same moves: the section's to the search's tolerance (0.005 m/s,
    // the frequency to 1e-5 of it).
    let body = json!({"section": section, "structure": structure_json(0.01), "derivatives": d,
        "diagram": {"wind_speeds": [40, 80]}});
    let (st, r) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{r}");
    for (key, within) in [
        ("critical_wind_speed_interval", 0.01),
        ("flutter_frequency_interval", 2e-5),
    ] {
        for k in 0..2 {
            let (a, b) = (r[key][k].as_f64().unwrap(), own[key][k].as_f64().unwrap());
            assert!((a - b).abs() < within, "{key}: {r} against {own}");
        }
    }

    let x: Vec<f64> = (0..200).map(|i| (i as f64 * 0.1).sin()).collect();
    let (st, m) = s.json(
        "POST",
        "/compare",
        &json!({"reference": x, "candidate": x, "dt": 0.05}),
    );
    assert_eq!(st, 200);
    assert_eq!(m["rms"], 1.0);

    let (st, ct, text) = s.call("GET", "/metrics", None, &[]);
    assert_eq!(st, 200);
    assert!(ct.starts_with("text/plain"));
    assert!(
        text.contains("aeroelm_requests_total{route=\"/models/{id}/predict\",status=\"200\"} 1"),
        "{text}"
    );
    assert!(text.contains("aeroelm_models_loaded 1"));
    let (st, ct, spec) = s.call("GET", "/openapi.yaml", None, &[]);
    assert_eq!(st, 200);
    assert!(ct.contains("yaml") && spec.starts_with("openapi: 3."));
    let _ = std::fs::remove_dir_all(&dir);
}
