//! Shared fixtures of the integration tests: the bundled model and the reference case.

pub mod pg;
pub mod process;
pub mod replica;
pub mod server;

use aeroelm::aero::model::SectionModel;
use aeroelm::aero::records::Section;
use aeroelm::dynamics::structure::Structure;
use aeroelm::store::record;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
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
    Structure::reference_deck(zeta)
}

/// The reference structure as a request body's `structure` (damping `zeta`).
pub fn structure_json(zeta: f64) -> serde_json::Value {
    serde_json::json!({"mass": 22740.0, "inertia": 2.47e6, "heave_frequency": 0.1,
        "pitch_frequency": 0.278, "damping_ratio": zeta})
}

/// The folder that holds every file this test process writes:
/// `$TMPDIR/aeroelm-tests-<pid>`, removed when the process exits. The harness has no
/// teardown hook, hence `atexit` (it runs when the harness returns from `main`); the
/// roots of runs that were killed are swept by the next run, when their process is gone.
fn root() -> &'static Path {
    ROOT.get_or_init(|| {
        sweep_stale_roots();
        let r = std::env::temp_dir().join(format!("{ROOT_PREFIX}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&r);
        std::fs::create_dir_all(&r).unwrap();
        // The PostgreSQL fixture runs its server as `postgres` when the tests run as root:
        // that user must be able to pass through, whatever the umask.
        std::fs::set_permissions(&r, std::fs::Permissions::from_mode(0o755)).unwrap();
        // SAFETY: `remove_root` is a plain `extern "C" fn` that only touches the
        // filesystem; registering it has no other precondition.
        let registered = unsafe { libc::atexit(remove_root) };
        assert_eq!(
            registered,
            0,
            "atexit refused the clean-up of {}",
            r.display()
        );
        r
    })
}

static ROOT: OnceLock<PathBuf> = OnceLock::new();
const ROOT_PREFIX: &str = "aeroelm-tests-";

extern "C" fn remove_root() {
    if let Some(r) = ROOT.get() {
        let _ = std::fs::remove_dir_all(r);
    }
}

/// Removes the roots of earlier test processes that no longer run.
fn sweep_stale_roots() {
    let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name.to_str().and_then(|n| n.strip_prefix(ROOT_PREFIX)) else {
            continue;
        };
        if pid.parse::<u32>().is_ok() && !Path::new("/proc").join(pid).exists() {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// A path for a file or folder `name` inside this process's test root (nothing is
/// created).
pub fn scratch_path(name: &str) -> PathBuf {
    root().join(name)
}

/// A fresh, empty folder `name` inside this process's test root.
pub fn fresh_dir(name: &str) -> PathBuf {
    let d = scratch_path(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The repository's bundled model file.
pub const BUNDLED_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/flat-plate.aeroelm");
