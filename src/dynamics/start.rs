//! Where a time-domain flutter run starts, and at what amplitude it reads each motion's
//! forces: the initial pitch (and, in a mode's shape, the heave with it), each motion's
//! reading gain (by default the frequency domain's amplitudes), and the motions read at
//! their one trained amplitude throughout a run.

use super::time_domain::SimulationOptions;
use crate::aero::model::SectionModel;
use crate::aero::records::Motion;

/// The largest initial heave of a run in a mode's shape, relative to the largest trained
/// heave: the run starts inside the trained states.
const HEAVE_START_CAP: f64 = 0.9;

/// The initial pitch a run is asked to start at ([`SimulationOptions::initial_fraction`];
/// [`initial_state`] lowers it if the mode's heave would leave the trained heave).
pub fn asked_pitch(model: &SectionModel, opts: &SimulationOptions) -> f64 {
    let a_hi = model.pitch.amplitude[1];
    opts.initial_fraction
        .map_or(model.pitch.reference_amplitude, |f| f * a_hi)
}

/// Where a run starts, and at what amplitude it reads each motion's forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Heave, pitch displacement (m, rad).
    pub displacement: [f64; 2],
    /// Their velocities.
    pub velocity: [f64; 2],
    /// Per motion (heave, pitch), the factor its inputs are multiplied by before the
    /// model reads them, its forces divided by after: 1, unless a superposed model's motion
    /// starts outside its trained amplitudes (see [`reading_gain`]).
    pub gains: [f64; 2],
    /// Per motion, the amplitude a superposed model's motion trained on one amplitude is
    /// read at throughout the run: its gain then follows the motion, the trained
    /// amplitude over the motion's current one ([`tracked_amplitudes`]).
    pub track: [Option<f64>; 2],
}

impl Start {
    /// At `displacement` with `velocity`, every motion read as it is (gains 1).
    pub fn at(displacement: [f64; 2], velocity: [f64; 2]) -> Self {
        Self {
            displacement,
            velocity,
            gains: [1.0; 2],
            track: [None; 2],
        }
    }
}

/// Whether trained amplitudes `[lo, hi]` are one amplitude (to 5 %): the network saw one
/// motion ellipse per v_r and holds nothing on the motion's amplitude dependence.
pub fn one_amplitude([lo, hi]: [f64; 2]) -> bool {
    lo > 0.0 && hi <= 1.05 * lo
}

/// The motions of `model` trained on one amplitude ([`one_amplitude`]), heave first. On
/// such a model the frequency domain is the method to trust: its derivatives are read at
/// that amplitude, where the network was trained, while a time-domain run leaves it (a
/// coupled model) or is read there through a tracked gain that a second mode in the run
/// can upset. Measured (sampling study, 2 x 90 samplings x structures at 5 % noise): every
/// time-domain U_cr more than 1 % off was on such a sampling (seven of 180; up to
/// -5.8 %), no frequency-domain one was; on the paper's sampling the time domain was
/// 10.7 % off on one training seed of nine, the frequency domain within 0.96 % on all
/// (BENCHMARKS.md).
pub fn one_amplitude_motions(model: &SectionModel) -> Vec<Motion> {
    (Motion::ALL.into_iter())
        .filter(|&m| one_amplitude(model.domain(m).amplitude))
        .collect()
}

/// Per motion, the amplitude a flutter run of `model` reads it at throughout: a
/// superposed model's motion trained on one amplitude is read there whatever the run's
/// amplitude, its forces scaled linearly in it, as the frequency domain reads its
/// derivatives. Read as it is, such a run left the trained amplitude as soon as it grew
/// or decayed, and stopped 5 % above it: on the paper's sampling (one amplitude per
/// motion) the time domain's U_cr spread over -6.3..+0.8 % across training seeds where
/// the frequency domain's stayed within 1 % (BENCHMARKS.md). Coupled models, whose network
/// reads both motions at once, are read as they are.
pub fn tracked_amplitudes(model: &SectionModel) -> [Option<f64>; 2] {
    Motion::ALL.map(|m| {
        let d = model.domain(m);
        (model.reads_motions_apart() && one_amplitude(d.amplitude)).then_some(d.reference_amplitude)
    })
}

