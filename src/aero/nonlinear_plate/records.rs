//! Forced-oscillation records of the non-linear plate, in their periodic steady state.

use super::{Kinematics, NonlinearPlate};
use crate::aero::derivatives::scanlan_fit;
use crate::aero::error::{AeroError, positive_at_most, within};
use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::records::{Motion, RecordInput, Section};
use std::f64::consts::{FRAC_PI_2, PI};

/// Forced records of the non-linear plate, in their periodic steady state: one heave
/// record per (v_r, heave amplitude), one pitch record per (v_r, pitch amplitude), and
/// coupled records (both motions at once) per (v_r, pitch amplitude, heave ratio, phase).
/// The sampling options and their checks are the flat-plate generator's.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearPlateRecords {
    /// Section, wind speed, reduced velocities, amplitudes and sampling. Empty heave
    /// amplitudes: by the paper's rule, h = tan(a) U / (2 pi f) for each pitch amplitude.
    pub plate: FlatPlateRecords,
    /// a_s (rad); none: linear.
    pub saturation: Option<f64>,
    /// Phases (rad) by which heave leads pitch in the coupled records; none: no coupled
    /// records.
    pub coupled_phases: Vec<f64>,
    /// Heave amplitudes of the coupled records as fractions of the paper's rule for their
    /// pitch amplitude.
    pub coupled_heave_ratios: Vec<f64>,
}

/// Most coupled phases and heave ratios each.
pub const MAX_COUPLED_OPTIONS: usize = 8;

impl Default for NonlinearPlateRecords {
    /// Ten reduced velocities 2..15.5 (step 1.5), pitch amplitudes 0.5, 1.5, 3, 5, 7.5,
    /// 10.5 and 12 degrees with heave amplitudes by the paper's rule, 40 points per cycle,
    /// 2 cycles, a_s = 6 degrees; coupled records with heave at half the rule, leading
    /// pitch by 0, 90, 180 and 270 degrees (the interaction spans reinforcing and
    /// cancelling downwash).
    fn default() -> Self {
        Self {
            plate: FlatPlateRecords {
                reduced_velocities: (0..10).map(|i| 2.0 + 1.5 * i as f64).collect(),
                heave_amplitudes: Vec::new(),
                pitch_amplitudes: [0.5f64, 1.5, 3.0, 5.0, 7.5, 10.5, 12.0]
                    .map(f64::to_radians)
                    .to_vec(),
                points_per_cycle: 40,
                cycles: 2,
                ..FlatPlateRecords::default()
            },
            saturation: Some(6f64.to_radians()),
            coupled_phases: (0..4).map(|k| FRAC_PI_2 * k as f64).collect(),
            coupled_heave_ratios: vec![0.5],
        }
    }
}

impl NonlinearPlateRecords {
    /// Checks the options: the flat plate's, a_s in (0, pi/2], and heave amplitudes by
    /// the rule of at most B.
    pub fn validate(&self) -> Result<(), AeroError> {
        let mut p = self.plate.clone();
        if p.heave_amplitudes.is_empty() {
            let v_max = p.reduced_velocities.iter().copied().fold(0.0, f64::max);
            for (i, a) in p.pitch_amplitudes.iter().enumerate() {
                let h = a.tan() * v_max * p.width / (2.0 * PI);
                if h > p.width {
                    return Err(AeroError::invalid(
                        format!("pitch_amplitudes/{i}"),
                        format!(
                            "the paper's rule h = tan(a) v_r B / (2 pi) gives a heave amplitude of {h:.3} m > B at v_r {v_max}; give heave_amplitudes"
                        ),
                    ));
                }
            }
            // Counted like the pitch records, for the sample limit.
            p.heave_amplitudes = vec![p.width * 0.01; p.pitch_amplitudes.len()];
        }
        p.validate()?;
        if let Some(a_s) = self.saturation {
            positive_at_most("saturation_angle", a_s, FRAC_PI_2)?;
        }
        for (name, list, range) in [
            (
                "coupled_phases",
                &self.coupled_phases,
                [-2.0 * PI, 2.0 * PI],
            ),
            (
                "coupled_heave_ratios",
                &self.coupled_heave_ratios,
                [1e-3, 2.0],
            ),
        ] {
            if list.len() > MAX_COUPLED_OPTIONS {
                return Err(AeroError::invalid(
                    name,
                    format!("at most {MAX_COUPLED_OPTIONS} values"),
                ));
            }
            for (i, &v) in list.iter().enumerate() {
                within(&format!("{name}/{i}"), v, range)?;
            }
        }
        let plate = self.section();
        let per_amplitude =
            p.heave_amplitudes.len() + p.pitch_amplitudes.len() * (1 + self.coupled_count());
        let steps: f64 = (p.reduced_velocities.iter())
            .map(|v_r| {
                let f = p.wind_speed / (v_r * p.width);
                let dt = 1.0 / (f * p.points_per_cycle as f64);
                let (t0, sub) = warm_up(&plate, p.wind_speed, f, dt);
                t0 / dt * sub as f64 * per_amplitude as f64
            })
            .sum();
        if steps > MAX_WARM_UP_STEPS {
            return Err(AeroError::invalid(
                "wind_speed",
                format!(
                    "the records' warm-up to the periodic state would take {steps:.2e} lag steps, at most {MAX_WARM_UP_STEPS:.0e}: raise the wind speed or give fewer records"
                ),
            ));
        }
        Ok(())
    }

