//! Multimode requests: which tables act where (the request's, stored models', the
//! sections'), resolved before the work, and the work itself on a worker.

use crate::aero::derivatives::{extract, flutter_grid};
use crate::aero::records::Section;
use crate::control::Control;
use crate::dynamics::bridge::{StripSpec, assemble};
use crate::dynamics::frequency::check_range;
use crate::dynamics::modal::ModalInput;
use crate::dynamics::multimode::check_diagram;
use crate::dynamics::scanlan::ScanlanTable;
use crate::http::dto::{Diagram, FlutterResponse, Method, SpanSectionDto};
use crate::http::error::Problem;
use crate::http::state::AppState;
use crate::store::{StoredModel, valid_id};
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

/// Where a strip's derivatives come from.
enum Source {
    /// A table of the request.
    Table(Box<ScanlanTable>),
    /// A stored model: its extracted derivatives (made on the worker).
    Model(Arc<StoredModel>),
}

/// One strip before its derivatives are known.
struct PendingStrip {
    span: Option<[f64; 2]>,
    source: Source,
    section: Section,
    table_path: String,
    span_path: String,
}

/// A multimode request, resolved and checked: everything but the heavy work.
pub struct BridgePlan {
    structure: ModalInput,
    strips: Vec<PendingStrip>,
    range: Option<[f64; 2]>,
    tolerance: f64,
    diagram: Option<Vec<f64>>,
    /// The request gave bands, which a bridge or a diagram does not read: the answer
    /// says so.
    bands_given: bool,
}

/// What acts where no `sections` are given: the request's table or the path's model.
pub enum Whole {
    /// A table with its section.
    Table(Box<ScanlanTable>, Section),
    /// A stored model.
    Model(Arc<StoredModel>),
}

/// Default refinement of U_cr (m/s): the reported speed is within 0.01 m/s.
const TOLERANCE: f64 = 0.005;

impl BridgePlan {
    /// Resolves the `sections` of `structure` (stored models by id) against the default
    /// aerodynamics `whole`; checks range, tolerance and diagram.
    pub fn new(
        st: &AppState,
        structure: ModalInput,
        sections: Option<Vec<SpanSectionDto>>,
        whole: Whole,
        range: Option<[f64; 2]>,
        tolerance: Option<f64>,
        diagram: Option<Vec<f64>>,
    ) -> Result<Self, Problem> {
        if let Some(r) = range {
            check_range(r)?;
        }
        let tolerance = match tolerance {
            Some(t) if !(t.is_finite() && t > 0.0) => {
                return Err(Problem::invalid(
                    "/tolerance",
                    "must be a finite number > 0 (m/s)",
                ));
            }
            t => t.unwrap_or(TOLERANCE),
        };
        // Checked here as well as in the domain: a bad request must get its 422 before a
        // job is accepted (202), not as the job's failure.
        if let Some(d) = &diagram {
            check_diagram(d)?;
        }
        let default_section = match &whole {
            Whole::Table(_, s) => s.clone(),
            Whole::Model(m) => m.model.section.clone(),
        };
        let mut bands_given = false;
        let strips = match sections {
            None => vec![PendingStrip {
                span: None,
                section: default_section,
                table_path: "derivatives".into(),
                span_path: "modal".into(),
                source: match whole {
                    Whole::Table(t, _) => Source::Table(t),
                    Whole::Model(m) => Source::Model(m),
                },
            }],
            Some(sections) => {
                if sections.is_empty() {
                    return Err(Problem::invalid("/modal/sections", "must not be empty"));
                }
                let mut out = Vec::with_capacity(sections.len());
                for (k, s) in sections.into_iter().enumerate() {
                    let at = format!("modal/sections/{k}");
                    let (source, section) = match (s.model, s.derivatives) {
                        (Some(id), None) => {
                            if s.section.is_some() {
                                return Err(Problem::invalid(
                                    format!("/{at}/section"),
                                    "a stored model brings its own section",
                                ));
                            }
                            if !valid_id(&id) {
                                return Err(Problem::invalid(
                                    format!("/{at}/model"),
                                    "is not a valid model id",
                                ));
                            }
                            let m = st.models.get(&id)?;
                            let section = m.model.section.clone();
                            (Source::Model(m), section)
                        }
                        (None, Some(t)) => {
                            bands_given |= t.bands.is_some();
                            (
                                Source::Table(Box::new(t.into())),
                                s.section.map_or(default_section.clone(), Section::from),
                            )
                        }
                        _ => {
                            return Err(Problem::invalid(
                                format!("/{at}/model"),
                                "give either a model or derivatives for each section",
                            ));
                        }
                    };
                    out.push(PendingStrip {
                        span: Some([s.from, s.to]),
                        source,
                        section,
                        table_path: format!("{at}/derivatives"),
                        span_path: at,
                    });
                }
                out
            }
        };
        Ok(Self {
            structure,
            strips,
            range,
            tolerance,
            diagram,
            bands_given,
        })
    }

