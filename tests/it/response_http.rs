//! `/models/{id}/response` and `/models/{id}/limit-cycles` on the bundled (linear) model:
//! below the onset the motion dies out, above it grows out of the trained amplitudes and
//! stops with a warning (a linear model has no limit cycle); SVG answers; bad input by
//! name; the diagram as a job.

use crate::common::server::{config, scratch, start};
use serde_json::{Value, json};

fn structure() -> Value {
    json!({"mass": 22740.0, "inertia": 2.47e6, "heave_frequency": 0.1,
        "pitch_frequency": 0.278, "damping_ratio": 0.01})
}

#[test]
fn responses_and_limit_cycles_of_the_bundled_model() {
    let s = start(&scratch("response"), config(None, 1 << 20));
    // Below U_cr (78.6 m/s for this model): decays, no limit cycle.
    let body = json!({"structure": structure(), "wind_speed": 70.0, "duration": 40.0,
        "initial": {"heave": 0.0, "pitch": 0.02}, "every": 10});
    let (st, r) = s.json("POST", "/models/flat-plate/response", &body);
    assert_eq!(st, 200, "{r}");
    let pitch: Vec<f64> = serde_json::from_value(r["pitch"].clone()).unwrap();
    let n = pitch.len();
    assert_eq!(r["time"].as_array().unwrap().len(), n);
    assert_eq!(
        n, 112,
        "40 s at T_a/100 (1,112 steps), every 10th, and t = 0"
    );
    assert_eq!(pitch[0], 0.02);
    let late = pitch[n - n / 10..]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(late < 0.5 * 0.02, "decays: {late}");
    assert!(r["growth_rate"].as_f64().unwrap() < 0.0);
    assert!(r["limit_cycle"].is_null());
    let f = r["frequency"].as_f64().unwrap();
    assert!((0.15..0.3).contains(&f), "pitch-branch frequency {f}");

    // At rest just below the model's onset, where the bands allow the section to
    // flutter (at the smallest trained pitch amplitude U_cr is 79.14 m/s in [79.03,
    // 79.24] for this model), the answer says so; well below it, not.
    for (u, warns) in [(79.1, true), (75.0, false)] {
        let body = json!({"structure": structure(), "wind_speed": u, "duration": 8000.0,
            "initial": {"heave": 0.0, "pitch": 0.02}, "every": 1000});
        let (st, r) = s.json("POST", "/models/flat-plate/response", &body);
        assert_eq!(st, 200, "{r}");
        assert!(r["limit_cycle"].is_null());
        let w = r["warnings"].to_string();
        eprintln!("at rest at {u} m/s: {w}");
        assert_eq!(
            w.contains("the section may flutter from 79.03"),
            warns,
            "{w}"
        );
    }

    // Above U_cr the linear model grows until it leaves its trained amplitudes: it stops
    // there and says so.
    let body = json!({"structure": structure(), "wind_speed": 90.0, "duration": 2000.0,
        "initial": {"heave": 0.0, "pitch": 0.02}});
    let (st, r) = s.json("POST", "/models/flat-plate/response", &body);
    assert_eq!(st, 200, "{r}");
    assert!(r["limit_cycle"].is_null());
    let w = r["warnings"].to_string();
    assert!(w.contains("left the trained amplitudes"), "{w}");
    let t = r["time"].as_array().unwrap();
    assert!(
        t.last().unwrap().as_f64().unwrap() < 2000.0,
        "stopped early"
    );

    // The plot: four panels against time.
    let svg = s.svg("POST", "/models/flat-plate/response", &body);
    let doc = roxmltree::Document::parse(&svg).expect("valid XML");
    let texts: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    for c in ["h (m)", "alpha (rad)", "L (N/m)", "M (N m/m)"] {
        assert!(texts.contains(&c), "{c}: {texts:?}");
    }
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/plots");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("response.svg"), &svg).unwrap();

    // Bad input by name.
    for (patch, pointer) in [
        (json!({"duration": -1.0}), "duration"),
        (json!({"initial": {"heave": 0.0, "pitch": 1.0}}), "initial"),
        (json!({"every": 0}), "every"),
        (json!({"duration": 1e6, "dt": 1e-3}), "duration"),
    ] {
        let mut b = body.clone();
        for (k, v) in patch.as_object().unwrap() {
            b[k] = v.clone();
        }
        let (st, p) = s.json("POST", "/models/flat-plate/response", &b);
        assert_eq!(st, 422, "{patch}: {p}");
        assert!(
            p["detail"]
                .as_str()
                .unwrap()
                .starts_with(&format!("/{pointer}")),
            "{patch}: {p}"
        );
    }

    // The diagram, as a job: at rest below the onset, unsettled (left the domain) above.
    let body = json!({"structure": structure(), "wind_speeds": [60.0, 90.0], "duration": 600.0});
    let (st, _, text) = s.call(
        "POST",
        "/models/flat-plate/limit-cycles",
        Some(&body.to_string()),
        &[
            ("content-type", "application/json"),
            ("prefer", "respond-async"),
        ],
    );
    assert_eq!(st, 202, "{text}");
    let id = serde_json::from_str::<Value>(&text).unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let view = s.poll_job(&id, 1200, 100, |st| st == "succeeded" || st == "failed");
    assert_eq!(view["status"], "succeeded", "{view}");
    assert_eq!(view["kind"], "limit-cycles");
    let rows = view["result"]["limit_cycles"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["wind_speed"], 60.0);
    assert_eq!(rows[0]["pitch_amplitude"], 0.0, "{view}");
    assert_eq!(rows[0]["converged"], true);
    assert!(rows[1]["pitch_amplitude"].is_null());
    assert_eq!(rows[1]["converged"], false);
    // The linear plate's U_cr does not change with amplitude: within its bands the
    // section is at rest at 60 m/s, and at 90 no amplitude on the grid balances.
    assert_eq!(
        rows[0]["describing_function_pitch_interval"],
        json!([0.0, 0.0])
    );
    assert!(rows[1]["describing_function_pitch_interval"].is_null());
    assert_eq!(rows[0]["pitch_amplitude_interval"], json!([0.0, 0.0]));
    assert!(rows[1]["pitch_amplitude_interval"].is_null());
    assert!(rows[0]["heave_amplitude_interval"].is_null(), "at rest");
    for p in view["result"]["describing_function"].as_array().unwrap() {
        let u = p["critical_wind_speed"].as_f64().unwrap();
        let iv = &p["critical_wind_speed_interval"];
        let (lo, hi) = (iv[0].as_f64().unwrap(), iv[1].as_f64().unwrap());
        assert!(lo < u && u < hi && hi - lo < 0.1 * u, "{p}");
    }
    assert!(
        view["result"]["warnings"][0]
            .as_str()
            .unwrap()
            .contains("U = 90")
    );
    let (st, p) = s.json(
        "POST",
        "/models/flat-plate/limit-cycles",
        &json!({"structure": structure(), "wind_speeds": [60.0, -1.0]}),
    );
    assert_eq!(st, 422);
    assert!(
        p["detail"].as_str().unwrap().starts_with("/wind_speeds/1"),
        "{p}"
    );
}
