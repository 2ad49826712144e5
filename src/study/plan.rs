//! The planner: expands a study's axes into cases (full factorial over the axes), applies the
//! settings, checks every case and gives each a stable id.

use super::error::{Span, SpecIssue};
use super::spec::{Axis, FactorLevels, OatLevels, SensitivitySpec, Setting, StudySpec};
use crate::analysis::model2d::MAX_EQUATIONS;
use crate::analysis::model3d::{self, Size};
use crate::model::analyses::ReceptanceMethod;
use crate::model::schema::{self, Value};
use crate::model::vehicle::{IrregularityKind, MeasuredProfile};
use crate::model::{CaseConfig, ModelKind};
use crate::sensitivity::design::{self, Design, Method};
use sha2::{Digest, Sha256};
use std::collections::HashMap;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Position in the expanded study, from 0.
    pub index: usize,
    /// Hash of the canonical, SI-normalised parameters, analyses and engine version.
    pub id: String,
    pub config: CaseConfig,
    /// The settings that vary across the study, in axis order.
    pub varied: Vec<(&'static str, Value)>,
    /// Estimated peak memory of the case [bytes] (3D cases, from the mesh before anything is
    /// assembled; 0 for the 2D model's, which need a few MB): the runner runs cases that could
    /// not all fit side by side one at a time.
    pub memory_bytes: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub name: String,
    pub cases: Vec<Case>,
    /// Paths that vary across the study, in axis order.
    pub varied_paths: Vec<&'static str>,
    /// Things worth saying that do not stop the study (e.g. a varied parameter no analysis uses).
    pub warnings: Vec<String>,
    /// A sensitivity study's design.
    pub design: Option<PlannedDesign>,
    /// Tolerances for `study compare` of its runs.
    pub compare: Option<super::spec::CompareSpec>,
    /// Formats a run exports every case's model in (`export:`), into `<out>/export/<case id>/`.
    pub export: Option<Vec<&'static str>>,
    /// A calibration (then `cases` holds its first start only).
    pub calibration: Option<super::calibrate::PlannedCalibration>,
}

/// A sensitivity study's design and the case each point runs as.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedDesign {
    pub design: Design,
    /// Case index of each design point (points that coincide share one case).
    pub cases: Vec<usize>,
    /// Summaries to analyse (default: every numeric summary).
    pub outputs: Option<Vec<String>>,
    pub seed: u64,
}

/// The design of a `sensitivity:` block around the base configuration, and each point's
/// settings; a level outside a parameter's range is a located problem.
fn expand_design(sens: &SensitivitySpec, base: &CaseConfig) -> (Design, Vec<Vec<Setting>>, Vec<SpecIssue>) {
    let mut issues = Vec::new();
    let defs: Vec<&'static schema::ParamDef> =
        sens.factors.iter().map(|f| schema::find(f.path).expect("factors are registry paths")).collect();
    let design = match sens.method {
        Method::Oat => {
            let centre: Vec<Value> = defs.iter().map(|d| (d.get)(base)).collect();
            let mut factors = Vec::new();
            for (f, x0) in sens.factors.iter().zip(&centre) {
                let FactorLevels::Oat(levels) = &f.levels else { unreachable!("one-at-a-time factors have levels") };
                let levels = match (levels, x0) {
                    (OatLevels::Given(v), _) => v.clone(),
                    (OatLevels::Relative(_), Value::Real(x)) if *x == 0.0 => {
                        issues.push(SpecIssue {
                            span: f.span,
                            path: format!("sensitivity.factors.{}", f.path),
                            message:
                                "its base value is 0: a relative step moves nothing; give an absolute step or levels"
                                    .into(),
                        });
                        Vec::new()
                    }
                    (OatLevels::Relative(r), Value::Real(x)) => {
                        vec![Value::Real(x * (1.0 - r)), Value::Real(x * (1.0 + r))]
                    }
                    (OatLevels::Absolute(h), Value::Real(x)) => vec![Value::Real(x - h), Value::Real(x + h)],
                    (OatLevels::Absolute(h), Value::Int(i)) => {
                        let h = h.round() as i64;
                        vec![Value::Int(i - h), Value::Int(i + h)]
                    }
                    _ => unreachable!("steps are checked against the parameter's kind when read"),
                };
                factors.push(design::OatFactor { name: f.path.to_string(), levels });
            }
            design::one_at_a_time(&factors, &centre)
        }
        Method::Morris | Method::Sobol => {
            let factors: Vec<design::Factor> = sens
                .factors
                .iter()
                .map(|f| {
                    let FactorLevels::Range(mapping) = &f.levels else { unreachable!("ranges for Morris and Sobol'") };
                    design::Factor { name: f.path.to_string(), mapping: mapping.clone() }
                })
                .collect();
            if sens.method == Method::Morris {
                design::morris(&factors, sens.trajectories, sens.levels, sens.seed)
            } else {
                design::sobol(&factors, sens.samples, sens.seed)
            }
        }
    };
    let mut reported = vec![false; defs.len()];
    let settings = design
        .points
        .iter()
        .map(|p| {
            defs.iter()
                .zip(&sens.factors)
                .zip(&p.values)
                .enumerate()
                .map(|(i, ((def, f), value))| {
                    if let Err(message) = schema::check(def, value)
                        && !reported[i]
                    {
                        reported[i] = true;
                        let path = format!("sensitivity.factors.{}", f.path);
                        issues.push(SpecIssue {
                            span: f.span,
                            path,
                            message: format!("a level of the design: {message}"),
                        });
                    }
                    Setting { path: def.path, value: value.clone(), span: f.span }
                })
                .collect()
        })
        .collect();
    (design, settings, issues)
}

