//! The study file: what to vary and which analyses to run, read from YAML into validated
//! settings. All problems are collected (with line, column and full key path) before any
//! case runs.
//!
//! ```yaml
//! study: foundation            # output goes to results/<study>/
//! model: track2d
//! base:                        # overrides of the defaults, nested like the parameter paths
//!   pads: {stiffness: 40 kN/mm}
//! analyses:
//!   track_stiffness: {first_seat: 55, last_seat: 67}
//!   receptance: {f_max: 1500 Hz}
//! grid:                        # full factorial over every listed path
//!   foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, num: 5, scale: log}
//! zip:                         # groups of paths varied together
//!   - {pads.stiffness: [20 MN/m, 40 MN/m], pads.damping: [5 kN s/m, 10 kN s/m]}
//! cases:                       # explicit parameter sets
//!   - {mesh.elements_per_bay: 8}
//! ```
//!
//! A sensitivity study replaces `grid:`/`zip:` by a design (`study::design`); its `cases:`, if
//! any, run beside the design and are not used for the indices:
//!
//! ```yaml
//! sensitivity:
//!   method: morris                 # oat | morris | sobol
//!   factors:
//!     pads.stiffness: {from: 20 MN/m, to: 80 MN/m}
//!     foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, scale: log}
//!   trajectories: 10
//!   levels: 4
//!   seed: 1
//! ```
//!
//! A calibration replaces them by the parameters to fit and the data to fit them to
//! (`study::spec::calibrate`, docs/calibration.md):
//!
//! ```yaml
//! calibrate:
//!   parameters:
//!     pads.stiffness: {from: 10 MN/m, to: 200 MN/m}
//!   data:
//!     - {kind: receptance, excitation: seat, file: hammer_seat.csv, f_min: 50 Hz}
//! ```

mod calibrate;
mod outputs;
mod params;
mod sensitivity;

use super::error::{Span, SpecIssue};
use super::yaml::{Key, Node, NodeKind};
use crate::model::schema::{self, Kind, ParamDef, Value};
use crate::model::track::Zone;
use crate::model::units::{Dimension, parse_quantity};
use crate::sensitivity::design::{Mapping, Method};
pub use calibrate::{CALIBRATE_KEYS, CalibrateSpec, DataSource, DataSpec, FittedSpec, MAX_STARTS};

/// One parameter value set by the study file, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub path: &'static str,
    pub value: Value,
    pub span: Span,
}

/// One axis of variation: a list of alternatives, each a set of settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub alternatives: Vec<Vec<Setting>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct StudySpec {
    pub name: String,
    pub base: Vec<Setting>,
    /// Analyses requested under `analyses:`.
    pub analyses: Vec<&'static str>,
    pub axes: Vec<Axis>,
    /// A sensitivity design (then `axes` holds only the extra `cases:`).
    pub sensitivity: Option<SensitivitySpec>,
    /// A calibration (then `axes` is empty).
    pub calibrate: Option<CalibrateSpec>,
    /// Tolerances for `study compare` of this study's runs (`compare:`).
    pub compare: Option<CompareSpec>,
    /// Formats every case's model is exported in by a run (`export: {formats: [...]}`).
    pub export: Option<Vec<&'static str>>,
    /// The most cases the study may expand to (`max_cases:`; [`DEFAULT_MAX_CASES`] if not
    /// given), with where it was written.
    pub max_cases: Option<(usize, Span)>,
    pub span: Span,
}

/// The most cases a study expands to unless its file raises the limit with `max_cases: N`:
/// the cases are counted from the axes and the design's size before anything is built, so
/// that a mistyped `num: 10000` is refused in milliseconds instead of exhausting the memory
/// (a case's configuration takes about 1 kB, its row of the tables more).
pub const DEFAULT_MAX_CASES: usize = 100_000;

/// The largest `max_cases:` accepted (10^8 cases: about 100 GB of configurations).
pub const MAX_MAX_CASES: i64 = 100_000_000;

