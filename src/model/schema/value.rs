//! The values, ranges and kinds of the parameter registry: what a parameter accepts, and the
//! entry ([`ParamDef`]) that reads and writes it in a case.

use crate::model::CaseConfig;
use crate::model::track::Zone;
use crate::model::units::Dimension;

/// A parameter value after unit conversion (SI).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i64),
    Text(String),
    Texts(Vec<String>),
    Zones(Vec<Zone>),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Int(v) => write!(f, "{v}"),
            Value::Text(s) => f.write_str(s),
            Value::Texts(v) => write!(f, "[{}]", v.join(", ")),
            Value::Zones(z) => {
                let parts: Vec<String> =
                    z.iter().map(|z| format!("{{from: {}, to: {}, factor: {}}}", z.from, z.to, z.factor)).collect();
                write!(f, "[{}]", parts.join(", "))
            }
        }
    }
}

/// One end of an allowed interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Unbounded,
    Inclusive(f64),
    Exclusive(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: Bound,
    pub max: Bound,
}

impl Range {
    pub const POSITIVE: Range = Range { min: Bound::Exclusive(0.0), max: Bound::Unbounded };
    pub const NON_NEGATIVE: Range = Range { min: Bound::Inclusive(0.0), max: Bound::Unbounded };

    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.min {
            Bound::Unbounded => true,
            Bound::Inclusive(m) => v >= m,
            Bound::Exclusive(m) => v > m,
        };
        let hi = match self.max {
            Bound::Unbounded => true,
            Bound::Inclusive(m) => v <= m,
            Bound::Exclusive(m) => v < m,
        };
        (v.is_finite() || matches!(self.max, Bound::Inclusive(m) if m == v)) && lo && hi
    }
}

impl Range {
    /// The range as `study params` shows it: its bounds times `scale`, readable.
    pub fn shown(&self, scale: f64) -> String {
        use crate::model::units::readable;
        let lo = match self.min {
            Bound::Unbounded => "(-inf, ".to_string(),
            Bound::Inclusive(m) => format!("[{}, ", readable(m * scale)),
            Bound::Exclusive(m) => format!("({}, ", readable(m * scale)),
        };
        let hi = match self.max {
            Bound::Unbounded => "inf)".to_string(),
            Bound::Inclusive(m) => format!("{}]", readable(m * scale)),
            Bound::Exclusive(m) => format!("{})", readable(m * scale)),
        };
        lo + &hi
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.min {
            Bound::Unbounded => write!(f, "(-inf, ")?,
            Bound::Inclusive(m) => write!(f, "[{m}, ")?,
            Bound::Exclusive(m) => write!(f, "({m}, ")?,
        }
        match self.max {
            Bound::Unbounded => write!(f, "inf)"),
            Bound::Inclusive(m) => write!(f, "{m}]"),
            Bound::Exclusive(m) => write!(f, "{m})"),
        }
    }
}

/// The type of a parameter and what it accepts.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    Real {
        dim: Dimension,
        range: Range,
    },
    Int {
        range: Range,
    },
    Choice(&'static [&'static str]),
    ChoiceList(&'static [&'static str]),
    /// A list of `{from, to, factor}` maps (lengths in m).
    Zones,
    /// A file path, relative to the study file.
    File,
}

impl Kind {
    /// Unit and range as shown to users.
    /// Unit and allowed range as a person reads them: in the dimension's engineering unit
    /// ([`crate::model::units::Dimension::display_unit`]), or in SI with `si`.
    pub fn describe_shown(&self, si: bool) -> (String, String) {
        match self {
            Kind::Real { dim, range } if !si => {
                let u = dim.display_unit();
                (u.unit.to_string(), range.shown(u.scale))
            }
            _ => self.describe(),
        }
    }

    /// A value of this kind as a person reads it (engineering unit, or SI with `si`).
    pub fn shown(&self, value: &Value, si: bool) -> String {
        use crate::model::units::readable;
        match (self, value) {
            (Kind::Real { dim, .. }, Value::Real(x)) => readable(x * if si { 1.0 } else { dim.display_unit().scale }),
            (_, v) => v.to_string(),
        }
    }

    /// The unit a value of this kind is shown in (empty for numbers without one).
    pub fn shown_unit(&self, si: bool) -> &'static str {
        match self {
            Kind::Real { dim, .. } if *dim != crate::model::units::Dimension::NONE => {
                if si {
                    dim.si_unit()
                } else {
                    dim.display_unit().unit
                }
            }
            _ => "",
        }
    }

    pub fn describe(&self) -> (String, String) {
        match self {
            Kind::Real { dim, range } => (dim.si_unit().to_string(), range.to_string()),
            Kind::Int { range } => ("integer".into(), range.to_string()),
            Kind::Choice(c) => ("choice".into(), c.join(" | ")),
            Kind::File => ("path".into(), "a file".into()),
            Kind::ChoiceList(c) => ("list".into(), format!("subset of {}", c.join(", "))),
            Kind::Zones => ("zones".into(), "list of {from: m, to: m, factor: > 0}".into()),
        }
    }
}

/// A registry entry: the dotted path a study sets, what it accepts, its meaning, and how it
/// is read from and written to a case.
pub struct ParamDef {
    pub path: &'static str,
    pub kind: Kind,
    pub doc: &'static str,
    pub get: fn(&CaseConfig) -> Value,
    pub set: fn(&mut CaseConfig, Value),
}