/// Canonical text of a case: every parameter (SI, shortest round-trip form) and the analyses.
pub fn canonical(config: &CaseConfig) -> String {
    let mut s = format!("engine={}\n", crate::study::ENGINE_VERSION);
    s += &format!("analyses.track_stiffness={}\n", config.analyses.track_stiffness.is_some());
    s += &format!("analyses.receptance={}\n", config.analyses.receptance.is_some());
    s += &format!("analyses.modes={}\n", config.analyses.modes);
    s += &format!("analyses.contact={}\n", config.analyses.contact.is_some());
    for def in schema::case_params(config) {
        s += &format!("{}={}\n", def.path, canonical_value(&(def.get)(config)));
    }
    if let Some(p) = &config.irregularity.profile {
        s += &format!("irregularity.profile_sha256={}\n", p.sha256);
    }
    s
}

/// The parameter groups a track model and its modal basis are made of.
const MODEL_GROUPS: &[&str] = &["geometry.", "rail.", "pads.", "slab.", "foundation.", "mesh.", "solid.", "modes."];

/// Canonical text of what a case's track model and modal settings are made of: the model kind
/// and the parameters of [`MODEL_GROUPS`] (cases that differ only in the vehicle, the
/// irregularity or the analyses' settings share one model and one modal basis). A 3D track
/// without a solid section leaves out the solid's own parameters ([`schema::SOLID_ONLY`]): it
/// is the same model whatever its mesh densities or concrete, so such cases share it too.
pub fn model_canonical(config: &CaseConfig) -> String {
    let mut s = format!("engine={}\nmodel={}\n", crate::study::ENGINE_VERSION, config.model.name());
    let no_solid = config.model == ModelKind::Track3d && config.track3d().solid.bays == 0;
    let read = |path: &str| !(no_solid && schema::SOLID_ONLY.contains(&path));
    for def in schema::case_params(config)
        .filter(|d| d.path != "model" && MODEL_GROUPS.iter().any(|g| d.path.starts_with(g)) && read(d.path))
    {
        s += &format!("{}={}\n", def.path, canonical_value(&(def.get)(config)));
    }
    s
}

fn canonical_value(v: &Value) -> String {
    match v {
        Value::Real(x) => format!("{x:?}"),
        other => other.to_string(),
    }
}

