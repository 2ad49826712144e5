//! The per-case result cache under `<out>/cache/<case_id>/`: one Parquet file per long table,
//! `summary.json`, and last `entry.json`, the size and SHA-256 of every other file of the entry
//! (FIPS 180-4). An entry is written in a temporary folder of a unique name and renamed into
//! place, so an entry that exists was complete when it was written, whatever moment a run was
//! killed at; `entry.json` lets a reader tell whether it still is (a truncated, changed or
//! deleted file, an entry of an older version without `entry.json`): such an entry is
//! [`Entry::Damaged`] and is never trusted. A case that failed leaves `<case_id>.failed.json`
//! (its error) instead, so that the tables of a study run in shards can be collected; it is
//! retried by the next run.
//!
//! Several processes (the shards of a Slurm job array, on different hosts) may store into one
//! cache at once, even the same case: temporary names never collide, and a store that finds
//! the entry already in place keeps the one there if it verifies.

use super::error::Result;
use super::files::{self, io, unique_suffix};
use super::parquet;
use crate::results::table::{Scalar, Table};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What a case produces: scalar summaries (columns of `cases`) and rows of the long tables.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseOutput {
    pub summaries: Vec<(String, Scalar)>,
    pub tables: Vec<(String, Table)>,
    /// Other files of the case, by name and contents (a 3D case's `.vtu` drawing).
    pub files: Vec<(String, Vec<u8>)>,
}

impl CaseOutput {
    /// A case's typed results as they are cached and written: the summary as the row of
    /// `cases`, the tables, and the drawing encoded as ParaView's `.vtu`
    /// ([`super::vtk::encode_vtu`]) under [`DRAWING`].
    pub fn from_results(results: crate::study::summaries::CaseResults) -> Self {
        use crate::results::Summary;
        CaseOutput {
            summaries: results.summary.to_record(),
            tables: results.tables.into_iter().map(|(name, t)| (name.to_string(), t)).collect(),
            files: results.drawing.iter().map(|d| (DRAWING.to_string(), super::vtk::encode_vtu(d))).collect(),
        }
    }
}

/// A case's recorded failure.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub error: String,
    pub kind: Option<String>,
    pub elapsed_s: f64,
}

/// The name of a case's drawing for ParaView among its files, written as `vtk/<case id>.vtu`.
pub const DRAWING: &str = "drawing.vtu";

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

/// Why a cache entry cannot be trusted: the file of the entry and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    pub file: String,
    pub problem: String,
}

impl std::fmt::Display for Damage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.file, self.problem)
    }
}

/// A case's entry in the cache.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry<T> {
    Missing,
    Damaged(Damage),
    Valid(T),
}

/// What [`Cache::store`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stored {
    Written,
    /// Another process had stored the case meanwhile; its entry verified and was kept.
    Kept,
}

const SUMMARY: &str = "summary.json";
const MANIFEST: &str = "entry.json";
/// The case's canonical parameters (`study::canonical`), for `--explain`.
const PARAMETERS: &str = "parameters.txt";
/// Version of the entry layout, recorded in `entry.json`.
const FORMAT: u64 = 1;
const TMP_PREFIX: &str = ".tmp-";
/// Entry files holding a case's other files ([`CaseOutput::files`]).
const FILE_PREFIX: &str = "file-";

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

fn damage(file: &str, problem: impl Into<String>) -> Damage {
    Damage { file: file.to_string(), problem: problem.into() }
}

/// A temporary folder, removed when dropped unless it was renamed into place.
struct TempDir(Option<PathBuf>);

impl TempDir {
    fn path(&self) -> &Path {
        self.0.as_deref().expect("temporary folder in use")
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_dir_all(p);
        }
    }
}

/// Removes a folder; one that is already gone is fine.
fn remove_dir(path: &Path) -> Result<()> {
    match std::fs::remove_dir_all(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io("remove", path)(e)),
        _ => Ok(()),
    }
}

impl Cache {
    /// Opens (creating) the cache of an output folder.
    pub fn open(out_dir: &Path, cleanup: Cleanup) -> Result<Self> {
        let dir = out_dir.join("cache");
        files::create_dir(&dir, "create cache folder")?;
        if cleanup == Cleanup::Leftovers {
            for entry in std::fs::read_dir(&dir).map_err(io("list", &dir))?.flatten() {
                if entry.file_name().to_string_lossy().starts_with(TMP_PREFIX) {
                    remove_dir(&entry.path())?;
                }
            }
            files::remove_partial_files(&dir)?;
        }
        Ok(Cache { dir })
    }

