//! The per-case result cache under `<out>/cache/<case_id>/`: one Parquet file per long table
//! and `summary.json`. An entry is written in a temporary folder and renamed into place, so an
//! entry that exists is complete, whatever moment a run was killed at. A case that failed
//! leaves `<case_id>.failed.json` (its error) instead, so that the tables of a study run in
//! shards can be collected; it is retried by the next run.

use super::parquet;
use super::table::{Scalar, Table};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// What a case produces: scalar summaries (columns of `cases`) and rows of the long tables.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseOutput {
    pub summaries: Vec<(String, Scalar)>,
    pub tables: Vec<(String, Table)>,
}

pub struct Cache {
    dir: PathBuf,
}

/// Whether opening the cache removes the temporary folders of interrupted writes: not while
/// other processes (the shards of a Slurm job array) may be writing into it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cleanup {
    Leftovers,
    Nothing,
}

const SUMMARY: &str = "summary.json";
const TMP_PREFIX: &str = ".tmp-";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.to_path_buf(), source }
}

fn to_json(s: &Scalar) -> serde_json::Value {
    match s {
        Scalar::F64(x) => serde_json::json!(x),
        Scalar::I64(i) => serde_json::json!({ "int": i }),
        Scalar::Str(t) => serde_json::json!(t),
        Scalar::Null => serde_json::Value::Null,
    }
}

fn from_json(v: &serde_json::Value) -> Scalar {
    match v {
        serde_json::Value::Number(n) => n.as_f64().map_or(Scalar::Null, Scalar::F64),
        serde_json::Value::Object(o) => o.get("int").and_then(|i| i.as_i64()).map_or(Scalar::Null, Scalar::I64),
        serde_json::Value::String(t) => Scalar::Str(t.clone()),
        _ => Scalar::Null,
    }
}

impl Cache {
    /// Opens (creating) the cache of an output folder.
    pub fn open(out_dir: &Path, cleanup: Cleanup) -> Result<Self> {
        let dir = out_dir.join("cache");
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        for entry in std::fs::read_dir(&dir).map_err(io(&dir))?.flatten() {
            if cleanup == Cleanup::Leftovers && entry.file_name().to_string_lossy().starts_with(TMP_PREFIX) {
                let p = entry.path();
                std::fs::remove_dir_all(&p).map_err(io(&p))?;
            }
        }
        Ok(Cache { dir })
    }

    pub fn contains(&self, id: &str) -> bool {
        self.dir.join(id).join(SUMMARY).is_file()
    }

    fn failure_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.failed.json"))
    }

    /// Records that a case failed, with its error and the time it took.
    pub fn store_failure(&self, id: &str, error: &str, elapsed_s: f64) -> Result<()> {
        super::files::write_json(&self.failure_path(id), &serde_json::json!({ "error": error, "elapsed_s": elapsed_s }))
    }

    /// The recorded failure of a case, if its last run failed.
    pub fn failure(&self, id: &str) -> Result<Option<(String, f64)>> {
        let path = self.failure_path(id);
        let Ok(text) = std::fs::read_to_string(&path) else { return Ok(None) };
        let json: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| Error::Table { path: path.clone(), reason: e.to_string() })?;
        let error = json["error"].as_str().unwrap_or("unknown error").to_string();
        Ok(Some((error, json["elapsed_s"].as_f64().unwrap_or(0.0))))
    }

    /// Stores a finished case: written aside, then renamed into place; clears a recorded failure.
    pub fn store(&self, id: &str, output: &CaseOutput, elapsed_s: f64) -> Result<()> {
        let tmp = self.dir.join(format!("{TMP_PREFIX}{id}-{}", std::process::id()));
        std::fs::create_dir_all(&tmp).map_err(io(&tmp))?;
        for (name, table) in &output.tables {
            parquet::write(&tmp.join(format!("{name}.parquet")), table, &[])?;
        }
        let summaries: Vec<serde_json::Value> =
            output.summaries.iter().map(|(k, v)| serde_json::json!([k, to_json(v)])).collect();
        let order: Vec<&str> = output.tables.iter().map(|(n, _)| n.as_str()).collect();
        let json = serde_json::json!({ "summaries": summaries, "tables": order, "elapsed_s": elapsed_s });
        super::files::write_json(&tmp.join(SUMMARY), &json)?;
        let dest = self.dir.join(id);
        if dest.exists() {
            std::fs::remove_dir_all(&dest).map_err(io(&dest))?;
        }
        std::fs::rename(&tmp, &dest).map_err(io(&dest))?;
        let failure = self.failure_path(id);
        if failure.exists() {
            std::fs::remove_file(&failure).map_err(io(&failure))?;
        }
        Ok(())
    }

    /// Loads a stored case and the time it took when it ran.
    pub fn load(&self, id: &str) -> Result<(CaseOutput, f64)> {
        let dir = self.dir.join(id);
        let path = dir.join(SUMMARY);
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let bad = |reason: &str| Error::Table { path: path.clone(), reason: reason.to_string() };
        let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(&e.to_string()))?;
        let summaries = json["summaries"]
            .as_array()
            .ok_or_else(|| bad("no summaries"))?
            .iter()
            .map(|pair| (pair[0].as_str().unwrap_or_default().to_string(), from_json(&pair[1])))
            .collect();
        let mut tables = Vec::new();
        for name in json["tables"].as_array().ok_or_else(|| bad("no table list"))? {
            let name = name.as_str().ok_or_else(|| bad("bad table name"))?;
            tables.push((name.to_string(), parquet::read(&dir.join(format!("{name}.parquet")))?));
        }
        Ok((CaseOutput { summaries, tables }, json["elapsed_s"].as_f64().unwrap_or(0.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stored case reads back exactly (values bit for bit, including ones JSON parsers get
    /// wrong without exact float parsing; nulls kept), and leftovers of a killed write are
    /// removed when the cache is opened again (not by a shard).
    #[test]
    fn store_and_load_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        let out = CaseOutput {
            summaries: vec![
                ("a_hz".into(), Scalar::F64(0.1 + 0.2)),
                ("hard".into(), Scalar::F64(72_123_456.789_012_34 / 3.0)),
                ("tiny".into(), Scalar::F64(5e-324)),
                ("root".into(), Scalar::F64(2f64.sqrt() * 1e-7)),
                ("b".into(), Scalar::Null),
                ("n".into(), Scalar::I64(7)),
            ],
            tables: vec![(
                "t".into(),
                Table::default().f64("x_m", vec![1.0 / 3.0, -2.5]).str("s", vec!["p".into(), "q".into()]),
            )],
        };
        cache.store("abc", &out, 1.5).unwrap();
        assert!(cache.contains("abc") && !cache.contains("abd"));
        assert_eq!(cache.load("abc").unwrap(), (out.clone(), 1.5));
        std::fs::create_dir_all(dir.path().join("cache/.tmp-zzz-1")).unwrap();
        Cache::open(dir.path(), Cleanup::Nothing).unwrap();
        assert!(dir.path().join("cache/.tmp-zzz-1").exists(), "a shard leaves others' writes alone");
        Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        assert!(!dir.path().join("cache/.tmp-zzz-1").exists());
        cache.store_failure("bad", "it broke", 0.5).unwrap();
        assert_eq!(cache.failure("bad").unwrap(), Some(("it broke".to_string(), 0.5)));
        cache.store("bad", &out, 1.0).unwrap();
        assert_eq!(cache.failure("bad").unwrap(), None, "a success clears the failure");
    }
}