/// The parameters that differ between two canonical texts, as (path, value in `a`, value in
/// `b`), in the order of `b` (a path only one has shows as `-` in the other). The engine
/// version counts as a parameter (`engine`).
pub fn canonical_differences(a: &str, b: &str) -> Vec<(String, String, String)> {
    let pairs = |t: &str| -> Vec<(String, String)> {
        t.lines().filter_map(|l| l.split_once('=')).map(|(k, v)| (k.to_string(), v.to_string())).collect()
    };
    let (a, b) = (pairs(a), pairs(b));
    let in_a: std::collections::HashMap<&str, &str> = a.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    let in_b: std::collections::HashSet<&str> = b.iter().map(|(k, _)| k.as_str()).collect();
    let mut out: Vec<(String, String, String)> = b
        .iter()
        .filter(|(k, vb)| in_a.get(k.as_str()) != Some(&vb.as_str()))
        .map(|(k, vb)| (k.clone(), in_a.get(k.as_str()).unwrap_or(&"-").to_string(), vb.clone()))
        .collect();
    out.extend(a.iter().filter(|(k, _)| !in_b.contains(k.as_str())).map(|(k, va)| (k.clone(), va.clone(), "-".into())));
    out
}

/// Reads the file a `Kind::File` parameter names (as written in the study); the study layer
/// touches no files itself.
pub type FileReader<'a> = dyn Fn(&str) -> Result<Arc<MeasuredProfile>, String> + 'a;

/// A case of `config` outside a planned study (a point of a calibration or an optimisation):
/// its id and, for a 3D case, its memory estimate, as the planner gives them; it varies
/// nothing.
pub fn case_at(index: usize, config: CaseConfig) -> Case {
    let memory_bytes = if config.model == ModelKind::Track3d {
        memory_estimate(&config, &model3d::size(&config.track3d()))
    } else {
        0.0
    };
    Case { index, id: case_id(&config), config, varied: Vec::new(), memory_bytes }
}

