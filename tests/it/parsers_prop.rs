//! Property tests of the parsers of user data (issue 6, item 1): the CSV train body and
//! record validation never panic and never accept non-finite values, whatever arrives.
//! 2 x 2000 cases per run (proptest's default shrinking on failure).

use aeroelm::aero::records::{RecordInput, Section};
use aeroelm::http::csv::{self, CsvQuery};
use proptest::prelude::*;

fn query() -> CsvQuery {
    CsvQuery::parse(Some("width=31&air_density=1.2")).unwrap()
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-0.0),
        Just(0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        -1e6f64..1e6,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Arbitrary text under a valid header, and arbitrary headers: an answer, never a panic;
    /// a parsed body holds only finite numbers.
    #[test]
    fn csv_parser_never_panics(lines in prop::collection::vec("[a-z0-9,.eE+\\-]{0,40}", 0..30), with_header in any::<bool>()) {
        let mut text = String::new();
        if with_header {
            text.push_str("record,motion,wind_speed,time,displacement,lift,moment\n");
        }
        for l in &lines {
            text.push_str(l);
            text.push('\n');
        }
        if let Ok(req) = csv::parse(text.as_bytes(), &query()) {
            for r in &req.records {
                prop_assert!(r.displacement.iter().flatten().all(|v| v.is_finite()));
                prop_assert!(r.wind_speed.is_finite());
            }
        }
    }

    /// Arbitrary numbers and lengths in a record: validation answers, and what it accepts
    /// is finite, of equal lengths, with positive U, dt and frequency.
    #[test]
    fn record_validation_never_panics(
        n in 0usize..80,
        m_other in 0usize..80,
        same_length in any::<bool>(),
        u in number(),
        dt in number(),
        fill in number(),
        motion in prop_oneof![Just("heave"), Just("pitch"), Just("yaw")],
        coefficients in any::<bool>(),
    ) {
        let m = if same_length { n } else { m_other };
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() * 0.2).collect();
        let mut f: Vec<f64> = (0..m).map(|i| (i as f64 * 0.1).cos()).collect();
        if let Some(v) = f.get_mut(m / 2) {
            *v = fill;
        }
        let mut r = RecordInput { motion: motion.into(), wind_speed: u, dt, displacement: x, ..RecordInput::default() };
        if coefficients {
            (r.cl, r.cm) = (Some(f.clone()), Some(f));
        } else {
            (r.lift, r.moment) = (Some(f.clone()), Some(f));
        }
        let s = Section { width: 31.0, air_density: 1.2, description: None };
        if let Ok(v) = r.validate(0, &s) {
            prop_assert!(v.wind_speed > 0.0 && v.dt > 0.0 && v.frequency > 0.0);
            let len = v.len();
            let (h, a) = (&v.heave, &v.pitch);
            for col in [&h.displacement, &h.velocity, &h.acceleration, &a.displacement, &a.velocity, &a.acceleration, &v.cl, &v.cm] {
                prop_assert_eq!(col.len(), len);
                prop_assert!(col.iter().all(|c| c.is_finite()));
            }
        }
    }
}
