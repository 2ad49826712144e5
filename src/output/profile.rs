//! Measured rail profiles: a CSV file with the header `x_m,z_m` and one sample per row (x along
//! the track from its start, strictly increasing; z the irregularity, both in metres); lines
//! starting with `#` are comments.

use crate::model::vehicle::MeasuredProfile;
use std::path::Path;

/// Reads and checks a profile; the error names the line and what is wrong.
pub fn read_profile_csv(path: &Path) -> Result<MeasuredProfile, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the profile: {e}"))?;
    parse(&bytes)
}

fn parse(bytes: &[u8]) -> Result<MeasuredProfile, String> {
    let mut reader = csv::ReaderBuilder::new().comment(Some(b'#')).trim(csv::Trim::All).from_reader(bytes);
    let header = reader.headers().map_err(|e| format!("unreadable header: {e}"))?;
    if header.iter().collect::<Vec<_>>() != ["x_m", "z_m"] {
        return Err(format!(
            "line 1: expected the header `x_m,z_m`, found `{}`",
            header.iter().collect::<Vec<_>>().join(",")
        ));
    }
    let (mut x, mut z) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |i: usize, name: &str| -> Result<f64, String> {
            let field = record.get(i).unwrap_or("");
            match field.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!("line {line}: {name} `{field}` is not a finite number")),
            }
        };
        let (xi, zi) = (number(0, "x_m")?, number(1, "z_m")?);
        if let Some(&prev) = x.last()
            && xi <= prev
        {
            return Err(format!("line {line}: x_m = {xi} is not greater than the previous {prev}"));
        }
        x.push(xi);
        z.push(zi);
    }
    if x.len() < 2 {
        return Err(format!("needs at least two samples, found {}", x.len()));
    }
    let sha256 = super::files::sha256_hex(bytes);
    Ok(MeasuredProfile { x, z, sha256 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_samples_and_names_the_bad_line() {
        let p = parse(b"x_m,z_m\n# measured 2026\n0.0, 1e-5\n0.5,-2e-5\n1.0,0\n").unwrap();
        assert_eq!(p.x, [0.0, 0.5, 1.0]);
        assert_eq!(p.z, [1e-5, -2e-5, 0.0]);
        assert_eq!(p.sha256.len(), 64);
        let e = parse(b"x_m,z_m\n0,0\n0.5,abc\n").unwrap_err();
        assert!(e.contains("line 3") && e.contains("abc"), "{e}");
        let e = parse(b"x_m,z_m\n0,0\n0.5,0\n0.5,0\n").unwrap_err();
        assert!(e.contains("line 4") && e.contains("not greater"), "{e}");
        let e = parse(b"x,z\n0,0\n").unwrap_err();
        assert!(e.contains("x_m,z_m"), "{e}");
        let e = parse(b"x_m,z_m\n0,0,0\n").unwrap_err();
        assert!(!e.is_empty());
        assert!(parse(b"x_m,z_m\n0,0\n").unwrap_err().contains("two samples"));
    }
}
