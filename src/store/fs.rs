//! The embedded default store: one file per model in a folder.
//!
//! Writes are crash-safe: the image goes to a uniquely named temporary file in the same
//! folder, is fsynced, renamed over `<id>.aeroelm` (atomic on POSIX), and the folder is
//! fsynced so that the rename itself survives a crash. A reader therefore finds the old
//! file or the new one, never a mix; temporary files are never loaded as models (their
//! names do not end in `.aeroelm`) and are removed at the next start.

use super::record;
use super::{LoadReport, ModelStore, Skipped, StoreError, StoredModel, valid_id};
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Extension of model files.
pub const EXTENSION: &str = "aeroelm";

/// A models folder.
pub struct FsStore {
    dir: PathBuf,
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

impl FsStore {
    /// A store in `dir` (created when missing).
    pub fn open(dir: impl Into<PathBuf>) -> Result<Self, StoreError> {
        let dir = dir.into();
        fs::create_dir_all(&dir)
            .map_err(|e| StoreError::Io(format!("creating {}: {e}", dir.display())))?;
        Ok(Self { dir })
    }

    fn path_of(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.{EXTENSION}"))
    }
}

fn sync_dir(dir: &Path) -> std::io::Result<()> {
    File::open(dir)?.sync_all()
}

impl ModelStore for FsStore {
    fn load_all(&self) -> LoadReport {
        let mut report = LoadReport::default();
        let entries = match fs::read_dir(&self.dir) {
            Ok(e) => e,
            Err(e) => {
                report.skipped.push(Skipped {
                    file: self.dir.display().to_string(),
                    reason: format!("cannot read the models folder: {e}"),
                });
                return report;
            }
        };
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for path in paths {
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            if name.ends_with(".tmp") {
                // Left by a write that crashed before its rename: never a model.
                let _ = fs::remove_file(&path);
                continue;
            }
            let Some(id) = name.strip_suffix(&format!(".{EXTENSION}")) else {
                continue;
            };
            let skip = |reason: String| Skipped {
                file: name.clone(),
                reason,
            };
            match fs::read(&path) {
                Err(e) => report.skipped.push(skip(format!("unreadable: {e}"))),
                Ok(bytes) => match record::decode(&bytes) {
                    Err(e) => report.skipped.push(skip(e.to_string())),
                    Ok(m) if m.id != id => report
                        .skipped
                        .push(skip(format!("holds model {:?}, not {id:?}", m.id))),
                    Ok(m) => report.models.push(m),
                },
            }
        }
        report
    }

    fn put(&self, model: &StoredModel) -> Result<(), StoreError> {
        if !valid_id(&model.id) {
            return Err(StoreError::InvalidId(model.id.clone()));
        }
        let bytes = record::encode(model).map_err(|e| StoreError::Io(e.to_string()))?;
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = self
            .dir
            .join(format!(".{}.{}.{n}.tmp", model.id, std::process::id()));
        let io = |e: std::io::Error| StoreError::Io(format!("writing {}: {e}", model.id));
        let result = (|| {
            let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            drop(f);
            fs::rename(&tmp, self.path_of(&model.id))?;
            sync_dir(&self.dir)
        })();
        if result.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        result.map_err(io)
    }

    fn delete(&self, id: &str) -> Result<bool, StoreError> {
        if !valid_id(id) {
            return Err(StoreError::InvalidId(id.to_string()));
        }
        match fs::remove_file(self.path_of(id)) {
            Ok(()) => {
                sync_dir(&self.dir).map_err(|e| StoreError::Io(format!("deleting {id}: {e}")))?;
                Ok(true)
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(StoreError::Io(format!("deleting {id}: {e}"))),
        }
    }
}
