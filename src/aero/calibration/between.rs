//! Points between the records: half-way between two neighbouring groups' reduced
//! velocities, where a network that passes through its records can still be wrong. What
//! the records say there is the cubic through the four nearest groups' measures.

use super::measure::Level;
use super::scores::Point;

/// The points half-way between neighbouring groups (`at_groups`: each group's measures)
/// of each (scored motion, level) that `wanted` asks for: between groups i and i + 1
/// (sorted by reduced velocity) for every i with a group on either side of the pair, so
/// that the cubic through groups i - 1 ..= i + 2 interpolates (no point lies in the outer
/// gaps, as no held-out group does). The amplitude and weight are the pair's means.
/// Groups closer than the others (at least 0.5 % apart: `training_arrays`) make the cubic
/// amplify their fits' noise: a larger score, which can only leave a band wider.
pub(super) fn between_points(
    at_groups: &[Point],
    scored: usize,
    wanted: impl Fn(usize, Level) -> bool,
) -> Vec<Point> {
    let mut out = Vec::new();
    for motion in 0..scored {
        for level in Level::ALL {
            if !wanted(motion, level) {
                continue;
            }
            let mut at: Vec<&Point> = (at_groups.iter())
                .filter(|m| m.scored == motion && m.level == level)
                .collect();
            at.sort_by(|a, b| a.reduced_velocity.total_cmp(&b.reduced_velocity));
            for w in at.windows(4) {
                let nodes: [f64; 4] = std::array::from_fn(|k| w[k].reduced_velocity);
                let v = 0.5 * (nodes[1] + nodes[2]);
                out.push(Point {
                    scored: motion,
                    level,
                    reduced_velocity: v,
                    amplitude: 0.5 * (w[1].amplitude + w[2].amplitude),
                    derivatives: std::array::from_fn(|j| {
                        cubic(nodes, std::array::from_fn(|k| w[k].derivatives[j]), v)
                    }),
                    weight: 0.5 * (w[1].weight + w[2].weight),
                });
            }
        }
    }
    out
}

/// The cubic through `(x[k], y[k])` (distinct `x`) at `at` (Lagrange's form).
fn cubic(x: [f64; 4], y: [f64; 4], at: f64) -> f64 {
    (0..4)
        .map(|k| {
            let basis: f64 = (0..4)
                .filter(|&l| l != k)
                .map(|l| (at - x[l]) / (x[k] - x[l]))
                .product();
            y[k] * basis
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::calibration::magnitudes;
    use crate::aero::derivatives::DerivativeTable;
    use crate::aero::records::Motion;

    #[test]
    fn points_lie_half_way_between_interior_neighbours() {
        // Six groups, not in v_r order; derivatives linear in v_r, so the cubic is exact.
        let v_r = [8.0, 2.0, 12.0, 4.0, 10.0, 6.0];
        let measure = |v: f64, level| Point {
            scored: 0,
            level,
            reduced_velocity: v,
            amplitude: 0.01 + 0.001 * v,
            derivatives: [v, -v, 1.0, 2.0 * v],
            weight: 1.0,
        };
        let measures: Vec<Point> = (v_r.iter())
            .flat_map(|&v| [measure(v, Level::Reference), measure(v, Level::Lowest)])
            .collect();
        let points = between_points(&measures, 1, |_, l| l == Level::Reference);
        // The outer gaps (2-4 and 10-12) have no point: no held-out group lies there.
        let at: Vec<f64> = points.iter().map(|p| p.reduced_velocity).collect();
        assert_eq!(at, [5.0, 7.0, 9.0]);
        for p in &points {
            let v = p.reduced_velocity;
            assert_eq!(p.level, Level::Reference);
            assert!((p.amplitude - (0.01 + 0.001 * v)).abs() < 1e-15);
            let want = [v, -v, 1.0, 2.0 * v];
            assert!((p.derivatives.iter().zip(want)).all(|(d, w)| (d - w).abs() < 1e-12));
        }
    }

    #[test]
    fn a_cubic_is_interpolated_exactly() {
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.1 * x * x * x;
        let x = [2.0, 3.5, 4.0, 6.0];
        let got = cubic(x, x.map(f), 3.75);
        assert!((got - f(3.75)).abs() < 1e-12, "{got}");
    }

    /// What the cubic costs on the flat plate's own derivatives: half-way between reduced
    /// velocities 1.5 apart (sparser than any sampling with nine held-out groups in the
    /// study: 11 over at most 14), relative to the component's magnitude as the scores
    /// are, 1.8e-4 at worst; the study's per-sampling median errors are 5e-4 to 5e-3
    /// (BENCHMARKS.md), so the reference adds little to a score, and less where the groups
    /// are denser (the error goes as the gap's fourth power).
    #[test]
    fn the_cubic_reads_theodorsens_derivatives_between_groups() {
        let nodes: Vec<f64> = (0..10).map(|i| 2.0 + 1.5 * f64::from(i)).collect();
        let t = DerivativeTable::flat_plate(&nodes).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..nodes.len() - 3 {
            let x: [f64; 4] = std::array::from_fn(|k| nodes[i + k]);
            let mid = 0.5 * (x[1] + x[2]);
            let exact = DerivativeTable::flat_plate(&[mid]).unwrap().row(0);
            for m in [Motion::Heave, Motion::Pitch] {
                let (want, mag) = (exact.motion(m), magnitudes(exact.motion(m)));
                for j in 0..4 {
                    let y: [f64; 4] = std::array::from_fn(|k| t.row(i + k).motion(m)[j]);
                    worst = worst.max((cubic(x, y, mid) - want[j]).abs() / mag[j]);
                }
            }
        }
        assert!(worst < 5e-4, "worst relative error {worst}");
    }
}
