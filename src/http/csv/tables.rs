//! Derivative tables as CSV answers.

use crate::aero::derivatives::{Bands, DerivativeTable, Extraction};

/// A derivative table as CSV: a header line, then one row per reduced velocity (numbers
/// only, so nothing needs quoting). With bands, columns `H1_lower`, `H1_upper`, ... follow
/// the eight derivatives.
pub fn table(t: &DerivativeTable, bands: Option<&Bands>) -> String {
    let mut out = String::from("reduced_velocity");
    for (name, _) in t.columns() {
        out.push(',');
        out.push_str(name);
    }
    let mut extra: Vec<&Vec<f64>> = Vec::new();
    if let Some(b) = bands {
        for ((name, lo), (_, hi)) in b.lower.columns().into_iter().zip(b.upper.columns()) {
            out.push_str(&format!(",{name}_lower,{name}_upper"));
            extra.extend([lo, hi]);
        }
    }
    out.push('\n');
    for i in 0..t.len() {
        let row: Vec<String> = std::iter::once(t.reduced_velocity[i])
            .chain(t.columns().iter().map(|(_, c)| c[i]))
            .chain(extra.iter().map(|c| c[i]))
            .map(|v| format!("{v:.10e}"))
            .collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Tables at several amplitudes stacked: `heave_amplitude,pitch_amplitude`, then the
/// columns of [`table`] (bands included when every table has them).
pub fn amplitude_tables(tables: &[Extraction]) -> String {
    let with_bands = tables.iter().all(|e| e.bands.is_some());
    let mut out = String::new();
    for (k, e) in tables.iter().enumerate() {
        let one = table(&e.table, e.bands.as_ref().filter(|_| with_bands));
        let mut lines = one.lines();
        let head = lines.next().unwrap_or_default();
        if k == 0 {
            out.push_str(&format!("heave_amplitude,pitch_amplitude,{head}\n"));
        }
        for line in lines {
            let (h, a) = (e.heave_amplitude, e.pitch_amplitude);
            out.push_str(&format!("{h:.10e},{a:.10e},{line}\n"));
        }
    }
    out
}
