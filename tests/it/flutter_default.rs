//! The flutter route's default method: the time domain (the paper's), unless a motion's
//! records have one amplitude, where the frequency domain is the method to trust
//! (`dynamics::start::one_amplitude_motions`).

use crate::common::server::{config, scratch, start};
use crate::common::structure_json;
use serde_json::{Value, json};

#[test]
fn records_of_one_pitch_amplitude_default_to_the_frequency_domain() {
    let dir = scratch("flutter-default");
    let s = start(&dir, config(None, 64 << 20));
    // Two heave amplitudes, one pitch amplitude.
    let spec = json!({"reduced_velocities": [3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0],
                      "heave_amplitudes": [0.31, 0.93], "pitch_amplitudes": [0.03],
                      "cycles": 2});
    let (st, mut body) = s.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200, "{body}");
    body["training"] = json!({"neurons": 80, "regularization": 0.01, "seed": 3, "ensemble": 1});
    let (st, m) = s.json("POST", "/models/one-pitch/train", &body);
    assert_eq!(st, 201, "{m}");
    let flutter = |req: Value| {
        let (st, f) = s.json("POST", "/models/one-pitch/flutter", &req);
        assert_eq!(st, 200, "{f}");
        f
    };
    let said = |f: &Value| f["warnings"].as_array().unwrap().clone();

    let f = flutter(json!({"structure": structure_json(0.01)}));
    assert_eq!(f["method"], "frequency-domain", "{f}");
    let first = said(&f)[0].as_str().unwrap().to_string();
    assert!(
        first.starts_with("no method asked: the frequency domain")
            && first.contains("the pitch records have")
            && !first.contains("heave"),
        "{first}"
    );
    // A flutter answer of this deck (Theodorsen: 79.08 m/s; measured 78.84, -0.31 %). The
    // test is about the method chosen; 3 % only rules out a wrong deck or structure (the
    // 1 % accuracy targets are the sampling study's).
    let u = f["critical_wind_speed"].as_f64().unwrap();
    assert!((u - 79.08).abs() / 79.08 < 0.03, "{u}");
    eprintln!("default: U_cr {u} m/s");

    // Asked by name, each method is the one run, without the default's warning; an
    // initial pitch asks for the time domain.
    for (req, method) in [
        (json!({"method": "time-domain"}), "time-domain"),
        (json!({"method": "frequency-domain"}), "frequency-domain"),
        (json!({"initial_pitch": 0.03}), "time-domain"),
    ] {
        let mut req = req;
        req["structure"] = structure_json(0.01);
        let f = flutter(req);
        assert_eq!(f["method"], method, "{f}");
        eprintln!("{method}: U_cr {} m/s", f["critical_wind_speed"]);
        assert!(
            !said(&f)
                .iter()
                .any(|w| w.to_string().contains("no method asked")),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
