//! Plain-text tables for the terminal (`study plan`, `params`, `summary`, `compare`): columns
//! aligned to their widest cell, and a table wider than the terminal split into blocks of
//! columns that each fit, every block repeating the key columns that identify a row.

use polars::prelude as pl;

/// How a column is aligned: numbers right, text left.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// A table of text cells.
#[derive(Debug, Clone, Default)]
pub struct TextTable {
    pub headers: Vec<String>,
    pub align: Vec<Align>,
    pub rows: Vec<Vec<String>>,
    /// The first `keys` columns are repeated in every block of a split table.
    pub keys: usize,
}

/// Width of a cell as the terminal shows it (characters, not bytes).
fn width(s: &str) -> usize {
    s.chars().count()
}

/// A cell cut to `max` characters, the cut marked by an ellipsis.
pub fn clip(s: &str, max: usize) -> String {
    if width(s) <= max {
        return s.to_string();
    }
    let mut out: String = s.chars().take(max.saturating_sub(1)).collect();
    out.push('…');
    out
}

/// A real number as a person reads it in a table: up to six significant digits, plain between
/// 1e-3 and 1e6, else with an exponent (`3.113e7`), and without trailing zeros.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    // The exponent after rounding to six significant digits decides the form.
    let s = format!("{x:.5e}");
    let (mantissa, exponent) = s.split_once('e').expect("exponent form");
    let e: i32 = exponent.parse().expect("integer exponent");
    let trim = |m: &str| {
        if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.').to_string() } else { m.to_string() }
    };
    if (-3..6).contains(&e) {
        let decimals = (5 - e).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    } else {
        format!("{}e{e}", trim(mantissa))
    }
}

impl TextTable {
    pub fn new(headers: &[&str], align: &[Align]) -> Self {
        TextTable {
            headers: headers.iter().map(|h| h.to_string()).collect(),
            align: align.to_vec(),
            rows: Vec::new(),
            keys: 0,
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    fn column_widths(&self) -> Vec<usize> {
        (0..self.headers.len())
            .map(|c| {
                self.rows
                    .iter()
                    .map(|r| r.get(c).map_or(0, |s| width(s)))
                    .max()
                    .unwrap_or(0)
                    .max(width(&self.headers[c]))
            })
            .collect()
    }

    /// The columns of each block: the key columns, then as many of the others as fit in
    /// `max_width` (at least one per block, however wide).
    fn blocks(&self, widths: &[usize], max_width: Option<usize>) -> Vec<Vec<usize>> {
        let n = self.headers.len();
        let Some(max_width) = max_width else { return vec![(0..n).collect()] };
        let keys = self.keys.min(n);
        let key_width: usize = widths[..keys].iter().map(|w| w + 2).sum();
        // Keys that leave no room for anything else are not repeated.
        let keys = if key_width + 12 > max_width { 0 } else { keys };
        let key_width = if keys == 0 { 0 } else { key_width };
        let mut blocks = Vec::new();
        let mut current: Vec<usize> = (0..keys).collect();
        let mut used = key_width;
        for (c, w) in widths.iter().enumerate().skip(keys) {
            if current.len() > keys && used + w > max_width {
                blocks.push(std::mem::replace(&mut current, (0..keys).collect()));
                used = key_width;
            }
            current.push(c);
            used += w + 2;
        }
        if current.len() > keys || blocks.is_empty() {
            blocks.push(current);
        }
        blocks
    }

    /// The table as lines of at most `max_width` characters where possible (`None`: one block).
    pub fn render(&self, max_width: Option<usize>) -> String {
        let widths = self.column_widths();
        let mut out = String::new();
        let blocks = self.blocks(&widths, max_width);
        for (b, cols) in blocks.iter().enumerate() {
            if b > 0 {
                out.push('\n');
            }
            let line = |cells: &dyn Fn(usize) -> String| -> String {
                let mut s = String::new();
                for (i, &c) in cols.iter().enumerate() {
                    let cell = cells(c);
                    let pad = widths[c].saturating_sub(width(&cell));
                    if i > 0 {
                        s.push_str("  ");
                    }
                    match self.align.get(c).copied().unwrap_or(Align::Left) {
                        Align::Right => {
                            s.push_str(&" ".repeat(pad));
                            s.push_str(&cell);
                        }
                        Align::Left => {
                            s.push_str(&cell);
                            if i + 1 < cols.len() {
                                s.push_str(&" ".repeat(pad));
                            }
                        }
                    }
                }
                s.trim_end().to_string() + "\n"
            };
            out += &line(&|c| self.headers[c].clone());
            for row in &self.rows {
                out += &line(&|c| row.get(c).cloned().unwrap_or_default());
            }
        }
        out
    }

    /// A data frame as text: numbers by [`number`], nulls as `null`, text cut to `max_cell`.
    pub fn from_frame(df: &pl::DataFrame, max_cell: usize) -> Self {
        let mut t = TextTable::default();
        for col in df.columns() {
            t.headers.push(col.name().to_string());
            let numeric = col.dtype().is_primitive_numeric();
            t.align.push(if numeric { Align::Right } else { Align::Left });
        }
        for i in 0..df.height() {
            let row = df
                .columns()
                .iter()
                .map(|col| match col.get(i) {
                    Ok(pl::AnyValue::Null) | Err(_) => "null".to_string(),
                    Ok(pl::AnyValue::Float64(x)) => number(x),
                    Ok(pl::AnyValue::Float32(x)) => number(x as f64),
                    Ok(pl::AnyValue::String(s)) => clip(s, max_cell),
                    Ok(pl::AnyValue::StringOwned(s)) => clip(&s, max_cell),
                    Ok(v) => clip(&v.to_string(), max_cell),
                })
                .collect();
            t.rows.push(row);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_written() {
        for (x, s) in [
            (0.0, "0"),
            (62.483386, "62.4834"),
            (3.1130e7, "3.113e7"),
            (1.0e7, "1e7"),
            (5000.0, "5000"),
            (-0.5, "-0.5"),
            (1.2e-9, "1.2e-9"),
            (999999.9, "1e6"),
            (123456.7, "123457"),
        ] {
            assert_eq!(number(x), s, "{x}");
        }
    }

    #[test]
    fn columns_align_and_split_into_blocks_that_fit() {
        let mut t = TextTable::new(&["case", "name", "value"], &[Align::Right, Align::Left, Align::Right]);
        t.keys = 1;
        t.push(vec!["0".into(), "a".into(), "1.5".into()]);
        t.push(vec!["10".into(), "longer name".into(), "22".into()]);
        assert_eq!(t.render(None), "case  name         value\n   0  a              1.5\n  10  longer name     22\n");
        let split = t.render(Some(20));
        assert!(split.lines().all(|l| l.chars().count() <= 20), "{split}");
        assert_eq!(split, "case  name\n   0  a\n  10  longer name\n\ncase  value\n   0    1.5\n  10     22\n");
    }
}
