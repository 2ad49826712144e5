//! The results folder as a whole: its lock, the study it belongs to, and which tables in it
//! are the tool's.
//!
//! The lock is an advisory lock (`flock(2)`, through `std::fs::File::try_lock`) on the file
//! `.slabtrack.lock` in the folder: a command that writes tables takes it exclusively, a shard
//! of a sharded run shares it with the other shards. It is released when the process ends,
//! however it ends. Linux NFS clients carry such locks to the server, so they hold across the
//! hosts of a cluster (Lustre only when mounted with `flock`; `localflock` keeps them per
//! node). A file system that has no locks makes [`lock`] report it, and the caller goes on
//! without.

use super::error::{Error, Result};
use super::files::{self, io};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

pub const LOCK_FILE: &str = ".slabtrack.lock";
const MANIFEST: &str = "manifest.json";
/// Present while a command writes the tables of a folder: written before the first table,
/// removed after the manifest. A folder that has it holds tables of two runs, or half of one
/// (the disk filled, the process was killed), and the reading commands refuse it.
pub const INCOMPLETE: &str = ".slabtrack.incomplete";

/// How a command holds the folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// Writes tables (`study run`, `study collect`): alone.
    Exclusive,
    /// Writes only into the cache (a shard of `study run --shard`): with other shards.
    Shared,
}

/// A held lock of a results folder, released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    file: std::fs::File,
    exclusive: bool,
    /// Why the lock could not be taken, if the file system does not support locks.
    pub unsupported: Option<String>,
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        if self.exclusive && self.unsupported.is_none() {
            // Forget the holder before the lock goes (with the file, when it is closed).
            let _ = self.file.set_len(0);
        }
    }
}

fn holder_of(path: &Path) -> Option<String> {
    let mut text = String::new();
    std::fs::File::open(path).ok()?.read_to_string(&mut text).ok()?;
    let text = text.trim();
    (!text.is_empty()).then(|| text.to_string())
}

/// Takes the lock of the results folder `dir` (which must exist); `what` describes the
/// command for whoever finds the folder locked (e.g. "`study run` of study `smoke`"). Refused
/// with [`Error::Locked`] while another process holds it in a way that excludes `access`.
pub fn lock(dir: &Path, access: Access, what: &str) -> Result<FolderLock> {
    let path = dir.join(LOCK_FILE);
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(io("open the lock file", &path))?;
    let attempt = match access {
        Access::Exclusive => file.try_lock(),
        Access::Shared => file.try_lock_shared(),
    };
    let exclusive = access == Access::Exclusive;
    match attempt {
        Ok(()) => {
            let mut lock = FolderLock { file, exclusive, unsupported: None };
            if exclusive {
                let record = format!("pid {} on host {} ({what})\n", std::process::id(), files::host_name());
                let f = &mut lock.file;
                f.set_len(0)
                    .and_then(|()| f.rewind())
                    .and_then(|()| f.write_all(record.as_bytes()))
                    .map_err(io("write the lock file", &path))?;
            }
            Ok(lock)
        }
        Err(std::fs::TryLockError::WouldBlock) => {
            let shards_hold_it = exclusive && file.try_lock_shared().is_ok();
            let _ = file.unlock();
            let (holder, advice) = if shards_hold_it {
                (
                    "sharded runs (`study run --shard`, which share the lock)".to_string(),
                    "collect or run it unsharded once they have finished",
                )
            } else {
                let holder = holder_of(&path).unwrap_or_else(|| "another process".to_string());
                let advice = if exclusive {
                    "wait until it has finished, or use another --out"
                } else {
                    "start the shards once it has finished"
                };
                (holder, advice)
            };
            Err(Error::Locked { dir: dir.to_path_buf(), holder, advice })
        }
        Err(std::fs::TryLockError::Error(e)) => Ok(FolderLock { file, exclusive, unsupported: Some(e.to_string()) }),
    }
}