/// The case id: the first 8 bytes of the SHA-256 of [`canonical`], in hex.
pub fn case_id(config: &CaseConfig) -> String {
    let digest = Sha256::digest(canonical(config).as_bytes());
    digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

fn apply(config: &mut CaseConfig, settings: &[&Setting]) {
    for s in settings {
        let def = schema::find(s.path).expect("settings hold registry paths");
        (def.set)(config, s.value.clone());
    }
}

/// The settings that make a 3D model large, the finest first: a size problem is reported at the
/// first of them the study sets.
const SIZE_PATHS: &[&str] = &[
    "mesh.vertical",
    "mesh.longitudinal",
    "mesh.lateral",
    "mesh.rail_seat",
    "mesh.preset",
    "solid.length",
    "mesh.elements_per_bay",
    "geometry.bays",
];

/// The estimated peak memory of a 3D case [bytes]: its model, the modal basis if it needs one,
/// and a direct receptance's complex factors, one per worker thread.
fn memory_estimate(config: &CaseConfig, size: &Size) -> f64 {
    let modal = config.needs_modal_basis().then_some(config.modes.f_max);
    let direct = config.analyses.receptance.as_ref().is_some_and(|r| r.method == ReceptanceMethod::Direct);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    size.memory_estimate(modal, direct.then_some(threads))
}

/// Why a 3D case is too large to run, from its mesh before anything is assembled: over the
/// equation limit, or an estimated peak memory over `memory_bytes` (the machine's or the job's).
fn too_large(config: &CaseConfig, size: &Size, memory_bytes: Option<u64>) -> Option<(&'static str, String)> {
    if size.equations > MAX_EQUATIONS {
        return Some((
            "mesh.preset",
            format!("the 3D model would have {} equations, more than the limit of {MAX_EQUATIONS}", size.equations),
        ));
    }
    let modal = config.needs_modal_basis().then_some(config.modes.f_max);
    // A direct receptance factors one frequency per worker thread, at most one per core.
    let direct = config.analyses.receptance.as_ref().is_some_and(|r| r.method == ReceptanceMethod::Direct);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let estimate = memory_estimate(config, size);
    let what = match (modal.is_some(), direct) {
        (true, true) => format!(" with its modal basis or a direct receptance on {threads} threads"),
        (true, false) => " with its modal basis".to_string(),
        (false, true) => format!(" with a direct receptance on {threads} threads"),
        (false, false) => String::new(),
    };
    let limit = memory_bytes? as f64;
    (estimate > limit).then(|| {
        (
            "mesh.preset",
            format!(
                "the 3D model would have {} equations ({} solid nodes per bay) and need about {:.1} GiB{}, more than the {:.1} GiB this machine or job allows: choose a coarser mesh or a shorter solid section",
                size.equations,
                size.solid_nodes_per_bay,
                estimate / GIB,
                what,
                limit / GIB
            ),
        )
    })
}

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// The number of points of a sensitivity design, from its block alone: one at a time
/// 1 + the levels of every factor; Morris r (k + 1); Sobol' N (k + 2).
fn design_size(sens: &SensitivitySpec) -> u128 {
    let k = sens.factors.len() as u128;
    match sens.method {
        Method::Oat => {
            1 + sens
                .factors
                .iter()
                .map(|f| match &f.levels {
                    FactorLevels::Oat(OatLevels::Given(v)) => v.len() as u128,
                    _ => 2,
                })
                .sum::<u128>()
        }
        Method::Morris => sens.trajectories as u128 * (k + 1),
        Method::Sobol => sens.samples as u128 * (k + 2),
    }
}

/// The number of cases the study expands to, counted before anything is built, and a problem
/// if it is over the study's limit ([`super::spec::DEFAULT_MAX_CASES`] or `max_cases:`).
/// Points of a design that coincide count once each here: the count is an upper bound.
fn check_case_count(spec: &StudySpec) -> Result<usize, SpecIssue> {
    let (limit, limit_given) = match spec.max_cases {
        Some((n, _)) => (n, true),
        None => (super::spec::DEFAULT_MAX_CASES, false),
    };
    let describe = |a: &Axis| {
        let first = a.alternatives.iter().flatten().next();
        (first.map_or("cases".to_string(), |s| s.path.to_string()), first.map_or(spec.span, |s| s.span))
    };
    let (count, parts, span, path): (u128, Vec<String>, Span, String) = match &spec.sensitivity {
        Some(sens) => {
            let points = design_size(sens);
            let extra: u128 = spec.axes.iter().map(|a| a.alternatives.len() as u128).sum();
            let mut parts = vec![format!("{points} design points ({})", sens.method.name())];
            if extra > 0 {
                parts.push(format!("{extra} more under `cases:`"));
            }
            let path = match sens.method {
                Method::Oat => "sensitivity.factors",
                Method::Morris => "sensitivity.trajectories",
                Method::Sobol => "sensitivity.samples",
            };
            (points + extra, parts, sens.span, path.to_string())
        }
        None => {
            let mut count: u128 = 1;
            for a in &spec.axes {
                count = count.saturating_mul(a.alternatives.len() as u128);
            }
            let parts =
                spec.axes.iter().map(|a| format!("{} ({} values)", describe(a).0, a.alternatives.len())).collect();
            // The first of the largest axes.
            let largest = spec.axes.iter().rev().max_by_key(|a| a.alternatives.len());
            let (path, span) = largest.map_or(("grid".to_string(), spec.span), describe);
            (count, parts, span, path)
        }
    };
    if count <= limit as u128 {
        return Ok(count as usize);
    }
    let product = if spec.sensitivity.is_some() { parts.join(" + ") } else { parts.join(" x ") };
    let raise = if limit_given {
        format!("the limit `max_cases: {limit}` set in the file")
    } else {
        format!("the limit of {limit} cases")
    };
    Err(SpecIssue {
        span,
        path,
        message: format!(
            "the study expands to {count} cases ({product}), more than {raise}; check the sizes (`num:`, `samples:`, `trajectories:`), or raise the limit with `max_cases: N` at the top of the study file (allowed 1 to {})",
            super::spec::MAX_MAX_CASES
        ),
    })
}

/// Warnings about a design that do not stop it: a Sobol' sample count that is not a power of
/// two (the sequence is balanced over 2^m points only), Morris levels of an integer or listed
/// factor that round to fewer values than the grid has (their steps move nothing).
fn design_warnings(sens: &SensitivitySpec) -> Vec<String> {
    let mut out = Vec::new();
    if sens.method == Method::Sobol && !sens.samples.is_power_of_two() {
        let (lo, hi) = (sens.samples.next_power_of_two() / 2, sens.samples.next_power_of_two());
        out.push(format!(
            "sensitivity.samples: {} is not a power of two; the Sobol' sequence's points are balanced over 2^m of them only (the net property, Sobol' 1967), so the indices converge more slowly: use {lo} or {hi}",
            sens.samples
        ));
    }
    if sens.method == Method::Morris {
        for f in &sens.factors {
            let FactorLevels::Range(m) = &f.levels else { continue };
            if matches!(m, design::Mapping::Integer { .. } | design::Mapping::Values(_)) {
                let values = m.grid_values(sens.levels);
                if values.len() < sens.levels {
                    let shown: Vec<String> =
                        (0..sens.levels).map(|i| m.value(i as f64 / (sens.levels as f64 - 1.0)).to_string()).collect();
                    out.push(format!(
                        "sensitivity.factors.{}: Morris's {} levels round to {} distinct values ({}); steps between equal values move nothing and are left out of its effects (the notes in sensitivity.parquet count them): use `levels: {}` or fewer, or a wider range",
                        f.path,
                        sens.levels,
                        values.len(),
                        shown.join(", "),
                        values.len() - values.len() % 2
                    ));
                }
            }
        }
    }
    out
}

/// Expands and checks the study; measured profiles are read by `files`. `Err` holds every
/// problem found.
pub fn plan(
    spec: &StudySpec,
    files: &FileReader,
    measured: &super::calibrate::MeasuredReader,
    memory_bytes: Option<u64>,
) -> Result<Plan, Vec<SpecIssue>> {
    check_case_count(spec).map_err(|issue| vec![issue])?;
    let mut issues = Vec::new();
    let mut sizes: HashMap<String, Size> = HashMap::new();
    let mut base = base_config(spec);
    // A calibration's one planned case is its first start.
    for f in spec.calibrate.iter().flat_map(|c| &c.parameters) {
        if let (Some(x), Some(def)) = (f.initial, schema::find(f.path)) {
            (def.set)(&mut base, Value::Real(x));
        }
    }
    // A sensitivity design is one axis of design points, followed by the extra `cases:`.
    let (axes, design, points) = match &spec.sensitivity {
        None => (spec.axes.clone(), None, 0),
        Some(sens) => {
            let (design, mut alternatives, design_issues) = expand_design(sens, &base);
            issues.extend(design_issues);
            let points = alternatives.len();
            alternatives.extend(spec.axes.iter().flat_map(|a| a.alternatives.iter().cloned()));
            (vec![Axis { alternatives }], Some((design, sens)), points)
        }
    };
    let mut point_case: Vec<usize> = Vec::with_capacity(points);
    // Case index by id: designs have up to 10^5 points.
    let mut by_id: HashMap<String, usize> = HashMap::new();
    let varied_paths = varied_paths(&axes);
    let total: usize = axes.iter().map(|a| a.alternatives.len()).product();
    let mut cases: Vec<Case> = Vec::with_capacity(total);
    let mut repeated: Vec<(SpecIssue, Vec<usize>)> = Vec::new();
    for index in 0..total {
        let settings = settings_of(&axes, index);
        let mut config = base.clone();
        apply(&mut config, &settings);
        let given = |path: &str| settings.iter().any(|s| s.path == path) || spec.base.iter().any(|s| s.path == path);
        schema::centre_on_track(&mut config, &given);
        schema::panel_follows_solid(&mut config, &given);
        let (per_case, case_memory) = case_issues(spec, &settings, &mut config, files, &mut sizes, memory_bytes);
        // The same problem in many cases is one problem: merged, listing its cases.
        for issue in per_case {
            match repeated.iter_mut().find(|(i, _): &&mut (SpecIssue, Vec<usize>)| *i == issue) {
                Some((_, cases)) => cases.push(index),
                None => repeated.push((issue, vec![index])),
            }
        }
        let varied = varied_values(&varied_paths, &config);
        let id = case_id(&config);
        // Design points that coincide (a Morris trajectory crossing another, a given level equal
        // to the base) are one case; elsewhere two equal cases are a mistake.
        let same = by_id.get(&id).copied();
        if design.is_some()
            && let Some(other) = same
        {
            if index < points {
                point_case.push(other);
            }
            continue;
        }
        if index < points {
            point_case.push(cases.len());
        }
        // A case with problems of its own may match another only through what was refused
        // (a 3D parameter in a 2D case): its problems are reported, not a duplicate.
        let troubled = repeated.iter().any(|(_, which)| which.contains(&index));
        if let Some(other) = same
            && !troubled
        {
            let span = settings.last().map_or(spec.span, |s| s.span);
            issues.push(SpecIssue {
                span,
                path: format!("case {index}"),
                message: format!("duplicate of case {other}: both expand to the same parameters"),
            });
        }
        by_id.entry(id.clone()).or_insert(cases.len());
        cases.push(Case { index: cases.len(), id, config, varied, memory_bytes: case_memory });
    }
    // A 3D parameter in `base` is for the study's 3D cases; with none, it is a mistake.
    if !cases.iter().any(|c| c.config.model == ModelKind::Track3d) {
        for s in spec.base.iter().filter(|s| !schema::applies(s.path, ModelKind::Track2d)) {
            repeated.push((
                SpecIssue {
                    span: s.span,
                    path: s.path.to_string(),
                    message: "is a parameter of model track3d; this study's model is track2d (choose it with `model: track3d`)"
                        .to_string(),
                },
                Vec::new(),
            ));
        }
    }
    issues.extend(merged(repeated, total));
    issues.sort_by_key(|i| (i.span.line, i.span.column));
    let mut warnings = spec.sensitivity.as_ref().map(design_warnings).unwrap_or_default();
    for &path in &varied_paths {
        if !cases.iter().any(|c| schema::used_by_analyses(&c.config, path)) {
            warnings.push(format!(
                "`{path}` is varied, but no requested analysis uses it: its cases compute the same results under different ids"
            ));
        }
    }
    if let Some((_, sens)) = &design {
        let unknown = unknown_outputs(sens, &cases);
        if !unknown.is_empty() {
            issues.extend(unknown);
            issues.sort_by_key(|i| (i.span.line, i.span.column));
        }
    }
    let calibration = match (&spec.calibrate, cases.first()) {
        (Some(cal), Some(first)) if issues.is_empty() => {
            match super::calibrate::plan_calibration(cal, &first.config, measured) {
                Ok(planned) => Some(planned),
                Err(more) => {
                    issues.extend(more);
                    issues.sort_by_key(|i| (i.span.line, i.span.column));
                    None
                }
            }
        }
        _ => None,
    };
    let design = design.map(|(design, sens)| PlannedDesign {
        design,
        cases: point_case,
        outputs: sens.outputs.clone(),
        seed: sens.seed,
    });
    if issues.is_empty() {
        Ok(Plan {
            name: spec.name.clone(),
            cases,
            varied_paths,
            warnings,
            design,
            compare: spec.compare.clone(),
            export: spec.export.clone(),
            calibration,
        })
    } else {
        Err(issues)
    }
}

/// The defaults with the study's analyses requested and its `base:` applied.
fn base_config(spec: &StudySpec) -> CaseConfig {
    let mut base = CaseConfig::default();
    for name in &spec.analyses {
        schema::enable_analysis(&mut base, name);
    }
    apply(&mut base, &spec.base.iter().collect::<Vec<_>>());
    base
}

/// Every path that some alternative of some axis sets, in axis order.
fn varied_paths(axes: &[Axis]) -> Vec<&'static str> {
    let mut paths: Vec<&'static str> = Vec::new();
    for s in axes.iter().flat_map(|axis| axis.alternatives.iter().flatten()) {
        if !paths.contains(&s.path) {
            paths.push(s.path);
        }
    }
    paths
}

