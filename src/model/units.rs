//! Physical dimensions and the parsing of quantities with units ("40 kN/mm", "100 MN/m^3").
//!
//! Internally everything is SI. A dimension is a vector of exponents of kg, m and s, stored
//! in halves so that the Hertz constant's N/m^1.5 is exact.

use std::fmt;

/// Exponents (times two) of kg, m and s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Dimension {
    kg2: i32,
    m2: i32,
    s2: i32,
}

impl Dimension {
    const fn new(kg: i32, m: i32, s: i32) -> Self {
        Dimension { kg2: 2 * kg, m2: 2 * m, s2: 2 * s }
    }
    pub const NONE: Dimension = Dimension::new(0, 0, 0);
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1);
    pub const TIME: Dimension = Dimension::new(0, 0, 1);
    pub const SPEED: Dimension = Dimension::new(0, 1, -1);
    pub const MASS: Dimension = Dimension::new(1, 0, 0);
    pub const FORCE: Dimension = Dimension::new(1, 1, -2);
    /// N/m
    pub const STIFFNESS: Dimension = Dimension::new(1, 0, -2);
    /// N s/m
    pub const DAMPING: Dimension = Dimension::new(1, 0, -1);
    /// N/m^3 (bed modulus)
    pub const BED_MODULUS: Dimension = Dimension::new(1, -2, -2);
    /// N s/m^3
    pub const BED_DAMPING: Dimension = Dimension::new(1, -2, -1);
    /// N m^2
    pub const BENDING_STIFFNESS: Dimension = Dimension::new(1, 3, -2);
    /// kg/m
    pub const MASS_PER_LENGTH: Dimension = Dimension::new(1, -1, 0);
    /// kg m (rotary inertia per unit length)
    pub const ROTARY_INERTIA_PER_LENGTH: Dimension = Dimension::new(1, 1, 0);
    /// kg m^2
    pub const MOMENT_OF_INERTIA: Dimension = Dimension::new(1, 2, 0);
    /// Pa (elastic modulus)
    pub const PRESSURE: Dimension = Dimension::new(1, -1, -2);
    /// kg/m^3
    pub const DENSITY: Dimension = Dimension::new(1, -3, 0);
    /// N m per radian (torsional spring)
    pub const TORSIONAL_STIFFNESS: Dimension = Dimension::new(1, 2, -2);
    /// N/m^1.5 (Hertz constant)
    pub const HERTZ_CONSTANT: Dimension = Dimension { kg2: 2, m2: -1, s2: -4 };

    fn mul(self, o: Dimension, power2: i32) -> Dimension {
        // power2 is the exponent of `o` times two.
        Dimension {
            kg2: self.kg2 + o.kg2 * power2 / 2,
            m2: self.m2 + o.m2 * power2 / 2,
            s2: self.s2 + o.s2 * power2 / 2,
        }
    }

    /// The SI unit written out, e.g. `N/m^3`; used in messages and docs.
    pub fn si_unit(self) -> &'static str {
        const NAMED: &[(Dimension, &str)] = &[
            (Dimension::NONE, "-"),
            (Dimension::LENGTH, "m"),
            (Dimension::FREQUENCY, "Hz"),
            (Dimension::TIME, "s"),
            (Dimension::SPEED, "m/s"),
            (Dimension::MASS, "kg"),
            (Dimension::FORCE, "N"),
            (Dimension::STIFFNESS, "N/m"),
            (Dimension::DAMPING, "N s/m"),
            (Dimension::BED_MODULUS, "N/m^3"),
            (Dimension::BED_DAMPING, "N s/m^3"),
            (Dimension::BENDING_STIFFNESS, "N m^2"),
            (Dimension::MASS_PER_LENGTH, "kg/m"),
            (Dimension::ROTARY_INERTIA_PER_LENGTH, "kg m"),
            (Dimension::MOMENT_OF_INERTIA, "kg m^2"),
            (Dimension::HERTZ_CONSTANT, "N/m^1.5"),
            (Dimension::PRESSURE, "Pa"),
            (Dimension::DENSITY, "kg/m^3"),
            (Dimension::TORSIONAL_STIFFNESS, "N m/rad"),
        ];
        NAMED.iter().find(|(d, _)| *d == self).map(|(_, s)| *s).unwrap_or("(derived SI unit)")
    }
}

/// How a person reads a quantity: its engineering unit, written as a study file accepts it,
/// and the factor from SI (shown = SI value x `scale`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub unit: &'static str,
    pub scale: f64,
}