/// The gain a flutter run reads a motion at whose start amplitude is `amplitude` and
/// whose trained amplitudes are `[lo, hi]`: 1 inside them, else the nearest trained
/// amplitude over the start's, so that the model is read where it was trained, its forces
/// scaled linearly in amplitude. A linear section's forces are, and the records hold
/// nothing else on that motion's amplitude dependence: the frequency domain reads its
/// derivatives at the trained amplitudes too. (Read as it is, a model trained on one pitch
/// amplitude and started below it was extrapolated: the sampling study's time-domain U_cr
/// were 1-3.5 % off on such samplings, its frequencies 2-10 %, where the frequency domain
/// stayed within 0.3 %; BENCHMARKS.md.)
pub fn reading_gain(amplitude: f64, [lo, hi]: [f64; 2]) -> f64 {
    if amplitude > 0.0 && lo > 0.0 {
        amplitude.clamp(lo, hi) / amplitude
    } else {
        1.0
    }
}

/// Whether a run of `model` with `opts` reads each motion where the frequency domain
/// reads its derivatives, its reference amplitude: a superposed model run at
/// the default start (no [`SimulationOptions::initial_fraction`]), that of a flutter
/// answer not asked for an initial pitch, whose bands are the derivatives' at those
/// amplitudes.
/// Read as they were (the mode's heave |h / a| times the middle pitch, the pitch lowered
/// when that heave passed `HEAVE_START_CAP` of the largest trained, either pulled to the
/// nearest end of its range), the two methods answered at different amplitudes: on the
/// sampling study's seed-2027 case 19 (noise-free) the time-domain f_cr was 0.09-0.31 %
/// from the frequency domain's, which at the run's own amplitudes (pitch 0.021 rad
/// against the middle, 0.034) agreed with it to 0.015 %; read at the middle (the reference
/// amplitude then), 0.02 %.
pub fn reads_at_reference(model: &SectionModel, opts: &SimulationOptions) -> bool {
    model.reads_motions_apart() && opts.initial_fraction.is_none()
}

/// The start of a flutter run: the pitch ([`SimulationOptions::initial_fraction`]) and,
/// in a mode's shape, the heave with it; for a superposed model, each motion's gain. At
/// the reference ([`reads_at_reference`]) each motion is read at its reference amplitude
/// ([`crate::aero::model::MotionDomain::reference_amplitude`]); otherwise the pitch and
/// heave are scaled down together if that heave exceeds `HEAVE_START_CAP` of the largest
/// trained heave, and each motion is read at its [`reading_gain`]. (A coupled model's
/// network reads both motions at once, and the coupling would not survive scaling them
/// apart: it is read as it is, gains 1.)
pub fn initial_state(model: &SectionModel, opts: &SimulationOptions) -> Start {
    let h_max = model.heave.amplitude[1];
    let a0 = asked_pitch(model, opts);
    let reference = reads_at_reference(model, opts);
    let mut start = match opts.mode {
        None => Start::at([0.0, a0], [0.0; 2]),
        Some(m) => {
            let phi = m.heave_per_pitch;
            let a0 = match reference {
                // The heave is read at its reference amplitude whatever its amplitude.
                true => a0,
                false => a0.min(HEAVE_START_CAP * h_max / phi.norm().max(1e-300)),
            };
            // Re(phi a0 e^{i omega t}) and its derivative at t = 0.
            Start::at([phi.re * a0, a0], [-m.omega * phi.im * a0, 0.0])
        }
    };
    if model.reads_motions_apart() {
        let amplitudes = start_amplitudes(opts, start.displacement[1]);
        start.track = tracked_amplitudes(model);
        // A tracked motion is read at its amplitude from the first step on, as after
        // every step (`Integrator::step`), not at the nearest end of its trained range.
        start.gains = Motion::ALL.map(|m| {
            let (k, amplitude) = (m as usize, amplitudes[m as usize]);
            let d = model.domain(m);
            let at = start.track[k].or(reference.then_some(d.reference_amplitude));
            match at {
                Some(at) if amplitude > 0.0 => at / amplitude,
                _ => reading_gain(amplitude, d.amplitude),
            }
        });
    }
    start
}