    /// The files of an entry, each checked against the size and SHA-256 `entry.json` records.
    fn verify(&self, id: &str) -> Entry<HashMap<String, Vec<u8>>> {
        let dir = self.dir.join(id);
        match std::fs::symlink_metadata(&dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Entry::Missing,
            Err(e) => return Entry::Damaged(damage(".", e.to_string())),
            Ok(m) if !m.is_dir() => return Entry::Damaged(damage(".", "not a folder")),
            Ok(_) => {}
        }
        let text = match std::fs::read(dir.join(MANIFEST)) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Entry::Damaged(damage(
                    MANIFEST,
                    "missing (an incomplete entry, or one of an older version without checksums)",
                ));
            }
            Err(e) => return Entry::Damaged(damage(MANIFEST, e.to_string())),
        };
        let Ok(json) = serde_json::from_slice::<serde_json::Value>(&text) else {
            return Entry::Damaged(damage(MANIFEST, "not valid JSON"));
        };
        if json["format"].as_u64() != Some(FORMAT) {
            return Entry::Damaged(damage(MANIFEST, format!("unknown entry format {}", json["format"])));
        }
        let Some(list) = json["files"].as_array() else {
            return Entry::Damaged(damage(MANIFEST, "no file list"));
        };
        let mut contents = HashMap::new();
        for f in list {
            let (Some(name), Some(size), Some(sha)) = (f["name"].as_str(), f["bytes"].as_u64(), f["sha256"].as_str())
            else {
                return Entry::Damaged(damage(MANIFEST, "bad file record"));
            };
            if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
                return Entry::Damaged(damage(MANIFEST, format!("bad file name `{name}`")));
            }
            let bytes = match std::fs::read(dir.join(name)) {
                Ok(b) => b,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Entry::Damaged(damage(name, "missing")),
                Err(e) => return Entry::Damaged(damage(name, e.to_string())),
            };
            if bytes.len() as u64 != size {
                return Entry::Damaged(damage(
                    name,
                    format!("{} bytes, {size} when it was written (truncated or changed)", bytes.len()),
                ));
            }
            if files::sha256_hex(&bytes) != sha {
                return Entry::Damaged(damage(name, "SHA-256 differs from the one recorded when it was written"));
            }
            contents.insert(name.to_string(), bytes);
        }
        if !contents.contains_key(SUMMARY) {
            return Entry::Damaged(damage(SUMMARY, "not in the entry"));
        }
        Entry::Valid(contents)
    }

    /// Whether a case has an entry, and whether every file of it is as it was written.
    pub fn check(&self, id: &str) -> Entry<()> {
        match self.verify(id) {
            Entry::Valid(_) => Entry::Valid(()),
            Entry::Missing => Entry::Missing,
            Entry::Damaged(d) => Entry::Damaged(d),
        }
    }

    /// The ids of the entries in the cache (valid or not; of any engine version).
    pub fn ids(&self) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else { return Vec::new() };
        entries
            .flatten()
            .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|name| !name.starts_with(TMP_PREFIX))
            .collect()
    }

    /// The canonical parameter text an entry was stored with, if it verifies and has one
    /// (entries stored before parameters were recorded have none).
    pub fn parameters(&self, id: &str) -> Option<String> {
        match self.verify(id) {
            Entry::Valid(mut contents) => String::from_utf8(contents.remove(PARAMETERS)?).ok(),
            _ => None,
        }
    }

    fn failure_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.failed.json"))
    }

    /// Records that a case failed, with its error, the error's kind (as the crate names it) and
    /// the time it took.
    pub fn store_failure(&self, id: &str, kind: &str, error: &str, elapsed_s: f64) -> Result<()> {
        let record = serde_json::json!({ "error": error, "kind": kind, "elapsed_s": elapsed_s });
        files::write_json(&self.failure_path(id), &record)
    }

    /// The recorded failure of a case, if its last run failed (an unreadable record counts as
    /// none: the case is then `not_run`, and the next run retries it anyway). The kind is `None` in a record written before kinds were recorded.
    pub fn failure(&self, id: &str) -> Option<Failure> {
        let text = std::fs::read_to_string(self.failure_path(id)).ok()?;
        let json: serde_json::Value = serde_json::from_str(&text).ok()?;
        Some(Failure {
            error: json["error"].as_str().unwrap_or("unknown error").to_string(),
            kind: json["kind"].as_str().map(str::to_string),
            elapsed_s: json["elapsed_s"].as_f64().unwrap_or(0.0),
        })
    }

    fn clear_failure(&self, id: &str) -> Result<()> {
        let failure = self.failure_path(id);
        match std::fs::remove_file(&failure) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io("remove", &failure)(e)),
            _ => Ok(()),
        }
    }

    /// Stores a finished case: written aside (tables, summary, then `entry.json`), then renamed
    /// into place; clears a recorded failure. A damaged entry in the way is replaced; a valid
    /// one too with `replace` (a forced rerun), else it is kept and ours discarded. If another
    /// process renames its entry into place first, ours is discarded once theirs verifies. No
    /// temporary folder is left behind, whatever happens.
    ///
    /// `parameters` (the case's canonical parameter text, may be empty) is kept beside the
    /// results, so that `--explain` can name what differs between a new case and the nearest
    /// cached one.
    pub fn store(
        &self,
        id: &str,
        output: &CaseOutput,
        elapsed_s: f64,
        replace: bool,
        parameters: &str,
    ) -> Result<Stored> {
        let mut tmp = TempDir(Some(self.dir.join(format!("{TMP_PREFIX}{id}-{}", unique_suffix()))));
        std::fs::create_dir(tmp.path()).map_err(io("create", tmp.path()))?;
        let mut records = Vec::new();
        let mut put = |name: &str, bytes: &[u8]| -> Result<()> {
            files::write_new(&tmp.path().join(name), bytes)?;
            records.push(serde_json::json!({ "name": name, "bytes": bytes.len(), "sha256": files::sha256_hex(bytes) }));
            Ok(())
        };
        for (name, table) in &output.tables {
            let file = format!("{name}.parquet");
            put(&file, &parquet::encode(&tmp.path().join(&file), table, &[])?)?;
        }
        let summaries: Vec<serde_json::Value> =
            output.summaries.iter().map(|(k, v)| serde_json::json!([k, to_json(v)])).collect();
        let order: Vec<&str> = output.tables.iter().map(|(n, _)| n.as_str()).collect();
        for (name, bytes) in &output.files {
            put(&format!("{FILE_PREFIX}{name}"), bytes)?;
        }
        let names: Vec<&str> = output.files.iter().map(|(n, _)| n.as_str()).collect();
        let summary =
            serde_json::json!({ "summaries": summaries, "tables": order, "files": names, "elapsed_s": elapsed_s });
        put(SUMMARY, &files::json_bytes(&summary))?;
        if !parameters.is_empty() {
            put(PARAMETERS, parameters.as_bytes())?;
        }
        let manifest = serde_json::json!({ "format": FORMAT, "files": records });
        files::write_new(&tmp.path().join(MANIFEST), &files::json_bytes(&manifest))?;
        let dest = self.dir.join(id);
        let mut replace = replace;
        let mut last_error = None;
        for _ in 0..10 {
            if std::fs::symlink_metadata(&dest).is_ok() {
                if !replace && self.check(id) == Entry::Valid(()) {
                    self.clear_failure(id)?;
                    return Ok(Stored::Kept);
                }
                let old = self.dir.join(format!("{TMP_PREFIX}old-{id}-{}", unique_suffix()));
                match std::fs::rename(&dest, &old) {
                    Ok(()) => remove_dir(&old)?,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => return Err(io("move aside the cache entry", &dest)(e)),
                }
            }
            match std::fs::rename(tmp.path(), &dest) {
                Ok(()) => {
                    tmp.0 = None;
                    self.clear_failure(id)?;
                    return Ok(Stored::Written);
                }
                // Another process stored the case between our look and our rename (it may
                // already be moving that entry aside again, so the folder need not be there
                // when we look: the error says it was).
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::DirectoryNotEmpty | std::io::ErrorKind::AlreadyExists
                    ) || std::fs::symlink_metadata(&dest).is_ok() =>
                {
                    replace = false;
                    last_error = Some(e);
                }
                Err(e) => return Err(io("store the cache entry", &dest)(e)),
            }
        }
        Err(io("store the cache entry", &dest)(last_error.expect("a failed attempt")))
    }

    /// Loads a stored case and the time it took when it ran, if its entry verifies.
    pub fn load(&self, id: &str) -> Entry<(CaseOutput, f64)> {
        let contents = match self.verify(id) {
            Entry::Valid(c) => c,
            Entry::Missing => return Entry::Missing,
            Entry::Damaged(d) => return Entry::Damaged(d),
        };
        match self.decode(id, contents) {
            Ok(out) => Entry::Valid(out),
            Err(d) => Entry::Damaged(d),
        }
    }

    fn decode(
        &self,
        id: &str,
        mut contents: HashMap<String, Vec<u8>>,
    ) -> std::result::Result<(CaseOutput, f64), Damage> {
        let text = contents.remove(SUMMARY).expect("verified entries have a summary");
        let bad = |reason: &str| damage(SUMMARY, reason);
        let json: serde_json::Value = serde_json::from_slice(&text).map_err(|e| bad(&e.to_string()))?;
        let summaries = json["summaries"]
            .as_array()
            .ok_or_else(|| bad("no summaries"))?
            .iter()
            .map(|pair| (pair[0].as_str().unwrap_or_default().to_string(), from_json(&pair[1])))
            .collect();
        let mut tables = Vec::new();
        for name in json["tables"].as_array().ok_or_else(|| bad("no table list"))? {
            let name = name.as_str().ok_or_else(|| bad("bad table name"))?;
            let file = format!("{name}.parquet");
            let bytes = contents.remove(&file).ok_or_else(|| damage(&file, "not in the entry"))?;
            let table =
                parquet::decode(&self.dir.join(id).join(&file), bytes).map_err(|e| damage(&file, e.to_string()))?;
            tables.push((name.to_string(), table));
        }
        let mut files = Vec::new();
        for name in json["files"].as_array().into_iter().flatten() {
            let name = name.as_str().ok_or_else(|| bad("bad file name"))?;
            let file = format!("{FILE_PREFIX}{name}");
            let bytes = contents.remove(&file).ok_or_else(|| damage(&file, "not in the entry"))?;
            files.push((name.to_string(), bytes));
        }
        Ok((CaseOutput { summaries, tables, files }, json["elapsed_s"].as_f64().unwrap_or(0.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn output() -> CaseOutput {
        CaseOutput {
            summaries: vec![
                ("a_hz".into(), Scalar::F64(0.1 + 0.2)),
                ("hard".into(), Scalar::F64(72_123_456.789_012_34 / 3.0)),
                ("tiny".into(), Scalar::F64(5e-324)),
                ("root".into(), Scalar::F64(2f64.sqrt() * 1e-7)),
                ("b".into(), Scalar::Null),
                ("n".into(), Scalar::I64(7)),
            ],
            tables: vec![
                ("t".into(), Table::default().f64("x_m", vec![1.0 / 3.0, -2.5]).str("s", vec!["p".into(), "q".into()])),
                ("u".into(), Table::default().i64("k", vec![1, 2, 3])),
            ],
            files: vec![("drawing.vtu".into(), b"<VTKFile/>\n".to_vec())],
        }
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir.join("cache"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with(TMP_PREFIX) || n.ends_with(".tmp"))
            .collect()
    }

    /// A stored case reads back exactly (values bit for bit, including ones JSON parsers get
    /// wrong without exact float parsing; nulls kept), and leftovers of a killed write are
    /// removed when the cache is opened again (not by a shard).
    #[test]
    fn store_and_load_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        let out = output();
        assert_eq!(cache.store("abc", &out, 1.5, false, "").unwrap(), Stored::Written);
        assert_eq!((cache.check("abc"), cache.check("abd")), (Entry::Valid(()), Entry::Missing));
        assert_eq!(cache.load("abc"), Entry::Valid((out.clone(), 1.5)));
        std::fs::create_dir_all(dir.path().join("cache/.tmp-zzz-1")).unwrap();
        std::fs::write(dir.path().join("cache/x.failed.json.h-1-0-ab.tmp"), "{").unwrap();
        Cache::open(dir.path(), Cleanup::Nothing).unwrap();
        assert_eq!(leftovers(dir.path()).len(), 2, "a shard leaves others' writes alone");
        Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        assert!(leftovers(dir.path()).is_empty());
        cache.store_failure("bad", "computation", "it broke", 0.5).unwrap();
        let failure = Failure { error: "it broke".into(), kind: Some("computation".into()), elapsed_s: 0.5 };
        assert_eq!(cache.failure("bad"), Some(failure));
        std::fs::write(cache.failure_path("old"), r#"{"error": "it broke", "elapsed_s": 0.5}"#).unwrap();
        assert_eq!(cache.failure("old").unwrap().kind, None, "a record without a kind has none");
        cache.store("bad", &out, 1.0, false, "").unwrap();
        assert_eq!(cache.failure("bad"), None, "a success clears the failure");
        std::fs::write(cache.failure_path("garbled"), "{not json").unwrap();
        assert_eq!(cache.failure("garbled"), None);
    }

    /// Every kind of damage is found and names the file; a damaged entry is replaced by the
    /// next store; a valid one is kept unless replacing is asked for.
    #[test]
    fn damaged_entries_are_found_and_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        let out = output();
        let entry = dir.path().join("cache/abc");
        let damaged = |cache: &Cache| match cache.load("abc") {
            Entry::Damaged(d) => d,
            other => panic!("not found damaged: {other:?}"),
        };
        let truncate = |name: &str| {
            let p = entry.join(name);
            let bytes = std::fs::read(&p).unwrap();
            std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        };
        type Harm<'a> = (&'a str, Box<dyn Fn() + 'a>, &'a str);
        let harms: Vec<Harm> = vec![
            ("t.parquet", Box::new(|| truncate("t.parquet")), "truncated"),
            ("u.parquet", Box::new(|| std::fs::remove_file(entry.join("u.parquet")).unwrap()), "missing"),
            ("summary.json", Box::new(|| std::fs::write(entry.join("summary.json"), "garbage").unwrap()), "bytes"),
            (
                "summary.json",
                Box::new(|| {
                    // Same size, other content.
                    let p = entry.join("summary.json");
                    let mut b = std::fs::read(&p).unwrap();
                    b[3] ^= 1;
                    std::fs::write(&p, b).unwrap();
                }),
                "SHA-256",
            ),
            ("entry.json", Box::new(|| std::fs::remove_file(entry.join("entry.json")).unwrap()), "older version"),
            ("entry.json", Box::new(|| std::fs::write(entry.join("entry.json"), "[").unwrap()), "JSON"),
        ];
        for (file, harm, problem) in harms {
            cache.store("abc", &out, 1.5, false, "").unwrap();
            harm();
            let d = damaged(&cache);
            assert!(d.file == file && d.problem.contains(problem), "{d}");
            assert_eq!(cache.check("abc"), Entry::Damaged(d));
            assert_eq!(cache.store("abc", &out, 1.5, false, "").unwrap(), Stored::Written, "{file}");
            assert_eq!(cache.load("abc"), Entry::Valid((out.clone(), 1.5)));
        }
        assert_eq!(cache.store("abc", &out, 2.5, false, "").unwrap(), Stored::Kept);
        assert_eq!(cache.load("abc"), Entry::Valid((out.clone(), 1.5)));
        assert_eq!(cache.store("abc", &out, 2.5, true, "").unwrap(), Stored::Written);
        assert_eq!(cache.load("abc"), Entry::Valid((out.clone(), 2.5)));
        assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
    }

    /// Many writers storing the same case at once (as shards of a job array rerun with --force
    /// do) all succeed, leave one valid entry and no temporary folder.
    #[test]
    fn concurrent_stores_of_one_case() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path(), Cleanup::Leftovers).unwrap();
        let out = output();
        std::thread::scope(|s| {
            for i in 0..8 {
                let (cache, out) = (&cache, &out);
                s.spawn(move || {
                    for _ in 0..10 {
                        cache.store("abc", out, 1.0, i % 2 == 0, "").unwrap();
                    }
                });
            }
        });
        assert_eq!(cache.load("abc"), Entry::Valid((out, 1.0)));
        assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
    }
}
