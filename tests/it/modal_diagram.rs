//! A bridge diagram's intervals from the derivatives' bands: the bundled model on the
//! Great Belt bridge (12 modes), V-f / V-g curves with their 90 % intervals in JSON, CSV
//! and the figure; a table without bands draws none.

use crate::common::server::{config, scratch, start};
use crate::modal_http::{body, interval};
use serde_json::{Value, json};

#[test]
fn a_bridge_diagram_carries_intervals_from_the_bands() {
    let dir = scratch("modal-diagram");
    let s = start(&dir, config(None, 8 << 20));
    let modal = body("2a")["modal"].clone();
    let (st, plain) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"modal": modal}),
    );
    assert_eq!(st, 200, "{plain}");
    let u = plain["critical_wind_speed"].as_f64().unwrap();
    let [lo, hi] = interval(&plain, "critical_wind_speed_interval");
    let speeds = [60.0, lo - 1.0, u, hi + 1.0];
    let req = json!({"modal": modal, "diagram": {"wind_speeds": speeds}});
    let (st, r) = s.json("POST", "/models/flat-plate/flutter", &req);
    assert_eq!(st, 200, "{r}");
    assert_eq!(
        r["critical_wind_speed_interval"],
        plain["critical_wind_speed_interval"]
    );
    let mode = r["critical_mode"].as_u64().unwrap() as usize;
    let curves = &r["diagram"]["modes"];
    let at = |m: usize, key: &str, k: usize| -> [f64; 2] {
        serde_json::from_value(curves[m][key][k].clone()).unwrap_or_else(|_| panic!("{r}"))
    };
    for m in 0..curves.as_array().unwrap().len() {
        for k in 0..speeds.len() {
            for key in ["frequency", "damping_ratio"] {
                let Some(x) = curves[m][key][k].as_f64() else {
                    continue;
                };
                let [a, b] = at(m, &format!("{key}_interval"), k);
                assert!(a <= x && x <= b, "mode {m} {key} at {}: {r}", speeds[k]);
            }
        }
    }
    // The critical mode: stable within the bands below U_cr's interval, unstable above
    // it, either way at U_cr.
    let zeta = |k: usize| at(mode, "damping_ratio_interval", k);
    assert!(zeta(0)[0] > 0.0 && zeta(1)[0] > 0.0, "{r}");
    assert!(zeta(2)[0] < 0.0 && 0.0 < zeta(2)[1], "{r}");
    assert!(zeta(3)[1] < 0.0, "{r}");
    let (st, ct, csv) = s.call(
        "POST",
        "/models/flat-plate/flutter",
        Some(&req.to_string()),
        &[("content-type", "application/json"), ("accept", "text/csv")],
    );
    assert_eq!((st, ct.as_str()), (200, "text/csv"), "{csv}");
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains(&format!("mode{mode}_damping_ratio,mode{mode}_frequency_low,mode{mode}_frequency_high,mode{mode}_damping_ratio_low,mode{mode}_damping_ratio_high")),
        "{header}"
    );
    let widths: Vec<usize> = csv.lines().map(|l| l.split(',').count()).collect();
    assert_eq!(widths, vec![1 + 6 * 12; 1 + speeds.len()], "{csv}");
    // The V-f / V-g figure shades the critical mode's band.
    let svg = s.svg("POST", "/models/flat-plate/flutter", &req);
    assert!(svg.contains(&format!("90 % band, mode {mode}")), "{svg}");
    // Theodorsen's table of the IABSE case has no bands: curves without intervals.
    let (st, table) = s.json("POST", "/flutter", &body("2a"));
    assert_eq!(st, 200, "{table}");
    assert_eq!(
        table["diagram"]["modes"][0].get("damping_ratio_interval"),
        None::<&Value>
    );
    let _ = std::fs::remove_dir_all(&dir);
}
