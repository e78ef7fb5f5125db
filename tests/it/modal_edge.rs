//! A bridge that flutters past the end of a model's trained range: the answer says so
//! and its intervals are widened (`dynamics::interval::edge_warning`, EDGE_INTERVAL_FACTOR),
//! the route's part of the rule (which model, which range).

use crate::common::server::{config, scratch, start};
use crate::modal_http::{body, interval};
use serde_json::json;

/// A model trained to v_r 15 (Theodorsen's records at seven reduced velocities 3-15) on
/// the Great Belt bridge, which flutters at v_r ~15.0: its answer names the model and
/// the range, and its U_cr and f_cr offsets are 1.5x those of the same derivatives and
/// bands sent back as a table (a table's given bands are read as given), to rounding.
#[test]
fn a_bridge_fluttering_at_a_models_range_end_widens_and_says_so() {
    let dir = scratch("modal-edge");
    let s = start(&dir, config(None, 64 << 20));
    let spec = json!({"reduced_velocities": [3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0],
        "heave_amplitudes": [0.31, 0.93], "pitch_amplitudes": [0.01, 0.03], "cycles": 2});
    let (st, mut records) = s.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200, "{records}");
    records["training"] = json!({"seed": 3});
    let (st, m) = s.json("POST", "/models/short/train", &records);
    assert_eq!(st, 201, "{m}");
    let modal = body("2a")["modal"].clone();
    let (st, r) = s.json("POST", "/models/short/flutter", &json!({"modal": modal}));
    assert_eq!(st, 200, "{r}");
    let v_r = r["reduced_velocity"].as_f64().unwrap();
    assert!(v_r > 14.4, "past 0.9 of [3, 15]: {r}");
    let said = |r: &serde_json::Value, what: &str| {
        (r["warnings"].as_array().unwrap().iter()).any(|w| w.as_str().unwrap().contains(what))
    };
    assert!(
        said(&r, "model \"short\"'s trained range [3.00, 15.00]") && said(&r, "widened 1.5x"),
        "{r}"
    );
    let table = s.flutter_table("short");
    assert!(table["bands"].is_object(), "a model with bands: {table}");
    let (st, given) = s.json(
        "POST",
        "/flutter",
        &json!({"section": {"width": 31.0, "air_density": 1.2}, "derivatives": table,
            "modal": modal}),
    );
    assert_eq!(st, 200, "{given}");
    assert_eq!(given["critical_wind_speed"], r["critical_wind_speed"]);
    assert!(
        !given["warnings"].to_string().contains("widened"),
        "{given}"
    );
    for (key, point) in [
        ("critical_wind_speed_interval", "critical_wind_speed"),
        ("flutter_frequency_interval", "flutter_frequency"),
    ] {
        let x = r[point].as_f64().unwrap();
        let ([lo, hi], [glo, ghi]) = (interval(&r, key), interval(&given, key));
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * x;
        assert!(
            glo < x && x < ghi && close(lo, x - 1.5 * (x - glo)) && close(hi, x + 1.5 * (ghi - x)),
            "{key}: {r} against {given}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
