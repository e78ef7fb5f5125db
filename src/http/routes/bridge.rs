//! Multimode requests: which tables act where (the request's, stored models', the
//! sections'), resolved before the work, and the work itself on a worker.

use crate::aero::AeroError;
use crate::aero::derivatives::{Bands, check_limits, extract, flutter_grid};
use crate::aero::records::Section;
use crate::control::Control;
use crate::dynamics::bridge::{StripSpec, assemble};
use crate::dynamics::frequency::check_range;
use crate::dynamics::interval::{
    BandedBridge, LateralBand, StripBands, bridge_intervals, edge_warning,
};
use crate::dynamics::modal::ModalInput;
use crate::dynamics::multimode::{StaticSlopes, check_diagram};
use crate::dynamics::scanlan::{ScanlanTable, column};
use crate::http::dto::{Diagram, FlutterResponse, GivenLimits, Method, SpanSectionDto};
use crate::http::error::Problem;
use crate::http::state::AppState;
use crate::store::{StoredModel, valid_id};
use faer::Par;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

/// A request's table and the bands it came with.
pub struct GivenTable {
    /// The derivatives.
    pub table: ScanlanTable,
    /// Their bands (H1..A4), checked against the table.
    pub bands: Option<Bands>,
    /// Bands on its lateral derivatives, checked against the table.
    pub lateral: Vec<LateralBand>,
}

impl GivenTable {
    /// `table` with its bands' `limits`, checked against its derivatives (`path` names
    /// the bands in errors, e.g. `derivatives/bands`). A lateral band needs its
    /// derivative in the table: a missing one is zero, and nothing to bound.
    pub fn new(
        table: ScanlanTable,
        limits: Option<GivenLimits>,
        path: &str,
    ) -> Result<Self, AeroError> {
        let Some(limits) = limits else {
            return Ok(Self {
                table,
                bands: None,
                lateral: Vec::new(),
            });
        };
        let bands = Bands::given(&table.two_dof(), limits.two_dof, path)?;
        let mut lateral = Vec::with_capacity(limits.lateral.len());
        for (name, (lower, upper)) in limits.lateral {
            let k = column(name);
            let at = format!("{path}/{name}");
            let Some(value) = &table.columns[k] else {
                return Err(AeroError::invalid(
                    at,
                    format!("the table has no {name} to bound (give its values too)"),
                ));
            };
            check_limits(value, (&lower, &upper), &at)?;
            lateral.push(LateralBand {
                column: k,
                lower,
                upper,
            });
        }
        Ok(Self {
            table,
            bands: Some(bands),
            lateral,
        })
    }
}

/// Where a strip's derivatives come from.
enum Source {
    /// A table of the request.
    Table(Box<GivenTable>),
    /// A stored model: its extracted derivatives and bands (made on the worker).
    Model(Arc<StoredModel>),
}

/// One strip before its derivatives are known.
struct PendingStrip {
    span: Option<[f64; 2]>,
    source: Source,
    section: Section,
    table_path: String,
    span_path: String,
    static_slopes: Option<StaticSlopes>,
}

/// A multimode request, resolved and checked: everything but the heavy work.
pub struct BridgePlan {
    structure: ModalInput,
    strips: Vec<PendingStrip>,
    range: Option<[f64; 2]>,
    tolerance: f64,
    diagram: Option<Vec<f64>>,
}

