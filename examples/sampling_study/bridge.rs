//! The study's bridge: the IABSE Great Belt full bridge (12 modes at 71 nodes; the
//! request file of `tests/it/fixtures/iabse/2a.json`) with one section's derivatives on
//! the whole girder, the model's (with its bands) against Theodorsen's on the same grid.

use aeroelm::aero::derivatives::{Bands, DerivativeTable};
use aeroelm::aero::records::Section;
use aeroelm::control::Control;
use aeroelm::dynamics::bridge::{StripSpec, assemble};
use aeroelm::dynamics::interval::{BandedBridge, StripBands, bridge_intervals};
use aeroelm::dynamics::modal::ModalInput;
use aeroelm::dynamics::scanlan::ScanlanTable;
use aeroelm::http::dto::ModalDto;
use faer::Par;

/// The flutter search's tolerance (m/s), the service's default.
const TOLERANCE: f64 = 0.005;

/// The Great Belt bridge's modal structure.
pub fn great_belt() -> ModalInput {
    let body: serde_json::Value =
        serde_json::from_str(include_str!("../../tests/it/fixtures/iabse/2a.json"))
            .expect("the fixture");
    let modal: ModalDto = serde_json::from_value(body["modal"].clone()).expect("its modal form");
    modal.structure()
}

/// A bridge's flutter point.
pub struct Point {
    /// U_cr (m/s).
    pub wind_speed: f64,
    /// f_cr (Hz).
    pub frequency: f64,
    /// U_cr's interval (with bands; `None` also when it would be open).
    pub interval: Option<[f64; 2]>,
    /// Within the bands another mode can flutter first (the answer warns).
    pub other_mode: bool,
}

/// The flutter point of `structure` with `table` (and `bands`) on the whole girder;
/// `None` without flutter.
pub fn bridge_flutter(
    structure: &ModalInput,
    table: &DerivativeTable,
    bands: Option<&Bands>,
    section: &Section,
) -> Option<Point> {
    let specs = [StripSpec::whole(ScanlanTable::from(table), section.clone())];
    let bridge = assemble(structure, &specs).expect("the bridge");
    let r = (bridge.system)
        .flutter(None, bridge.reach, TOLERANCE, Control::none())
        .expect("flutter");
    let (wind_speed, frequency) = r.critical_wind_speed.zip(r.flutter_frequency)?;
    let bands = [bands.map(|b| StripBands {
        source: 0,
        bands: b.clone(),
        lateral: Vec::new(),
    })];
    let b = BandedBridge {
        structure,
        specs: &specs,
        bands: &bands,
        range: None,
        tolerance: TOLERANCE,
        diagram: None,
    };
    let mut warnings = Vec::new();
    let iv = bridge_intervals(
        &b,
        (&r, None, None),
        Par::Seq,
        Control::none(),
        &mut warnings,
    )
    .expect("intervals");
    Some(Point {
        wind_speed,
        frequency,
        interval: iv.flutter.map(|iv| iv.critical_wind_speed),
        other_mode: warnings.iter().any(|w| w.contains("can flutter first")),
    })
}
