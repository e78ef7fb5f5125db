//! Critical-speed search on the time-domain growth rate.
//!
//! A coarse scan of the bracket (its speeds simulated in parallel) finds the lowest sign
//! change of the growth rate sigma(U); the Illinois variant of regula falsi then closes
//! in on it (superlinear on smooth sigma, never worse than bisection), each new point kept
//! at least tolerance/2 inside the bracket so that the bracket itself shrinks to the
//! tolerance.

use super::frequency::{
    FlutterResult, Iteration, check_range, least_damped_mode, unstable_at_lower_bound,
};
use super::par_map;
use super::start::{one_amplitude_motions, tracked_amplitudes};
use super::structure::Modal;
use super::time_domain::{Simulation, SimulationOptions, mode_warnings, simulate};
use crate::aero::AeroError;
use crate::aero::derivatives::DerivativeTable;
use crate::aero::model::SectionModel;
use crate::aero::records::{Motion, Section};
use crate::control::Control;
use faer::Par;

/// Options of a search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Wind-speed bracket (m/s); default from the model's reduced velocities and f_a.
    pub range: Option<[f64; 2]>,
    /// Tolerance on U_cr (m/s), default 0.05.
    pub tolerance: f64,
    /// Speeds of the initial scan (>= 2), default 6.
    pub scan_points: usize,
    /// The simulations' options.
    pub simulation: SimulationOptions,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            range: None,
            tolerance: 0.05,
            scan_points: 6,
            simulation: SimulationOptions::default(),
        }
    }
}

/// The default bracket: wind speeds at which motion at the pitch frequency has a reduced
/// velocity inside both motion models' trained range (flutter frequencies lie at or below
/// f_a, so the flutter point's own v_r is inside or above; above is reported).
pub fn default_range(model: &SectionModel, s: &Modal) -> [f64; 2] {
    let lo = model.heave.reduced_velocity[0].max(model.pitch.reduced_velocity[0]);
    let hi = model.heave.reduced_velocity[1].min(model.pitch.reduced_velocity[1]);
    let f_a = s.omega_a / (2.0 * std::f64::consts::PI);
    [
        lo * f_a * model.section.width,
        hi * f_a * model.section.width,
    ]
}

/// Validates search options (`tolerance`, `wind_speed_range`).
pub fn check_options(opts: &SearchOptions) -> Result<(), AeroError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(AeroError::invalid(
            "tolerance",
            "must be a finite number > 0 (m/s)",
        ));
    }
    if let Some(r) = opts.range {
        check_range(r)?;
    }
    if opts.scan_points < 2 {
        return Err(AeroError::invalid("scan_points", "must be >= 2"));
    }
    Ok(())
}

fn signed(sim: &Simulation) -> f64 {
    // A run that left the domain is unstable even if its short envelope fit says otherwise.
    if sim.left_domain {
        sim.growth_rate.abs().max(1e-9)
    } else {
        sim.growth_rate
    }
}

fn iteration(sim: &Simulation) -> Iteration {
    Iteration {
        wind_speed: sim.wind_speed,
        growth_rate: signed(sim),
        frequency: sim.frequency,
        stable: sim.stable(),
    }
}

/// Makes the search's runs start in the frequency-domain flutter mode `fd` of the same
/// model's derivatives `table` (no change when it found none): the runs then hold the
/// critical mode at the pitch they start at, and read the model there and at the heave
/// the mode carries with it. From a pitch displacement alone part of it goes into the
/// heave mode (on the bundled model at U_cr the flutter mode keeps 0.78-0.87 of it), so
/// the model is read at an amplitude nobody chose.
pub fn start_in_flutter_mode(
    opts: &mut SearchOptions,
    fd: &FlutterResult,
    table: &DerivativeTable,
    section: &Section,
    s: &Modal,
) -> Result<(), AeroError> {
    if let Some(v_r) = fd.reduced_velocity {
        opts.simulation.mode = least_damped_mode(table, section, s, v_r)?;
    }
    Ok(())
}

