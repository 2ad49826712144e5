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

use super::error::{Span, SpecIssue};
use super::yaml::{Key, Node, NodeKind};
use crate::model::schema::{self, Kind, ParamDef, Value};
use crate::model::track2d::Zone;
use crate::model::units::{Dimension, parse_quantity};
use crate::sensitivity::design::{Mapping, Method};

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

impl Reader {
    /// Records a problem once (a block's `step` is read for each of its factors).
    fn issue(&mut self, span: Span, path: impl Into<String>, message: impl Into<String>) {
        let issue = SpecIssue { span, path: path.into(), message: message.into() };
        if !self.issues.contains(&issue) {
            self.issues.push(issue);
        }
    }

    fn map<'n>(&mut self, node: &'n Node, path: &str) -> Option<&'n [(Key, Node)]> {
        match &node.kind {
            NodeKind::Map(m) => Some(m),
            NodeKind::Null => Some(&[]),
            other => {
                self.issue(node.span, path, format!("expected a map, found {}", other.describe()));
                None
            }
        }
    }

    fn text(&mut self, node: &Node, path: &str) -> Option<String> {
        match &node.kind {
            NodeKind::Str(s) => Some(s.clone()),
            other => {
                self.issue(node.span, path, format!("expected a text, found {}", other.describe()));
                None
            }
        }
    }

    /// Converts one YAML value for parameter `def` (units to SI) and checks its range.
    fn value(&mut self, def: &ParamDef, node: &Node, shown: &str) -> Option<Value> {
        match convert(def.kind, node).and_then(|v| schema::check(def, &v).map(|_| v)) {
            Ok(v) => Some(v),
            Err(message) => {
                self.issue(node.span, shown, message);
                None
            }
        }
    }

    /// Nested parameter maps (`base:`, each of `cases:`): keys join into dotted paths.
    fn params(&mut self, node: &Node, prefix: &str, shown_prefix: &str, out: &mut Vec<Setting>) {
        let Some(entries) = self.map(node, shown_prefix) else {
            return;
        };
        for (key, child) in entries {
            let path = join(prefix, &key.name);
            let shown = join(shown_prefix, &key.name);
            if let Some(def) = schema::find(&path) {
                if let Some(value) = self.value(def, child, &shown) {
                    out.push(Setting { path: def.path, value, span: child.span });
                }
            } else if schema::all_params().any(|p| p.path.starts_with(&format!("{path}."))) {
                self.params(child, &path, &shown, out);
            } else {
                let siblings: Vec<&str> = schema::all_params()
                    .filter_map(|p| p.path.strip_prefix(prefix).map(|r| r.trim_start_matches('.')))
                    .filter_map(|r| r.split('.').next())
                    .collect();
                let mut hint =
                    suggestion(&key.name, siblings.iter().copied().chain(schema::all_params().map(|p| p.path)));
                if hint.is_empty() {
                    hint = leaf_hint(&path);
                }
                self.issue(key.span, shown, format!("unknown parameter{hint} (`study params` lists them all)"));
            }
        }
    }

    fn analyses(&mut self, node: &Node, base: &mut Vec<Setting>) -> Vec<&'static str> {
        let mut enabled = Vec::new();
        let Some(entries) = self.map(node, "analyses") else {
            return enabled;
        };
        for (key, child) in entries {
            match schema::ANALYSES.iter().find(|a| **a == key.name) {
                Some(name) => {
                    enabled.push(*name);
                    let prefix = format!("analyses.{name}");
                    self.params(child, &prefix, &prefix, base);
                }
                None => {
                    let hint = suggestion(&key.name, schema::ANALYSES.iter().copied());
                    let shown = join("analyses", &key.name);
                    self.issue(
                        key.span,
                        shown,
                        format!("unknown analysis{hint}; known: {}", schema::ANALYSES.join(", ")),
                    );
                }
            }
        }
        enabled
    }

    /// A path used as a key of `grid:` or `zip:`.
    fn dotted(&mut self, key: &Key, shown: &str) -> Option<&'static ParamDef> {
        let found = schema::find(&key.name);
        if found.is_none() {
            let hint = hint_for(&key.name, &key.name, schema::all_params().map(|p| p.path));
            self.issue(key.span, shown, format!("unknown parameter path{hint} (`study params` lists them all)"));
        }
        found
    }

    /// The list of values of one varied path: a YAML list or a range `{from, to, num, scale}`.
    fn values(&mut self, def: &'static ParamDef, node: &Node, shown: &str) -> Option<Vec<Setting>> {
        let items: Vec<(Value, Span)> = match &node.kind {
            NodeKind::List(list) if list.is_empty() => {
                self.issue(node.span, shown, "the list of values is empty");
                return None;
            }
            NodeKind::List(list) => {
                let mut ok = Vec::new();
                for (i, item) in list.iter().enumerate() {
                    if let Some(v) = self.value(def, item, &format!("{shown}[{i}]")) {
                        ok.push((v, item.span));
                    }
                }
                if ok.len() != list.len() {
                    return None;
                }
                for (i, (v, span)) in ok.iter().enumerate() {
                    if let Some(first) = ok[..i].iter().position(|(w, _)| w == v) {
                        self.issue(
                            *span,
                            format!("{shown}[{i}]"),
                            format!("`{v}` is listed twice (first as item {first}): each value once"),
                        );
                        return None;
                    }
                }
                ok
            }
            NodeKind::Map(_) => self.range(def, node, shown)?.into_iter().map(|v| (v, node.span)).collect(),
            other => {
                self.issue(
                    node.span,
                    shown,
                    format!(
                        "expected a list of values or a range {{from, to, num, scale}}, found {}",
                        other.describe()
                    ),
                );
                return None;
            }
        };
        Some(items.into_iter().map(|(value, span)| Setting { path: def.path, value, span }).collect())
    }

    /// `scale: linear | log` of a range: whether it is logarithmic.
    fn log_scale(&mut self, node: &Node, shown: &str) -> Option<bool> {
        match self.text(node, shown).as_deref() {
            Some("linear") => Some(false),
            Some("log") => Some(true),
            Some(other) => {
                self.issue(node.span, shown, format!("`{other}` is not one of linear, log"));
                None
            }
            None => None,
        }
    }

    fn range(&mut self, def: &'static ParamDef, node: &Node, shown: &str) -> Option<Vec<Value>> {
        let Kind::Real { dim, .. } = def.kind else {
            self.issue(node.span, shown, "a range {from, to, num, scale} needs a real-valued parameter");
            return None;
        };
        let entries = self.map(node, shown)?;
        let (mut from, mut to, mut num, mut log) = (None, None, None, false);
        let start = self.issues.len();
        for (key, child) in entries {
            let p = join(shown, &key.name);
            match key.name.as_str() {
                "from" | "to" => match convert(def.kind, child) {
                    Ok(Value::Real(v)) => *(if key.name == "from" { &mut from } else { &mut to }) = Some(v),
                    Ok(_) => {}
                    Err(m) => self.issue(child.span, p, m),
                },
                "num" => match child.kind {
                    NodeKind::Int(n) if (2..=100_000).contains(&n) => num = Some(n as usize),
                    _ => self.issue(
                        child.span,
                        p,
                        format!("expected an integer in [2, 100000], found {}", child.kind.describe()),
                    ),
                },
                "scale" => {
                    if let Some(l) = self.log_scale(child, &p) {
                        log = l;
                    }
                }
                other => {
                    let hint = suggestion(other, ["from", "to", "num", "scale"]);
                    self.issue(key.span, p, format!("unknown range key{hint}; a range has from, to, num, scale"));
                }
            }
        }
        if self.issues.len() > start {
            return None;
        }
        let (Some(a), Some(b), Some(n)) = (from, to, num) else {
            self.issue(node.span, shown, "a range needs `from`, `to` and `num`");
            return None;
        };
        if log && (a <= 0.0 || b <= 0.0) {
            self.issue(node.span, shown, format!("a log range needs positive ends (got {a} and {b} {dim})"));
            return None;
        }
        let values: Vec<Value> = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                Value::Real(if log { a * (b / a).powf(t) } else { a + (b - a) * t })
            })
            .collect();
        let mut ok = true;
        for v in &values {
            if let Err(m) = schema::check(def, v) {
                self.issue(node.span, shown, m);
                ok = false;
            }
        }
        ok.then_some(values)
    }

    fn grid(&mut self, node: &Node) -> Vec<Axis> {
        let mut axes = Vec::new();
        let Some(entries) = self.map(node, "grid") else {
            return axes;
        };
        if entries.is_empty() {
            self.issue(node.span, "grid", "the grid is empty");
        }
        for (key, child) in entries {
            let shown = join("grid", &key.name);
            if let Some(def) = self.dotted(key, &shown)
                && let Some(settings) = self.values(def, child, &shown)
            {
                axes.push(Axis { alternatives: settings.into_iter().map(|s| vec![s]).collect() });
            }
        }
        axes
    }

    fn zip(&mut self, node: &Node) -> Vec<Axis> {
        let NodeKind::List(groups) = &node.kind else {
            self.issue(node.span, "zip", format!("expected a list of groups, found {}", node.kind.describe()));
            return Vec::new();
        };
        let mut axes = Vec::new();
        for (g, group) in groups.iter().enumerate() {
            let shown_group = format!("zip[{g}]");
            let Some(entries) = self.map(group, &shown_group) else {
                continue;
            };
            let mut columns: Vec<(Vec<Setting>, &Key)> = Vec::new();
            for (key, child) in entries {
                let shown = join(&shown_group, &key.name);
                if let Some(def) = self.dotted(key, &shown)
                    && let Some(settings) = self.values(def, child, &shown)
                {
                    columns.push((settings, key));
                }
            }
            let Some(len) = columns.first().map(|c| c.0.len()) else {
                self.issue(group.span, shown_group, "the zip group is empty");
                continue;
            };
            if let Some((c, key)) = columns.iter().find(|c| c.0.len() != len) {
                let first = &columns[0].1.name;
                self.issue(
                    key.span,
                    join(&shown_group, &key.name),
                    format!("has {} values but `{first}` has {len}; zipped lists must have equal lengths", c.len()),
                );
                continue;
            }
            axes.push(Axis {
                alternatives: (0..len).map(|i| columns.iter().map(|c| c.0[i].clone()).collect()).collect(),
            });
        }
        axes
    }

    /// A tolerance: a non-negative number.
    fn tolerance(&mut self, node: &Node, shown: &str) -> Option<f64> {
        match node.kind {
            NodeKind::Int(i) if i >= 0 => Some(i as f64),
            NodeKind::Float(f) if f >= 0.0 && f.is_finite() => Some(f),
            _ => {
                self.issue(node.span, shown, format!("expected a non-negative number, found {}", node.kind.describe()));
                None
            }
        }
    }

    fn compare(&mut self, node: &Node) -> Option<CompareSpec> {
        let entries = self.map(node, "compare")?;
        let mut out = CompareSpec::default();
        let start = self.issues.len();
        for (key, child) in entries {
            let shown = join("compare", &key.name);
            match key.name.as_str() {
                "relative" => out.relative = self.tolerance(child, &shown),
                "absolute" => out.absolute = self.tolerance(child, &shown),
                "outputs" => {
                    for (name, bounds) in self.map(child, &shown).unwrap_or(&[]) {
                        let p = join(&shown, &name.name);
                        match &bounds.kind {
                            NodeKind::Map(m) => {
                                let (mut r, mut a) = (None, None);
                                for (k, v) in m {
                                    match k.name.as_str() {
                                        "relative" => r = self.tolerance(v, &join(&p, "relative")),
                                        "absolute" => a = self.tolerance(v, &join(&p, "absolute")),
                                        other => self.issue(
                                            k.span,
                                            join(&p, other),
                                            "unknown key; a tolerance has relative, absolute",
                                        ),
                                    }
                                }
                                out.outputs.push((name.name.clone(), r, a));
                            }
                            _ => {
                                let r = self.tolerance(bounds, &p);
                                out.outputs.push((name.name.clone(), r, None));
                            }
                        }
                    }
                }
                other => {
                    let hint = suggestion(other, ["relative", "absolute", "outputs"]);
                    self.issue(key.span, shown, format!("unknown key{hint}; compare has relative, absolute, outputs"));
                }
            }
        }
        (self.issues.len() == start).then_some(out)
    }

    /// `export: {formats: [mtx, vtu, inp]}`: the formats every case of a run is exported in.
    fn export(&mut self, node: &Node) -> Option<Vec<&'static str>> {
        let entries = self.map(node, "export")?;
        let start = self.issues.len();
        let mut formats = Vec::new();
        for (key, child) in entries {
            let shown = join("export", &key.name);
            if key.name != "formats" {
                let hint = suggestion(&key.name, ["formats"]);
                self.issue(key.span, shown, format!("unknown key{hint}; export has formats"));
                continue;
            }
            let items: Vec<&Node> = match &child.kind {
                NodeKind::List(items) => items.iter().collect(),
                _ => vec![child],
            };
            for item in items {
                let Some(name) = self.text(item, &shown) else { continue };
                match EXPORT_FORMATS.iter().find(|&&f| f == name) {
                    Some(f) if !formats.contains(f) => formats.push(*f),
                    Some(_) => {}
                    None => self.issue(
                        item.span,
                        shown.clone(),
                        format!("unknown format `{name}`; choose from {}", EXPORT_FORMATS.join(", ")),
                    ),
                }
            }
        }
        if formats.is_empty() && self.issues.len() == start {
            self.issue(
                node.span,
                "export",
                format!("no format given: export: {{formats: [{}]}}", EXPORT_FORMATS.join(", ")),
            );
        }
        (self.issues.len() == start).then_some(formats)
    }

    /// A non-negative integer of the `sensitivity:` block within `[lo, hi]`.
    fn count(&mut self, node: &Node, shown: &str, lo: i64, hi: i64, why: &str) -> Option<usize> {
        match node.kind {
            NodeKind::Int(n) if (lo..=hi).contains(&n) => Some(n as usize),
            _ => {
                self.issue(
                    node.span,
                    shown,
                    format!("expected an integer in [{lo}, {hi}]{why}, found {}", node.kind.describe()),
                );
                None
            }
        }
    }

    /// A one-at-a-time step: `10 %` (relative) or a value in the factor's unit (absolute).
    fn step(&mut self, def: &ParamDef, node: &Node, shown: &str) -> Option<OatLevels> {
        if let NodeKind::Str(s) = &node.kind
            && let Some(number) = s.trim().strip_suffix('%')
        {
            return match number.trim().parse::<f64>() {
                Ok(p) if p > 0.0 && p < 100.0 && matches!(def.kind, Kind::Real { .. }) => {
                    Some(OatLevels::Relative(p / 100.0))
                }
                Ok(_) if !matches!(def.kind, Kind::Real { .. }) => {
                    self.issue(
                        node.span,
                        shown,
                        format!("`{}` is not real-valued: give an absolute step or levels", def.path),
                    );
                    None
                }
                _ => {
                    self.issue(
                        node.span,
                        shown,
                        format!("a relative step is a percentage in (0 %, 100 %), found `{s}`"),
                    );
                    None
                }
            };
        }
        match (def.kind, convert(def.kind, node)) {
            (Kind::Real { .. }, Ok(Value::Real(h))) if h > 0.0 => Some(OatLevels::Absolute(h)),
            (Kind::Int { .. }, Ok(Value::Int(h))) if h > 0 => Some(OatLevels::Absolute(h as f64)),
            (Kind::Real { .. } | Kind::Int { .. }, Ok(_)) => {
                self.issue(node.span, shown, "a step must be positive");
                None
            }
            (Kind::Real { .. } | Kind::Int { .. }, Err(m)) => {
                self.issue(node.span, shown, format!("{m}; or a relative step such as `10 %`"));
                None
            }
            _ => {
                self.issue(node.span, shown, format!("`{}` is not numeric: give its levels as a list", def.path));
                None
            }
        }
    }

    /// A Morris or Sobol' factor: `{from, to, scale}` or `{values: [...]}` (or a plain list of
    /// values).
    fn factor_range(&mut self, def: &'static ParamDef, node: &Node, shown: &str) -> Option<Mapping> {
        if let NodeKind::List(_) = node.kind {
            return self.values(def, node, shown).map(|s| Mapping::Values(s.into_iter().map(|s| s.value).collect()));
        }
        let entries = self.map(node, shown)?;
        if let [(key, child)] = entries
            && key.name == "values"
        {
            let list = self.values(def, child, &join(shown, "values"))?;
            if list.len() < 2 {
                self.issue(child.span, join(shown, "values"), "a factor needs at least two values");
                return None;
            }
            return Some(Mapping::Values(list.into_iter().map(|s| s.value).collect()));
        }
        let (mut from, mut to, mut log) = (None, None, false);
        let start = self.issues.len();
        for (key, child) in entries {
            let p = join(shown, &key.name);
            match key.name.as_str() {
                "from" | "to" => {
                    // A bare number would be read in SI: 20 for a pad stiffness is 20 N/m, a
                    // range a Morris design would spread its cases over without complaint.
                    if let Kind::Real { dim, .. } = def.kind
                        && dim != Dimension::NONE
                        && matches!(child.kind, NodeKind::Int(_) | NodeKind::Float(_))
                    {
                        self.issue(
                            child.span,
                            p,
                            format!(
                                "a factor's range needs its unit: a bare number would be read as {dim}; write it with a unit of {dim}'s dimension (e.g. `20 MN/m`, `25 MN/m^3`, `1.3 m`)"
                            ),
                        );
                        continue;
                    }
                    if let Some(v) = self.value(def, child, &p) {
                        *(if key.name == "from" { &mut from } else { &mut to }) = Some((v, child.span));
                    }
                }
                "scale" => {
                    if let Some(l) = self.log_scale(child, &p) {
                        log = l;
                    }
                }
                other => {
                    let hint = suggestion(other, ["from", "to", "scale", "values"]);
                    self.issue(key.span, p, format!("unknown key{hint}; a factor has from, to, scale (or values)"));
                }
            }
        }
        if self.issues.len() > start {
            return None;
        }
        let (Some((a, _)), Some((b, to_span))) = (from, to) else {
            self.issue(node.span, shown, "a factor needs `from` and `to` (or `values: [...]`)");
            return None;
        };
        let number = |v: &Value| match v {
            Value::Real(x) => Some(*x),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        };
        let (Some(x), Some(y)) = (number(&a), number(&b)) else {
            self.issue(node.span, shown, format!("`{}` is not numeric: give its levels as `values: [...]`", def.path));
            return None;
        };
        let unit = match def.kind {
            Kind::Real { dim, .. } if dim != Dimension::NONE => format!(" {dim}"),
            _ => String::new(),
        };
        if x >= y {
            self.issue(to_span, join(shown, "to"), format!("`from` ({x}{unit}) must be below `to` ({y}{unit})"));
            return None;
        }
        if log && x <= 0.0 {
            self.issue(
                node.span,
                shown,
                format!(
                    "a log scale needs positive ends; `from` is {x}{unit}: use `scale: linear` or a positive `from`"
                ),
            );
            return None;
        }
        Some(match (a, b, log) {
            (Value::Int(from), Value::Int(to), false) => Mapping::Integer { from, to },
            (Value::Int(_), Value::Int(_), true) => {
                self.issue(node.span, shown, "a log scale needs a real-valued parameter");
                return None;
            }
            (_, _, true) => Mapping::Log { from: x, to: y },
            _ => Mapping::Linear { from: x, to: y },
        })
    }

    fn sensitivity(&mut self, node: &Node) -> Option<SensitivitySpec> {
        let entries = self.map(node, "sensitivity")?;
        let find = |name: &str| entries.iter().find(|(k, _)| k.name == name);
        for (key, _) in entries {
            if !SENSITIVITY_KEYS.contains(&key.name.as_str()) {
                let hint = suggestion(&key.name, SENSITIVITY_KEYS.iter().copied());
                self.issue(
                    key.span,
                    join("sensitivity", &key.name),
                    format!("unknown key{hint}; a sensitivity block has {}", SENSITIVITY_KEYS.join(", ")),
                );
            }
        }
        let method = match find("method") {
            None => {
                self.issue(
                    node.span,
                    "sensitivity.method",
                    format!("missing: choose one of {}", Method::NAMES.join(", ")),
                );
                None
            }
            Some((_, m)) => match self.text(m, "sensitivity.method").as_deref() {
                Some(name) if Method::from_name(name).is_some() => Method::from_name(name),
                Some(other) => {
                    let hint = suggestion(other, Method::NAMES);
                    self.issue(
                        m.span,
                        "sensitivity.method",
                        format!("`{other}` is not one of oat, morris, sobol{hint}"),
                    );
                    None
                }
                None => None,
            },
        };
        // Keys of one method in another's block are mistakes, not silently ignored.
        let own: &[(&str, Method)] = &[
            ("trajectories", Method::Morris),
            ("levels", Method::Morris),
            ("samples", Method::Sobol),
            ("step", Method::Oat),
        ];
        if let Some(method) = method {
            for (name, m) in own {
                if let Some((key, _)) = find(name)
                    && *m != method
                {
                    self.issue(
                        key.span,
                        join("sensitivity", name),
                        format!("applies to method {} only; this block's method is {}", m.name(), method.name()),
                    );
                }
            }
        }
        let trajectories = match find("trajectories") {
            Some((_, n)) => self.count(n, "sensitivity.trajectories", 2, 10_000, " (sigma needs two trajectories)"),
            None => Some(10),
        };
        let levels = match find("levels") {
            Some((_, n)) => match self.count(n, "sensitivity.levels", 2, 1000, "") {
                Some(p) if p % 2 == 1 => {
                    self.issue(n.span, "sensitivity.levels", format!("{p} levels: Morris's grid needs an even number (Delta = p / (2 (p - 1)) then keeps the points on the grid)"));
                    None
                }
                p => p,
            },
            None => Some(4),
        };
        let samples = match find("samples") {
            Some((_, n)) => self.count(
                n,
                "sensitivity.samples",
                8,
                MAX_SOBOL_SAMPLES,
                " (Sobol' indices need at least 8 samples; the Sobol' sequence used has 2^16 points)",
            ),
            None if method == Some(Method::Sobol) => {
                self.issue(
                    node.span,
                    "sensitivity.samples",
                    "missing: a Sobol' design needs `samples: N` (N (k + 2) cases for k factors)",
                );
                None
            }
            None => Some(0),
        };
        let seed = match find("seed") {
            Some((_, n)) => match n.kind {
                NodeKind::Int(s) if s >= 0 => Some(s as u64),
                _ => {
                    self.issue(
                        n.span,
                        "sensitivity.seed",
                        format!("expected a non-negative integer, found {}", n.kind.describe()),
                    );
                    None
                }
            },
            None => Some(0),
        };
        let output_spans: Vec<Span> = match find("outputs").map(|(_, n)| &n.kind) {
            Some(NodeKind::List(items)) => items.iter().map(|item| item.span).collect(),
            _ => Vec::new(),
        };
        let outputs = match find("outputs") {
            None => Some(None),
            Some((_, n)) => match &n.kind {
                NodeKind::List(items) if !items.is_empty() => {
                    let names: Vec<String> = items
                        .iter()
                        .enumerate()
                        .filter_map(|(i, item)| self.text(item, &format!("sensitivity.outputs[{i}]")))
                        .collect();
                    (names.len() == items.len()).then_some(Some(names))
                }
                NodeKind::List(_) => {
                    self.issue(
                        n.span,
                        "sensitivity.outputs",
                        "the list is empty: name at least one summary, or leave `outputs` out to analyse every numeric summary",
                    );
                    None
                }
                other => {
                    self.issue(
                        n.span,
                        "sensitivity.outputs",
                        format!("expected a list of summary names, found {}", other.describe()),
                    );
                    None
                }
            },
        };
        let step_node = find("step").map(|(_, n)| n);
        let mut factors = Vec::new();
        let mut factors_ok = true;
        match (find("factors"), method) {
            (None, _) => {
                self.issue(node.span, "sensitivity.factors", "missing: list the parameters to vary");
                factors_ok = false;
            }
            (Some(_), None) => factors_ok = false,
            (Some((_, list)), Some(method)) => {
                // One-at-a-time factors may be a list of paths (each moved by `step`).
                let items: Vec<(Key, Option<Node>)> = match &list.kind {
                    NodeKind::Map(m) => m.iter().map(|(k, v)| (k.clone(), Some(v.clone()))).collect(),
                    NodeKind::List(l) if method == Method::Oat => {
                        let mut keys = Vec::new();
                        for (i, item) in l.iter().enumerate() {
                            match &item.kind {
                                NodeKind::Str(s) => keys.push((Key { name: s.clone(), span: item.span }, None)),
                                other => self.issue(
                                    item.span,
                                    format!("sensitivity.factors[{i}]"),
                                    format!("expected a parameter path, found {}", other.describe()),
                                ),
                            }
                        }
                        keys
                    }
                    other => {
                        let what = if method == Method::Oat {
                            "a list of parameter paths or a map"
                        } else {
                            "a map of parameter paths to ranges"
                        };
                        self.issue(
                            list.span,
                            "sensitivity.factors",
                            format!("expected {what}, found {}", other.describe()),
                        );
                        return None;
                    }
                };
                if items.is_empty() {
                    self.issue(list.span, "sensitivity.factors", "no factors given");
                    factors_ok = false;
                }
                for (i, (key, _)) in items.iter().enumerate() {
                    if let Some((first, _)) = items[..i].iter().find(|(k, _)| k.name == key.name) {
                        self.issue(
                            key.span,
                            join("sensitivity.factors", &key.name),
                            format!("listed twice (first on line {}): each factor once", first.span.line),
                        );
                        factors_ok = false;
                    }
                }
                for (key, value) in &items {
                    match self.factor(key, value.as_ref(), method, step_node) {
                        Some(f) => factors.push(f),
                        None => factors_ok = false,
                    }
                }
            }
        }
        let (Some(method), Some(trajectories), Some(levels), Some(samples), Some(seed), Some(outputs)) =
            (method, trajectories, levels, samples, seed, outputs)
        else {
            return None;
        };
        factors_ok.then_some(SensitivitySpec {
            method,
            factors,
            trajectories,
            levels,
            samples,
            seed,
            outputs,
            output_spans,
            span: node.span,
        })
    }

    /// One factor: its path and what it takes under `method`.
    fn factor(&mut self, key: &Key, value: Option<&Node>, method: Method, step: Option<&Node>) -> Option<FactorSpec> {
        let shown = join("sensitivity.factors", &key.name);
        let def = self.dotted(key, &shown)?;
        if def.path == "model" {
            self.issue(
                key.span,
                &shown,
                "the model kind is not a factor: run one sensitivity study per model (`model: track2d` or `track3d`)",
            );
            return None;
        }
        let span = value.map_or(key.span, |v| v.span);
        let levels = match (method, value.map(|v| &v.kind)) {
            (Method::Oat, None | Some(NodeKind::Null)) => match step {
                Some(s) => FactorLevels::Oat(self.step(def, s, "sensitivity.step")?),
                None if matches!(def.kind, Kind::Real { .. }) => FactorLevels::Oat(OatLevels::Relative(0.1)),
                None => {
                    self.issue(key.span, &shown, "is not real-valued: give an absolute `step` or its levels as a list");
                    return None;
                }
            },
            (Method::Oat, Some(NodeKind::List(_))) => {
                let values = self.values(def, value.expect("matched a list"), &shown)?;
                FactorLevels::Oat(OatLevels::Given(values.into_iter().map(|s| s.value).collect()))
            }
            (Method::Oat, Some(NodeKind::Map(m))) if m.len() == 1 && m[0].0.name == "step" => {
                FactorLevels::Oat(self.step(def, &m[0].1, &join(&shown, "step"))?)
            }
            (Method::Oat, Some(other)) => {
                self.issue(
                    span,
                    &shown,
                    format!(
                        "expected nothing (the block's step), `{{step: ...}}` or a list of levels, found {}",
                        other.describe()
                    ),
                );
                return None;
            }
            (_, None | Some(NodeKind::Null)) => {
                self.issue(key.span, &shown, "needs a range `{from, to, scale}` or `values: [...]`");
                return None;
            }
            (_, Some(_)) => FactorLevels::Range(self.factor_range(def, value.expect("matched a value"), &shown)?),
        };
        Some(FactorSpec { path: def.path, levels, span })
    }

    fn cases(&mut self, node: &Node) -> Option<Axis> {
        let NodeKind::List(list) = &node.kind else {
            self.issue(
                node.span,
                "cases",
                format!("expected a list of parameter sets, found {}", node.kind.describe()),
            );
            return None;
        };
        if list.is_empty() {
            self.issue(node.span, "cases", "the list of cases is empty");
            return None;
        }
        let mut alternatives = Vec::new();
        for (i, item) in list.iter().enumerate() {
            let mut settings = Vec::new();
            let shown = format!("cases[{i}]");
            // Dotted keys and nested maps are both accepted.
            if let NodeKind::Map(entries) = &item.kind {
                for (key, child) in entries {
                    if key.name.contains('.') {
                        let s = join(&shown, &key.name);
                        if let Some(def) = self.dotted(key, &s)
                            && let Some(v) = self.value(def, child, &s)
                        {
                            settings.push(Setting { path: def.path, value: v, span: child.span });
                        }
                    } else {
                        let single = Node { span: item.span, kind: NodeKind::Map(vec![(key.clone(), child.clone())]) };
                        self.params(&single, "", &shown, &mut settings);
                    }
                }
            } else {
                self.map(item, &shown);
            }
            alternatives.push(settings);
        }
        Some(Axis { alternatives })
    }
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
            "compare" => spec.compare = r.compare(child),
            "export" => spec.export = r.export(child),
            "cases" => spec.axes.extend(r.cases(child)),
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
    if spec.sensitivity.is_some() || entries.iter().any(|(k, _)| k.name == "sensitivity") {
        for (name, span) in crossed {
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