/// The settings of case `index` of the full factorial over `axes` (a mixed-radix counter, the
/// last axis fastest).
fn settings_of(axes: &[Axis], index: usize) -> Vec<&Setting> {
    let mut choice = vec![0usize; axes.len()];
    let mut rest = index;
    for a in (0..axes.len()).rev() {
        let n = axes[a].alternatives.len();
        choice[a] = rest % n;
        rest /= n;
    }
    axes.iter().zip(&choice).flat_map(|(axis, &c)| axis.alternatives[c].iter()).collect()
}

/// Where the study file set `path` for a case with `settings`; else where it set the nearest
/// parameter of the same group (`analyses.contact.*` for a default of the contact analysis it
/// asked for), else the model kind, else the top of the file.
fn span_of(spec: &StudySpec, settings: &[&Setting], path: &str) -> Span {
    let written: Vec<&Setting> = settings.iter().rev().copied().chain(spec.base.iter().rev()).collect();
    let groups: Vec<&str> = path.rmatch_indices('.').map(|(i, _)| &path[..=i]).collect();
    written
        .iter()
        .find(|s| s.path == path)
        .or_else(|| groups.iter().find_map(|g| written.iter().find(|s| s.path.starts_with(g))))
        .or_else(|| written.iter().find(|s| s.path == "model"))
        .map_or(spec.span, |s| s.span)
}