/// Takes a shared lock of the results folder `dir` for a command that only reads it (`study
/// plot`, `report`): refused while a writer holds it. Nothing is created: a folder without a
/// lock file has no writer (writers create it before they write), and a read-only folder or
/// file system needs none. `dir` must be a folder.
pub fn lock_for_reading(dir: &Path) -> Result<Option<FolderLock>> {
    if !dir.is_dir() {
        let why = if dir.exists() { "it is a file, not a folder" } else { "there is no such folder" };
        return Err(Error::NotResults { dir: dir.to_path_buf(), why: why.to_string() });
    }
    let path = dir.join(LOCK_FILE);
    let file = match std::fs::File::open(&path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) if e.kind() == std::io::ErrorKind::PermissionDenied => return Ok(None),
        Err(e) => return Err(io("open the lock file", &path)(e)),
    };
    match file.try_lock_shared() {
        Ok(()) => Ok(Some(FolderLock { file, exclusive: false, unsupported: None })),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::Locked {
            dir: dir.to_path_buf(),
            holder: holder_of(&path).unwrap_or_else(|| "another process".to_string()),
            advice: "wait until it has finished",
        }),
        Err(std::fs::TryLockError::Error(e)) => {
            Ok(Some(FolderLock { file, exclusive: false, unsupported: Some(e.to_string()) }))
        }
    }
}

/// Marks `dir` as being written by a run of `study` (spec hash `spec`): [`INCOMPLETE`], written
/// atomically before the first table.
pub fn begin_writing(dir: &Path, study: &str, spec: &str) -> Result<()> {
    let record = serde_json::json!({
        "study": study, "spec_sha256": spec, "pid": std::process::id(), "host": files::host_name(),
    });
    files::write_json(&dir.join(INCOMPLETE), &record)
}

/// Clears the mark of [`begin_writing`] once the tables and the manifest are written.
pub fn end_writing(dir: &Path) -> Result<()> {
    let path = dir.join(INCOMPLETE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io("remove", &path)(e)),
        _ => Ok(()),
    }
}

/// The study of an unfinished write's mark, if `dir` has one (`Some("")` if it cannot be read).
fn unfinished(dir: &Path) -> Option<String> {
    let bytes = std::fs::read(dir.join(INCOMPLETE)).ok()?;
    let json: serde_json::Value = serde_json::from_slice(&bytes).unwrap_or_default();
    Some(json["study"].as_str().unwrap_or("").to_string())
}

/// The key–value metadata of the folder's `cases.parquet`: `None` without one; `Err` with the
/// reason it cannot be read.
fn table_metadata(dir: &Path) -> Option<std::result::Result<Vec<(String, String)>, String>> {
    let path = dir.join("cases.parquet");
    path.exists().then(|| super::parquet::key_values(&path).map_err(|e| e.to_string()))
}

fn meta<'a>(kv: &'a [(String, String)], key: &str) -> Option<&'a str> {
    kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// Checks that `dir` is a complete results folder of the tool, for the commands that read one
/// (`summary`, `plot`, `report`, `compare`): a folder, no unfinished write, a manifest of the
/// tool, a `cases.parquet` whose metadata names the same study and study file (hash) as the
/// manifest, and every table and drawing the manifest lists present.
pub fn check_results(dir: &Path) -> Result<()> {
    let not = |why: String| Err(Error::NotResults { dir: dir.to_path_buf(), why });
    if !dir.is_dir() {
        return not(if dir.exists() { "it is a file, not a folder".into() } else { "there is no such folder".into() });
    }
    if let Some(study) = unfinished(dir) {
        let whose = if study.is_empty() { String::new() } else { format!(" of study `{study}`") };
        return not(format!(
            "a run{whose} began writing its tables there and did not finish (the disk filled, or it was killed), so its tables and manifest may be of different runs; run `study run` (or `study collect`) again to rewrite them"
        ));
    }
    let manifest = match read_manifest(dir) {
        Ok(Some(m)) => m,
        Ok(None) if dir.join("cases.parquet").exists() => {
            return not("it has a cases.parquet but no manifest.json: not written by slabtrack, or damaged; run the study again".into());
        }
        Ok(None) => {
            return not("it has neither cases.parquet nor manifest.json: no study has written its tables there".into());
        }
        Err((path, reason)) => return not(format!("{} cannot be read ({reason})", path.display())),
    };
    if manifest["tool"].as_str() != Some("slabtrack") {
        return not("its manifest.json is not slabtrack's".into());
    }
    let study = manifest["study"].as_str().unwrap_or("");
    let kv = match table_metadata(dir) {
        None => return not("it has no cases.parquet".into()),
        Some(Err(reason)) => return not(format!("its cases.parquet cannot be read ({reason})")),
        Some(Ok(kv)) => kv,
    };
    match meta(&kv, "study") {
        None => return not("its cases.parquet was not written by slabtrack (no study in its metadata)".into()),
        Some(s) if s != study => {
            return not(format!(
                "its cases.parquet is of study `{s}` but its manifest.json of `{study}`: they are of different runs; run the study again"
            ));
        }
        Some(_) => {}
    }
    let (a, b) = (meta(&kv, "spec_sha256"), manifest["provenance"]["spec_sha256"].as_str());
    if a != b {
        return not(format!(
            "its cases.parquet and manifest.json are of different runs (study file SHA-256 {} against {}); run the study again",
            a.unwrap_or("none"),
            b.unwrap_or("none")
        ));
    }
    for name in manifest["tables"].as_array().into_iter().flatten().filter_map(|v| v.as_str()) {
        if !dir.join(format!("{name}.parquet")).exists() {
            return not(format!("{name}.parquet, listed in its manifest.json, is missing"));
        }
    }
    for name in manifest["drawings"].as_array().into_iter().flatten().filter_map(|v| v.as_str()) {
        if !dir.join(DRAWINGS).join(name).exists() {
            return not(format!("{DRAWINGS}/{name}, listed in its manifest.json, is missing"));
        }
    }
    Ok(())
}