/// What acts where no `sections` are given: the request's table or the path's model.
pub enum Whole {
    /// A table with its section.
    Table(Box<GivenTable>, Section),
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
        let strips = match sections {
            None => vec![PendingStrip {
                span: None,
                section: default_section,
                table_path: "derivatives".into(),
                span_path: "modal".into(),
                static_slopes: None,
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
                        (None, Some(mut t)) => {
                            let limits = t.bands.take().map(GivenLimits::from);
                            let path = format!("{at}/derivatives/bands");
                            let given = GivenTable::new(t.into(), limits, &path)?;
                            (
                                Source::Table(Box::new(given)),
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
                    let slopes = s
                        .static_slopes
                        .map(|d| d.slopes(&format!("{at}/static_slopes")));
                    out.push(PendingStrip {
                        span: Some([s.from, s.to]),
                        source,
                        section,
                        table_path: format!("{at}/derivatives"),
                        static_slopes: slopes.transpose()?,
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
        })
    }

    /// The request's top-level static slopes, for the whole girder's aerodynamics; with
    /// `modal.sections` each section gives its own, and a top-level one is refused.
    pub fn with_static_slopes(mut self, slopes: Option<StaticSlopes>) -> Result<Self, Problem> {
        let Some(slopes) = slopes else {
            return Ok(self);
        };
        match self.strips.as_mut_slice() {
            [whole] if whole.span.is_none() => {
                whole.static_slopes = Some(slopes);
                Ok(self)
            }
            _ => Err(Problem::invalid(
                "/static_slopes",
                "with modal.sections give each section's own (modal/sections/k/static_slopes)",
            )),
        }
    }

    /// Extracts the models' derivatives, assembles the bridge, finds U_cr and, when asked,
    /// the diagram, and the intervals from the strips' bands (the moves on `par`).
    pub fn run(self, par: Par, ctl: Control<'_>) -> Result<FlutterResponse, Problem> {
        let t = Instant::now();
        let mut warnings = Vec::new();
        let mut specs = Vec::with_capacity(self.strips.len());
        let mut bands = Vec::with_capacity(self.strips.len());
        // A model's strips share one source (its errors); each table is its own.
        let mut extracted: HashMap<String, (ScanlanTable, Option<Bands>, usize)> = HashMap::new();
        // The models read, in order, for the warnings on where the flutter point sits.
        let mut models: Vec<Arc<StoredModel>> = Vec::new();
        let mut sources = 0;
        for s in self.strips {
            let (table, b, source, lateral) = match s.source {
                Source::Table(t) => {
                    sources += 1;
                    (t.table, t.bands, sources - 1, t.lateral)
                }
                Source::Model(m) => match extracted.get(&m.id) {
                    // A model on several sections is extracted once; it has no
                    // lateral derivatives, nor bands on them.
                    Some((t, b, source)) => (t.clone(), b.clone(), *source, Vec::new()),
                    None => {
                        let [lo, hi] = m.model.pitch.reduced_velocity;
                        let grid = flutter_grid(&m.model);
                        let ex = extract(&m.model, &grid, None, None, Control::none())?;
                        let and_bands = if ex.bands.is_some() {
                            " and their bands"
                        } else {
                            ""
                        };
                        warnings.push(format!(
                            "the derivatives of model {:?} (H1..A4; the lateral terms are zero){and_bands} are held at their end values outside v_r {lo:.2}..{hi:.2}",
                            m.id
                        ));
                        sources += 1;
                        models.push(Arc::clone(&m));
                        let x = (ScanlanTable::from(&ex.table), ex.bands, sources - 1);
                        extracted.insert(m.id.clone(), x.clone());
                        (x.0, x.1, x.2, Vec::new())
                    }
                },
            };
            bands.push(b.map(|bands| StripBands {
                source,
                bands,
                lateral,
            }));
            specs.push(StripSpec {
                span: s.span,
                table,
                section: s.section,
                table_path: s.table_path,
                span_path: s.span_path,
                static_slopes: s.static_slopes,
            });
        }
        let bridge = assemble(&self.structure, &specs)?;
        // One chord for the whole girder: the flutter point has one reduced velocity.
        let width = specs[0].section.width;
        let one_width = specs.iter().all(|s| s.section.width == width);
        warnings.extend(bridge.warnings.iter().cloned());
        // Progress in shares of the work: the search, the diagram (about as long), the
        // intervals' moves (16 searches per banded source, on the job's threads, each
        // with its diagram when there is one).
        let banded = bands.iter().any(Option::is_some);
        let drawn = f64::from(u8::from(self.diagram.is_some()));
        let weights = [1.0, drawn, if banded { 8.0 * (1.0 + drawn) } else { 0.0 }];
        let total: f64 = weights.iter().sum();
        let part =
            |k: usize| ctl.mapped(weights[..k].iter().sum::<f64>() / total, weights[k] / total);
        let (first, second, rest) = (part(0), part(1), part(2));
        let result = bridge.system.flutter(
            self.range,
            bridge.reach,
            self.tolerance,
            ctl.with_progress(&first),
        )?;
        let curves = match &self.diagram {
            Some(speeds) => Some(bridge.system.diagram(speeds, ctl.with_progress(&second))?),
            None => None,
        };
        let divergence = bridge.system.divergence();
        let banded_bridge = BandedBridge {
            structure: &self.structure,
            specs: &specs,
            bands: &bands,
            range: self.range,
            tolerance: self.tolerance,
            diagram: self.diagram.as_deref(),
        };
        let mut interval_warnings = Vec::new();
        let mut iv = bridge_intervals(
            &banded_bridge,
            (&result, divergence.as_ref(), curves.as_deref()),
            par,
            ctl.with_progress(&rest),
            &mut interval_warnings,
        )?;
        let diagram = (self.diagram.zip(curves))
            .map(|(speeds, curves)| Diagram::new(speeds, curves, iv.diagram.take()));
        warnings.extend(result.warnings);
        warnings.extend(interval_warnings);
        if let (Some(_), Some(u), Some(f)) = (
            iv.flutter,
            result.critical_wind_speed,
            result.flutter_frequency,
        ) {
            for m in models.iter().filter(|m| m.model.calibration.is_some()) {
                let v_r = u / (f * m.model.section.width);
                warnings.extend(edge_warning(
                    v_r,
                    m.model.reduced_velocity_ranges(),
                    &format!("model {:?}'s", m.id),
                ));
            }
        }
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
            critical_wind_speed_interval: None,
            flutter_frequency_interval: None,
            divergence_wind_speed: None,
            divergence_wind_speed_interval: None,
            critical_mode: result.critical_mode,
            diagram,
            seconds: t.elapsed().as_secs_f64(),
        };
        answer.set_intervals(iv.flutter);
        answer.set_divergence(divergence, iv.divergence);
        Ok(answer)
    }
}
