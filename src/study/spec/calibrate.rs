//! Reading the `calibrate:` block: the parameters to fit with their bounds, the data sets to fit
//! them to, and the fit's settings (thesis Further Work, chapter 6: the model "tuned with
//! respect to real life experimental data").

use super::*;
use crate::analysis::receptance::Response;
use crate::model::analyses::Excitation;
use crate::model::measurement::MeasuredKind;

/// The keys of the `calibrate:` block.
pub const CALIBRATE_KEYS: &[&str] = &["parameters", "data", "starts", "max_iterations", "seed"];

/// The keys of a data set, and of which kinds.
const DATA_KEYS: &[&str] = &[
    "kind",
    "file",
    "from_study",
    "case",
    "response",
    "excitation",
    "f_min",
    "f_max",
    "x_min",
    "x_max",
    "wheelset",
    "speed",
    "weight",
];

/// The most starts of a calibration.
pub const MAX_STARTS: i64 = 256;

/// A parameter a calibration fits: its path, bounds (SI), scale and first start.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedSpec {
    pub path: &'static str,
    pub from: f64,
    pub to: f64,
    /// Fitted in ln p (the default for positive bounds).
    pub log: bool,
    /// The first start (the base value unless given).
    pub initial: Option<f64>,
    pub span: Span,
}

/// Where a data set's values come from.
#[derive(Debug, Clone, PartialEq)]
pub enum DataSource {
    /// A measurement file, relative to the study file.
    File(String),
    /// Case `case` of the results folder `folder` (relative to the study file): another model's
    /// computed response as the measurement, for fine-tuning one model from another.
    Study { folder: String, case: usize },
}

/// One data set of the `calibrate.data` list.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSpec {
    /// Its place in the `calibrate.data` list, from 0.
    pub index: usize,
    pub kind: MeasuredKind,
    pub source: DataSource,
    /// A receptance's response (default `rail_direct`) and excitation.
    pub response: Response,
    pub excitation: Option<Excitation>,
    /// `f_min`/`f_max` [Hz] of a receptance or a contact force.
    pub band: (Option<f64>, Option<f64>),
    /// `x_min`/`x_max` [m] of a track stiffness or a contact force (the wheel's position).
    pub window: (Option<f64>, Option<f64>),
    /// A contact force's wheelset, from 1 (default 1).
    pub wheelset: usize,
    /// A contact force's speed as measured [m/s] (required: it must be the model's).
    pub speed: Option<f64>,
    pub weight: f64,
    /// Where the data set is in the file, and where its source is.
    pub span: Span,
    pub source_span: Span,
}

/// The `calibrate:` block, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrateSpec {
    pub parameters: Vec<FittedSpec>,
    pub data: Vec<DataSpec>,
    pub starts: usize,
    pub max_iterations: usize,
    pub seed: u32,
    /// Every parameter and data set was read (else the file's issues say why some are missing,
    /// and the count of data points is not checked).
    pub complete: bool,
    pub span: Span,
}

impl Reader {
    pub(super) fn calibrate(&mut self, node: &Node) -> Option<CalibrateSpec> {
        let entries = self.map(node, "calibrate")?;
        let find = |name: &str| entries.iter().find(|(k, _)| k.name == name).map(|(_, v)| v);
        for (key, _) in entries {
            if !CALIBRATE_KEYS.contains(&key.name.as_str()) {
                let hint = suggestion(&key.name, CALIBRATE_KEYS.iter().copied());
                self.issue(
                    key.span,
                    join("calibrate", &key.name),
                    format!("unknown key{hint}; a calibrate block has {}", CALIBRATE_KEYS.join(", ")),
                );
            }
        }
        let parameters = match find("parameters") {
            Some(p) => self.fitted(p),
            None => {
                self.issue(node.span, "calibrate.parameters", "missing: list the parameters to fit with their bounds");
                None
            }
        };
        let data = match find("data") {
            Some(d) => self.data_sets(d),
            None => {
                self.issue(node.span, "calibrate.data", "missing: list the data sets to fit to");
                None
            }
        };
        let starts = match find("starts") {
            Some(n) => self.count(n, "calibrate.starts", 1, MAX_STARTS, " (the initial point and a Sobol' design)"),
            None => Some(4),
        };
        let max_iterations = match find("max_iterations") {
            Some(n) => self.count(n, "calibrate.max_iterations", 1, 10_000, " (per start)"),
            None => Some(100),
        };
        let seed = match find("seed") {
            Some(n) => self.count(n, "calibrate.seed", 0, i64::from(u32::MAX), "").map(|s| s as u32),
            None => Some(0),
        };
        // What could be read is kept (a wrong setting is an issue already), so that the planner
        // reports the problems of the parameters and data sets that were readable too.
        let (Some(parameters), Some(data)) = (parameters, data) else { return None };
        let listed = |name: &str| match find(name).map(|n| &n.kind) {
            Some(NodeKind::Map(m)) => m.len(),
            Some(NodeKind::List(l)) => l.len(),
            _ => 0,
        };
        let complete = parameters.len() == listed("parameters") && data.len() == listed("data");
        Some(CalibrateSpec {
            parameters,
            data,
            starts: starts.unwrap_or(4),
            max_iterations: max_iterations.unwrap_or(100),
            seed: seed.unwrap_or(0),
            complete,
            span: node.span,
        })
    }