/// Which study a results folder belongs to, by its witnesses: `manifest.json`, the mark of an
/// unfinished write, and the key–value metadata of `cases.parquet`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Owner {
    /// No manifest and no tables: a new folder, or only shards have run into it.
    Nobody,
    Study(String),
    /// A manifest that cannot be read (it is rewritten by the next run), and no other witness
    /// that names another study.
    Unreadable {
        path: PathBuf,
        reason: String,
    },
    /// Tables whose study cannot be told: a `cases.parquet` without the tool's metadata, or
    /// that cannot be read, and no manifest that names a study.
    Unknown {
        why: String,
    },
}

fn read_manifest(dir: &Path) -> std::result::Result<Option<serde_json::Value>, (PathBuf, String)> {
    let path = dir.join(MANIFEST);
    match std::fs::read(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err((path, e.to_string())),
        Ok(bytes) => serde_json::from_slice(&bytes).map(Some).map_err(|e| (path, e.to_string())),
    }
}

/// The folder's owner: the study its manifest names; a study that another witness names
/// instead (an unfinished write's mark, the tables' metadata) wins, so that a deleted or
/// damaged manifest does not let another study replace the tables.
pub fn owner(dir: &Path) -> Owner {
    let from_manifest = match read_manifest(dir) {
        Ok(None) => Ok(None),
        // `study` at the top; manifests of older versions have it only in `provenance`.
        Ok(Some(json)) => match json["study"].as_str().or_else(|| json["provenance"]["study"].as_str()) {
            Some(s) => Ok(Some(s.to_string())),
            None => Err((dir.join(MANIFEST), "no study name".to_string())),
        },
        Err(e) => Err(e),
    };
    let marked = unfinished(dir).filter(|s| !s.is_empty());
    let tables = table_metadata(dir);
    let in_tables = match &tables {
        Some(Ok(kv)) => meta(kv, "study").map(String::from),
        _ => None,
    };
    let named = [marked.as_ref(), in_tables.as_ref(), from_manifest.as_ref().ok().and_then(|m| m.as_ref())];
    if let Ok(Some(m)) = &from_manifest {
        // Another study named by a second witness.
        if let Some(other) = [&marked, &in_tables].into_iter().flatten().find(|s| *s != m) {
            return Owner::Study(other.clone());
        }
        return Owner::Study(m.clone());
    }
    if let Some(s) = named.into_iter().flatten().next() {
        return Owner::Study(s.clone());
    }
    match (from_manifest, tables) {
        (Ok(None), None) => Owner::Nobody,
        (Err((path, reason)), None) => Owner::Unreadable { path, reason },
        (_, Some(Err(reason))) => Owner::Unknown { why: format!("its cases.parquet cannot be read: {reason}") },
        (_, Some(Ok(_))) => Owner::Unknown {
            why: "its cases.parquet has no slabtrack metadata (another tool's table?) and there is no manifest.json"
                .to_string(),
        },
        (Ok(Some(_)), None) => unreachable!("a manifest naming a study returned above"),
    }
}