/// Finds the critical wind speed of `model` on structure `s` in the time domain.
pub fn time_domain_search(
    model: &SectionModel,
    s: &Modal,
    opts: &SearchOptions,
    control: Control<'_>,
    par: Par,
) -> Result<FlutterResult, AeroError> {
    check_options(opts)?;
    let [lo, hi] = match opts.range {
        Some(r) => r,
        None => check_range(default_range(model, s))?,
    };
    let cancelled = |_| AeroError::Cancelled;
    let expected = opts.scan_points as f64 + 8.0;
    let mut sims: Vec<Simulation> = Vec::new();
    let speeds: Vec<f64> = (0..opts.scan_points)
        .map(|i| lo + (hi - lo) * i as f64 / (opts.scan_points - 1) as f64)
        .collect();
    control.checkpoint().map_err(cancelled)?;
    let run = |u: &f64| simulate(model, s, *u, &opts.simulation);
    let scan: Vec<Simulation> = par_map(par, &speeds, run);
    sims.extend(&scan);
    control.report(sims.len() as f64 / expected);
    // Homogeneous networks' caveat first: every answer here rests on time histories.
    let mut warnings: Vec<String> = model.features_warning().into_iter().collect();
    let first_unstable = scan.iter().position(|r| signed(r) > 0.0);
    let result = match first_unstable {
        None => {
            warnings.push(format!(
                "no flutter between {lo:.2} and {hi:.2} m/s: every simulated speed was stable"
            ));
            None
        }
        Some(0) => {
            warnings.push(unstable_at_lower_bound(lo));
            None
        }
        Some(i) => {
            let (mut a, mut fa) = (scan[i - 1].wind_speed, signed(&scan[i - 1]));
            let (mut b, mut fb) = (scan[i].wind_speed, signed(&scan[i]));
            let mut side = 0i8;
            let tol = opts.tolerance;
            for _ in 0..60 {
                if b - a <= tol {
                    break;
                }
                control.checkpoint().map_err(cancelled)?;
                let mut x = b - fb * (b - a) / (fb - fa);
                x = x.clamp(a + tol / 2.0, b - tol / 2.0);
                if !x.is_finite() {
                    x = 0.5 * (a + b);
                }
                let sim = simulate(model, s, x, &opts.simulation);
                let fx = signed(&sim);
                sims.push(sim);
                control.report((sims.len() as f64 / expected).min(0.99));
                if fx > 0.0 {
                    (b, fb) = (x, fx);
                    if side == 1 {
                        fa /= 2.0;
                    }
                    side = 1;
                } else {
                    (a, fa) = (x, fx);
                    if side == -1 {
                        fb /= 2.0;
                    }
                    side = -1;
                }
            }
            Some(0.5 * (a + b))
        }
    };
    for sim in &sims {
        if sim.left_domain {
            warnings.push(format!(
                "at {:.2} m/s the motion grew beyond the trained amplitudes: counted unstable",
                sim.wind_speed
            ));
        }
        if sim.unconverged_steps > 0 {
            warnings.push(format!(
                "at {:.2} m/s the force iteration did not converge in {} steps",
                sim.wind_speed, sim.unconverged_steps
            ));
        }
    }
    let frequency = result.and_then(|u| flutter_frequency(&sims, u, opts.tolerance));
    if let Some(u) = result {
        let largest = Motion::ALL.map(|m| model.domain(m).amplitude[1]);
        warnings.extend(offset_warning(largest, &sims, u, opts.tolerance));
    }
    let reduced_velocity = result
        .zip(frequency)
        .map(|(u, f)| u / (f * model.section.width));
    if let Some(u) = result {
        warnings.extend(mode_warnings(model, s, u));
    }
    if let Some(v) = reduced_velocity {
        let d = &model.pitch.reduced_velocity;
        if v < d[0] || v > d[1] {
            warnings.push(format!(
                "the flutter reduced velocity {v:.2} lies outside the trained range [{:.2}, {:.2}]",
                d[0], d[1]
            ));
        }
    }
    let tracked = tracked_amplitudes(model);
    // One amplitude (to 5 %): the network saw one motion ellipse per v_r. A superposed
    // model's motion is read there throughout a run (`start::tracked_amplitudes`); a
    // coupled model's drifts off it as the run grows or decays.
    for m in one_amplitude_motions(model) {
        let consequence = if tracked[m as usize].is_some() {
            "the time domain reads that motion at it throughout a run, its forces scaled \
             linearly in amplitude, as the frequency domain reads its derivatives; the model \
             is untested at any other amplitude: where the two methods disagree, trust the \
             frequency domain (the interval, when there is one, spans both)"
        } else {
            "a time-domain run that grows or decays reads the model at others, where it is \
             untested; prefer the frequency domain or train on several amplitudes"
        };
        warnings.push(format!(
            "the {} records have one amplitude: {consequence}",
            m.name()
        ));
    }
    let mut iterations: Vec<Iteration> = sims.iter().map(iteration).collect();
    iterations.sort_by(|p, q| p.wind_speed.total_cmp(&q.wind_speed));
    control.report(1.0);
    Ok(FlutterResult {
        critical_wind_speed: result,
        flutter_frequency: frequency,
        reduced_velocity,
        iterations,
        warnings,
    })
}

/// The flutter frequency of a search that found `u`: of the longest run within
/// `tolerance` of it (the final bracket's runs, equally near `u` to the search's
/// tolerance: the longer one's end, more cycles of the critical mode, is the better
/// measured), else of the nearest run with a frequency. Nearest alone was a coin toss
/// between the bracket's two runs (BENCHMARKS.md, "The step's first guess": their
/// distances 4e-7 m/s apart, their frequencies 5 %).
fn flutter_frequency(sims: &[Simulation], u: f64, tolerance: f64) -> Option<f64> {
    let measured = sims.iter().filter(|r| r.frequency.is_some());
    (near(measured, u, tolerance).into_iter())
        .max_by_key(|r| r.steps)
        .and_then(|r| r.frequency)
}

