//! What a held-out group's records say of a motion's derivatives at a trained amplitude
//! ([`Level`]): each record's own Scanlan fit, interpolated to that amplitude. The
//! reference of the bands' scores ([`super::calibrate`]) and of the selection's
//! derivative probe (`aero::training::probe`).

use super::super::derivatives::scanlan_fit;
use super::Scored;
use crate::aero::model::MotionDomain;
use crate::aero::records::RecordKind;
use crate::elm::Dataset;
use std::f64::consts::PI;

/// What one group's records say of one scored motion at one level's amplitude (see
/// `record_points` and `at_reference`).
pub struct GroupMeasure {
    /// The group.
    pub group: usize,
    /// The motion's index in the scored motions.
    pub scored: usize,
    /// The trained amplitude it is measured at.
    pub level: Level,
    /// The (non-dimensional) amplitude it is measured at: the level's, or the nearest
    /// record's when all of the group's records lie on one side of it.
    pub amplitude: f64,
    /// The derivatives there, in `harmonic_fit`'s order.
    pub derivatives: [f64; 4],
    /// amplitude / the level's amplitude: a derivative's error goes as 1 / amplitude for
    /// a force error that is the same at every amplitude, so a score measured away from
    /// the level's amplitude is taken to it with this factor.
    pub weight: f64,
}

/// The trained amplitudes a motion's bands are calibrated at, in ascending order (`as
/// usize` indexes [`Level::ALL`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// The lowest.
    Lowest = 0,
    /// The reference amplitude a_ref ([`MotionDomain::reference_amplitude`]): where
    /// derivatives are read by default, and the selection's derivative probe's reference.
    Reference,
    /// The highest.
    Highest,
}

impl Level {
    /// Every level, ascending.
    pub const ALL: [Level; 3] = [Level::Lowest, Level::Reference, Level::Highest];

    /// The amplitude (m or rad) of this level in `domain`.
    pub fn of(self, domain: &MotionDomain) -> f64 {
        match self {
            Level::Lowest => domain.amplitude[0],
            Level::Reference => domain.reference_amplitude,
            Level::Highest => domain.amplitude[1],
        }
    }

    /// The same non-dimensional (h/B or a).
    pub fn of_nondimensional(self, domain: &MotionDomain) -> f64 {
        match self {
            Level::Lowest => domain.amplitude_nondimensional[0],
            Level::Reference => domain.reference_amplitude_nondimensional(),
            Level::Highest => domain.amplitude_nondimensional[1],
        }
    }
}

/// Every group's measure of every scored motion at each of `levels`, in (group, motion,
/// level) order: the reference of the bands' scores and (at [`Level::Reference`]) of the
/// selection's derivative probe (`records`: each row's record; `kinds`: its kind; groups
/// without single-motion records of a motion are left out).
pub fn measure_groups(
    data: &Dataset<'_>,
    (kinds, records): (&[RecordKind], &[usize]),
    group_reduced_velocity: &[f64],
    scored: &[Scored<'_>],
    levels: &[Level],
) -> Vec<GroupMeasure> {
    let mut out = Vec::new();
    for (group, &v_r) in group_reduced_velocity.iter().enumerate() {
        let kk = 2.0 * PI / v_r;
        for (i, s) in scored.iter().enumerate() {
            let members: Vec<usize> = (0..data.rows())
                .filter(|&r| data.groups()[r] == group && kinds[r].single() == Some(s.motion))
                .collect();
            let points = record_points(data, records, &members, s.column, kk);
            for &level in levels {
                let reference = level.of_nondimensional(s.domain);
                if let Some((a, d)) = at_reference(points.clone(), reference) {
                    out.push(GroupMeasure {
                        group,
                        scored: i,
                        level,
                        amplitude: a,
                        derivatives: d,
                        weight: a / reference,
                    });
                }
            }
        }
    }
    out
}

/// A group's records of one motion (`members`: its single-motion rows, features from
/// `column`), each as its amplitude (non-dimensional) and its own Scanlan fit there:
/// what [`at_reference`] interpolates to a reference amplitude (exact for a linear
/// section, second order in the records' gap for a saturated one).
fn record_points(
    data: &Dataset<'_>,
    record_of_row: &[usize],
    members: &[usize],
    column: usize,
    kk: f64,
) -> Vec<(f64, [f64; 4])> {
    let mut records: Vec<usize> = members.iter().map(|&r| record_of_row[r]).collect();
    records.sort_unstable();
    records.dedup();
    records
        .iter()
        .map(|&record| {
            let rows: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&r| record_of_row[r] == record)
                .collect();
            let features: Vec<[f64; 3]> = rows
                .iter()
                .map(|&r| std::array::from_fn(|d| data.inputs()[(r, column + d)]))
                .collect();
            let target = |j| rows.iter().map(|&r| data.targets()[(r, j)]).collect();
            let (cl, cm): (Vec<f64>, Vec<f64>) = (target(0), target(1));
            (
                amplitude(&features, kk),
                scanlan_fit(&features, &cl, &cm, kk).0,
            )
        })
        .collect()
}