/// The heave and pitch amplitudes of a run of `opts` starting at pitch `a`: in a mode's
/// shape the heave is the mode's |h / a| times it; from pitch alone there is none.
fn start_amplitudes(opts: &SimulationOptions, a: f64) -> [f64; 2] {
    [opts.mode.map_or(0.0, |m| m.heave_per_pitch.norm() * a), a]
}

/// What a run of `opts` starts from, for an answer's warnings: the initial pitch and
/// heave, whether in a mode's shape, whether (and from what) the pitch was lowered to
/// keep the mode's heave inside the trained heave, and where a motion is read when not
/// as it is (at the reference, [`reads_at_reference`]; starting outside its trained
/// amplitudes, [`reading_gain`]; a motion of one trained amplitude: there throughout,
/// [`tracked_amplitudes`]), or, when it cannot be (a coupled model), that it is
/// extrapolated. For an amplitude-dependent section the onset depends
/// on the start. For runs set up by [`super::search::start_in_flutter_mode`]: an empty
/// `opts.mode` is described as the frequency domain having found no flutter mode, the
/// only case in which that function leaves it empty.
pub fn describe_start(model: &SectionModel, opts: &SimulationOptions) -> String {
    let start = initial_state(model, opts);
    let [h, a] = start.displacement;
    let shape = if opts.mode.is_some() {
        "in the shape of the frequency-domain flutter mode"
    } else {
        "pitch alone (the frequency domain found no flutter mode)"
    };
    let asked = asked_pitch(model, opts);
    let lowered = if a < asked * (1.0 - 1e-9) {
        format!(
            " (lowered from {asked:.4} rad: the mode's heave there would leave the trained heave, {:.3} m)",
            model.heave.amplitude[1]
        )
    } else {
        String::new()
    };
    let mut read = String::new();
    let amplitudes = start_amplitudes(opts, a);
    for (k, m) in Motion::ALL.into_iter().enumerate() {
        let [lo, hi] = model.domain(m).amplitude;
        let amplitude = amplitudes[k];
        let outside = amplitude > 0.0 && (amplitude < lo * (1.0 - 1e-9) || amplitude > hi);
        let unit = if k == 0 { "m" } else { "rad" };
        if let Some(at) = start.track[k] {
            read.push_str(&format!(
                "; its {} records have one amplitude, {at:.4} {unit}: the run reads that motion there throughout, its forces scaled linearly in the motion's amplitude",
                m.name()
            ));
        } else if start.gains[k] != 1.0 && reads_at_reference(model, opts) {
            let at = amplitude * start.gains[k];
            read.push_str(&format!(
                "; its {} amplitude in the mode, {amplitude:.4} {unit}, is read at {at:.4} {unit}, its reference amplitude (the trained one nearest the middle of [{lo:.4}, {hi:.4}] {unit} among those recorded at the most reduced velocities), where the frequency domain reads its derivatives, its forces scaled linearly in amplitude",
                m.name()
            ));
        } else if start.gains[k] != 1.0 {
            let at = amplitude * start.gains[k];
            read.push_str(&format!(
                "; its {} amplitude {amplitude:.4} {unit} is outside the trained [{lo:.4}, {hi:.4}] {unit}: the run reads that motion at {at:.4} {unit}, the nearest trained, its forces scaled linearly in amplitude (the frequency domain reads its derivatives at the trained amplitudes too)",
                m.name()
            ));
        } else if outside {
            read.push_str(&format!(
                "; its {} amplitude {amplitude:.4} {unit} is outside the trained [{lo:.4}, {hi:.4}] {unit}, where the model is extrapolated: the frequency-domain answer, which reads each motion at its own trained amplitudes, is the one to trust",
                m.name()
            ));
        }
    }
    format!(
        "time domain from an initial pitch of {a:.4} rad{lowered} and heave of {h:.4} m, {shape}{read}: for an amplitude-dependent section the onset depends on it (initial_pitch)"
    )
}
