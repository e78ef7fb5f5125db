//! Helpers shared by the benches: npy files for the numpy references, the data folder,
//! peak RSS, the interpreter.

use faer::MatRef;
use std::path::{Path, PathBuf};

/// Writes a little-endian f64 `.npy` file (C order).
pub fn write_npy(path: &Path, m: MatRef<'_, f64>) {
    let header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}",
        m.nrows(),
        m.ncols()
    );
    let mut h = header.into_bytes();
    while (10 + h.len() + 1) % 64 != 0 {
        h.push(b' ');
    }
    h.push(b'\n');
    let mut out = Vec::with_capacity(10 + h.len() + 8 * m.nrows() * m.ncols());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(h.len() as u16).to_le_bytes());
    out.extend_from_slice(&h);
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.extend_from_slice(&m[(i, j)].to_le_bytes());
        }
    }
    std::fs::write(path, out).unwrap();
}

/// `target/bench-data`, created.
pub fn data_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench-data");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Peak resident set (MiB) from /proc/self/status.
pub fn peak_rss_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// The Python interpreter (AEROELM_PYTHON, default python3).
pub fn python() -> String {
    std::env::var("AEROELM_PYTHON").unwrap_or_else(|_| "python3".into())
}
