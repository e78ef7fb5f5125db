//! Shared fixtures of the integration tests: the bundled model and the reference case.

pub mod pg;
pub mod process;
pub mod replica;
pub mod server;

use aeroelm::aero::model::SectionModel;
use aeroelm::aero::records::Section;
use aeroelm::dynamics::structure::Structure;
use aeroelm::store::record;
use std::sync::OnceLock;

/// The bundled flat-plate model, decoded once per test binary.
pub fn bundled() -> &'static SectionModel {
    static MODEL: OnceLock<SectionModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let bytes = std::fs::read(BUNDLED_FILE).expect("bundled model present");
        record::decode(&bytes).expect("bundled model decodes").model
    })
}

/// The reference section: B = 31 m, rho = 1.2.
pub fn section() -> Section {
    Section {
        width: 31.0,
        air_density: 1.2,
        description: None,
    }
}

/// The reference structure with viscous damping `zeta` on both modes.
pub fn structure(zeta: f64) -> Structure {
    Structure {
        mass: 22740.0,
        inertia: 2.47e6,
        heave_frequency: 0.100,
        pitch_frequency: 0.278,
        damping_ratio: zeta,
        heave_damping_ratio: None,
        pitch_damping_ratio: None,
    }
}

/// A fresh folder under the temporary directory (removed first if present).
pub fn fresh_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("aeroelm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The repository's bundled model file.
pub const BUNDLED_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/flat-plate.aeroelm");
