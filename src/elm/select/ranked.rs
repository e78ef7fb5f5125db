//! The cells of a selection's grid in the order its rule prefers them: the chosen cell
//! first, then the rest by ascending criterion. Ensemble member k takes the k-th, so
//! that the ensemble's mean does not hinge on one cell of a grid whose score is flat near
//! its optimum (where which cell wins moves what the score does not weigh: BENCHMARKS.md,
//! "Members over the selection's cells").

use super::{SelectionReport, TargetGrid};

/// Each target's `k`-th cell by the report's rule (`k = 0`: the chosen one; past the
/// grid's end, wraps round), with the grid's statistics kept.
pub fn ranked_cell(report: &SelectionReport, k: usize) -> Vec<TargetGrid> {
    report
        .targets
        .iter()
        .map(|g| {
            let criterion = report
                .criterion
                .combine(&g.mean_mse, g.probe_score.as_deref());
            let mut cells: Vec<(usize, usize, f64)> = (criterion.iter().enumerate())
                .flat_map(|(ni, row)| row.iter().enumerate().map(move |(li, &c)| (ni, li, c)))
                .collect();
            let chosen = |&(ni, li, _): &(usize, usize, f64)| {
                report.neuron_grid[ni] == g.neurons
                    && report.regularization_grid[li] == g.regularization
            };
            cells.sort_by(|a, b| chosen(b).cmp(&chosen(a)).then(a.2.total_cmp(&b.2)));
            let (ni, li, _) = cells[k % cells.len()];
            TargetGrid {
                neurons: report.neuron_grid[ni],
                regularization: report.regularization_grid[li],
                validation_mse: g.mean_mse[ni][li],
                ..g.clone()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elm::probe::Criterion;

    /// A 2 x 2 grid whose rule chose the smaller network although a larger one scored
    /// lower (as the smallest-count rule does within its tolerance).
    fn report() -> SelectionReport {
        let mean_mse = vec![vec![0.30, 0.101], vec![0.100, 0.20]];
        SelectionReport {
            neuron_grid: vec![10, 20],
            regularization_grid: vec![1e-3, 1e-1],
            folds: 5,
            tolerance: 0.01,
            criterion: Criterion::Mse,
            targets: vec![TargetGrid {
                std_mse: vec![vec![0.0; 2]; 2],
                neurons: 10,
                regularization: 1e-1,
                validation_mse: 0.101,
                probe_score: None,
                mean_mse,
            }],
        }
    }

    #[test]
    fn the_chosen_cell_comes_first_then_the_criterion_orders_the_rest() {
        let r = report();
        let cell = |k: usize| {
            let g = &ranked_cell(&r, k)[0];
            (g.neurons, g.regularization, g.validation_mse)
        };
        assert_eq!(cell(0), (10, 1e-1, 0.101));
        assert_eq!(cell(1), (20, 1e-3, 0.100));
        assert_eq!(cell(2), (20, 1e-1, 0.20));
        assert_eq!(cell(3), (10, 1e-3, 0.30));
        assert_eq!(cell(4), cell(0), "past the grid's end it wraps round");
    }

    #[test]
    fn a_probe_reorders_the_cells_as_the_criterion_weighs_it() {
        let mut r = report();
        r.criterion = Criterion::Probe;
        r.targets[0].probe_score = Some(vec![vec![1.0, 3.0], vec![4.0, 2.0]]);
        let g = ranked_cell(&r, 1);
        assert_eq!((g[0].neurons, g[0].regularization), (10, 1e-3));
    }
}