/// The most samples of a Sobol' design: the generator (Burley's Owen-scrambled Sobol'
/// sequence, the `sobol_burley` crate) has 2^16 points per seed, and repeats them after.
pub const MAX_SOBOL_SAMPLES: i64 = 1 << 16;

/// The formats of `export: {formats: [...]}` (and of `study export --format`).
pub const EXPORT_FORMATS: &[&str] = &["mtx", "vtu", "inp"];

/// `compare: {relative, absolute, outputs: {name or prefix*: relative | {relative, absolute}}}`:
/// when a summary counts as changed between two runs of the study.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CompareSpec {
    pub relative: Option<f64>,
    pub absolute: Option<f64>,
    pub outputs: Vec<(String, Option<f64>, Option<f64>)>,
}

/// How a factor of a one-at-a-time design moves.
#[derive(Debug, Clone, PartialEq)]
pub enum OatLevels {
    /// x0 (1 - s) and x0 (1 + s).
    Relative(f64),
    /// x0 - h and x0 + h (SI).
    Absolute(f64),
    /// Given values.
    Given(Vec<Value>),
}

/// What a factor of the `sensitivity:` block takes.
#[derive(Debug, Clone, PartialEq)]
pub enum FactorLevels {
    Oat(OatLevels),
    /// Morris and Sobol': the map from the unit interval.
    Range(Mapping),
}

#[derive(Debug, Clone, PartialEq)]
pub struct FactorSpec {
    pub path: &'static str,
    pub levels: FactorLevels,
    pub span: Span,
}

/// The `sensitivity:` block, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivitySpec {
    pub method: Method,
    pub factors: Vec<FactorSpec>,
    pub trajectories: usize,
    pub levels: usize,
    pub samples: usize,
    pub seed: u64,
    /// Summary columns to analyse (default: every numeric summary).
    pub outputs: Option<Vec<String>>,
    /// Where each of `outputs` is in the file.
    pub output_spans: Vec<Span>,
    pub span: Span,
}

const TOP_KEYS: &[&str] = &[
    "study",
    "description",
    "model",
    "base",
    "analyses",
    "grid",
    "zip",
    "cases",
    "sensitivity",
    "calibrate",
    "compare",
    "export",
    "max_cases",
];

const SENSITIVITY_KEYS: &[&str] =
    &["method", "factors", "trajectories", "levels", "samples", "step", "seed", "outputs"];

/// Collects issues while reading.
struct Reader {
    issues: Vec<SpecIssue>,
}

pub(crate) fn suggestion<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let best = candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|&(d, c)| d <= (c.len() / 3).max(2))
        .min();
    match best {
        Some((_, c)) => format!("; did you mean `{c}`?"),
        None => String::new(),
    }
}

/// For an unknown path whose last key is a known parameter's last key (`analyses.modes.f_max`,
/// `analyses.contact.speed`): the paths it may have meant (`modes.f_max`, `vehicle.speed`).
fn leaf_hint(path: &str) -> String {
    let leaf = path.rsplit('.').next().unwrap_or(path);
    let found: Vec<String> = schema::all_params()
        .filter(|p| p.path != path && p.path.rsplit('.').next() == Some(leaf))
        .map(|p| format!("`{}`", p.path))
        .collect();
    match found.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean {one}? (set it under `base:`, or vary it by that path)"),
        many => format!("; did you mean one of {}?", many.join(", ")),
    }
}

/// [`suggestion`] among `candidates`, else [`leaf_hint`] of `path`.
fn hint_for(word: &str, path: &str, candidates: impl IntoIterator<Item = &'static str>) -> String {
    let near = suggestion(word, candidates);
    if near.is_empty() { leaf_hint(path) } else { near }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() { key.to_string() } else { format!("{prefix}.{key}") }
}

