//! Drives the `study` binary as a user would: runs bundled studies, reads the tables back with
//! polars, and feeds it bad study files, asserting the messages. One module per command or
//! area (below); the helpers they share are here.

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Hostile inputs and partial failures of the newer commands.
#[path = "cli/trust.rs"]
mod trust;

#[path = "cli/analyses.rs"]
mod analyses;
#[path = "cli/calibration.rs"]
mod calibration;
#[path = "cli/check.rs"]
mod check;
#[path = "cli/cluster.rs"]
mod cluster;
#[path = "cli/compare.rs"]
mod compare;
#[path = "cli/docs.rs"]
mod docs;
#[path = "cli/export.rs"]
mod export;
#[path = "cli/figures.rs"]
mod figures;
#[path = "cli/folder.rs"]
mod folder;
#[path = "cli/sensitivity.rs"]
mod sensitivity;

fn study(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).current_dir(dir).output().expect("binary runs")
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .finish()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Entries in place in the cache (not the temporary folders of writes under way).
fn cache_entries(out: &Path) -> usize {
    std::fs::read_dir(out.join("cache"))
        .map(|d| {
            d.flatten()
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.') && e.path().join("entry.json").is_file())
                .count()
        })
        .unwrap_or(0)
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        }
        out.push(p);
    }
    out
}

fn assert_same_tables(a: &Path, b: &Path) {
    for table in ["receptance", "track_stiffness", "foundation"] {
        let (ta, tb) = (read(&a.join(format!("{table}.parquet"))), read(&b.join(format!("{table}.parquet"))));
        assert!(ta.equals_missing(&tb), "{table} differs");
    }
    let drop_time = |df: DataFrame| df.drop("elapsed_s").unwrap();
    let (ca, cb) = (drop_time(read(&a.join("cases.parquet"))), drop_time(read(&b.join("cases.parquet"))));
    for c in ca.get_column_names() {
        assert!(ca.column(c).unwrap().equals_missing(cb.column(c).unwrap()), "cases column {c} differs");
    }
    assert!(ca.equals_missing(&cb));
}

/// The ids of the cases of a results folder, in case order.
fn case_ids(out: &Path) -> Vec<String> {
    let cases = read(&out.join("cases.parquet"));
    let ids = cases.column("case_id").unwrap().str().unwrap().clone();
    (0..ids.len()).map(|i| ids.get(i).unwrap().to_string()).collect()
}

/// Temporary files and folders anywhere under `dir`.
fn temporaries(dir: &Path) -> Vec<PathBuf> {
    walk(dir)
        .into_iter()
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            name.ends_with(".tmp") || name.starts_with(".tmp-")
        })
        .collect()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Runs `args` in `count` processes at once.
fn at_once(args: &[&str], dir: &Path, count: usize) -> Vec<Output> {
    let children: Vec<_> = (0..count)
        .map(|_| {
            Command::new(env!("CARGO_BIN_EXE_study"))
                .args(args)
                .current_dir(dir)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    children.into_iter().map(|c| c.wait_with_output().unwrap()).collect()
}

/// The tables of two result folders are identical (but for the cases' run times).
/// The smoke study run once into `single` and as one shard (0/1) into `sharded`; its path.
fn smoke_single_and_sharded(dir: &Path) -> String {
    let spec = repo("studies/smoke.yaml").to_str().unwrap().to_string();
    for args in [&["--out", "single"][..], &["--out", "sharded", "--shard", "0/1"]] {
        let o = study(&[&["run", spec.as_str(), "--quiet"][..], args].concat(), dir);
        assert!(o.status.success(), "{}", text(&o));
    }
    spec
}

/// `collect` of the shards run into `sharded` succeeds and gives the tables of the single run
/// into `single`.
fn collect_equals_single_run(dir: &Path, spec: &str) {
    let o = study(&["collect", spec, "--out", "sharded"], dir);
    assert!(o.status.success(), "{}", text(&o));
    assert_same_tables(&dir.join("single"), &dir.join("sharded"));
}

/// The data lines of an SVG: polylines drawn 2 px wide (as lines are when they have a legend;
/// axes and grid are 1 px) with more than `min_points` points, spanning more than 30 px in x
/// (the legend's samples are 18 px wide); and its text, after checking that it parses as XML.
fn svg_lines(path: &Path, min_points: usize) -> (usize, String) {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = quick_xml::Reader::from_str(&svg);
    let (mut lines, mut texts) = (0, String::new());
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Empty(e) | quick_xml::events::Event::Start(e))
                if e.name().as_ref() == b"polyline" =>
            {
                let points = e
                    .try_get_attribute("points")
                    .unwrap()
                    .map(|a| a.unescape_value().unwrap().to_string())
                    .unwrap_or_default();
                let xs: Vec<f64> =
                    points.split_whitespace().filter_map(|p| p.split(',').next()?.parse().ok()).collect();
                let extent = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - xs.iter().copied().fold(f64::INFINITY, f64::min);
                let wide = e.try_get_attribute("stroke-width").unwrap().is_some_and(|a| a.value.as_ref() == b"2");
                if xs.len() > min_points && extent > 30.0 && wide {
                    lines += 1;
                }
            }
            Ok(quick_xml::events::Event::Text(t)) => {
                texts.push_str(&t.decode().unwrap());
                texts.push('\n');
            }
            Ok(_) => {}
            Err(e) => panic!("{} is not well-formed XML at {}: {e}", path.display(), reader.buffer_position()),
        }
    }
    (lines, texts)
}

/// A small study with every table a figure is drawn from (stiffness, receptance at both
/// excitations, modes, a modal contact run with the slab envelopes), four cases of a 2 x 2 grid
/// of bed modulus and pad stiffness, and a fifth that fails (a model over the size limit).
fn plotted_study(dir: &Path) -> PathBuf {
    let spec = write_spec(
        dir,
        "plots.yaml",
        "study: plots\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n  vehicle: {speed: 200 km/h}\n\
         analyses:\n  track_stiffness: {first_seat: 19, last_seat: 23}\n  receptance: {seat: 21, f_max: 1200 Hz, f_step: 10 Hz}\n\
         \x20 modes: {}\n  contact: {distance: 4 m, method: modal, slab_response: on}\n\
         cases:\n  - {foundation.stiffness: 50 MN/m^3, pads.stiffness: 40 MN/m}\n  - {foundation.stiffness: 50 MN/m^3, pads.stiffness: 80 MN/m}\n\
         \x20 - {foundation.stiffness: 200 MN/m^3, pads.stiffness: 40 MN/m}\n  - {foundation.stiffness: 200 MN/m^3, pads.stiffness: 80 MN/m}\n\
         \x20 - {geometry.bays: 4000, mesh.elements_per_bay: 256}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir);
    assert_eq!(o.status.code(), Some(1), "one case fails: {}", text(&o));
    dir.join("out")
}

fn bad(spec: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.yaml");
    std::fs::write(&file, spec).unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    text(&o)
}

const HEAD: &str = "study: t\nmodel: track2d\nanalyses:\n  track_stiffness: {}\n";
