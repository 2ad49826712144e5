//! Measurements a calibration reads: CSV files with a header and one point per row, lines
//! starting with `#` are comments; and the computed results of another study's case, read
//! from its results folder as a measurement. A receptance file's columns, in any order:
//!
//! - `freq_hz`: strictly increasing, positive;
//! - the receptance, as `re_m_per_n` and `im_m_per_n`, or as `abs_m_per_n` (positive) and
//!   `phase_rad` or `phase_deg`;
//! - optionally the weights, as `coherence` (gamma², in (0, 1]) or `sigma` (the standard
//!   deviation of ln|H| and of the phase in rad, positive).
//!
//! A track stiffness file's: `x_m` (strictly increasing), `stiffness_n_per_m` (positive) and
//! optionally `sigma` (the standard deviation of ln k, positive).
//!
//! Any other column, a missing one, a value that is not a finite number, and points out of
//! order are refused with the line and the column.

use crate::model::measurement::{
    ForceAxis, Measured, MeasuredForce, MeasuredKind, MeasuredModes, MeasuredReceptance, MeasuredStiffness, Select,
    Weights,
};
use crate::model::vehicle::MeasuredProfile;
use crate::results::table::{Column, Table};
use std::path::Path;

/// The files a study names, read from the disk ([`crate::study::Files`]).
pub struct Disk;

impl crate::study::Files for Disk {
    fn profile(&self, path: &Path) -> Result<MeasuredProfile, String> {
        super::profile::read_profile_csv(path)
    }
    fn measured(&self, kind: MeasuredKind, path: &Path) -> Result<Measured, String> {
        match kind {
            MeasuredKind::Receptance => read_receptance_csv(path).map(Measured::Receptance),
            MeasuredKind::TrackStiffness => read_stiffness_csv(path).map(Measured::TrackStiffness),
            MeasuredKind::ContactForce => read_force_csv(path).map(Measured::ContactForce),
            MeasuredKind::Modes => read_modes_csv(path).map(Measured::Modes),
        }
    }
    fn computed(&self, kind: MeasuredKind, folder: &Path, case: usize, select: Select) -> Result<Measured, String> {
        read_computed(kind, folder, case, select)
    }
}

fn f64s(table: &Table, name: &str, rows: &[usize], what: &Path) -> Result<Vec<f64>, String> {
    match table.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c) {
        Some(Column::F64(v)) => {
            rows.iter().map(|&i| v[i].ok_or_else(|| format!("{}: row {i} has no {name}", what.display()))).collect()
        }
        _ => Err(format!("{}: no numeric column `{name}`", what.display())),
    }
}

fn strs<'t>(table: &'t Table, name: &str, what: &Path) -> Result<&'t [Option<String>], String> {
    match table.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c) {
        Some(Column::Str(v)) => Ok(v),
        _ => Err(format!("{}: no text column `{name}`", what.display())),
    }
}