/// The problems of one case (its profile file read, 3D parameters in a 2D case, the cross
/// checks, a 3D case too large for the memory) and its memory estimate [bytes].
fn case_issues(
    spec: &StudySpec,
    settings: &[&Setting],
    config: &mut CaseConfig,
    files: &FileReader,
    sizes: &mut HashMap<String, Size>,
    memory_bytes: Option<u64>,
) -> (Vec<SpecIssue>, f64) {
    let given = |path: &str| settings.iter().any(|s| s.path == path) || spec.base.iter().any(|s| s.path == path);
    let mut per_case: Vec<SpecIssue> = Vec::new();
    let ir = &mut config.irregularity;
    if ir.kind == IrregularityKind::Profile && !ir.profile_file.is_empty() {
        match files(&ir.profile_file) {
            Ok(p) => ir.profile = Some(p),
            Err(message) => {
                let path = "irregularity.profile_file";
                per_case.push(SpecIssue { span: span_of(spec, settings, path), path: path.to_string(), message });
            }
        }
    }
    for s in settings.iter().copied() {
        if !schema::applies(s.path, config.model) {
            per_case.push(SpecIssue {
                span: s.span,
                path: s.path.to_string(),
                message: format!(
                    "is a parameter of model track3d; this case's model is {} (choose it with `model: track3d`)",
                    config.model.name()
                ),
            });
        }
    }
    for (path, mut message) in schema::cross_check(config) {
        let mut span = span_of(spec, settings, path);
        // A design's continuous range puts a factor at values nobody wrote: say so.
        if let Some(sens) = &spec.sensitivity
            && let Some(f) = sens.factors.iter().find(|f| f.path == path)
            && matches!(f.levels, FactorLevels::Range(design::Mapping::Linear { .. } | design::Mapping::Log { .. }))
        {
            message = format!(
                "{message}: the design places this factor anywhere in its continuous range, at values the study file does not list; give the allowed values instead, as `values: [...]`"
            );
            span = f.span;
        }
        per_case.push(SpecIssue { span, path: path.to_string(), message });
    }
    let mut case_memory = 0.0;
    if config.model == ModelKind::Track3d && per_case.is_empty() {
        let key = model_canonical(config);
        let size = *sizes.entry(key).or_insert_with(|| model3d::size(&config.track3d()));
        case_memory = memory_estimate(config, &size);
        if let Some((path, message)) = too_large(config, &size, memory_bytes) {
            let path = SIZE_PATHS.iter().copied().find(|p| given(p)).unwrap_or(path);
            per_case.push(SpecIssue { span: span_of(spec, settings, path), path: path.to_string(), message });
        }
    }
    (per_case, case_memory)
}

