//! Generator of flat-plate forced-oscillation records (Theodorsen forces, steady state).
//! It makes the bundled default model and the tests' data.

use super::error::{AeroError, MAX_WIND_SPEED, positive_at_most};
use super::records::{Motion, RecordInput, Section};
use super::theodorsen::flat_plate_derivatives;
use std::f64::consts::PI;

/// What to generate: one heave record per (v_r, heave amplitude) and one pitch record
/// per (v_r, pitch amplitude), each starting at zero displacement.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatPlateRecords {
    /// B (m).
    pub width: f64,
    /// rho (kg/m^3).
    pub air_density: f64,
    /// U (m/s) of every record.
    pub wind_speed: f64,
    /// Reduced velocities v_r = U / (f B).
    pub reduced_velocities: Vec<f64>,
    /// Heave amplitudes (m).
    pub heave_amplitudes: Vec<f64>,
    /// Pitch amplitudes (rad).
    pub pitch_amplitudes: Vec<f64>,
    /// Samples per cycle.
    pub points_per_cycle: usize,
    /// Cycles per record.
    pub cycles: usize,
}

impl Default for FlatPlateRecords {
    /// The default training set of the bundled model: reduced velocities 1.5..17 in steps
    /// of 0.2 (79 values; the derivative range 2.5..15.5 and the flutter point, v_r ~ 13.4,
    /// lie inside), three heave amplitudes 0.01, 0.02, 0.03 B and three pitch amplitudes
    /// 1, 2, 3 degrees, 20 points per cycle, 2 cycles (steady-state harmonics repeat
    /// exactly: more cycles add rows, not information), start phases spread over the
    /// cycle (see [`FlatPlateRecords::generate`]). 9,480 rows per motion type.
    ///
    /// Chosen by measurement (`examples/dataset_study.rs`), default selection, scored by
    /// the transfer-function error against Theodorsen on v_r 2.5..15.5 in steps of 0.125
    /// (on and between training points; median / max), the frequency-domain U_cr from the
    /// extracted derivatives (oracle 79.078 m/s at 1% damping) and the worst held-out
    /// record NRMSE. Log-spaced 63 v_r x 4 amplitudes: 1.2% / 4.8%, 77.98 m/s, 6.8%;
    /// log 63 x 6: 0.8% / 4.3%, 78.34 m/s; log 1.5..5 + linear 5..17: 1.4% / 4.0%,
    /// 78.37 m/s; this set: 1.3% / 3.6%, 78.46 m/s. Flutter hinges on A2 (torsional
    /// damping) near v_r 13, where the velocity feature is small and Tikhonov shrinkage
    /// biases |A2| low (~10% at v_r 13.4): sets dense at high v_r do best. Before the start
    /// phases were spread, tiny-lambda models looked excellent in cross-validation and
    /// failed between the sampled phases.
    fn default() -> Self {
        Self {
            width: 31.0,
            air_density: 1.2,
            wind_speed: 40.0,
            reduced_velocities: (0..79).map(|i| 1.5 + 0.2 * i as f64).collect(),
            heave_amplitudes: vec![0.31, 0.62, 0.93],
            pitch_amplitudes: [1.0f64, 2.0, 3.0].map(f64::to_radians).to_vec(),
            points_per_cycle: 20,
            cycles: 2,
        }
    }
}

/// Longest record the generator writes, to bound a request's work.
pub const MAX_GENERATED_SAMPLES: usize = 1_000_000;

impl FlatPlateRecords {
    /// Held-out records for a model trained on the default set: reduced velocities and
    /// amplitudes between its training values, another wind speed (55 m/s) and sampling
    /// (40 points per cycle, 4 cycles).
    pub fn held_out() -> Self {
        Self {
            wind_speed: 55.0,
            reduced_velocities: vec![2.625, 4.375, 7.125, 10.875, 13.625, 15.375],
            heave_amplitudes: vec![31.0 * 0.0133, 31.0 * 0.0267],
            pitch_amplitudes: vec![1.33f64.to_radians(), 2.67f64.to_radians()],
            points_per_cycle: 40,
            cycles: 4,
            ..Self::default()
        }
    }

    /// The section of the records.
    pub fn section(&self) -> Section {
        Section {
            width: self.width,
            air_density: self.air_density,
            description: Some("flat plate (Theodorsen), generated".into()),
        }
    }