/// Case `case`'s computed `kind` in the results folder `folder` (the rows `select` picks), as
/// a measurement whose provenance is the case's id.
fn read_computed(kind: MeasuredKind, folder: &Path, case: usize, select: Select) -> Result<Measured, String> {
    let cases_path = folder.join("cases.parquet");
    let cases = super::parquet::read(&cases_path)
        .map_err(|e| format!("{e} (run the study whose results are `{}` first)", folder.display()))?;
    let ids = strs(&cases, "case_id", &cases_path)?;
    let status = strs(&cases, "status", &cases_path)?;
    let index = match cases.columns.iter().find(|(n, _)| n == "case_index").map(|(_, c)| c) {
        Some(Column::I64(v)) => v,
        _ => return Err(format!("{}: no column `case_index`", cases_path.display())),
    };
    let row = index
        .iter()
        .position(|&i| i == Some(case as i64))
        .ok_or_else(|| format!("{}: the study has no case {case} (it has {})", cases_path.display(), index.len()))?;
    let id = ids[row].clone().unwrap_or_default();
    if status[row].as_deref() != Some("ok") {
        return Err(format!(
            "{}: case {case} ({id}) is `{}`, not `ok`",
            cases_path.display(),
            status[row].as_deref().unwrap_or("null")
        ));
    }
    let path = folder.join(format!("{}.parquet", kind.name()));
    let table = super::parquet::read(&path).map_err(|e| e.to_string())?;
    let of_case = strs(&table, "case_id", &path)?;
    let rows: Vec<usize> = match select {
        Select::Receptance { response, excitation } => {
            let (r, e) = (strs(&table, "response", &path)?, strs(&table, "excitation", &path)?);
            (0..table.rows())
                .filter(|&i| {
                    of_case[i].as_deref() == Some(&id)
                        && r[i].as_deref() == Some(response)
                        && e[i].as_deref() == Some(excitation)
                })
                .collect()
        }
        Select::Wheelset(w) => {
            let Some(Column::I64(wheelset)) = table.columns.iter().find(|(n, _)| n == "wheelset").map(|(_, c)| c)
            else {
                return Err(format!("{}: no column `wheelset`", path.display()));
            };
            (0..table.rows()).filter(|&i| of_case[i].as_deref() == Some(&id) && wheelset[i] == Some(w as i64)).collect()
        }
        Select::All => (0..table.rows()).filter(|&i| of_case[i].as_deref() == Some(&id)).collect(),
    };
    let what = match select {
        Select::Receptance { response, excitation } => format!("{} {response} {excitation}", kind.name()),
        Select::Wheelset(w) => format!("{} of wheelset {w}", kind.name()),
        Select::All => kind.name().to_string(),
    };
    if rows.len() < 2 {
        return Err(format!(
            "{}: case {case} ({id}) has {} rows of {what}; a data set needs two",
            path.display(),
            rows.len()
        ));
    }
    let sha256 = format!("case {id}");
    Ok(match kind {
        MeasuredKind::Receptance => Measured::Receptance(MeasuredReceptance {
            freq_hz: f64s(&table, "freq_hz", &rows, &path)?,
            re_m_per_n: f64s(&table, "re_m_per_n", &rows, &path)?,
            im_m_per_n: f64s(&table, "im_m_per_n", &rows, &path)?,
            weights: Weights::Equal,
            sha256,
        }),
        MeasuredKind::TrackStiffness => Measured::TrackStiffness(MeasuredStiffness {
            x_m: f64s(&table, "x_m", &rows, &path)?,
            stiffness_n_per_m: f64s(&table, "stiffness_n_per_m", &rows, &path)?,
            sigma: None,
            sha256,
        }),
        MeasuredKind::Modes => {
            // The complex modes: their frequencies and damping ratios.
            let kinds = strs(&table, "kind", &path)?;
            let complex: Vec<usize> =
                rows.iter().copied().filter(|&i| kinds[i].as_deref() == Some("complex")).collect();
            if complex.is_empty() {
                return Err(format!("{}: case {case} ({id}) has no complex modes", path.display()));
            }
            let mut modes: Vec<(f64, f64)> = f64s(&table, "freq_hz", &complex, &path)?
                .into_iter()
                .zip(f64s(&table, "damping_ratio", &complex, &path)?)
                .collect();
            modes.sort_by(|a, b| a.0.total_cmp(&b.0));
            Measured::Modes(MeasuredModes {
                freq_hz: modes.iter().map(|m| m.0).collect(),
                damping_ratio: Some(modes.iter().map(|m| m.1).collect()),
                sha256,
            })
        }
        MeasuredKind::ContactForce => {
            let t = f64s(&table, "t_s", &rows, &path)?;
            let (start, step) = uniform(&t).map_err(|e| format!("{}: t_s of case {case}: {e}", path.display()))?;
            let force_n = f64s(&table, "force_n", &rows, &path)?;
            Measured::ContactForce(MeasuredForce { axis: ForceAxis::Time, step, start, force_n, sha256 })
        }
    })
}

/// The first value and the step of uniformly spaced, increasing samples (each step within
/// 0.1 % of the median one: a file's rounded abscissae pass, a gap or a changed rate does not).
fn uniform(v: &[f64]) -> Result<(f64, f64), String> {
    let n = v.len();
    let mut steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    if median.is_nan() || median <= 0.0 {
        return Err("not increasing".into());
    }
    for (i, w) in v.windows(2).enumerate() {
        if ((w[1] - w[0]) / median - 1.0).abs() > 1e-3 {
            return Err(format!(
                "not uniformly spaced: sample {} is {} after the previous one, the others {median} apart",
                i + 1,
                w[1] - w[0]
            ));
        }
    }
    Ok((v[0], (v[n - 1] - v[0]) / (n - 1) as f64))
}

/// The columns a modes file may have.
pub const MODES_COLUMNS: &[&str] = &["freq_hz", "damping_ratio"];

/// Reads and checks measured natural frequencies (and damping ratios); the error names the
/// line, the column and what is wrong.
pub fn read_modes_csv(path: &Path) -> Result<MeasuredModes, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the measured modes: {e}"))?;
    parse_modes(&bytes)
}