    /// Coupled records per (v_r, pitch amplitude).
    fn coupled_count(&self) -> usize {
        if self.coupled_phases.is_empty() {
            0
        } else {
            self.coupled_phases.len() * self.coupled_heave_ratios.len()
        }
    }

    /// The section model of the plate.
    pub fn section(&self) -> NonlinearPlate {
        NonlinearPlate {
            section: Section {
                description: Some("non-linear flat plate (Jones-Wagner, saturated)".into()),
                ..self.plate.section()
            },
            saturation: self.saturation,
        }
    }

    /// The records (heave, pitch, then coupled), start phases spread as the flat plate's,
    /// dimensional forces, exact velocity and acceleration. Each record starts after a warm-up from
    /// rest of whole cycles, at least three and ten time constants of the slower lag, so
    /// the lags are periodic to e^-10.
    pub fn generate(&self) -> Result<Vec<RecordInput>, AeroError> {
        self.validate()?;
        let plate = self.section();
        let p = &self.plate;
        let (b, u) = (p.width, p.wind_speed);
        let rule = |a: f64, f: f64| a.tan() * u / (2.0 * PI * f);
        // (f, heave amplitude, pitch amplitude, heave's lead) of every record.
        let mut motions = Vec::new();
        for motion in [Motion::Heave, Motion::Pitch] {
            for &v_r in &p.reduced_velocities {
                let f = u / (v_r * b);
                let amps: Vec<f64> = match motion {
                    Motion::Pitch => p.pitch_amplitudes.clone(),
                    Motion::Heave if p.heave_amplitudes.is_empty() => {
                        p.pitch_amplitudes.iter().map(|&a| rule(a, f)).collect()
                    }
                    Motion::Heave => p.heave_amplitudes.clone(),
                };
                for amp in amps {
                    motions.push(match motion {
                        Motion::Heave => (f, amp, 0.0, 0.0),
                        Motion::Pitch => (f, 0.0, amp, 0.0),
                    });
                }
            }
        }
        if self.coupled_count() > 0 {
            for &v_r in &p.reduced_velocities {
                let f = u / (v_r * b);
                for &a in &p.pitch_amplitudes {
                    for &ratio in &self.coupled_heave_ratios {
                        for &lead in &self.coupled_phases {
                            motions.push((f, ratio * rule(a, f), a, lead));
                        }
                    }
                }
            }
        }
        let golden = 0.618_033_988_749_894_9;
        let out = motions
            .into_iter()
            .enumerate()
            .map(|(k, (f, h, a, lead))| {
                let phase = 2.0 * PI * ((k as f64 * golden).fract()) / p.points_per_cycle as f64;
                forced(&plate, u, f, [h, a], lead, phase, p)
            })
            .collect();
        Ok(out)
    }

    /// The section's own four derivatives of motion `m` at `v_r` and amplitude `amp` (m,
    /// at most B, or rad, at most pi/2), in [`Derivatives::motion`]'s order: Scanlan's
    /// model fitted by least squares to its forced record in the periodic steady state
    /// (this spec's sampling), the describing-function derivatives of the saturated
    /// section. They are the oracle of a model's amplitude-dependent derivatives and bands.
    ///
    /// [`Derivatives::motion`]: crate::aero::theodorsen::Derivatives::motion
    pub fn derivatives(&self, m: Motion, v_r: f64, amp: f64) -> Result<[f64; 4], AeroError> {
        self.validate()?;
        positive_at_most("v_r", v_r, 1e3)?;
        let plate = self.section();
        let p = &self.plate;
        let (b, u) = (p.width, p.wind_speed);
        let amps = match m {
            Motion::Heave => [positive_at_most("amplitude", amp, b)?, 0.0],
            Motion::Pitch => [0.0, positive_at_most("amplitude", amp, FRAC_PI_2)?],
        };
        let r = forced(&plate, u, u / (v_r * b), amps, 0.0, 0.0, p);
        // `forced` writes a single-motion record with its exact velocity, acceleration
        // and both forces.
        fn given(f: &Option<Vec<f64>>) -> &[f64] {
            f.as_deref().expect("forced records carry it")
        }
        let (v, a) = (given(&r.velocity), given(&r.acceleration));
        let features: Vec<[f64; 3]> = (r.displacement.iter().zip(v).zip(a))
            .map(|((&x, &v), &a)| m.features(b, u, x, v, a))
            .collect();
        let coefficients = |f: &Option<Vec<f64>>, scale: f64| -> Vec<f64> {
            given(f).iter().map(|v| v / scale).collect()
        };
        let cl = coefficients(&r.lift, plate.section.lift_scale(u));
        let cm = coefficients(&r.moment, plate.section.moment_scale(u));
        Ok(scanlan_fit(&features, &cl, &cm, 2.0 * PI / v_r).0)
    }
}