impl Dimension {
    /// The engineering unit values of this dimension are printed in (`study params`, `study
    /// plan`): MN/m for pads and track stiffness, MN/m^3 for the bed modulus, kN s/m and
    /// kN s/m^3 for damping, kN for forces, km/h for speeds, MN m^2 for bending stiffness,
    /// GPa for moduli, kN m/rad for torsional stiffness; SI for the others.
    pub fn display_unit(self) -> DisplayUnit {
        const SHOWN: &[(Dimension, &str, f64)] = &[
            (Dimension::STIFFNESS, "MN/m", 1e-6),
            (Dimension::BED_MODULUS, "MN/m^3", 1e-6),
            (Dimension::DAMPING, "kN s/m", 1e-3),
            (Dimension::BED_DAMPING, "kN s/m^3", 1e-3),
            (Dimension::FORCE, "kN", 1e-3),
            (Dimension::SPEED, "km/h", 3.6),
            (Dimension::BENDING_STIFFNESS, "MN m^2", 1e-6),
            (Dimension::PRESSURE, "GPa", 1e-9),
            (Dimension::TORSIONAL_STIFFNESS, "kN m/rad", 1e-3),
        ];
        SHOWN
            .iter()
            .find(|(d, _, _)| *d == self)
            .map_or(DisplayUnit { unit: self.si_unit(), scale: 1.0 }, |&(_, unit, scale)| DisplayUnit { unit, scale })
    }
}

/// A number as a person reads it: rounded to 12 significant digits, so that float noise
/// (110000000.00000001, 0.27872210000000003) is not shown, in the shortest form that gives
/// those digits back.
pub fn readable(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    let plain = format!("{rounded}");
    // Very large or small magnitudes read better in exponent form.
    if rounded.abs() >= 1e15 || rounded.abs() < 1e-5 { format!("{rounded:e}") } else { plain }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.si_unit())
    }
}

/// Why a quantity could not be read.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitError {
    NotANumber(String),
    UnknownUnit(String),
    WrongDimension { found: Dimension, expected: Dimension },
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::NotANumber(s) => write!(f, "`{s}` is not a number with an optional unit"),
            UnitError::UnknownUnit(u) => write!(f, "unknown unit `{u}`"),
            UnitError::WrongDimension { found, expected } => {
                write!(f, "the unit has dimension {found}, expected {expected}")
            }
        }
    }
}

/// Base symbols: (symbol, factor to SI, dimension).
const SYMBOLS: &[(&str, f64, Dimension)] = &[
    ("m", 1.0, Dimension::LENGTH),
    ("g", 1e-3, Dimension::MASS),
    ("t", 1e3, Dimension::MASS),
    ("s", 1.0, Dimension::TIME),
    ("min", 60.0, Dimension::TIME),
    ("h", 3600.0, Dimension::TIME),
    ("N", 1.0, Dimension::FORCE),
    ("Pa", 1.0, Dimension::new(1, -1, -2)),
    ("Hz", 1.0, Dimension::FREQUENCY),
    ("rad", 1.0, Dimension::NONE),
];

const PREFIXES: &[(&str, f64)] =
    &[("G", 1e9), ("M", 1e6), ("k", 1e3), ("c", 1e-2), ("m", 1e-3), ("u", 1e-6), ("µ", 1e-6), ("n", 1e-9)];

fn symbol(s: &str) -> Option<(f64, Dimension)> {
    if let Some(&(_, f, d)) = SYMBOLS.iter().find(|(sym, _, _)| *sym == s) {
        return Some((f, d));
    }
    PREFIXES.iter().find_map(|(p, pf)| {
        let rest = s.strip_prefix(p)?;
        SYMBOLS.iter().find(|(sym, _, _)| *sym == rest).map(|&(_, f, d)| (pf * f, d))
    })
}

/// One factor such as `m^3`, `kN` or `s^-1`: its SI factor and dimension.
fn factor(token: &str) -> Result<(f64, Dimension), UnitError> {
    let unknown = || UnitError::UnknownUnit(token.to_string());
    let (sym, power) = match token.split_once('^') {
        Some((s, p)) => (s, p.parse::<f64>().map_err(|_| unknown())?),
        None => (token, 1.0),
    };
    let power2 = (power * 2.0).round();
    if (power2 - power * 2.0).abs() > 1e-12 {
        return Err(unknown());
    }
    let (f, d) = symbol(sym).ok_or_else(unknown)?;
    Ok((f.powf(power), Dimension::NONE.mul(d, power2 as i32)))
}