fn parse_modes(bytes: &[u8]) -> Result<MeasuredModes, String> {
    let (mut reader, header) = open_csv(bytes, MODES_COLUMNS, "the header `freq_hz` (and optionally `damping_ratio`)")?;
    let at = |name: &str| header.iter().position(|h| h == name);
    let f_at = at("freq_hz").ok_or("line 1: the column `freq_hz` is missing")?;
    let z_at = at("damping_ratio");
    let (mut f, mut z) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        let fi = finite(&record, &header, f_at)?;
        if fi <= 0.0 {
            return Err(format!("line {line}: freq_hz = {fi} is not positive"));
        }
        if let Some(&prev) = f.last()
            && fi <= prev
        {
            return Err(format!("line {line}: freq_hz = {fi} is not greater than the previous {prev}"));
        }
        if let Some(c) = z_at {
            let zi = finite(&record, &header, c)?;
            if !(zi > 0.0 && zi < 1.0) {
                return Err(format!("line {line}: damping_ratio = {zi} is outside (0, 1)"));
            }
            z.push(zi);
        }
        f.push(fi);
    }
    if f.is_empty() {
        return Err("no data rows below the header".into());
    }
    let sha256 = super::files::sha256_hex(bytes);
    Ok(MeasuredModes { freq_hz: f, damping_ratio: z_at.map(|_| z), sha256 })
}

/// The columns a wheel force file may have.
pub const FORCE_COLUMNS: &[&str] = &["x_m", "t_s", "force_n"];

/// Reads and checks a measured wheel–rail force; the error names the line, the column and
/// what is wrong.
pub fn read_force_csv(path: &Path) -> Result<MeasuredForce, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the measured wheel force: {e}"))?;
    parse_force(&bytes)
}

/// The fewest samples of a wheel force: a band's RMS needs a spectrum.
pub const MIN_FORCE_SAMPLES: usize = 64;

fn parse_force(bytes: &[u8]) -> Result<MeasuredForce, String> {
    let (mut reader, header) =
        open_csv(bytes, FORCE_COLUMNS, "the header `x_m,force_n` (against position) or `t_s,force_n` (against time)")?;
    let at = |name: &str| header.iter().position(|h| h == name);
    let (axis, a) = match (at("x_m"), at("t_s")) {
        (Some(x), None) => (ForceAxis::Position, x),
        (None, Some(t)) => (ForceAxis::Time, t),
        _ => return Err("line 1: give one abscissa, `x_m` or `t_s`".into()),
    };
    let f = at("force_n").ok_or("line 1: the column `force_n` is missing")?;
    let (mut abscissa, mut force) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |i: usize| finite(&record, &header, i);
        let x = number(a)?;
        if let Some(&prev) = abscissa.last()
            && x <= prev
        {
            return Err(format!("line {line}: {} = {x} is not greater than the previous {prev}", header[a]));
        }
        abscissa.push(x);
        force.push(number(f)?);
    }
    if abscissa.len() < MIN_FORCE_SAMPLES {
        return Err(format!("needs at least {MIN_FORCE_SAMPLES} samples for a spectrum, found {}", abscissa.len()));
    }
    let (start, step) = uniform(&abscissa).map_err(|e| format!("{}: {e}", header[a]))?;
    let sha256 = super::files::sha256_hex(bytes);
    Ok(MeasuredForce { axis, step, start, force_n: force, sha256 })
}

/// The columns a track stiffness file may have.
pub const STIFFNESS_COLUMNS: &[&str] = &["x_m", "stiffness_n_per_m", "sigma"];

/// Reads and checks a measured track stiffness; the error names the line, the column and what
/// is wrong.
pub fn read_stiffness_csv(path: &Path) -> Result<MeasuredStiffness, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the measured track stiffness: {e}"))?;
    parse_stiffness(&bytes)
}