/// Removes the tables of an earlier run that this run did not write: `<name>.parquet` for
/// every `name` in `known` (the tables the tool writes) or in the table list of the folder's
/// current `manifest.json` (an earlier version's), but not in `written`. Nothing else is ever
/// removed. Call it after writing the tables and before writing the new manifest. Returns the
/// names removed.
pub fn remove_stale_tables(dir: &Path, written: &[String], known: &[&str]) -> Result<Vec<String>> {
    let mut candidates: Vec<String> = known.iter().map(|s| s.to_string()).collect();
    if let Ok(Some(json)) = read_manifest(dir) {
        for name in json["tables"].as_array().into_iter().flatten().filter_map(|v| v.as_str()) {
            let plain = !name.is_empty() && !name.starts_with('.') && !name.contains(['/', '\\']);
            if plain && !candidates.iter().any(|c| c == name) {
                candidates.push(name.to_string());
            }
        }
    }
    let mut removed = Vec::new();
    for name in candidates.into_iter().filter(|c| !written.contains(c)) {
        let path = dir.join(format!("{name}.parquet"));
        match std::fs::remove_file(&path) {
            Ok(()) => removed.push(name),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io("remove the stale table", &path)(e)),
        }
    }
    Ok(removed)
}

/// The folder of the results folder that holds the cases' ParaView drawings.
pub const DRAWINGS: &str = "vtk";

/// Writes `<dir>/vtk/<name>` atomically (a reader never sees half a file).
pub fn write_drawing(dir: &Path, name: &str, bytes: &[u8]) -> Result<()> {
    let folder = dir.join(DRAWINGS);
    super::files::create_dir(&folder, "create the drawings folder")?;
    super::files::write_atomic(&folder.join(name), bytes)
}

/// Removes the `.vtu` files of `<dir>/vtk` that this run did not write (cases no longer in the
/// study, or 2D now); the folder too when it is left empty.
pub fn remove_stale_drawings(dir: &Path, written: &[String]) -> Result<()> {
    let folder = dir.join(DRAWINGS);
    let Ok(entries) = std::fs::read_dir(&folder) else { return Ok(()) };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if name.ends_with(".vtu") && !written.contains(&name) {
            std::fs::remove_file(entry.path()).map_err(io("remove the stale drawing", &entry.path()))?;
        }
    }
    if written.is_empty() {
        let _ = std::fs::remove_dir(&folder);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exclusive excludes everything, shared admits shared; the refusal names the holder, and
    /// the lock goes with its holder.
    #[test]
    fn exclusive_and_shared_locks() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let run = lock(d, Access::Exclusive, "`study run` of study `a`").unwrap();
        let e = lock(d, Access::Exclusive, "x").unwrap_err().to_string();
        assert!(e.contains(&format!("pid {} on host", std::process::id())) && e.contains("study `a`"), "{e}");
        let e = lock(d, Access::Shared, "x").unwrap_err().to_string();
        assert!(e.contains("study `a`") && e.contains("start the shards"), "{e}");
        drop(run);
        let (s1, s2) = (lock(d, Access::Shared, "s").unwrap(), lock(d, Access::Shared, "s").unwrap());
        let e = lock(d, Access::Exclusive, "x").unwrap_err().to_string();
        assert!(e.contains("sharded runs"), "{e}");
        drop((s1, s2));
        let again = lock(d, Access::Exclusive, "y").unwrap();
        assert!(again.unsupported.is_none());
    }

    /// Only the tool's tables go: known ones and those an earlier manifest lists.
    #[test]
    fn stale_tables_and_owner() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        assert_eq!(owner(d), Owner::Nobody);
        for f in ["cases.parquet", "receptance.parquet", "slab_moment.parquet", "old.parquet", "mine.parquet", "x.txt"]
        {
            std::fs::write(d.join(f), "x").unwrap();
        }
        std::fs::write(d.join(MANIFEST), r#"{"provenance": {"study": "s"}, "tables": ["old", "../x", "cases"]}"#)
            .unwrap();
        assert_eq!(owner(d), Owner::Study("s".into()));
        let written = vec!["cases".to_string(), "receptance".to_string()];
        let mut removed = remove_stale_tables(d, &written, &["cases", "receptance", "slab_moment"]).unwrap();
        removed.sort();
        assert_eq!(removed, ["old", "slab_moment"]);
        let mut left: Vec<String> =
            std::fs::read_dir(d).unwrap().flatten().map(|e| e.file_name().to_string_lossy().to_string()).collect();
        left.sort();
        assert_eq!(left, ["cases.parquet", "manifest.json", "mine.parquet", "receptance.parquet", "x.txt"]);
        std::fs::write(d.join(MANIFEST), "{").unwrap();
        // A damaged manifest beside a table that cannot be read: nobody can tell whose.
        assert!(matches!(owner(d), Owner::Unknown { .. }));
        std::fs::remove_file(d.join("cases.parquet")).unwrap();
        assert!(matches!(owner(d), Owner::Unreadable { .. }));
    }
}
