//! `study report`: one self-contained `report.html` of a results folder, to open in a browser
//! or attach to a mail: the study file, the provenance, the case table, the failed cases with
//! their errors, the figures of [`super::figures`] as inline SVG, and optionally the changes
//! against an earlier run ([`super::compare`]). Nothing is loaded from elsewhere: no scripts,
//! no fonts, no images by address. The page is well-formed XML (XHTML syntax) as well as HTML.

use super::compare::{Comparison, compare, recorded_tolerances};
use super::error::Result;
use super::figures::{Cases, Figure};
use polars::prelude as pl;
use std::fmt::Write as _;
use std::path::Path;

/// Text with the five XML special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1100px;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}\
table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ddd;padding:.2em .5em;text-align:right}\
th{background:#f3f3f3}td.text,th.text{text-align:left}.scroll{overflow-x:auto}\
pre{background:#f7f7f7;padding:.8em;overflow-x:auto;font-size:.85em}\
.failed{color:#b00}figure{margin:1.2em 0}figure svg{max-width:100%;height:auto}\
figcaption{font-size:.85em;color:#555}nav a{margin-right:1em}";

/// One cell of a polars frame as text (numbers with six significant digits).
fn cell(v: &pl::AnyValue) -> (String, bool) {
    match v {
        pl::AnyValue::Null => (String::new(), false),
        pl::AnyValue::Float64(x) => (format!("{}", Sig(*x)), false),
        pl::AnyValue::Float32(x) => (format!("{}", Sig(*x as f64)), false),
        pl::AnyValue::Int64(x) => (x.to_string(), false),
        pl::AnyValue::Int32(x) => (x.to_string(), false),
        pl::AnyValue::UInt32(x) => (x.to_string(), false),
        pl::AnyValue::UInt64(x) => (x.to_string(), false),
        pl::AnyValue::String(s) => (s.to_string(), true),
        other => (other.to_string(), true),
    }
}

/// A number to six significant digits.
struct Sig(f64);

impl std::fmt::Display for Sig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() {
            return write!(f, "{v}");
        }
        let a = v.abs();
        if (1e-3..1e6).contains(&a) {
            let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
            let s = format!("{v:.digits$}");
            let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
            write!(f, "{s}")
        } else {
            write!(f, "{v:.5e}")
        }
    }
}

fn frame_table(df: &pl::DataFrame, class: &str) -> String {
    let mut html = format!("<div class=\"scroll\"><table class=\"{class}\"><thead><tr>");
    for c in df.get_column_names() {
        let _ = write!(html, "<th class=\"text\">{}</th>", escape(c.as_str()));
    }
    html.push_str("</tr></thead><tbody>");
    for r in 0..df.height() {
        html.push_str("<tr>");
        for c in df.columns() {
            let (text, is_text) = c.get(r).map(|v| cell(&v)).unwrap_or_default();
            let failed = c.name().as_str() == "status" && text.as_str() != "ok";
            let class = match (is_text, failed) {
                (_, true) => " class=\"text failed\"",
                (true, false) => " class=\"text\"",
                _ => "",
            };
            let _ = write!(html, "<td{class}>{}</td>", escape(&text));
        }
        html.push_str("</tr>");
    }
    html.push_str("</tbody></table></div>");
    html
}

fn comparison_html(old: &Path, c: &Comparison) -> String {
    let mut h = format!(
        "<p>Against <code>{}</code>: {} cases matched{}.</p>",
        escape(&old.display().to_string()),
        c.matched,
        if c.by_design { " by their design point" } else { "" }
    );
    if c.identical() {
        h.push_str("<p>No change beyond the tolerances.</p>");
        return h;
    }
    let list = |h: &mut String, title: &str, items: Vec<String>| {
        if !items.is_empty() {
            let _ = write!(h, "<h3>{}</h3><ul>", escape(title));
            for i in items {
                let _ = write!(h, "<li>{}</li>", escape(&i));
            }
            h.push_str("</ul>");
        }
    };
    list(&mut h, "Cases only in the old run", c.only_old.clone());
    list(&mut h, "Cases only in the new run", c.only_new.clone());
    list(&mut h, "Parameters that differ", c.parameters.iter().map(|(p, o, n)| format!("{p}: {o} -> {n}")).collect());
    list(&mut h, "Status changes", c.status.iter().map(|(k, o, n)| format!("{k}: {o} -> {n}")).collect());
    if !c.changes.is_empty() {
        h.push_str("<h3>Summaries changed beyond the tolerance</h3><table><thead><tr><th class=\"text\">summary</th><th class=\"text\">case</th><th>old</th><th>new</th><th>relative change</th></tr></thead><tbody>");
        for ch in &c.changes {
            let num = |v: Option<f64>| v.map(|x| Sig(x).to_string()).unwrap_or_default();
            let _ = write!(
                h,
                "<tr><td class=\"text\">{}</td><td class=\"text\">{}</td><td>{}</td><td>{}</td><td>{:.3e}</td></tr>",
                escape(&ch.column),
                escape(&ch.case),
                num(ch.old),
                num(ch.new),
                ch.relative
            );
        }
        h.push_str("</tbody></table>");
    }
    list(
        &mut h,
        "Summaries found in one run only",
        c.presence
            .iter()
            .map(|p| {
                format!(
                    "{} of {}: {}",
                    p.column,
                    p.case,
                    p.reason.clone().unwrap_or_else(|| "no reason recorded".into())
                )
            })
            .collect(),
    );
    list(
        &mut h,
        "Text summaries that differ",
        c.text.iter().map(|t| format!("{} of {}: {} -> {}", t.column, t.case, t.old, t.new)).collect(),
    );
    h
}

/// The SVG of a figure without an XML declaration, to inline.
fn inline_svg(svg: &[u8]) -> String {
    let text = String::from_utf8_lossy(svg);
    match text.find("<svg") {
        Some(i) => text[i..].to_string(),
        None => text.into_owned(),
    }
}

/// A calibration's section: how the fit ended and by which rule, the estimates with their
/// intervals and notes, how each start stopped, the fit per data set with each data set's
/// source and SHA-256.
fn calibration_html(h: &mut String, c: &super::summary::CalibrationSummary, m: &serde_json::Value) {
    let converged = m["converged"].as_bool().unwrap_or(false);
    let _ = write!(
        h,
        "<section id=\"calibration\"><h2>Calibration</h2><p class=\"{}\">The fit {} after {} case evaluations: best start {}, cost {}, residual variance {}, smallest over largest singular value of the scaled Jacobian {}. Stopping rules: ftol {}, xtol {}, gtol {}, at most {} iterations per start.</p>",
        if converged { "ok" } else { "failed" },
        if converged { "converged" } else { "did not converge" },
        m["evaluations"],
        m["best_start"],
        m["cost"],
        m["residual_variance"],
        m["singular_ratio"],
        m["settings"]["ftol"],
        m["settings"]["xtol"],
        m["settings"]["gtol"],
        m["settings"]["max_iterations"],
    );
    let _ = write!(
        h,
        "<h3>Estimates (95 % intervals from the Jacobian at the optimum)</h3>{}",
        frame_table(&c.estimates, "calibration")
    );
    let _ = write!(h, "<h3>Starts</h3>{}", frame_table(&c.starts, "calibration"));
    if let Some(r) = &c.residuals {
        let _ = write!(h, "<h3>Fit per data set (weighted residuals)</h3>{}", frame_table(r, "calibration"));
    }
    h.push_str("<h3>Data</h3><table><thead><tr><th class=\"text\">data set</th><th class=\"text\">source</th><th>weight</th><th>residuals</th><th class=\"text\">SHA-256</th></tr></thead><tbody>");
    for d in m["data"].as_array().into_iter().flatten() {
        let _ = write!(
            h,
            "<tr><td class=\"text\">{}</td><td class=\"text\"><code>{}</code></td><td>{}</td><td>{}</td><td class=\"text\"><code>{}</code></td></tr>",
            escape(d["data_set"].as_str().unwrap_or("")),
            escape(d["source"].as_str().unwrap_or("")),
            d["weight"],
            d["residuals"],
            escape(d["sha256"].as_str().unwrap_or(""))
        );
    }
    h.push_str("</tbody></table></section>");
}

/// The report page of `dir` (with its figures already drawn as SVG, in order).
pub fn report(
    dir: &Path,
    cases: &Cases,
    figures: &[(Figure, Vec<u8>)],
    against: Option<&Path>,
    generated: &str,
) -> Result<String> {
    let manifest_path = dir.join("manifest.json");
    let manifest: serde_json::Value =
        std::fs::read_to_string(&manifest_path).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
    let study = manifest["study"].as_str().unwrap_or("(unnamed)").to_string();
    let prov = &manifest["provenance"];
    let spec_file = prov["spec_file"].as_str().unwrap_or("");
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head><meta charset=\"utf-8\"/><title>Study {}: slabtrack report</title><style>{STYLE}</style></head><body>",
        escape(&study)
    );
    let failed: Vec<_> = cases.list.iter().filter(|c| c.status != "ok").collect();
    let _ = write!(
        h,
        "<h1>Study <code>{}</code></h1><p>{} cases, {} ok, {} not ok. Report generated {} from <code>{}</code>.</p>",
        escape(&study),
        cases.list.len(),
        cases.list.len() - failed.len(),
        failed.len(),
        escape(generated),
        escape(&dir.display().to_string())
    );
    let calibration = super::summary::calibration(dir)?;
    h.push_str("<nav><a href=\"#provenance\">Provenance</a><a href=\"#study-file\">Study file</a>");
    if calibration.is_some() {
        h.push_str("<a href=\"#calibration\">Calibration</a>");
    }
    h.push_str("<a href=\"#cases\">Cases</a><a href=\"#failed\">Failed cases</a>");
    if against.is_some() {
        h.push_str("<a href=\"#comparison\">Comparison</a>");
    }
    h.push_str("<a href=\"#figures\">Figures</a></nav>");

    h.push_str("<section id=\"provenance\"><h2>Provenance</h2><table>");
    for (k, v) in [
        ("tool", manifest["tool"].as_str().unwrap_or("").to_string()),
        ("version", prov["slabtrack_version"].as_str().unwrap_or("").to_string()),
        ("git commit", prov["git_commit"].as_str().unwrap_or("").to_string()),
        ("study file", spec_file.to_string()),
        ("study file SHA-256", prov["spec_sha256"].as_str().unwrap_or("").to_string()),
        ("varied parameters", cases.varied.join(", ")),
    ] {
        let _ = write!(
            h,
            "<tr><th class=\"text\">{}</th><td class=\"text\"><code>{}</code></td></tr>",
            escape(k),
            escape(&v)
        );
    }
    h.push_str("</table></section>");

    h.push_str("<section id=\"study-file\"><h2>Study file</h2>");
    let spec_text = std::fs::read(spec_file).ok();
    match spec_text {
        Some(bytes) => {
            let same = prov["spec_sha256"].as_str() == Some(super::files::sha256_hex(&bytes).as_str());
            if !same {
                h.push_str("<p class=\"failed\">The study file has changed since this run (its SHA-256 differs from the manifest's); shown as it is now.</p>");
            }
            let _ = write!(h, "<pre>{}</pre>", escape(&String::from_utf8_lossy(&bytes)));
        }
        None => {
            let _ = write!(h, "<p>The study file <code>{}</code> is not readable from here.</p>", escape(spec_file));
        }
    }
    h.push_str("</section>");

    if let Some(c) = &calibration {
        calibration_html(&mut h, c, &manifest["calibration"]);
    }

    let table = super::summary::cases(dir)?;
    let _ = write!(
        h,
        "<section id=\"cases\"><h2>Cases ({})</h2>{}</section>",
        table.height(),
        frame_table(&table, "cases")
    );

    let _ = write!(h, "<section id=\"failed\"><h2>Failed cases ({})</h2>", failed.len());
    if failed.is_empty() {
        h.push_str("<p>None.</p>");
    } else {
        h.push_str("<table><thead><tr><th>case</th><th class=\"text\">parameters</th><th class=\"text\">status</th><th class=\"text\">error</th></tr></thead><tbody>");
        for c in &failed {
            let _ = write!(
                h,
                "<tr><td>{}</td><td class=\"text\">{}</td><td class=\"text failed\">{}</td><td class=\"text\"><pre>{}</pre></td></tr>",
                c.index,
                escape(&c.label),
                escape(&c.status),
                escape(c.error.as_deref().unwrap_or(""))
            );
        }
        h.push_str("</tbody></table>");
    }
    h.push_str("</section>");

    if let Some(old) = against {
        let c = compare(old, dir, &recorded_tolerances(dir)?)?;
        let _ = write!(h, "<section id=\"comparison\"><h2>Comparison</h2>{}</section>", comparison_html(old, &c));
    }

    let _ = write!(h, "<section id=\"figures\"><h2>Figures ({})</h2>", figures.len());
    for (f, svg) in figures {
        let _ = write!(
            h,
            "<figure id=\"{}\">{}<figcaption>{}</figcaption></figure>",
            escape(&f.name),
            inline_svg(svg),
            escape(&f.chart.title)
        );
    }
    h.push_str("</section></body></html>\n");
    Ok(h)
}