fn parse_stiffness(bytes: &[u8]) -> Result<MeasuredStiffness, String> {
    let (mut reader, header) =
        open_csv(bytes, STIFFNESS_COLUMNS, "the header `x_m,stiffness_n_per_m` (and optionally `sigma`)")?;
    let at = |name: &str| header.iter().position(|h| h == name);
    let x_at = at("x_m").ok_or("line 1: the column `x_m` is missing")?;
    let k_at = at("stiffness_n_per_m").ok_or("line 1: the column `stiffness_n_per_m` is missing")?;
    let sigma_at = at("sigma");
    let (mut x, mut k, mut sigma) = (Vec::new(), Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |i: usize| finite(&record, &header, i);
        let xi = number(x_at)?;
        if let Some(&prev) = x.last()
            && xi <= prev
        {
            return Err(format!("line {line}: x_m = {xi} is not greater than the previous {prev}"));
        }
        let ki = number(k_at)?;
        if ki <= 0.0 {
            return Err(format!("line {line}: stiffness_n_per_m = {ki} is not positive"));
        }
        if let Some(s) = sigma_at {
            let v = number(s)?;
            if v <= 0.0 {
                return Err(format!("line {line}: sigma = {v} is outside (0, inf)"));
            }
            sigma.push(v);
        }
        x.push(xi);
        k.push(ki);
    }
    if x.is_empty() {
        return Err("no data rows below the header".into());
    }
    let sha256 = super::files::sha256_hex(bytes);
    Ok(MeasuredStiffness { x_m: x, stiffness_n_per_m: k, sigma: sigma_at.map(|_| sigma), sha256 })
}

/// The columns a receptance file may have.
pub const COLUMNS: &[&str] =
    &["freq_hz", "re_m_per_n", "im_m_per_n", "abs_m_per_n", "phase_rad", "phase_deg", "coherence", "sigma"];

/// Reads and checks a measured receptance; the error names the line, the column and what is
/// wrong.
pub fn read_receptance_csv(path: &Path) -> Result<MeasuredReceptance, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the measured receptance: {e}"))?;
    parse(&bytes)
}

/// A CSV reader (`#` comments, trimmed fields) past its header, and the header: each column
/// one of `columns`, once; an empty file is refused with what its header should be.
fn open_csv<'b>(
    bytes: &'b [u8],
    columns: &[&str],
    expected: &str,
) -> Result<(csv::Reader<&'b [u8]>, Vec<String>), String> {
    let mut reader = csv::ReaderBuilder::new().comment(Some(b'#')).trim(csv::Trim::All).from_reader(bytes);
    let header: Vec<String> =
        reader.headers().map_err(|e| format!("unreadable header: {e}"))?.iter().map(String::from).collect();
    if header.iter().all(|h| h.is_empty()) {
        return Err(format!("the file is empty: expected {expected}"));
    }
    for (i, name) in header.iter().enumerate() {
        if !columns.contains(&name.as_str()) {
            return Err(format!("line 1: column {} `{name}` is not one of {}", i + 1, columns.join(", ")));
        }
        if header[..i].contains(name) {
            return Err(format!("line 1: column `{name}` appears twice"));
        }
    }
    Ok((reader, header))
}

/// Field `i` of a record as a finite number, or the line, the column and the text.
fn finite(record: &csv::StringRecord, header: &[String], i: usize) -> Result<f64, String> {
    let field = record.get(i).unwrap_or("");
    match field.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => {
            let line = record.position().map_or(0, |p| p.line());
            Err(format!("line {line}: {} `{field}` is not a finite number", header[i]))
        }
    }
}

/// The form of the receptance columns of a header.
enum Form {
    Cartesian { re: usize, im: usize },
    Polar { abs: usize, phase: usize, degrees: bool },
}