    /// `calibrate.parameters`: a map of real-valued parameter paths to `{from, to, scale,
    /// initial}`, each path once.
    fn fitted(&mut self, node: &Node) -> Option<Vec<FittedSpec>> {
        let NodeKind::Map(entries) = &node.kind else {
            self.issue(
                node.span,
                "calibrate.parameters",
                format!("expected a map of parameter paths to bounds {{from, to}}, found {}", node.kind.describe()),
            );
            return None;
        };
        if entries.is_empty() {
            self.issue(node.span, "calibrate.parameters", "no parameters given");
            return None;
        }
        let mut out = Vec::new();
        for (i, (key, child)) in entries.iter().enumerate() {
            let shown = join("calibrate.parameters", &key.name);
            if let Some((first, _)) = entries[..i].iter().find(|(k, _)| k.name == key.name) {
                self.issue(
                    key.span,
                    &shown,
                    format!("listed twice (first on line {}): each parameter once", first.span.line),
                );
                continue;
            }
            out.extend(self.fitted_one(key, child, &shown));
        }
        Some(out)
    }

    fn fitted_one(&mut self, key: &Key, node: &Node, shown: &str) -> Option<FittedSpec> {
        let def = self.dotted(key, shown)?;
        let Kind::Real { dim, .. } = def.kind else {
            self.issue(
                key.span,
                shown,
                format!("`{}` is not real-valued: a calibration fits continuous parameters only", def.path),
            );
            return None;
        };
        let entries = self.map(node, shown)?;
        let (mut from, mut to, mut log, mut initial) = (None, None, None, None);
        let start = self.issues.len();
        for (k, child) in entries {
            let p = join(shown, &k.name);
            match k.name.as_str() {
                "from" | "to" | "initial" => {
                    if dim != Dimension::NONE && matches!(child.kind, NodeKind::Int(_) | NodeKind::Float(_)) {
                        self.issue(
                            child.span,
                            p,
                            format!(
                                "a calibrated parameter's bounds need their unit: a bare number would be read as {dim}; write it with a unit of {dim}'s dimension (e.g. `20 MN/m`, `25 MN/m^3`)"
                            ),
                        );
                        continue;
                    }
                    if let Some(Value::Real(v)) = self.value(def, child, &p) {
                        let slot = match k.name.as_str() {
                            "from" => &mut from,
                            "to" => &mut to,
                            _ => &mut initial,
                        };
                        *slot = Some((v, child.span));
                    }
                }
                "scale" => log = self.log_scale(child, &p).map(|l| (l, child.span)),
                other => {
                    let hint = suggestion(other, ["from", "to", "scale", "initial"]);
                    self.issue(
                        k.span,
                        p,
                        format!("unknown key{hint}; a calibrated parameter has from, to, scale, initial"),
                    );
                }
            }
        }
        if self.issues.len() > start {
            return None;
        }
        let (Some((a, _)), Some((b, to_span))) = (from, to) else {
            self.issue(node.span, shown, "a calibrated parameter needs its bounds `from` and `to`");
            return None;
        };
        if a >= b {
            self.issue(to_span, join(shown, "to"), format!("`from` ({a} {dim}) must be below `to` ({b} {dim})"));
            return None;
        }
        if let Some((x, span)) = initial
            && !(a..=b).contains(&x)
        {
            self.issue(span, join(shown, "initial"), format!("{x} {dim} is outside the bounds [{a}, {b}] {dim}"));
            return None;
        }
        let log = match log {
            Some((true, span)) if a <= 0.0 => {
                self.issue(
                    span,
                    join(shown, "scale"),
                    format!("a log scale needs positive bounds; `from` is {a} {dim}"),
                );
                return None;
            }
            Some((l, _)) => l,
            None => a > 0.0,
        };
        Some(FittedSpec { path: def.path, from: a, to: b, log, initial: initial.map(|(x, _)| x), span: key.span })
    }