    /// Records that the request's top-level table had bands (which this plan does not
    /// read).
    pub fn bands_given(&mut self) {
        self.bands_given = true;
    }

    /// Extracts the models' derivatives, assembles the bridge, finds U_cr and, when asked,
    /// the diagram.
    pub fn run(self, ctl: Control<'_>) -> Result<FlutterResponse, Problem> {
        let t = Instant::now();
        let mut warnings = Vec::new();
        if self.bands_given {
            warnings.push("the table's bands give no interval here: intervals come from a 2-DOF structure without a diagram".to_string());
        }
        let mut specs = Vec::with_capacity(self.strips.len());
        let mut extracted: HashMap<String, ScanlanTable> = HashMap::new();
        for s in self.strips {
            let table = match s.source {
                Source::Table(t) => *t,
                Source::Model(m) => match extracted.get(&m.id) {
                    // A model on several sections is extracted once.
                    Some(t) => ScanlanTable::clone(t),
                    None => {
                        let [lo, hi] = m.model.pitch.reduced_velocity;
                        let grid = flutter_grid(&m.model);
                        let ex = extract(&m.model, &grid, None, None, Control::none())?;
                        warnings.push(format!(
                            "the derivatives of model {:?} (H1..A4; the lateral terms are zero) are held at their end values outside v_r {lo:.2}..{hi:.2}",
                            m.id
                        ));
                        let t = ScanlanTable::from(&ex.table);
                        extracted.insert(m.id.clone(), t.clone());
                        t
                    }
                },
            };
            specs.push(StripSpec {
                span: s.span,
                table,
                section: s.section,
                table_path: s.table_path,
                span_path: s.span_path,
            });
        }
        let bridge = assemble(&self.structure, &specs)?;
        // One chord for the whole girder: the flutter point has one reduced velocity.
        let width = specs[0].section.width;
        let one_width = specs.iter().all(|s| s.section.width == width);
        warnings.extend(bridge.warnings.iter().cloned());
        let result = bridge
            .system
            .flutter(self.range, bridge.reach, self.tolerance, ctl)?;
        let diagram = match self.diagram {
            Some(speeds) => {
                let curves = bridge.system.diagram(&speeds, ctl)?;
                Some(Diagram::new(speeds, curves))
            }
            None => None,
        };
        warnings.extend(result.warnings);
        let mut answer = FlutterResponse {
            critical_wind_speed: result.critical_wind_speed,
            flutter_frequency: result.flutter_frequency,
            reduced_velocity: match (result.critical_wind_speed, result.flutter_frequency) {
                (Some(u), Some(f)) if one_width => Some(u / (f * width)),
                _ => None,
            },
            iterations: result.iterations.into_iter().map(Into::into).collect(),
            warnings,
            method: Method::FrequencyDomain,
            // Bands reach only the 2-DOF section's eight derivatives so far.
            critical_wind_speed_interval: None,
            flutter_frequency_interval: None,
            divergence_wind_speed: None,
            divergence_wind_speed_interval: None,
            critical_mode: result.critical_mode,
            diagram,
            seconds: t.elapsed().as_secs_f64(),
        };
        answer.set_divergence(bridge.system.divergence(), None);
        Ok(answer)
    }
}