fn parse(bytes: &[u8]) -> Result<MeasuredReceptance, String> {
    let (mut reader, header) = open_csv(bytes, COLUMNS, "a header such as `freq_hz,re_m_per_n,im_m_per_n`")?;
    let at = |name: &str| header.iter().position(|h| h == name);
    let freq = at("freq_hz").ok_or("line 1: the column `freq_hz` is missing")?;
    let form = match (at("re_m_per_n"), at("im_m_per_n"), at("abs_m_per_n"), at("phase_rad"), at("phase_deg")) {
        (Some(re), Some(im), None, None, None) => Form::Cartesian { re, im },
        (None, None, Some(abs), Some(phase), None) => Form::Polar { abs, phase, degrees: false },
        (None, None, Some(abs), None, Some(phase)) => Form::Polar { abs, phase, degrees: true },
        _ => {
            return Err(format!(
                "line 1: the receptance needs `re_m_per_n,im_m_per_n` or `abs_m_per_n` with one of `phase_rad`, `phase_deg`; found `{}`",
                header.join(",")
            ));
        }
    };
    let weight = match (at("coherence"), at("sigma")) {
        (Some(_), Some(_)) => return Err("line 1: give `coherence` or `sigma`, not both".into()),
        (c, s) => c.map(|c| (c, true)).or(s.map(|s| (s, false))),
    };
    let (mut f, mut re, mut im, mut w) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |i: usize| finite(&record, &header, i);
        let fi = number(freq)?;
        if fi <= 0.0 {
            return Err(format!("line {line}: freq_hz = {fi} is not positive"));
        }
        if let Some(&prev) = f.last()
            && fi <= prev
        {
            return Err(format!("line {line}: freq_hz = {fi} is not greater than the previous {prev}"));
        }
        let (r, i) = match form {
            Form::Cartesian { re, im } => (number(re)?, number(im)?),
            Form::Polar { abs, phase, degrees } => {
                let a = number(abs)?;
                if a <= 0.0 {
                    return Err(format!("line {line}: abs_m_per_n = {a} is not positive"));
                }
                let p = number(phase)?;
                let p = if degrees { p.to_radians() } else { p };
                (a * p.cos(), a * p.sin())
            }
        };
        if r == 0.0 && i == 0.0 {
            return Err(format!("line {line}: the receptance is zero (its logarithm is not defined)"));
        }
        if let Some((column, coherence)) = weight {
            let v = number(column)?;
            let ok = if coherence { v > 0.0 && v <= 1.0 } else { v > 0.0 };
            if !ok {
                let range = if coherence { "(0, 1]" } else { "(0, inf)" };
                return Err(format!("line {line}: {} = {v} is outside {range}", header[column]));
            }
            w.push(v);
        }
        f.push(fi);
        re.push(r);
        im.push(i);
    }
    if f.len() < 2 {
        return Err(format!("needs at least two frequencies, found {}", f.len()));
    }
    let weights = match weight {
        None => Weights::Equal,
        Some((_, true)) => Weights::Coherence(w),
        Some((_, false)) => Weights::Sigma(w),
    };
    let sha256 = super::files::sha256_hex(bytes);
    Ok(MeasuredReceptance { freq_hz: f, re_m_per_n: re, im_m_per_n: im, weights, sha256 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both forms of the receptance, the weights, comments; and every refusal names its line
    /// and column: an empty file, an unknown, missing, doubled or incomplete column, a value
    /// that is not a finite number, frequencies out of order, a weight out of its range.
    #[test]
    fn reads_both_forms_and_names_what_is_wrong() {
        let m =
            parse(b"freq_hz,re_m_per_n,im_m_per_n\n# hammer, seat 61\n20,1e-9,-2e-10\n22,1.1e-9,-2.5e-10\n").unwrap();
        assert_eq!(
            (m.freq_hz.clone(), m.re_m_per_n.clone(), m.weights.clone()),
            (vec![20.0, 22.0], vec![1e-9, 1.1e-9], Weights::Equal)
        );
        let m = parse(b"phase_deg,abs_m_per_n,freq_hz,coherence\n-90,2e-9,20,0.99\n180,1e-9,30,1\n").unwrap();
        assert!((m.re_m_per_n[0]).abs() < 1e-24 && (m.im_m_per_n[0] + 2e-9).abs() < 1e-24);
        assert!((m.re_m_per_n[1] + 1e-9).abs() < 1e-24);
        assert_eq!(m.weights, Weights::Coherence(vec![0.99, 1.0]));
        let bad = |text: &str, words: &[&str]| {
            let e = parse(text.as_bytes()).unwrap_err();
            assert!(words.iter().all(|w| e.contains(w)), "`{text}`: {e}");
        };
        bad("", &["empty"]);
        bad("freq_hz,re,im\n", &["line 1", "`re`", "not one of"]);
        bad("re_m_per_n,im_m_per_n\n1,1\n", &["freq_hz", "missing"]);
        bad("freq_hz,re_m_per_n\n1,1\n", &["re_m_per_n,im_m_per_n"]);
        bad("freq_hz,freq_hz\n", &["twice"]);
        bad("freq_hz,re_m_per_n,im_m_per_n\n1,1e-9,0\n2,nan,0\n", &["line 3", "re_m_per_n", "nan"]);
        bad("freq_hz,re_m_per_n,im_m_per_n\n2,1e-9,0\n1,1e-9,0\n", &["line 3", "not greater"]);
        bad("freq_hz,re_m_per_n,im_m_per_n,sigma\n1,1e-9,0,0.1\n2,1e-9,0,0\n", &["line 3", "sigma", "(0, inf)"]);
        bad("freq_hz,abs_m_per_n,phase_rad\n1,-1e-9,0\n", &["line 2", "not positive"]);
        bad("freq_hz,re_m_per_n,im_m_per_n\n1,1e-9,0\n", &["two frequencies"]);
    }

    /// Natural frequencies with and without damping ratios; refusals name the line.
    #[test]
    fn reads_modes_and_names_what_is_wrong() {
        let m = parse_modes(b"freq_hz,damping_ratio\n62.5,0.12\n164,0.05\n").unwrap();
        assert_eq!((m.freq_hz, m.damping_ratio), (vec![62.5, 164.0], Some(vec![0.12, 0.05])));
        assert_eq!(parse_modes(b"freq_hz\n62.5\n").unwrap().damping_ratio, None);
        let bad = |text: &str, words: &[&str]| {
            let e = parse_modes(text.as_bytes()).unwrap_err();
            assert!(words.iter().all(|w| e.contains(w)), "`{text}`: {e}");
        };
        bad("freq_hz,damping_ratio\n62.5,1.5\n", &["line 2", "(0, 1)"]);
        bad("freq_hz\n164\n62.5\n", &["line 3", "not greater"]);
        bad("freq_hz\n", &["no data rows"]);
    }

    /// A wheel force against position or time, its step and start; refusals name the line,
    /// the column and what is wrong: two abscissae, no force, too few samples, a gap.
    #[test]
    fn reads_a_wheel_force_and_names_what_is_wrong() {
        let rows =
            |n: usize, step: f64| (0..n).map(|i| format!("{},{}\n", 10.0 + i as f64 * step, 1e5)).collect::<String>();
        let m = parse_force(format!("x_m,force_n\n{}", rows(64, 0.005)).as_bytes()).unwrap();
        assert_eq!((m.axis, m.start, m.force_n.len()), (ForceAxis::Position, 10.0, 64));
        assert!((m.step - 0.005).abs() < 1e-15);
        let m = parse_force(
            format!(
                "force_n,t_s\n{}",
                rows(64, 1e-4)
                    .lines()
                    .map(|l| {
                        let (t, f) = l.split_once(',').unwrap();
                        format!("{f},{t}\n")
                    })
                    .collect::<String>()
            )
            .as_bytes(),
        )
        .unwrap();
        assert_eq!(m.axis, ForceAxis::Time);
        let bad = |text: String, words: &[&str]| {
            let e = parse_force(text.as_bytes()).unwrap_err();
            assert!(words.iter().all(|w| e.contains(w)), "`{text}`: {e}");
        };
        bad("x_m,t_s,force_n\n".into(), &["one abscissa"]);
        bad(format!("x_m\n{}", "1\n"), &["force_n", "missing"]);
        bad(format!("x_m,force_n\n{}", rows(10, 0.005)), &["at least 64 samples"]);
        let mut gap = rows(64, 0.005);
        gap.push_str("20,1e5\n");
        bad(format!("x_m,force_n\n{gap}"), &["x_m", "not uniformly spaced", "sample 64"]);
    }

    /// A track stiffness with and without `sigma`; refusals name the line and the column.
    #[test]
    fn reads_a_track_stiffness_and_names_what_is_wrong() {
        let m = parse_stiffness(b"x_m,stiffness_n_per_m\n39.0,7.1e7\n39.3,7.3e7\n").unwrap();
        assert_eq!((m.x_m, m.stiffness_n_per_m, m.sigma), (vec![39.0, 39.3], vec![7.1e7, 7.3e7], None));
        let m = parse_stiffness(b"sigma,x_m,stiffness_n_per_m\n0.05,1,7e7\n").unwrap();
        assert_eq!(m.sigma, Some(vec![0.05]));
        let bad = |text: &str, words: &[&str]| {
            let e = parse_stiffness(text.as_bytes()).unwrap_err();
            assert!(words.iter().all(|w| e.contains(w)), "`{text}`: {e}");
        };
        bad("", &["empty"]);
        bad("x_m,k\n", &["line 1", "`k`"]);
        bad("x_m\n1\n", &["stiffness_n_per_m", "missing"]);
        bad("x_m,stiffness_n_per_m\n", &["no data rows"]);
        bad("x_m,stiffness_n_per_m\n1,7e7\n1,7e7\n", &["line 3", "not greater"]);
        bad("x_m,stiffness_n_per_m\n1,-7e7\n", &["line 2", "not positive"]);
        bad("x_m,stiffness_n_per_m\n1,NaN\n", &["line 2", "stiffness_n_per_m", "NaN"]);
    }
}