    /// Checks the options.
    pub fn validate(&self) -> Result<(), AeroError> {
        self.section().validate("")?;
        positive_at_most("wind_speed", self.wind_speed, MAX_WIND_SPEED)?;
        // Amplitudes up to one chord width and a quarter turn; v_r up to 1000.
        for (name, list, max) in [
            ("reduced_velocities", &self.reduced_velocities, 1e3),
            ("heave_amplitudes", &self.heave_amplitudes, self.width),
            (
                "pitch_amplitudes",
                &self.pitch_amplitudes,
                std::f64::consts::FRAC_PI_2,
            ),
        ] {
            for (i, &v) in list.iter().enumerate() {
                positive_at_most(&format!("{name}/{i}"), v, max)?;
            }
        }
        if self.reduced_velocities.is_empty() {
            return Err(AeroError::invalid(
                "reduced_velocities",
                "must not be empty",
            ));
        }
        if self.heave_amplitudes.is_empty() && self.pitch_amplitudes.is_empty() {
            return Err(AeroError::invalid(
                "heave_amplitudes",
                "give heave or pitch amplitudes",
            ));
        }
        if !(8..=10_000).contains(&self.points_per_cycle) {
            return Err(AeroError::invalid(
                "points_per_cycle",
                "must be an integer in 8..=10000",
            ));
        }
        if !(2..=10_000).contains(&self.cycles) {
            return Err(AeroError::invalid(
                "cycles",
                "must be an integer in 2..=10000",
            ));
        }
        let total = self.points_per_cycle
            * self.cycles
            * self.reduced_velocities.len()
            * (self.heave_amplitudes.len() + self.pitch_amplitudes.len());
        if total > MAX_GENERATED_SAMPLES {
            return Err(AeroError::invalid(
                "cycles",
                format!("would generate {total} samples; at most {MAX_GENERATED_SAMPLES}"),
            ));
        }
        Ok(())
    }

    /// The records, heave first, dimensional forces, exact velocity and acceleration.
    ///
    /// Record j starts at phase 2 pi frac(j / golden ratio) / N_tp: a sub-sample shift, so
    /// that together the records sample the whole cycle instead of the same N_tp phases
    /// (with a common start phase, a model sees only N_tp rays of each motion ellipse and
    /// is untested between them: measured, a prediction at 40 points per cycle from a
    /// model trained at 20 was 70% off with a common phase).
    pub fn generate(&self) -> Result<Vec<RecordInput>, AeroError> {
        self.validate()?;
        let section = self.section();
        let (b, u) = (self.width, self.wind_speed);
        let mut out = Vec::new();
        for (motion, amps) in [
            (Motion::Heave, &self.heave_amplitudes),
            (Motion::Pitch, &self.pitch_amplitudes),
        ] {
            for &v_r in &self.reduced_velocities {
                for &amp in amps.iter() {
                    let golden = 0.618_033_988_749_894_9;
                    let phase = 2.0 * PI * ((out.len() as f64 * golden).fract())
                        / self.points_per_cycle as f64;
                    let mut rec = Harmonic {
                        motion,
                        width: b,
                        wind_speed: u,
                        reduced_velocity: v_r,
                        amplitude: amp,
                        points_per_cycle: self.points_per_cycle,
                        cycles: self.cycles,
                        phase,
                    }
                    .record();
                    let scale =
                        |c: Option<Vec<f64>>, k: f64| c.map(|c| c.iter().map(|v| v * k).collect());
                    rec.lift = scale(rec.cl.take(), section.lift_scale(u));
                    rec.moment = scale(rec.cm.take(), section.moment_scale(u));
                    out.push(rec);
                }
            }
        }
        Ok(out)
    }
}

/// One steady-state harmonic record of the flat plate: the motion
/// x(t) = amplitude sin(omega t + phase) with exact velocity and acceleration, and
/// Theodorsen's C_L, C_M; the frequency given. The generator above and the sampling study
/// (`super::study`) both write their records with it.
pub struct Harmonic {
    /// Heave or pitch.
    pub motion: Motion,
    /// B (m).
    pub width: f64,
    /// U (m/s).
    pub wind_speed: f64,
    /// v_r = U / (f B).
    pub reduced_velocity: f64,
    /// Amplitude (m or rad).
    pub amplitude: f64,
    /// Samples per cycle.
    pub points_per_cycle: usize,
    /// Cycles.
    pub cycles: usize,
    /// Start phase (rad).
    pub phase: f64,
}

impl Harmonic {
    /// The record, forces as coefficients (`cl`, `cm`).
    pub fn record(&self) -> RecordInput {
        let (b, u, amp) = (self.width, self.wind_speed, self.amplitude);
        let f = u / (self.reduced_velocity * b);
        let w = 2.0 * PI * f;
        let kk = w * b / u;
        let d = flat_plate_derivatives(self.reduced_velocity);
        let dt = 1.0 / (f * self.points_per_cycle as f64);
        let n = self.points_per_cycle * self.cycles;
        let (mut x, mut xd, mut xdd, mut cl, mut cm) = (vec![], vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let t = i as f64 * dt;
            let (s, c) = (w * t + self.phase).sin_cos();
            let (p, v) = (amp * s, amp * w * c);
            let (l, m) = match self.motion {
                Motion::Heave => d.coefficients(kk, p / b, v / u, 0.0, 0.0),
                Motion::Pitch => d.coefficients(kk, 0.0, 0.0, p, v * b / u),
            };
            x.push(p);
            xd.push(v);
            xdd.push(-w * w * p);
            cl.push(l);
            cm.push(m);
        }
        RecordInput {
            motion: self.motion.name().into(),
            wind_speed: u,
            dt,
            displacement: x,
            velocity: Some(xd),
            acceleration: Some(xdd),
            cl: Some(cl),
            cm: Some(cm),
            frequency: Some(f),
            ..Default::default()
        }
    }
}
