//! Given bands on a table's lateral derivatives (H5, H6, A5, A6, P1..P6) widen a
//! bridge's intervals: the IABSE Great Belt 3-DOF section (11c: all eighteen
//! derivatives, a lateral, a vertical and a torsion mode).

use crate::common::server::{config, scratch, start};
use crate::modal_http::{body, interval};
use serde_json::{Value, json};

/// +-`share` of each named derivative of `table`, as given bands.
fn bands(table: &Value, names: &[&str], share: f64) -> Value {
    let mut out = serde_json::Map::new();
    for name in names {
        let v: Vec<f64> = serde_json::from_value(table[*name].clone()).unwrap();
        let at = |s: f64| {
            v.iter()
                .map(|x| x - s * share * x.abs())
                .collect::<Vec<f64>>()
        };
        out.insert(
            name.to_string(),
            json!({"lower": at(1.0), "upper": at(-1.0)}),
        );
    }
    Value::Object(out)
}

const LATERAL: [&str; 10] = ["H5", "H6", "A5", "A6", "P1", "P2", "P3", "P4", "P5", "P6"];
const TWO_DOF: [&str; 8] = ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"];

/// Bands on the lateral derivatives alone give U_cr an interval, through the lateral mode
/// (+-100 %: 0.11 m/s of 72.21; the mode, at 0.052 Hz, is far from the flutter
/// frequency), far narrower than +-10 % on H1..A4 (7.40 m/s: the torsion-heave coupling
/// decides this deck's flutter); all eighteen at +-10 % are wider than H1..A4's alone
/// (root sum of squares per side). A band on a derivative the table lacks, or on the wrong
/// side of it, is a 422 naming it; a 2-DOF section checks the lateral bands but has
/// nothing for them to move.
#[test]
fn lateral_bands_widen_a_bridges_interval() {
    let dir = scratch("modal-lateral");
    let s = start(&dir, config(None, 64 << 20));
    let case = body("11c");
    let table = case["derivatives"].clone();
    let ask = |names: &[&str], share: f64| {
        let mut b = case.clone();
        b.as_object_mut().unwrap().remove("diagram");
        b["derivatives"]["bands"] = bands(&table, names, share);
        let (st, r) = s.json("POST", "/flutter", &b);
        assert_eq!(st, 200, "{r}");
        r
    };
    let width = |r: &Value| {
        let [lo, hi] = interval(r, "critical_wind_speed_interval");
        hi - lo
    };
    let lateral = ask(&LATERAL, 1.0);
    let two_dof = ask(&TWO_DOF, 0.1);
    let all = ask(&[&LATERAL[..], &TWO_DOF[..]].concat(), 0.1);
    let u0 = lateral["critical_wind_speed"].as_f64().unwrap();
    assert_eq!(
        two_dof["critical_wind_speed"],
        lateral["critical_wind_speed"]
    );
    let (wl, wt, wa) = (width(&lateral), width(&two_dof), width(&all));
    assert!(0.0 < wl && wl < wt, "lateral {wl}, 2-DOF {wt} (U_cr {u0})");
    assert!(wt < wa && wa < wt + wl, "all {wa}: {all}");
    let refused = |b: &Value, pointer: &str| {
        let (st, p) = s.json("POST", "/flutter", b);
        assert_eq!(st, 422, "{p}");
        assert_eq!(p["errors"][0]["pointer"], pointer, "{p}");
    };
    let mut no_p1 = case.clone();
    no_p1["derivatives"].as_object_mut().unwrap().remove("P1");
    no_p1["derivatives"]["bands"] = bands(&table, &["P1"], 0.1);
    refused(&no_p1, "/derivatives/bands/P1");
    let mut wrong = case.clone();
    let mut b = bands(&table, &["P2"], 0.1);
    b["P2"]["lower"][3] = json!(table["P2"][3].as_f64().unwrap() + 1.0);
    wrong["derivatives"]["bands"] = b;
    refused(&wrong, "/derivatives/bands/P2/lower/3");
    // The 2-DOF section: the lateral bands are checked, and move nothing.
    let mut section = wrong.clone();
    section.as_object_mut().unwrap().remove("modal");
    section["structure"] = crate::common::structure_json(0.003);
    refused(&section, "/derivatives/bands/P2/lower/3");
    section["derivatives"]["bands"] = bands(&table, &LATERAL, 0.1);
    let (st, r) = s.json("POST", "/flutter", &section);
    assert_eq!(st, 200, "{r}");
    let u = r["critical_wind_speed"].as_f64().unwrap();
    assert_eq!(interval(&r, "critical_wind_speed_interval"), [u, u], "{r}");
    eprintln!("U_cr {u0}: interval widths lateral {wl}, 2-DOF {wt}, all {wa} m/s");
    let _ = std::fs::remove_dir_all(&dir);
}
