//! A bridge in modal space: still-air modes with shapes along the girder, validated, and
//! the span integrals that turn section forces into generalised forces.

use super::structure::{Modal, ratio};
use crate::aero::AeroError;
use crate::aero::error::{finite_all, positive};

/// Most modes and nodes accepted: beyond every design model, and they bound a request's
/// work (the eigenproblem is 2 x modes square).
pub const MAX_MODES: usize = 200;
/// See [`MAX_MODES`].
pub const MAX_NODES: usize = 100_000;

/// One still-air mode as it arrives.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModeInput {
    /// Natural frequency (Hz).
    pub frequency: f64,
    /// Viscous damping ratio, in [0, 1).
    pub damping_ratio: f64,
    /// phi^T M phi of the shape as given.
    pub generalized_mass: f64,
    /// Lateral shape p (m) at the nodes, positive downwind; absent: zero.
    pub lateral: Option<Vec<f64>>,
    /// Vertical shape h (m) at the nodes, positive downward; absent: zero.
    pub vertical: Option<Vec<f64>>,
    /// Torsional shape a (rad) at the nodes, nose-up; absent: zero.
    pub torsion: Option<Vec<f64>>,
}

/// The modal structure as it arrives.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalInput {
    /// Positions along the girder axis (m), strictly increasing.
    pub nodes: Vec<f64>,
    /// The modes.
    pub modes: Vec<ModeInput>,
}

/// A validated mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// omega (rad/s).
    pub omega: f64,
    /// zeta.
    pub zeta: f64,
    /// Generalised mass.
    pub mass: f64,
    /// Shape components (p, h, a) at the nodes.
    pub shape: [Vec<f64>; 3],
}

/// A validated modal structure: strictly increasing nodes (at least two), modes with
/// finite shapes of the nodes' length, not all zero.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalStructure {
    /// Node positions (m).
    pub nodes: Vec<f64>,
    /// The modes.
    pub modes: Vec<Mode>,
}

impl ModalInput {
    /// Validates (`path` prefixes field names, e.g. `modal`).
    pub fn validate(&self, path: &str) -> Result<ModalStructure, AeroError> {
        let x = &self.nodes;
        let n = x.len();
        if !(2..=MAX_NODES).contains(&n) {
            return Err(AeroError::invalid(
                format!("{path}/nodes"),
                format!("has {n} nodes; between 2 and {MAX_NODES} are needed"),
            ));
        }
        finite_all(&format!("{path}/nodes"), x)?;
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1]) {
            return Err(AeroError::invalid(
                format!("{path}/nodes/{i}"),
                "must be strictly increasing",
            ));
        }
        if self.modes.is_empty() || self.modes.len() > MAX_MODES {
            return Err(AeroError::invalid(
                format!("{path}/modes"),
                format!(
                    "has {} modes; between 1 and {MAX_MODES} are needed",
                    self.modes.len()
                ),
            ));
        }
        let mut modes = Vec::with_capacity(self.modes.len());
        for (k, m) in self.modes.iter().enumerate() {
            let p = |f: &str| format!("{path}/modes/{k}/{f}");
            let f = positive(&p("frequency"), m.frequency)?;
            let zeta = ratio(&p("damping_ratio"), m.damping_ratio)?;
            let mass = positive(&p("generalized_mass"), m.generalized_mass)?;
            let mut shape: [Vec<f64>; 3] = Default::default();
            for (c, (name, given)) in [
                ("lateral", &m.lateral),
                ("vertical", &m.vertical),
                ("torsion", &m.torsion),
            ]
            .into_iter()
            .enumerate()
            {
                shape[c] = match given {
                    Some(v) if v.len() != n => {
                        return Err(AeroError::invalid(
                            p(name),
                            format!("has {} values but nodes has {n}", v.len()),
                        ));
                    }
                    Some(v) => {
                        finite_all(&p(name), v)?;
                        v.clone()
                    }
                    None => vec![0.0; n],
                };
            }
            if shape.iter().flatten().all(|v| *v == 0.0) {
                return Err(AeroError::invalid(
                    format!("{path}/modes/{k}"),
                    "its shape is zero everywhere: give lateral, vertical or torsion values",
                ));
            }
            modes.push(Mode {
                omega: 2.0 * std::f64::consts::PI * f,
                zeta,
                mass,
                shape,
            });
        }
        Ok(ModalStructure {
            nodes: x.clone(),
            modes,
        })
    }
}

