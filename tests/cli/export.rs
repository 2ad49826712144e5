//! `study export` and studies that export.

use super::*;

/// `study export`: a case named by index and by id writes the Matrix Market files (NIST
/// banner, as many equations as the DOF table), the mesh and the ABAQUS input into the default
/// folder results/<study>/export/<case id>/, with no temporary file left; formats may be
/// comma-separated; an unknown case names the valid range, an unknown format the allowed ones.
#[test]
fn export_writes_the_model_and_rejects_unknown_cases_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke_export.yaml");
    let spec = spec.to_str().unwrap();
    let o = study(&["export", spec, "--case", "1", "--format", "mtx,vtu", "--format", "inp"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let root = dir.path().join("results/smoke_export/export");
    let folders: Vec<_> = std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(folders.len(), 1, "{folders:?}");
    let out = &folders[0];
    let case: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("case.json")).unwrap()).unwrap();
    assert_eq!(case["case_index"], 1);
    let id = case["case_id"].as_str().unwrap().to_string();
    assert_eq!(out.file_name().unwrap().to_string_lossy(), id);
    let n = case["equations"].as_u64().unwrap() as usize;
    let k = std::fs::read_to_string(out.join("K.mtx")).unwrap();
    assert!(k.starts_with("%%MatrixMarket matrix coordinate real symmetric\n"), "{}", &k[..80]);
    let size = k.lines().find(|l| !l.starts_with('%')).unwrap();
    assert!(size.starts_with(&format!("{n} {n} ")), "{size}");
    let dofs = std::fs::read_to_string(out.join("dofs.csv")).unwrap();
    assert_eq!(dofs.lines().count(), n + 1);
    assert!(dofs.starts_with("equation_1based,node_1based,x_m,y_m,z_m,dof\n"));
    let ops = std::fs::read_to_string(out.join("operators.csv")).unwrap();
    assert!(ops.contains("1,rail_seat,rail,seat,") && ops.contains("slab_midspan"), "{ops}");
    let inp = std::fs::read_to_string(out.join("model.inp")).unwrap();
    assert!(inp.starts_with("*HEADING\n") && inp.contains("*ELEMENT, TYPE=B21") && inp.contains("*FREQUENCY"));
    for name in ["M.mtx", "C.mtx", "operators.mtx", "dofs.parquet", "README.txt", "mesh.vtu"] {
        assert!(out.join(name).exists(), "{name}");
    }
    assert!(!std::fs::read_dir(out).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));

    // By id, into --out, one format.
    let o = study(&["export", spec, "--case", &id, "--format", "vtu", "--out", "by_id"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(dir.path().join("by_id/mesh.vtu").exists() && !dir.path().join("by_id/K.mtx").exists());

    let o = study(&["export", spec, "--case", "7"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no case `7`") && text(&o).contains("0 to 1"), "{}", text(&o));
    let o = study(&["export", spec, "--case", "0", "--format", "stl"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("mtx") && text(&o).contains("vtu") && text(&o).contains("inp"), "{}", text(&o));
}

/// `export: {formats: [...]}` in a study file: a run exports every case into
/// <out>/export/<case id>/; an unknown format is located in the file and the allowed ones named.
#[test]
fn a_study_with_export_writes_every_case() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = std::fs::read_to_string(repo("studies/smoke_export.yaml")).unwrap();
    std::fs::write(dir.path().join("s.yaml"), format!("{yaml}export: {{formats: [mtx]}}\n")).unwrap();
    let o = study(&["run", "s.yaml", "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let ids = cases.column("case_id").unwrap().str().unwrap().clone();
    assert_eq!(ids.len(), 2);
    for id in (0..ids.len()).filter_map(|i| ids.get(i)) {
        let folder = dir.path().join("out/export").join(id);
        assert!(folder.join("K.mtx").exists() && folder.join("case.json").exists(), "{}", folder.display());
        assert!(!folder.join("mesh.vtu").exists());
    }
    std::fs::write(dir.path().join("bad.yaml"), format!("{yaml}export: {{formats: [mtx, stl]}}\n")).unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("unknown format `stl`; choose from mtx, vtu, inp"), "{}", text(&o));
}