/// The derivatives of `points` (amplitude, derivatives) at `reference`: interpolated
/// linearly between the two points around it, or the nearest point's outside them.
fn at_reference(mut points: Vec<(f64, [f64; 4])>, reference: f64) -> Option<(f64, [f64; 4])> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let above = points.partition_point(|p| p.0 < reference);
    match (above.checked_sub(1).map(|i| points[i]), points.get(above)) {
        (Some((a, p)), Some(&(b, q))) => {
            let t = (reference - a) / (b - a);
            let d = std::array::from_fn(|j| p[j] + t * (q[j] - p[j]));
            Some((reference, d))
        }
        (Some(below), None) => Some(below),
        (None, above) => above.copied(),
    }
}

/// The amplitude of a harmonic motion from its rows' features (displacement, velocity
/// and acceleration, non-dimensional) at reduced frequency `kk`: the mean of
/// sqrt(x^2 + (x' / K)^2), which is the amplitude at every point of a harmonic.
fn amplitude(features: &[[f64; 3]], kk: f64) -> f64 {
    let sum: f64 = features.iter().map(|f| f[0].hypot(f[1] / kk)).sum();
    sum / features.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measured_derivatives_are_interpolated_to_the_reference_amplitude() {
        let points = vec![
            (0.3, [3.0; 4]),
            (0.1, [1.0; 4]),
            (0.2, [2.0, 2.0, 4.0, 0.0]),
        ];
        // Between 0.2 and 0.3, a quarter of the way.
        let (a, d) = at_reference(points.clone(), 0.225).unwrap();
        assert_eq!(a, 0.225);
        for (got, want) in d.iter().zip([2.25, 2.25, 3.75, 0.75]) {
            assert!((got - want).abs() < 1e-12, "{d:?}");
        }
        // Outside the records' amplitudes: the nearest record, at its own amplitude.
        assert_eq!(at_reference(points.clone(), 0.05), Some((0.1, [1.0; 4])));
        assert_eq!(at_reference(points, 0.4), Some((0.3, [3.0; 4])));
        assert_eq!(at_reference(Vec::new(), 0.2), None);
    }

    #[test]
    fn a_harmonic_records_amplitude_is_read_at_every_point() {
        // x = A sin(t), non-dimensional velocity K A cos(t), acceleration -K^2 A sin(t),
        // at a handful of unevenly spaced phases (a thinned record).
        let (a, kk) = (0.07, 0.6);
        let rows: Vec<[f64; 3]> = [0.1, 0.9, 2.0, 4.4, 5.1]
            .iter()
            .map(|&t: &f64| [a * t.sin(), kk * a * t.cos(), -kk * kk * a * t.sin()])
            .collect();
        assert!((amplitude(&rows, kk) - a).abs() < 1e-15);
    }
}
