//! Matrix Market exchange files (NIST, "The Matrix Market Exchange Formats: Initial Design",
//! Boisvert, Pozo and Remington 1996): `coordinate real symmetric` for K, C and M (the lower
//! triangle, 1-based) and `coordinate real general` for the operators, readable by
//! `scipy.io.mmread` and MATLAB's `mmread.m`. Values are written in Rust's shortest
//! round-trip form (`{:e}`), so a reader that parses to the nearest double gets every bit back.

use super::error::{Error, Result, TableCause};
use crate::assembly::PointOperator;
use faer::sparse::SparseColMat;
use std::fmt::Write;
use std::path::Path;

/// The header lines: the banner, then each comment line prefixed with `%`.
fn header(kind: &str, comments: &[String]) -> String {
    let mut out = format!("%%MatrixMarket matrix coordinate real {kind}\n");
    for c in comments {
        let _ = writeln!(out, "% {c}");
    }
    out
}

/// The lower triangle of a symmetric sparse matrix, every stored entry (explicit zeros
/// included: K, C and M share one pattern, and a reader that keeps it gets the same matrix).
pub fn encode_symmetric(a: &SparseColMat<usize, f64>, comments: &[String]) -> Vec<u8> {
    let (n, cols, rows, values) = (a.nrows(), a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let lower: usize = (0..n).map(|j| rows[cols[j]..cols[j + 1]].iter().filter(|&&i| i >= j).count()).sum();
    let mut out = header("symmetric", comments);
    out.reserve(lower * 32);
    let _ = writeln!(out, "{n} {n} {lower}");
    // itoa and ryu: the shortest text that reads back to the same bits, as `{:e}` gives, faster.
    let (mut int, mut float) = (itoa::Buffer::new(), ryu::Buffer::new());
    for j in 0..n {
        for k in cols[j]..cols[j + 1] {
            if rows[k] >= j {
                out.push_str(int.format(rows[k] + 1));
                out.push(' ');
                out.push_str(int.format(j + 1));
                out.push(' ');
                out.push_str(if values[k].is_finite() { float.format_finite(values[k]) } else { "nan" });
                out.push('\n');
            }
        }
    }
    out.into_bytes()
}

/// Operators as the columns of an n-row matrix (entries of an operator on the same equation
/// are summed, in their order).
pub fn encode_columns(n: usize, columns: &[&PointOperator], comments: &[String]) -> Vec<u8> {
    let merged: Vec<Vec<(usize, f64)>> = columns
        .iter()
        .map(|op| {
            let mut m: std::collections::BTreeMap<usize, f64> = Default::default();
            for &(eq, c) in op.iter() {
                *m.entry(eq).or_insert(0.0) += c;
            }
            m.into_iter().collect()
        })
        .collect();
    let mut out = header("general", comments);
    let _ = writeln!(out, "{n} {} {}", columns.len(), merged.iter().map(Vec::len).sum::<usize>());
    for (j, col) in merged.iter().enumerate() {
        for &(i, v) in col {
            let _ = writeln!(out, "{} {} {v:e}", i + 1, j + 1);
        }
    }
    out.into_bytes()
}

/// A coordinate Matrix Market file as read: its size, whether symmetric, and its entries
/// (0-based, in file order).
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    pub rows: usize,
    pub cols: usize,
    pub symmetric: bool,
    pub entries: Vec<(usize, usize, f64)>,
}

/// Parses a `coordinate real` (general or symmetric) file; `path` names it in errors.
pub fn decode(path: &Path, text: &str) -> Result<Coordinate> {
    let fail = |line: usize, what: String| Error::Table {
        action: "read",
        path: path.to_path_buf(),
        cause: TableCause::Format { message: format!("line {line}: {what}") },
    };
    let mut lines = text.lines().enumerate();
    let (_, banner) = lines.next().ok_or_else(|| fail(1, "empty file".into()))?;
    let words: Vec<String> = banner.split_whitespace().map(str::to_lowercase).collect();
    let symmetric = match words.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["%%matrixmarket", "matrix", "coordinate", "real", "general"] => false,
        ["%%matrixmarket", "matrix", "coordinate", "real", "symmetric"] => true,
        _ => return Err(fail(1, format!("`{banner}`: expected a coordinate real general or symmetric matrix"))),
    };
    let mut lines = lines.filter(|(_, l)| !l.starts_with('%') && !l.trim().is_empty());
    let (at, size) = lines.next().ok_or_else(|| fail(2, "no size line".into()))?;
    let size: Vec<usize> = size
        .split_whitespace()
        .map(str::parse)
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| fail(at + 1, format!("size line `{size}`: {e}")))?;
    let [rows, cols, count] = size[..] else {
        return Err(fail(at + 1, "size line: expected rows cols entries".into()));
    };
    let mut entries = Vec::with_capacity(count);
    for (at, line) in lines {
        let mut w = line.split_whitespace();
        let bad = |what: &str| fail(at + 1, format!("`{line}`: {what}"));
        let index = |s: Option<&str>, max: usize| -> Result<usize> {
            let i: usize = s.and_then(|s| s.parse().ok()).ok_or_else(|| bad("expected row col value"))?;
            if i == 0 || i > max {
                return Err(bad("index outside the matrix"));
            }
            Ok(i - 1)
        };
        let (i, j) = (index(w.next(), rows)?, index(w.next(), cols)?);
        let v: f64 = w.next().and_then(|s| s.parse().ok()).ok_or_else(|| bad("expected a real value"))?;
        entries.push((i, j, v));
    }
    if entries.len() != count {
        return Err(fail(at + 1, format!("{count} entries announced, {} found", entries.len())));
    }
    Ok(Coordinate { rows, cols, symmetric, entries })
}