    /// `calibrate.data`: a non-empty list of data sets.
    fn data_sets(&mut self, node: &Node) -> Option<Vec<DataSpec>> {
        let NodeKind::List(items) = &node.kind else {
            self.issue(
                node.span,
                "calibrate.data",
                format!("expected a list of data sets {{kind, file, ...}}, found {}", node.kind.describe()),
            );
            return None;
        };
        if items.is_empty() {
            self.issue(node.span, "calibrate.data", "the list is empty: give at least one data set");
            return None;
        }
        Some(items.iter().enumerate().filter_map(|(i, item)| self.data_set(item, i)).collect())
    }

    fn data_set(&mut self, node: &Node, index: usize) -> Option<DataSpec> {
        let shown = &format!("calibrate.data[{index}]");
        let entries = self.map(node, shown)?;
        let find = |name: &str| entries.iter().find(|(k, _)| k.name == name);
        let start = self.issues.len();
        for (key, _) in entries {
            if !DATA_KEYS.contains(&key.name.as_str()) {
                let hint = suggestion(&key.name, DATA_KEYS.iter().copied());
                self.issue(
                    key.span,
                    join(shown, &key.name),
                    format!("unknown key{hint}; a data set has {}", DATA_KEYS.join(", ")),
                );
            }
        }
        let kind = match find("kind") {
            None => {
                let names = MeasuredKind::NAMES.join(", ");
                self.issue(node.span, join(shown, "kind"), format!("missing: one of {names}"));
                None
            }
            Some((_, k)) => self.named(k, &join(shown, "kind"), MeasuredKind::NAMES, MeasuredKind::from_name),
        };
        let source = self.data_source(node, shown, &find);
        // The keys of the other kind are mistakes, not ignored.
        if let Some(kind) = kind {
            let foreign: &[&str] = match kind {
                MeasuredKind::Receptance => &["x_min", "x_max", "wheelset", "speed"],
                MeasuredKind::TrackStiffness => &["response", "excitation", "f_min", "f_max", "wheelset", "speed"],
                MeasuredKind::ContactForce => &["response", "excitation"],
                MeasuredKind::Modes => &["response", "excitation", "x_min", "x_max", "wheelset", "speed"],
            };
            for name in foreign {
                if let Some((key, _)) = find(name) {
                    self.issue(
                        key.span,
                        join(shown, name),
                        format!("does not apply to a data set of kind {}", kind.name()),
                    );
                }
            }
        }
        let response = match find("response") {
            None => Some(Response::RailDirect),
            Some((_, r)) => self.named(r, &join(shown, "response"), Response::NAMES, Response::from_name),
        };
        let excitation = find("excitation")
            .and_then(|(_, e)| self.named(e, &join(shown, "excitation"), Excitation::NAMES, Excitation::from_name));
        if kind == Some(MeasuredKind::Receptance) && find("excitation").is_none() {
            self.issue(
                node.span,
                join(shown, "excitation"),
                format!("missing: where the receptance was excited, one of {}", Excitation::NAMES.join(", ")),
            );
        }
        let bound = |r: &mut Self, name: &str, dim: Dimension| -> Option<f64> {
            let (_, n) = find(name)?;
            let p = join(shown, name);
            match convert(Kind::Real { dim, range: schema::Range::NON_NEGATIVE }, n) {
                Ok(Value::Real(v)) if v >= 0.0 => Some(v),
                Ok(_) => {
                    r.issue(n.span, p, "must not be negative");
                    None
                }
                Err(m) => {
                    r.issue(n.span, p, m);
                    None
                }
            }
        };
        let pair = |r: &mut Self, lo_key: &str, hi_key: &str, dim: Dimension| {
            let pair = (bound(r, lo_key, dim), bound(r, hi_key, dim));
            if let (Some(a), Some(b)) = pair
                && a >= b
            {
                let span = find(hi_key).map_or(node.span, |(_, n)| n.span);
                r.issue(
                    span,
                    join(shown, hi_key),
                    format!("`{lo_key}` ({a} {dim}) must be below `{hi_key}` ({b} {dim})"),
                );
            }
            pair
        };
        let band = pair(self, "f_min", "f_max", Dimension::FREQUENCY);
        let window = pair(self, "x_min", "x_max", Dimension::LENGTH);
        let wheelset = match find("wheelset") {
            None => 1,
            Some((_, n)) => {
                self.count(n, &join(shown, "wheelset"), 1, 1000, " (from 1, the leading wheelset)").unwrap_or(1)
            }
        };
        let speed = find("speed").and_then(|(_, n)| {
            match convert(Kind::Real { dim: Dimension::SPEED, range: schema::Range::POSITIVE }, n) {
                Ok(Value::Real(v)) if v > 0.0 => Some(v),
                Ok(_) => {
                    self.issue(n.span, join(shown, "speed"), "must be positive");
                    None
                }
                Err(m) => {
                    self.issue(n.span, join(shown, "speed"), m);
                    None
                }
            }
        });
        if kind == Some(MeasuredKind::ContactForce) {
            if find("speed").is_none() {
                self.issue(node.span, join(shown, "speed"), "missing: the speed the force was measured at (e.g. `speed: 250 km/h`), which must be the model's `vehicle.speed`");
            }
            for key in ["f_min", "f_max"] {
                if find(key).is_none() {
                    self.issue(node.span, join(shown, key), "missing: a contact force is compared in one-third-octave bands between `f_min` and `f_max` (e.g. 20 Hz and 500 Hz)");
                }
            }
        }
        let weight = match find("weight") {
            None => Some(1.0),
            Some((_, w)) => match w.kind {
                NodeKind::Int(i) if i > 0 => Some(i as f64),
                NodeKind::Float(x) if x > 0.0 && x.is_finite() => Some(x),
                _ => {
                    self.issue(
                        w.span,
                        join(shown, "weight"),
                        format!("expected a positive number, found {}", w.kind.describe()),
                    );
                    None
                }
            },
        };
        if self.issues.len() > start {
            return None;
        }
        let (Some(kind), Some((source, source_span)), Some(response), Some(weight)) = (kind, source, response, weight)
        else {
            return None;
        };
        Some(DataSpec {
            index,
            kind,
            source,
            response,
            excitation,
            band,
            window,
            wheelset,
            speed,
            weight,
            span: node.span,
            source_span,
        })
    }