/// Lag steps at most of all records' warm-ups together (a few seconds of work).
const MAX_WARM_UP_STEPS: f64 = 5e7;

/// The warm-up time (whole cycles, so that sample i is at phase w i dt + phase as the
/// flat plate's: at least three, and ten time constants of the slower lag) and the lag
/// sub-steps per sample (steps of at most 0.05 s and a tenth of the faster lag's time
/// constant).
fn warm_up(plate: &NonlinearPlate, u: f64, f: f64, dt: f64) -> (f64, usize) {
    let beta = plate.beta(u);
    let cycles = (3.0f64).max(10.0 / beta[0] * f).ceil();
    let sub = (dt / (0.05f64).min(0.1 / beta[1])).ceil().max(1.0) as usize;
    (cycles / f, sub)
}

/// One forced record in its periodic steady state: heave and pitch amplitudes `amp`
/// (a zero one is at rest: a single-motion record), heave leading pitch by `lead`.
fn forced(
    plate: &NonlinearPlate,
    u: f64,
    f: f64,
    amp: [f64; 2],
    lead: f64,
    phase: f64,
    p: &FlatPlateRecords,
) -> RecordInput {
    let w = 2.0 * PI * f;
    let sine = |a: f64, ph: f64, t: f64| {
        let (s, c) = (w * t + ph).sin_cos();
        [a * s, a * w * c, -a * w * w * s]
    };
    let at = |t: f64| Kinematics {
        heave: sine(amp[0], phase + lead, t),
        pitch: sine(amp[1], phase, t),
    };
    let dt = 1.0 / (f * p.points_per_cycle as f64);
    let (t0, sub) = warm_up(plate, u, f, dt);
    let h = dt / sub as f64;
    let mut x = plate.lags_after(u, at, t0, h);
    let n = p.points_per_cycle * p.cycles;
    let mut states: [[Vec<f64>; 3]; 2] = Default::default();
    let (mut lift, mut moment) = (vec![], vec![]);
    for i in 0..n {
        let t = t0 + i as f64 * dt;
        let k = at(t);
        let (l, m) = plate.forces(u, &k, x);
        for (state, d) in states.iter_mut().zip([k.heave, k.pitch]) {
            for (s, v) in state.iter_mut().zip(d) {
                s.push(v);
            }
        }
        lift.push(l);
        moment.push(m);
        for j in 0..sub {
            x = plate.advance_lags(u, at, t + j as f64 * h, x, h);
        }
    }
    let [[h, hv, ha], [a, av, aa]] = states;
    let base = RecordInput {
        wind_speed: u,
        dt,
        lift: Some(lift),
        moment: Some(moment),
        frequency: Some(f),
        ..Default::default()
    };
    let single = |motion: Motion, x, v, a| RecordInput {
        motion: motion.name().into(),
        displacement: x,
        velocity: Some(v),
        acceleration: Some(a),
        ..base.clone()
    };
    match amp {
        [_, 0.0] => single(Motion::Heave, h, hv, ha),
        [0.0, _] => single(Motion::Pitch, a, av, aa),
        _ => RecordInput {
            motion: "coupled".into(),
            heave: Some(h),
            heave_velocity: Some(hv),
            heave_acceleration: Some(ha),
            pitch: Some(a),
            pitch_velocity: Some(av),
            pitch_acceleration: Some(aa),
            ..base
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::derivatives::DerivativeTable;
    use crate::aero::theodorsen::Derivatives;

    /// Unsaturated, the section is Jones' two-lag approximation of Theodorsen's plate, and
    /// its derivatives are Theodorsen's within that approximation's accuracy (measured
    /// 1.7-2.3 % transfer-function error at v_r 4, 10, 15; bound 3 %). Saturated at
    /// 6 degrees, the stiffness term H3* at v_r 9 falls from 2 to 10 degrees of pitch to
    /// 0.64 of its value (bound 0.55-0.75).
    #[test]
    fn derivatives_are_theodorsens_when_linear_and_fall_when_saturated() {
        let linear = NonlinearPlateRecords {
            saturation: None,
            ..Default::default()
        };
        let mut table = DerivativeTable::default();
        for v_r in [4.0, 10.0, 15.0] {
            let mut d = Derivatives::default();
            for (m, amp) in [(Motion::Heave, 1.0), (Motion::Pitch, 2f64.to_radians())] {
                d.set_motion(m, linear.derivatives(m, v_r, amp).unwrap());
            }
            table.push(v_r, &d);
        }
        for (row, errors) in table.flat_plate_errors().iter().enumerate() {
            assert!(errors.iter().all(|&e| e < 0.03), "row {row}: {errors:?}");
        }
        let saturated = NonlinearPlateRecords::default();
        let h3 = |deg: f64| {
            saturated
                .derivatives(Motion::Pitch, 9.0, deg.to_radians())
                .unwrap()[1]
        };
        let ratio = h3(10.0) / h3(2.0);
        assert!((0.55..0.75).contains(&ratio), "{ratio}");
    }
}