/// Parses a unit expression: factors separated by spaces or `*`, with at most one `/`
/// after which every factor is in the denominator (`kN s/m`, `MN/m^3`, `km/h`).
pub fn parse_unit(expr: &str) -> Result<(f64, Dimension), UnitError> {
    let (num, den) = match expr.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (expr, None),
    };
    if den.is_some_and(|d| d.contains('/')) {
        return Err(UnitError::UnknownUnit(expr.to_string()));
    }
    let mut scale = 1.0;
    let mut dim = Dimension::NONE;
    for (part, sign) in [(num, 1), (den.unwrap_or(""), -1)] {
        for token in part.split(|c: char| c.is_whitespace() || c == '*' || c == '·').filter(|t| !t.is_empty()) {
            let (f, d) = factor(token)?;
            scale *= if sign > 0 { f } else { 1.0 / f };
            dim = dim.mul(d, 2 * sign);
        }
    }
    Ok((scale, dim))
}

/// Parses `"<number> [unit]"` into SI and checks the dimension. A bare number is SI.
pub fn parse_quantity(text: &str, expected: Dimension) -> Result<f64, UnitError> {
    let text = text.trim();
    let split = text
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit() || c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E' || c == '_')
                || ((c == 'e' || c == 'E')
                    && !text[i + 1..].starts_with(|n: char| n.is_ascii_digit() || n == '-' || n == '+'))
        })
        .map(|(i, _)| i)
        .unwrap_or(text.len());
    let (number, unit) = text.split_at(split);
    let value: f64 = number.replace('_', "").parse().map_err(|_| UnitError::NotANumber(text.to_string()))?;
    let unit = unit.trim();
    if unit.is_empty() {
        return Ok(value);
    }
    let (scale, dim) = parse_unit(unit)?;
    if dim != expected {
        return Err(UnitError::WrongDimension { found: dim, expected });
    }
    Ok(value * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    /// The quantities of the thesis's Table 3.1 and the bundled studies, written as engineers
    /// write them, convert to SI within round-off.
    #[test]
    fn engineering_quantities_convert_to_si() {
        let cases = [
            ("100 MN/m^3", Dimension::BED_MODULUS, 100e6),
            ("40 kN/mm", Dimension::STIFFNESS, 40e6),
            ("10 kN s/m", Dimension::DAMPING, 10e3),
            ("250 km/h", Dimension::SPEED, 250.0 / 3.6),
            ("0.65 m", Dimension::LENGTH, 0.65),
            ("1500 Hz", Dimension::FREQUENCY, 1500.0),
            ("6.4 MN m^2", Dimension::BENDING_STIFFNESS, 6.4e6),
            ("93 GN/m^1.5", Dimension::HERTZ_CONSTANT, 93e9),
            ("82 kN s/m^3", Dimension::BED_DAMPING, 82e3),
            ("60 kg/m", Dimension::MASS_PER_LENGTH, 60.0),
            ("17 t", Dimension::MASS, 17e3),
            ("2.5e7", Dimension::STIFFNESS, 2.5e7),
            ("1e-3 m", Dimension::LENGTH, 1e-3),
            ("37.5 GPa", Dimension::PRESSURE, 37.5e9),
            ("2416.7 kg/m^3", Dimension::DENSITY, 2416.7),
            ("50 kN m/rad", Dimension::TORSIONAL_STIFFNESS, 50e3),
        ];
        for (text, dim, si) in cases {
            let v = parse_quantity(text, dim).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(close(v, si), "{text}: {v} != {si}");
        }
    }

    #[test]
    fn wrong_dimension_and_unknown_unit_are_rejected() {
        assert_eq!(
            parse_quantity("40 MN", Dimension::STIFFNESS),
            Err(UnitError::WrongDimension { found: Dimension::FORCE, expected: Dimension::STIFFNESS })
        );
        assert!(matches!(parse_quantity("40 furlongs", Dimension::LENGTH), Err(UnitError::UnknownUnit(_))));
        assert!(matches!(parse_quantity("abc", Dimension::LENGTH), Err(UnitError::NotANumber(_))));
    }
}

#[cfg(test)]
mod display_tests {
    use super::*;

    /// Float noise is not shown; the engineering units scale SI values.
    #[test]
    fn readable_numbers_in_engineering_units() {
        assert_eq!(readable(110000000.00000001), "110000000");
        assert_eq!(readable(0.27872210000000003), "0.2787221");
        assert_eq!(readable(90200.00000000001), "90200");
        assert_eq!(readable(250.0 / 3.6 * 3.6), "250");
        assert_eq!(readable(2e-5), "0.00002");
        assert_eq!(readable(3e-9), "3e-9");
        let u = Dimension::BED_MODULUS.display_unit();
        assert_eq!((u.unit, readable(1e8 * u.scale)), ("MN/m^3", "100".to_string()));
        assert_eq!(Dimension::LENGTH.display_unit(), DisplayUnit { unit: "m", scale: 1.0 });
    }
}