/// The values of the varied paths in a case; a parameter its model does not read shows as `-`.
fn varied_values(varied_paths: &[&'static str], config: &CaseConfig) -> Vec<(&'static str, Value)> {
    varied_paths
        .iter()
        .map(|&p| {
            let value = if schema::applies(p, config.model) {
                (schema::find(p).expect("registry path").get)(config)
            } else {
                Value::Text("-".into())
            };
            (p, value)
        })
        .collect()
}

/// The problems shared by several cases as one each, naming (up to six of) its cases when the
/// study has more than one.
fn merged(repeated: Vec<(SpecIssue, Vec<usize>)>, total: usize) -> Vec<SpecIssue> {
    repeated
        .into_iter()
        .map(|(mut issue, which)| {
            if total > 1 && !which.is_empty() {
                let list: Vec<String> = which.iter().take(6).map(|i| i.to_string()).collect();
                let more = if which.len() > 6 { format!(" and {} more", which.len() - 6) } else { String::new() };
                let word = if which.len() == 1 { "case" } else { "cases" };
                issue.path = format!("{} ({word} {}{more})", issue.path, list.join(", "));
            }
            issue
        })
        .collect()
}

/// The outputs a sensitivity block names that are not numeric summaries its cases write.
fn unknown_outputs(sens: &SensitivitySpec, cases: &[Case]) -> Vec<SpecIssue> {
    let Some(outputs) = &sens.outputs else { return Vec::new() };
    let mut known: Vec<String> = cases.iter().flat_map(|c| super::summaries::numeric(&c.config)).collect();
    known.sort();
    known.dedup();
    let mut issues = Vec::new();
    for (i, name) in outputs.iter().enumerate() {
        if !known.contains(name) {
            let hint = super::spec::suggestion(name, known.iter().map(String::as_str));
            issues.push(SpecIssue {
                span: sens.output_spans.get(i).copied().unwrap_or(sens.span),
                path: format!("sensitivity.outputs[{i}]"),
                message: format!(
                    "`{name}` is not a numeric summary of this study's analyses{hint} (they write: {})",
                    known.join(", ")
                ),
            });
        }
    }
    issues
}

#[cfg(test)]
mod tests {
    #[test]
    fn canonical_differences_name_changed_added_and_removed_paths() {
        let a = "engine=0.2.0\npads.stiffness=60000000.0\nslab.height=0.2\nold=1\n";
        let b = "engine=0.3.0\npads.stiffness=80000000.0\nslab.height=0.2\nnew=2\n";
        let d = super::canonical_differences(a, b);
        let d: Vec<(&str, &str, &str)> = d.iter().map(|(k, x, y)| (k.as_str(), x.as_str(), y.as_str())).collect();
        assert_eq!(
            d,
            [
                ("engine", "0.2.0", "0.3.0"),
                ("pads.stiffness", "60000000.0", "80000000.0"),
                ("new", "-", "2"),
                ("old", "1", "-")
            ]
        );
        assert!(super::canonical_differences(a, a).is_empty());
    }

    /// 3D cases without a solid section that differ only in the solid's mesh or seats share one
    /// model (and modal basis); with a solid section they do not, nor do they when the
    /// concrete's modulus differs (the panel's beams are stretched by it: axial modes).
    #[test]
    fn a_3d_track_without_solid_ignores_the_solids_parameters() {
        use crate::model::track3d::MeshPreset;
        use crate::model::{CaseConfig, ModelKind};
        let base = CaseConfig { model: ModelKind::Track3d, ..Default::default() };
        let variant = |length: f64, preset: MeshPreset, young: f64, seat_height: f64| {
            let mut c = base.clone();
            c.solid.length = length;
            c.solid.preset = preset;
            c.solid.lateral = if preset == MeshPreset::High { None } else { Some(7) };
            c.panel3d.young = young;
            c.panel3d.seat_height = seat_height;
            super::model_canonical(&c)
        };
        assert_eq!(variant(0.0, MeshPreset::Low, 37.5e9, 0.04), variant(0.0, MeshPreset::High, 37.5e9, 0.05));
        assert_ne!(variant(0.0, MeshPreset::Low, 37.5e9, 0.04), variant(0.0, MeshPreset::Low, 30e9, 0.04));
        assert_ne!(variant(6.5, MeshPreset::Low, 37.5e9, 0.04), variant(6.5, MeshPreset::High, 37.5e9, 0.04));
        assert_ne!(variant(0.0, MeshPreset::Low, 37.5e9, 0.04), variant(6.5, MeshPreset::Low, 37.5e9, 0.04));
    }
}
