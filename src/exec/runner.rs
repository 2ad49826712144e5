//! Runs the cases of a plan on a rayon pool, records failures without stopping the others,
//! and writes `cases.parquet`, one long table per analysis and `manifest.json`.

use super::case::{CaseOutput, run_case};
use crate::error::{Error, Result};
use crate::model::schema::{self, Value};
use crate::output::{self, Scalar, Table};
use crate::study::{Case, Plan};
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// Worker threads; `None` uses every core.
    pub threads: Option<usize>,
    /// Hash of the study file's text, for provenance.
    pub spec_hash: String,
}

/// The outcome of one case.
#[derive(Debug)]
pub struct CaseResult {
    pub index: usize,
    pub id: String,
    pub elapsed_s: f64,
    pub outcome: std::result::Result<CaseOutput, String>,
}

#[derive(Debug)]
pub struct StudyReport {
    pub ok: usize,
    /// (case index, case id, error)
    pub failed: Vec<(usize, String, String)>,
    pub out_dir: PathBuf,
}

fn run_one(case: &Case) -> CaseResult {
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(|| run_case(&case.config)).unwrap_or_else(|p| {
        let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
        Err(Error::NonFinite { what: format!("internal error (panic): {}", msg.unwrap_or_default()) })
    });
    CaseResult {
        index: case.index,
        id: case.id.clone(),
        elapsed_s: start.elapsed().as_secs_f64(),
        outcome: outcome.map_err(|e| e.to_string()),
    }
}

fn scalar(v: &Value) -> Scalar {
    match v {
        Value::Real(x) => Scalar::F64(*x),
        Value::Int(i) => Scalar::I64(*i),
        other => Scalar::Str(other.to_string()),
    }
}

/// One row of `cases`: id, index, every parameter by its path, status, error, time, summaries.
fn case_record(case: &Case, result: &CaseResult) -> Vec<(String, Scalar)> {
    let mut rec = vec![
        ("case_id".to_string(), Scalar::Str(case.id.clone())),
        ("case_index".to_string(), Scalar::I64(case.index as i64)),
    ];
    for def in schema::PARAMS {
        rec.push((def.path.to_string(), scalar(&(def.get)(&case.config))));
    }
    let (status, error) = match &result.outcome {
        Ok(_) => ("ok", Scalar::Null),
        Err(e) => ("failed", Scalar::Str(e.clone())),
    };
    rec.push(("status".into(), Scalar::Str(status.into())));
    rec.push(("error".into(), error));
    rec.push(("elapsed_s".into(), Scalar::F64(result.elapsed_s)));
    if let Ok(out) = &result.outcome {
        rec.extend(out.summaries.iter().cloned());
    }
    rec
}

pub fn run_study(plan: &Plan, opts: &RunOptions) -> Result<StudyReport> {
    crate::solve::sequential_kernels();
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| Error::Assembly(format!("thread pool: {e}")))?;
    let results: Vec<CaseResult> = pool.install(|| plan.cases.par_iter().map(run_one).collect());
    write_tables(plan, &results, opts)?;
    let failed: Vec<_> =
        results.iter().filter_map(|r| r.outcome.as_ref().err().map(|e| (r.index, r.id.clone(), e.clone()))).collect();
    Ok(StudyReport { ok: results.len() - failed.len(), failed, out_dir: opts.out_dir.clone() })
}

fn write_tables(plan: &Plan, results: &[CaseResult], opts: &RunOptions) -> Result<()> {
    output::manifest::create_dir(&opts.out_dir)?;
    let meta = vec![
        ("slabtrack_version".to_string(), crate::ENGINE_VERSION.to_string()),
        ("study".to_string(), plan.name.clone()),
        ("spec_sha256".to_string(), opts.spec_hash.clone()),
    ];
    let records: Vec<_> = plan.cases.iter().zip(results).map(|(c, r)| case_record(c, r)).collect();
    output::parquet::write(&opts.out_dir.join("cases.parquet"), &Table::from_records(&records), &meta)?;
    let mut long: Vec<(&'static str, Table)> = Vec::new();
    for r in results {
        let Ok(out) = &r.outcome else { continue };
        for (name, table) in &out.tables {
            let rows = table.clone().keyed("case_id", &r.id);
            match long.iter_mut().find(|(n, _)| n == name) {
                Some((_, t)) => t.append(rows),
                None => long.push((name, rows)),
            }
        }
    }
    for (name, table) in &long {
        output::parquet::write(&opts.out_dir.join(format!("{name}.parquet")), table, &meta)?;
    }
    let cases: Vec<serde_json::Value> = plan
        .cases
        .iter()
        .zip(results)
        .map(|(c, r)| {
            let params: serde_json::Map<String, serde_json::Value> = schema::PARAMS
                .iter()
                .map(|d| (d.path.to_string(), serde_json::Value::String((d.get)(&c.config).to_string())))
                .collect();
            serde_json::json!({
                "case_id": c.id, "case_index": c.index,
                "status": if r.outcome.is_ok() { "ok" } else { "failed" },
                "error": r.outcome.as_ref().err(),
                "parameters": params,
            })
        })
        .collect();
    let manifest = serde_json::json!({
        "tool": "slabtrack", "version": crate::ENGINE_VERSION, "study": plan.name,
        "spec_sha256": opts.spec_hash, "varied": plan.varied_paths, "cases": cases,
    });
    output::manifest::write_json(&opts.out_dir.join("manifest.json"), &manifest)
}