/// Reads a symmetric matrix written by [`encode_symmetric`] back into a sparse matrix with both
/// triangles stored (as assembled): the same pattern and, bit for bit, the same values.
pub fn read_symmetric(path: &Path) -> Result<SparseColMat<usize, f64>> {
    let text = std::fs::read_to_string(path).map_err(super::files::io("read", path))?;
    let c = decode(path, &text)?;
    let fail = |message: String| Error::Table {
        action: "read",
        path: path.to_path_buf(),
        cause: TableCause::Format { message },
    };
    if !c.symmetric || c.rows != c.cols {
        return Err(fail("expected a square symmetric matrix".into()));
    }
    let n = c.rows;
    let mut triplets = Vec::with_capacity(2 * c.entries.len());
    for &(i, j, v) in &c.entries {
        triplets.push(faer::sparse::Triplet::new(i, j, v));
        if i != j {
            triplets.push(faer::sparse::Triplet::new(j, i, v));
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &triplets).map_err(|e| fail(format!("{e:?}")))
}

/// The n x m matrix of a `general` file as dense columns.
pub fn read_columns(path: &Path) -> Result<faer::Mat<f64>> {
    let text = std::fs::read_to_string(path).map_err(super::files::io("read", path))?;
    let c = decode(path, &text)?;
    let mut m = faer::Mat::<f64>::zeros(c.rows, c.cols);
    for (i, j, v) in c.entries {
        m[(i, j)] += v;
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric 3 x 3 matrix with an explicit zero and values that need all 17 digits:
    /// written and read back, pattern and values are the same to the bit (the NIST format's
    /// lower triangle, 1-based).
    #[test]
    fn symmetric_matrices_round_trip_to_the_bit() {
        let v = [1.0 / 3.0, -2.0e-17, 0.0, std::f64::consts::PI * 1e12, 5e-324];
        let t = [(0, 0, v[0]), (1, 0, v[1]), (0, 1, v[1]), (2, 1, v[2]), (1, 2, v[2]), (1, 1, v[3]), (2, 2, v[4])];
        let triplets: Vec<_> = t.iter().map(|&(i, j, x)| faer::sparse::Triplet::new(i, j, x)).collect();
        let a = SparseColMat::try_new_from_triplets(3, 3, &triplets).unwrap();
        let bytes = encode_symmetric(&a, &["K".into()]);
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.starts_with("%%MatrixMarket matrix coordinate real symmetric\n% K\n3 3 5\n1 1 "), "{text}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.mtx");
        std::fs::write(&path, bytes).unwrap();
        let b = read_symmetric(&path).unwrap();
        assert_eq!(a.symbolic().col_ptr(), b.symbolic().col_ptr());
        assert_eq!(a.symbolic().row_idx(), b.symbolic().row_idx());
        let bits = |m: &SparseColMat<usize, f64>| m.val().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b));
    }

    /// Operator columns: repeated equations summed, and a bad index named by its line.
    #[test]
    fn columns_sum_repeated_equations_and_bad_files_are_located() {
        let ops: Vec<PointOperator> = vec![vec![(0, 0.5), (2, 1.0), (0, 0.25)], vec![(1, -1.0)]];
        let text = String::from_utf8(encode_columns(3, &[&ops[0], &ops[1]], &[])).unwrap();
        assert_eq!(text, "%%MatrixMarket matrix coordinate real general\n3 2 3\n1 1 7.5e-1\n3 1 1e0\n2 2 -1e0\n");
        let e =
            decode(Path::new("x.mtx"), "%%MatrixMarket matrix coordinate real general\n3 2 1\n4 1 1.0\n").unwrap_err();
        assert!(e.to_string().contains("line 3") && e.to_string().contains("outside"), "{e}");
    }
}
