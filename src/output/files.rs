//! Folders and small files, written atomically (a temporary file of a unique name, then a
//! rename), and the names that keep concurrent writers apart.

use super::error::{Error, Result};
use crate::study;
use sha2::{Digest, Sha256};
use std::hash::{BuildHasher, Hasher};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The error of an I/O operation: what was being done, on which path.
pub(crate) fn io<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> Error + 'a {
    move |source| Error::Io { action, path: path.to_path_buf(), source }
}

/// SHA-256 of `bytes`, in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The name of this host, for temporary names and lock records (only letters, digits, `-`,
/// `_` and `.`; `localhost` if it cannot be found).
pub fn host_name() -> &'static str {
    static HOST: OnceLock<String> = OnceLock::new();
    HOST.get_or_init(|| {
        let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .or_else(|| std::env::var("COMPUTERNAME").ok())
            .unwrap_or_default();
        let name: String =
            raw.trim().chars().filter(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')).take(40).collect();
        if name.is_empty() { "localhost".to_string() } else { name }
    })
}

/// A name no other writer uses at the same time: host, process id, a counter of this process
/// and a random number (processes of a Slurm job array run on different hosts and may reuse
/// process ids; threads of one process differ by the counter).
/// The memory this process may use [bytes]: `SLABTRACK_MEMORY_GIB` if set (to plan on a login
/// node for bigger compute nodes), else the machine's (MemTotal of /proc/meminfo), less if a
/// cgroup limit (cgroup v2 `memory.max`, as Slurm's task/cgroup plugin sets it) or a Slurm
/// allocation (`SLURM_MEM_PER_NODE`, MB) says so. None where none of these can be read. A
/// `SLABTRACK_MEMORY_GIB` that is not a positive number of GiB is an error (a silent default
/// would plan for the wrong machine).
pub fn memory_limit() -> Result<Option<u64>> {
    if let Ok(v) = std::env::var("SLABTRACK_MEMORY_GIB") {
        return match v.trim().parse::<f64>() {
            Ok(gib) if gib > 0.0 && gib.is_finite() => Ok(Some((gib * (1u64 << 30) as f64) as u64)),
            _ => Err(Error::Environment {
                variable: "SLABTRACK_MEMORY_GIB",
                value: v,
                expected: "expected a positive number of GiB without a unit, e.g. 64 or 1.5",
            }),
        };
    }
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        t.lines()
            .find_map(|l| l.strip_prefix("MemTotal:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    let cgroup = std::fs::read_to_string("/sys/fs/cgroup/memory.max").ok().and_then(|t| t.trim().parse::<u64>().ok());
    let slurm = std::env::var("SLURM_MEM_PER_NODE").ok().and_then(|v| v.parse::<u64>().ok()).map(|mb| mb << 20);
    Ok([total, cgroup, slurm].into_iter().flatten().min())
}

pub fn unique_suffix() -> String {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let count = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(count);
    h.write_u128(std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos()));
    format!("{}-{}-{count}-{:08x}", host_name(), std::process::id(), h.finish() as u32)
}

/// The temporary file `path` is written to before it is renamed into place:
/// `<name>.<unique>.tmp` in the same folder (a rename within a file system is atomic).
pub(crate) fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!("{name}.{}.tmp", unique_suffix()))
}

/// Whether `name` is a temporary file of [`temp_path`] for a table or a JSON file (or of an
/// older version: `<name>.parquet.tmp`, `<name>.json.tmp`).
fn is_partial_file(name: &str) -> bool {
    name.ends_with(".tmp") && (name.contains(".parquet.") || name.contains(".json."))
}

/// Writes `bytes` to `path` atomically (temporary file, flushed to disk, renamed); the
/// temporary file is removed if anything fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let written = (|| {
        let mut file = std::fs::File::create(&tmp).map_err(io("create", &tmp))?;
        file.write_all(bytes).map_err(io("write", &tmp))?;
        file.sync_all().map_err(io("write", &tmp))?;
        std::fs::rename(&tmp, path).map_err(io("write", path))
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Writes `bytes` to a new file `path` (inside a private temporary folder), not flushed: what
/// is written this way is verified when read (the cache's entries record every file's size and
/// SHA-256), so a file a power loss truncated is found and recomputed, not trusted.
pub(crate) fn write_new(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut file = std::fs::File::create(path).map_err(io("create", path))?;
    file.write_all(bytes).map_err(io("write", path))
}

pub(crate) fn json_bytes(value: &serde_json::Value) -> Vec<u8> {
    serde_json::to_string_pretty(value).expect("a JSON value serializes").into_bytes()
}

pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    write_atomic(path, &json_bytes(value))
}

pub fn create_dir(path: &Path, what: &'static str) -> Result<()> {
    std::fs::create_dir_all(path).map_err(io(what, path))
}

/// Reads a study file: its text and the SHA-256 of its bytes.
pub fn read_spec(path: &Path) -> study::Result<(String, String)> {
    let bytes = std::fs::read(path).map_err(|source| study::Error::Read { file: path.to_path_buf(), source })?;
    let hash = sha256_hex(&bytes);
    let text = String::from_utf8(bytes).map_err(|e| {
        // Point at the first byte that is not UTF-8 (line and column of the characters before).
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
        let start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&good[start..]).chars().count() as u64 + 1;
        study::Error::Spec {
            file: path.to_path_buf(),
            issues: vec![study::SpecIssue {
                span: study::Span { line, column },
                path: "(file)".into(),
                message: format!(
                    "byte 0x{:02x} is not UTF-8 text: study files are UTF-8 (save it as UTF-8)",
                    e.as_bytes()[good.len()]
                ),
            }],
        }
    })?;
    Ok((text, hash))
}

/// Removes the temporary table and JSON files a killed run left in `dir` (never a finished
/// table, never a file the tool did not write).
pub fn remove_partial_files(dir: &Path) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(io("list", dir))?;
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_file() && is_partial_file(&entry.file_name().to_string_lossy()) {
            match std::fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io("remove", &path)(e)),
                _ => {}
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_unique_and_recognised() {
        let p = Path::new("/x/cases.parquet");
        let (a, b) = (temp_path(p), temp_path(p));
        assert_ne!(a, b);
        let name = a.file_name().unwrap().to_string_lossy().to_string();
        assert!(name.starts_with("cases.parquet.") && name.contains(&format!("-{}-", std::process::id())), "{name}");
        assert!(is_partial_file(&name));
        assert!(is_partial_file("manifest.json.tmp") && is_partial_file("receptance.parquet.tmp"));
        assert!(!is_partial_file("notes.tmp") && !is_partial_file("cases.parquet"));
    }
}