/// The static deflection, relative to the largest trained amplitude, above which a search
/// says its runs near U_cr deflect statically. Measured (sampling study, two seeds, 360
/// pairs of samplings x structures, noise-free and 5 %): below 10 % the two methods' U_cr
/// differed by 0.35 % at most, by more than 0.3 % in one pair of 316; of the 44 pairs
/// above (40 of them with 5 % noise), 17 differed by more than 0.3 %, up to 3.2 %
/// (BENCHMARKS.md).
const OFFSET_WARNING: f64 = 0.1;

/// How a search's warning of a static deflection near U_cr begins (the sampling study
/// counts them).
pub const DEFLECTION_WARNING: &str = "near U_cr the runs deflect statically";

/// The runs of `sims` nearest a search's `u`: those within `tolerance`, else the nearest
/// one (the first of equals).
fn near<'a>(
    sims: impl IntoIterator<Item = &'a Simulation>,
    u: f64,
    tolerance: f64,
) -> Vec<&'a Simulation> {
    let sims: Vec<&Simulation> = sims.into_iter().collect();
    let distance = |r: &Simulation| (r.wind_speed - u).abs();
    let within: Vec<&Simulation> = (sims.iter().copied())
        .filter(|r| distance(r) <= tolerance)
        .collect();
    if !within.is_empty() {
        return within;
    }
    let nearest = (sims.into_iter()).min_by(|p, q| distance(p).total_cmp(&distance(q)));
    nearest.into_iter().collect()
}

/// A warning when the runs near U_cr deflect a motion statically by more than
/// [`OFFSET_WARNING`] of its largest trained amplitude: a mean force of the model under
/// oscillation, which the frequency domain's derivatives (first harmonics) leave out, and
/// which shifts the motion off the states the model was trained on (records oscillate
/// about rest). `largest_trained`: each motion's largest trained amplitude (m, rad).
fn offset_warning(
    largest_trained: [f64; 2],
    sims: &[Simulation],
    u: f64,
    tolerance: f64,
) -> Option<String> {
    let runs = near(sims, u, tolerance);
    let largest = |k: usize| runs.iter().map(|r| r.offset[k].abs()).fold(0.0, f64::max);
    let parts: Vec<String> = (Motion::ALL.into_iter())
        .filter(|&m| largest(m as usize) > OFFSET_WARNING)
        .map(|m| {
            let (k, unit) = (m as usize, ["m", "rad"][m as usize]);
            let d = largest(k);
            let amplitude = largest_trained[k];
            format!(
                "{} by {:.3} {unit} ({:.0} % of the largest trained, {amplitude:.3} {unit})",
                m.name(),
                d * amplitude,
                100.0 * d
            )
        })
        .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "{DEFLECTION_WARNING}, {}: the model's mean force under oscillation, which the frequency domain's derivatives leave out, moves the motion off the states it was trained on (records oscillate about rest); where the two methods disagree, this is a cause",
            parts.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(wind_speed: f64, frequency: Option<f64>, steps: usize) -> Simulation {
        Simulation {
            wind_speed,
            growth_rate: 0.0,
            frequency,
            left_domain: false,
            steps,
            unconverged_steps: 0,
            offset: [0.0; 2],
        }
    }

    #[test]
    fn the_frequency_is_the_best_measured_run_at_u_cr() {
        // The bracket of seed 2027's case 1 (1 % noise): two runs 0.0203 m/s either side
        // of U_cr; the nearer by 4e-7 m/s is the shorter and 5 % off.
        let u = 66.093_017;
        let sims = [
            run(64.868, Some(0.16347), 900),
            run(66.072_69, Some(0.16093), 3000),
            run(66.113_34, Some(0.15283), 1200),
            run(66.221_90, None, 800),
        ];
        assert_eq!(flutter_frequency(&sims, u, 0.05), Some(0.16093));
        // Nothing within the tolerance: the nearest run with a frequency.
        assert_eq!(flutter_frequency(&sims, 66.2, 0.05), Some(0.15283));
        assert_eq!(flutter_frequency(&sims[3..], u, 0.05), None);
    }

    /// The warning reads the runs within the tolerance of U_cr (else the nearest), names
    /// each motion deflected by more than 10 % of its largest trained amplitude, in its
    /// unit, and nothing else.
    #[test]
    fn a_static_deflection_near_u_cr_is_said() {
        let at = |u: f64, offset: [f64; 2]| Simulation {
            offset,
            ..run(u, None, 1000)
        };
        let largest = [0.8, 0.05];
        let sims = [
            at(60.0, [0.5, 0.5]),
            at(66.0, [0.12, -0.02]),
            at(66.04, [-0.05, 0.0]),
        ];
        let w = offset_warning(largest, &sims, 66.02, 0.05).expect("a warning");
        assert!(
            w.contains("heave by 0.096 m (12 % of the largest trained, 0.800 m)"),
            "{w}"
        );
        assert!(!w.contains("pitch"), "{w}");
        assert_eq!(
            offset_warning(largest, &sims[1..], 66.03, 0.005),
            None,
            "nearest: 66.04"
        );
        assert_eq!(offset_warning(largest, &sims[2..], 66.02, 0.05), None);
    }
}