impl From<&Modal> for ModalStructure {
    /// The 2-DOF section as two uniform modes over a unit span (heave with mass m, pitch
    /// with inertia I): the same equations per unit length.
    fn from(s: &Modal) -> Self {
        let one = vec![1.0, 1.0];
        let zero = vec![0.0, 0.0];
        Self {
            nodes: vec![0.0, 1.0],
            modes: vec![
                Mode {
                    omega: s.omega_h,
                    zeta: s.zeta_h,
                    mass: s.mass,
                    shape: [zero.clone(), one.clone(), zero.clone()],
                },
                Mode {
                    omega: s.omega_a,
                    zeta: s.zeta_a,
                    mass: s.inertia,
                    shape: [zero.clone(), zero, one],
                },
            ],
        }
    }
}

impl From<&ModalStructure> for ModalInput {
    /// The unchecked form of a checked structure (validating it again gives it back).
    fn from(s: &ModalStructure) -> Self {
        Self {
            nodes: s.nodes.clone(),
            modes: s
                .modes
                .iter()
                .map(|m| ModeInput {
                    frequency: m.omega / (2.0 * std::f64::consts::PI),
                    damping_ratio: m.zeta,
                    generalized_mass: m.mass,
                    lateral: Some(m.shape[0].clone()),
                    vertical: Some(m.shape[1].clone()),
                    torsion: Some(m.shape[2].clone()),
                })
                .collect(),
        }
    }
}

/// Span integrals of shape products over a part of the girder:
/// `of(a, b)[i * n + j]` = integral of phi_i,a phi_j,b dx (components a, b of p, h, a).
#[derive(Debug, Clone, PartialEq)]
pub struct SpanIntegrals {
    modes: usize,
    values: [[Vec<f64>; 3]; 3],
}

impl SpanIntegrals {
    /// Integrals over [from, to] by the trapezoid rule on the nodes (shapes linear between
    /// nodes; a boundary inside an element is interpolated).
    pub fn new(s: &ModalStructure, from: f64, to: f64) -> Self {
        let n = s.modes.len();
        let mut values: [[Vec<f64>; 3]; 3] = Default::default();
        for row in values.iter_mut() {
            for v in row.iter_mut() {
                *v = vec![0.0; n * n];
            }
        }
        let x = &s.nodes;
        let at = |k: usize, t: f64, i: usize, c: usize| {
            let (x0, x1) = (x[k], x[k + 1]);
            let w = (t - x0) / (x1 - x0);
            let sh = &s.modes[i].shape[c];
            sh[k] * (1.0 - w) + sh[k + 1] * w
        };
        for k in 0..x.len() - 1 {
            let (xa, xb) = (x[k].max(from), x[k + 1].min(to));
            if xb <= xa {
                continue;
            }
            let half = 0.5 * (xb - xa);
            for (a, row) in values.iter_mut().enumerate() {
                for (b, v) in row.iter_mut().enumerate() {
                    for i in 0..n {
                        let (ia, ib) = (at(k, xa, i, a), at(k, xb, i, a));
                        if ia == 0.0 && ib == 0.0 {
                            continue;
                        }
                        for j in 0..n {
                            v[i * n + j] += half * (ia * at(k, xa, j, b) + ib * at(k, xb, j, b));
                        }
                    }
                }
            }
        }
        Self { modes: n, values }
    }

    /// The n x n matrix of components (a, b), row-major.
    pub fn of(&self, a: usize, b: usize) -> &[f64] {
        &self.values[a][b]
    }

    /// Modes.
    pub fn modes(&self) -> usize {
        self.modes
    }
}