    /// A text that must be one of `names`, as `from_name` reads it; else a located issue with
    /// the nearest name.
    fn named<T>(&mut self, node: &Node, shown: &str, names: &[&str], from_name: fn(&str) -> Option<T>) -> Option<T> {
        let name = self.text(node, shown)?;
        let found = from_name(&name);
        if found.is_none() {
            let hint = suggestion(&name, names.iter().copied());
            self.issue(node.span, shown, format!("`{name}` is not one of {}{hint}", names.join(", ")));
        }
        found
    }

    /// A data set's `file`, or `from_study` with its `case`.
    fn data_source<'n>(
        &mut self,
        node: &Node,
        shown: &str,
        find: &dyn Fn(&str) -> Option<&'n (Key, Node)>,
    ) -> Option<(DataSource, Span)> {
        match (find("file"), find("from_study"), find("case")) {
            (Some((_, f)), None, None) => {
                let name = self.text(f, &join(shown, "file"))?;
                if name.trim().is_empty() {
                    self.issue(f.span, join(shown, "file"), "the file name is empty");
                    return None;
                }
                Some((DataSource::File(name), f.span))
            }
            (None, Some((_, s)), Some((_, c))) => {
                let folder = self.text(s, &join(shown, "from_study"))?;
                let case = self.count(c, &join(shown, "case"), 0, i64::MAX, " (the case index of that study)")?;
                Some((DataSource::Study { folder, case }, s.span))
            }
            (None, Some((_, s)), None) => {
                self.issue(s.span, join(shown, "case"), "missing: `from_study` needs the `case` (its index) to fit to");
                None
            }
            (Some(_), Some((key, _)), _) => {
                self.issue(key.span, join(shown, "from_study"), "give `file` or `from_study`, not both");
                None
            }
            (Some(_), None, Some((key, _))) => {
                self.issue(key.span, join(shown, "case"), "applies to `from_study` only");
                None
            }
            (None, None, _) => {
                self.issue(
                    node.span,
                    join(shown, "file"),
                    "missing: a data set needs a measurement `file` (or `from_study` and `case`)",
                );
                None
            }
        }
    }
}