/// Converts a YAML value to a parameter value of `kind` (SI), without range checks.
pub fn convert(kind: Kind, node: &Node) -> Result<Value, String> {
    let found = || node.kind.describe();
    match kind {
        Kind::Real { dim, .. } => match &node.kind {
            NodeKind::Int(i) => Ok(Value::Real(*i as f64)),
            NodeKind::Float(f) => Ok(Value::Real(*f)),
            NodeKind::Str(s) => parse_quantity(s, dim).map(Value::Real).map_err(|e| format!("{e} (unit {dim})")),
            _ => Err(format!("expected a number (SI, {dim}) or a quantity with a unit, found {}", found())),
        },
        Kind::Int { .. } => match &node.kind {
            NodeKind::Int(i) => Ok(Value::Int(*i)),
            _ => Err(format!("expected an integer, found {}", found())),
        },
        Kind::Choice(options) => match &node.kind {
            NodeKind::Str(s) => Ok(Value::Text(s.clone())),
            // YAML 1.1 reads a bare on / off (yes / no, true / false) as a boolean.
            NodeKind::Bool(b) if options.contains(&"on") && options.contains(&"off") => {
                Ok(Value::Text(if *b { "on" } else { "off" }.into()))
            }
            _ => Err(format!("expected one of {}, found {}", options.join(", "), found())),
        },
        Kind::File => match &node.kind {
            NodeKind::Str(s) if !s.trim().is_empty() => Ok(Value::Text(s.clone())),
            _ => Err(format!("expected a file path, found {}", found())),
        },
        Kind::ChoiceList(options) => match &node.kind {
            NodeKind::Str(s) => Ok(Value::Texts(vec![s.clone()])),
            NodeKind::List(items) => items
                .iter()
                .map(|i| match &i.kind {
                    NodeKind::Str(s) => Ok(s.clone()),
                    k => Err(format!("expected one of {}, found {}", options.join(", "), k.describe())),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Value::Texts),
            _ => Err(format!("expected a list of {}, found {}", options.join(", "), found())),
        },
        Kind::Zones => {
            let NodeKind::List(items) = &node.kind else {
                return Err(format!("expected a list of {{from, to, factor}}, found {}", found()));
            };
            let mut zones = Vec::new();
            for (i, item) in items.iter().enumerate() {
                let NodeKind::Map(entries) = &item.kind else {
                    return Err(format!(
                        "zone {i}: expected a map {{from, to, factor}}, found {}",
                        item.kind.describe()
                    ));
                };
                let mut z = [None, None, None];
                for (key, child) in entries {
                    let (slot, dim) = match key.name.as_str() {
                        "from" => (0, Dimension::LENGTH),
                        "to" => (1, Dimension::LENGTH),
                        "factor" => (2, Dimension::NONE),
                        other => {
                            return Err(format!(
                                "zone {i}: unknown key `{other}`{}",
                                suggestion(other, ["from", "to", "factor"])
                            ));
                        }
                    };
                    match convert(Kind::Real { dim, range: schema::Range::NON_NEGATIVE }, child)? {
                        Value::Real(v) => z[slot] = Some(v),
                        _ => unreachable!("convert of a real kind returns a real"),
                    }
                }
                match z {
                    [Some(from), Some(to), Some(factor)] => zones.push(Zone { from, to, factor }),
                    _ => return Err(format!("zone {i}: needs from, to and factor")),
                }
            }
            Ok(Value::Zones(zones))
        }
    }
}

/// Reads a study document. `Err` holds every problem found.
pub fn read(doc: &Node) -> Result<StudySpec, Vec<SpecIssue>> {
    let (spec, issues) = read_partial(doc);
    if issues.is_empty() { Ok(spec) } else { Err(issues) }
}

/// The study as far as it could be read, and every problem found: the readable settings are
/// kept so that the planner's checks can run too and report their problems at the same time.
pub fn read_partial(doc: &Node) -> (StudySpec, Vec<SpecIssue>) {
    let mut r = Reader { issues: Vec::new() };
    let mut spec = StudySpec {
        name: String::new(),
        base: Vec::new(),
        analyses: Vec::new(),
        axes: Vec::new(),
        sensitivity: None,
        calibrate: None,
        compare: None,
        export: None,
        max_cases: None,
        span: doc.span,
    };
    let mut crossed: Vec<(&str, Span)> = Vec::new();
    let entries = r.map(doc, "").unwrap_or(&[]);
    let mut seen_study = false;
    for (key, child) in entries {
        match key.name.as_str() {
            "study" => {
                seen_study = true;
                if let Some(name) = r.text(child, "study") {
                    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                        r.issue(
                            child.span,
                            "study",
                            format!("`{name}` is not a valid study name (letters, digits, `_` and `-` only)"),
                        );
                    }
                    spec.name = name;
                }
            }
            "description" => {
                r.text(child, "description");
            }
            // The model kind is a parameter (`model`), so that `cases:` may also compare them.
            "model" => {
                let def = schema::find("model").expect("`model` is in the registry");
                if let Some(value) = r.value(def, child, "model") {
                    spec.base.push(Setting { path: def.path, value, span: child.span });
                }
            }
            "base" => {
                let mut base = Vec::new();
                r.params(child, "", "base", &mut base);
                spec.base.extend(base);
            }
            "analyses" => {
                let mut settings = Vec::new();
                spec.analyses = r.analyses(child, &mut settings);
                spec.base.extend(settings);
            }
            "grid" => {
                crossed.push(("grid", key.span));
                spec.axes.extend(r.grid(child));
            }
            "zip" => {
                crossed.push(("zip", key.span));
                spec.axes.extend(r.zip(child));
            }
            "sensitivity" => spec.sensitivity = r.sensitivity(child),
            "calibrate" => spec.calibrate = r.calibrate(child),
            "compare" => spec.compare = r.compare(child),
            "export" => spec.export = r.export(child),
            "cases" => {
                crossed.push(("cases", key.span));
                spec.axes.extend(r.cases(child))
            }
            "max_cases" => {
                spec.max_cases = r
                    .count(child, "max_cases", 1, MAX_MAX_CASES, " (the most cases the study may expand to)")
                    .map(|n| (n, child.span))
            }
            other => {
                let hint = suggestion(other, TOP_KEYS.iter().copied());
                r.issue(key.span, other, format!("unknown key{hint}; a study has {}", TOP_KEYS.join(", ")));
            }
        }
    }
    let has = |name: &str| entries.iter().find(|(k, _)| k.name == name).map(|(k, _)| k.span);
    if let Some(span) = has("calibrate") {
        let others: Vec<(&str, Span)> =
            crossed.iter().copied().chain(has("sensitivity").map(|s| ("sensitivity", s))).collect();
        for (name, other) in others {
            r.issue(
                other,
                name,
                format!(
                    "cannot be combined with `calibrate:` (line {}): a calibration places its cases itself, at the points its fit asks for; run the {name} as a study of its own",
                    span.line
                ),
            );
        }
    } else if spec.sensitivity.is_some() || has("sensitivity").is_some() {
        for (name, span) in crossed.into_iter().filter(|(n, _)| *n != "cases") {
            r.issue(
                span,
                name,
                format!(
                    "cannot be combined with `sensitivity:`: the design places every case itself (crossing it with a `{name}` would change what the indices mean); put cases to run beside the design under `cases:`, or run the {name} as a study of its own"
                ),
            );
        }
    }
    if !seen_study {
        r.issue(doc.span, "study", "missing: every study needs a name (`study: <name>`)");
    }
    if spec.analyses.is_empty() && !spec.base.iter().any(|s| s.path.starts_with("analyses.")) {
        r.issue(doc.span, "analyses", format!("no analysis requested; choose from {}", schema::ANALYSES.join(", ")));
    }
    (spec, r.issues)
}
