//! Column tables in memory: what an analysis produces, what a case caches and what the Parquet
//! writer takes.

/// One cell of a wide record (a row of `cases`).
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    F64(f64),
    I64(i64),
    Str(String),
    Null,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    F64(Vec<Option<f64>>),
    I64(Vec<Option<i64>>),
    Str(Vec<Option<String>>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn empty_like(&self) -> Column {
        match self {
            Column::F64(_) => Column::F64(Vec::new()),
            Column::I64(_) => Column::I64(Vec::new()),
            Column::Str(_) => Column::Str(Vec::new()),
        }
    }
    fn push_nulls(&mut self, n: usize) {
        match self {
            Column::F64(v) => v.extend(std::iter::repeat_n(None, n)),
            Column::I64(v) => v.extend(std::iter::repeat_n(None, n)),
            Column::Str(v) => v.extend(std::iter::repeat_n(None, n)),
        }
    }
    fn push(&mut self, s: &Scalar) -> bool {
        match (self, s) {
            (Column::F64(v), Scalar::F64(x)) => v.push(Some(*x)),
            (Column::F64(v), Scalar::I64(x)) => v.push(Some(*x as f64)),
            (Column::I64(v), Scalar::I64(x)) => v.push(Some(*x)),
            (Column::Str(v), Scalar::Str(x)) => v.push(Some(x.clone())),
            (c, Scalar::Null) => c.push_nulls(1),
            _ => return false,
        }
        true
    }
    fn append(&mut self, other: Column) -> bool {
        match (self, other) {
            (Column::F64(a), Column::F64(b)) => a.extend(b),
            (Column::I64(a), Column::I64(b)) => a.extend(b),
            (Column::Str(a), Column::Str(b)) => a.extend(b),
            _ => return false,
        }
        true
    }
}

/// Named columns of equal length, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub columns: Vec<(String, Column)>,
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    pub fn with(mut self, name: &str, column: Column) -> Self {
        debug_assert!(self.columns.is_empty() || column.len() == self.rows(), "column {name} has another length");
        self.columns.push((name.to_string(), column));
        self
    }

    pub fn f64(self, name: &str, v: Vec<f64>) -> Self {
        self.with(name, Column::F64(v.into_iter().map(Some).collect()))
    }
    pub fn i64(self, name: &str, v: Vec<i64>) -> Self {
        self.with(name, Column::I64(v.into_iter().map(Some).collect()))
    }
    pub fn str(self, name: &str, v: Vec<String>) -> Self {
        self.with(name, Column::Str(v.into_iter().map(Some).collect()))
    }

    /// Puts a constant string column (e.g. `case_id`) first.
    pub fn keyed(mut self, name: &str, key: &str) -> Self {
        let n = self.rows();
        self.columns.insert(0, (name.to_string(), Column::Str(vec![Some(key.to_string()); n])));
        self
    }

    /// Appends the rows of `other`; columns are matched by name, missing ones become null.
    pub fn append(&mut self, other: Table) {
        let before = self.rows();
        let added = other.rows();
        for (name, col) in other.columns {
            match self.columns.iter_mut().find(|(n, _)| *n == name) {
                Some((_, mine)) => {
                    if !mine.append(col) {
                        mine.push_nulls(added);
                    }
                }
                None => {
                    let mut c = col.empty_like();
                    c.push_nulls(before);
                    c.append(col);
                    self.columns.push((name, c));
                }
            }
        }
        for (_, c) in &mut self.columns {
            if c.len() < before + added {
                c.push_nulls(before + added - c.len());
            }
        }
    }

    /// A wide table from records of (column, value); column types come from the first
    /// non-null value, a value of another type becomes null.
    pub fn from_records(records: &[Vec<(String, Scalar)>]) -> Table {
        let mut t = Table::default();
        // Columns in first-seen order; the type of each from its first non-null value.
        let mut names: Vec<&str> = Vec::new();
        for (name, _) in records.iter().flatten() {
            if !names.contains(&name.as_str()) {
                names.push(name);
            }
        }
        for name in names {
            let cell = |rec: &'_ Vec<(String, Scalar)>| rec.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone());
            let mut col = match records.iter().filter_map(cell).find(|v| *v != Scalar::Null) {
                Some(Scalar::I64(_)) => Column::I64(Vec::new()),
                Some(Scalar::Str(_)) => Column::Str(Vec::new()),
                _ => Column::F64(Vec::new()),
            };
            for rec in records {
                if !col.push(&cell(rec).unwrap_or(Scalar::Null)) {
                    col.push_nulls(1);
                }
            }
            t.columns.push((name.to_string(), col));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_with_different_columns_fill_nulls() {
        let a = vec![("id".to_string(), Scalar::Str("a".into())), ("k".to_string(), Scalar::F64(1.0))];
        let b = vec![("id".to_string(), Scalar::Str("b".into())), ("err".to_string(), Scalar::Str("x".into()))];
        let c = vec![("id".to_string(), Scalar::Str("c".into())), ("err".to_string(), Scalar::Null)];
        let t = Table::from_records(&[a.clone(), b.clone(), c]);
        assert_eq!(t.columns[2].1, Column::Str(vec![None, Some("x".into()), None]));
        let t = Table::from_records(&[a, b]);
        assert_eq!(t.rows(), 2);
        assert_eq!(t.columns[1].1, Column::F64(vec![Some(1.0), None]));
        assert_eq!(t.columns[2].1, Column::Str(vec![None, Some("x".into())]));
    }
}
