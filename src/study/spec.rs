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

use super::error::{Span, SpecIssue};
use super::yaml::{Key, Node, NodeKind};
use crate::model::schema::{self, Kind, ParamDef, Value};
use crate::model::track2d::Zone;
use crate::model::units::{Dimension, parse_quantity};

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
    pub span: Span,
}

const TOP_KEYS: &[&str] = &["study", "description", "model", "base", "analyses", "grid", "zip", "cases"];

/// Collects issues while reading.
struct Reader {
    issues: Vec<SpecIssue>,
}

fn suggestion<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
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

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() { key.to_string() } else { format!("{prefix}.{key}") }
}

impl Reader {
    fn issue(&mut self, span: Span, path: impl Into<String>, message: impl Into<String>) {
        self.issues.push(SpecIssue { span, path: path.into(), message: message.into() });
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
            } else if schema::PARAMS.iter().any(|p| p.path.starts_with(&format!("{path}."))) {
                self.params(child, &path, &shown, out);
            } else {
                let siblings: Vec<&str> = schema::PARAMS
                    .iter()
                    .filter_map(|p| p.path.strip_prefix(prefix).map(|r| r.trim_start_matches('.')))
                    .filter_map(|r| r.split('.').next())
                    .collect();
                let hint = suggestion(&key.name, siblings.iter().copied().chain(schema::PARAMS.iter().map(|p| p.path)));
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
            let hint = suggestion(&key.name, schema::PARAMS.iter().map(|p| p.path));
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
                "scale" => match self.text(child, &p).as_deref() {
                    Some("linear") => log = false,
                    Some("log") => log = true,
                    Some(other) => self.issue(child.span, p, format!("`{other}` is not one of linear, log")),
                    None => {}
                },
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
    let mut spec =
        StudySpec { name: String::new(), base: Vec::new(), analyses: Vec::new(), axes: Vec::new(), span: doc.span };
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
            "grid" => spec.axes.extend(r.grid(child)),
            "zip" => spec.axes.extend(r.zip(child)),
            "cases" => spec.axes.extend(r.cases(child)),
            other => {
                let hint = suggestion(other, TOP_KEYS.iter().copied());
                r.issue(key.span, other, format!("unknown key{hint}; a study has {}", TOP_KEYS.join(", ")));
            }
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
