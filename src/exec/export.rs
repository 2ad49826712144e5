//! `study export`: one case's model as files for other codes (thesis section 3.3, Figure
//! 3.15: the model leaves the program as its topology and its global K, M and C). Orchestration
//! only: the case is found, its model built as a run builds it, and the output layer writes.

use super::case::build_model;
use crate::analysis::export::{dof_table, operator_node, receptance_operators};
use crate::error::{Error, Result};
use crate::model::schema;
use crate::output::abaqus::Steps;
use crate::output::export::{CaseInfo, MatrixExport, write_case_json, write_inp, write_matrices, write_mesh_vtu};
use crate::study::{Case, Plan};
use std::path::{Path, PathBuf};

/// The file formats of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Format {
    /// K, M, C as Matrix Market files with the DOF table and the receptance operators.
    Mtx,
    /// The mesh as a VTK unstructured grid.
    Vtu,
    /// The model as an ABAQUS input file.
    Inp,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Mtx => "mtx",
            Format::Vtu => "vtu",
            Format::Inp => "inp",
        }
    }
    /// The format of a name of [`crate::study::spec::EXPORT_FORMATS`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "mtx" => Some(Format::Mtx),
            "vtu" => Some(Format::Vtu),
            "inp" => Some(Format::Inp),
            _ => None,
        }
    }
}

/// The case a user names: its index in the study (as `study plan` numbers them) or its id.
pub fn find_case<'a>(plan: &'a Plan, key: &str) -> Result<&'a Case> {
    let key = key.trim();
    let found = match key.parse::<usize>() {
        Ok(i) => plan.cases.get(i),
        Err(_) => plan.cases.iter().find(|c| c.id == key),
    };
    found.ok_or_else(|| Error::UnknownCase {
        study: plan.name.clone(),
        given: key.to_string(),
        cases: plan.cases.len(),
    })
}

/// Writes the files of `formats` for `case` into `dir` (created if missing); returns their
/// paths.
pub fn export_case(
    plan: &Plan,
    case: &Case,
    formats: &[Format],
    dir: &Path,
    provenance: &[(String, String)],
) -> Result<Vec<PathBuf>> {
    crate::output::files::create_dir(dir, "create export folder")?;
    let model = build_model(&case.config)?;
    let model = model.as_ref();
    let mut settings = case.config.analyses.receptance.clone().unwrap_or_default();
    if case.config.analyses.receptance.is_none() {
        // The seat a receptance of this track would use by default (the middle one).
        let mut c = case.config.clone();
        c.analyses.receptance = Some(settings);
        schema::centre_on_track(&mut c, &|_| false);
        settings = c.analyses.receptance.expect("set above");
    }
    let operators = receptance_operators(model, &settings)?;
    let mesh = model.mesh();
    let info = CaseInfo {
        study: &plan.name,
        index: case.index,
        id: &case.id,
        model: model.kind().name(),
        equations: model.system().n(),
        seat: (settings.seat, model.seat_x(settings.seat)),
    };
    let title = format!("study {} case {} ({}), {}", plan.name, case.index, case.id, model.kind().name());
    let mut written = Vec::new();
    if formats.contains(&Format::Mtx) {
        let dofs = dof_table(model, &mesh);
        let export = MatrixExport {
            title: title.clone(),
            system: model.system(),
            dofs: &dofs,
            operators: &operators,
            provenance: provenance.to_vec(),
        };
        written.extend(write_matrices(dir, &export)?);
    }
    if formats.contains(&Format::Vtu) {
        let path = dir.join("mesh.vtu");
        write_mesh_vtu(&path, &mesh)?;
        written.push(path);
    }
    let mut inp = None;
    if formats.contains(&Format::Inp) {
        let path = dir.join("model.inp");
        let load_node = operator_node(model, &operators[0].operator)
            .ok_or(crate::analysis::Error::NotAvailable { what: "a receptance seat off the rail's nodes" })?;
        // ABAQUS's steady-state step starts at the sweep's first frequency above 0 Hz.
        let frequencies: Vec<f64> = settings.frequencies().into_iter().filter(|&f| f > 0.0).collect();
        let receptance = match (frequencies.first(), frequencies.last()) {
            (Some(&first), Some(&last)) => (first, last, frequencies.len()),
            _ => (settings.f_step, settings.f_step, 1),
        };
        let steps = Steps { modes_f_max: case.config.modes.f_max, receptance, load_node };
        let header = vec![format!("slabtrack export: {title}")];
        inp = Some(write_inp(&path, &model.fe_model(), &mesh, &steps, &header)?);
        written.push(path);
    }
    written.push(write_case_json(dir, &info, &mesh, &operators, inp.as_ref())?);
    crate::output::export::remove_stale_exports(dir, &written)?;
    Ok(written)
}

/// The exports a study file asks for (`export: {formats: [...]}`) after a run that wrote its
/// tables: every case that did not fail, into `<out_dir>/export/<case id>/`; returns how many.
pub fn export_study(plan: &Plan, report: &super::StudyReport, provenance: &[(String, String)]) -> Result<usize> {
    let Some(names) = &plan.export else { return Ok(0) };
    if !report.tables_written {
        return Ok(0);
    }
    let formats: Vec<Format> = names.iter().filter_map(|n| Format::from_name(n)).collect();
    let failed: std::collections::HashSet<&str> = report.failed.iter().map(|(_, id, _)| id.as_str()).collect();
    let cases: Vec<&Case> = plan.cases.iter().filter(|c| !failed.contains(c.id.as_str())).collect();
    for case in &cases {
        export_case(plan, case, &formats, &report.out_dir.join("export").join(&case.id), provenance)?;
    }
    Ok(cases.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CaseConfig, ModelKind};
    use crate::output::mtx::{read_columns, read_symmetric};
    use crate::solve::harmonic::HarmonicSolver;
    use crate::solve::lanczos::{EigenOptions, modes_below};
    use crate::solve::statics::StaticSolver;
    use faer::sparse::SparseColMat;

    fn plan_of(config: CaseConfig) -> Plan {
        let id = crate::study::plan::case_id(&config);
        Plan {
            name: "t".into(),
            cases: vec![Case { index: 0, id, config, varied: vec![], memory_bytes: 0.0 }],
            varied_paths: vec![],
            warnings: vec![],
            design: None,
            compare: None,
            export: None,
            calibration: None,
        }
    }

    /// The bits of the lower triangle's values, column by column.
    fn bits(a: &SparseColMat<usize, f64>) -> Vec<u64> {
        let (cols, rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
        (0..a.ncols())
            .flat_map(|j| (cols[j]..cols[j + 1]).filter(move |&k| rows[k] >= j))
            .map(|k| a.val()[k].to_bits())
            .collect()
    }

    /// Round trip through our own Matrix Market reader (NIST format): K, M and C read back have
    /// the assembled pattern and every value to the bit (the assembly makes them exactly
    /// symmetric, and the file holds the lower triangle), for a 2D track (consistent bed) and a
    /// 3D track with a solid section; so the static deflection under the seat load (the track
    /// stiffness, thesis section 3.3.1), the eigenvalues below 200 Hz and a receptance at 80 Hz
    /// computed from the matrices read back equal the case's bit for bit.
    #[test]
    fn exported_matrices_read_back_reproduce_the_case_bit_for_bit() {
        let mut two = CaseConfig::default();
        two.track.geometry.bays = 12;
        let mut three = two.clone();
        three.model = ModelKind::Track3d;
        three.track.mesh.elements_per_bay = 2;
        three.solid.length = 1.3;
        three.solid.preset = crate::model::track3d::MeshPreset::Low;
        for config in [two, three] {
            let plan = plan_of(config);
            let case = &plan.cases[0];
            let dir = tempfile::tempdir().unwrap();
            export_case(&plan, case, &[Format::Mtx], dir.path(), &[]).unwrap();
            let model = build_model(&case.config).unwrap();
            let s = model.system();
            let read = |name: &str| read_symmetric(&dir.path().join(name)).unwrap();
            let back =
                crate::assembly::System { stiffness: read("K.mtx"), damping: read("C.mtx"), mass: read("M.mtx") };
            for (a, b) in [(&s.stiffness, &back.stiffness), (&s.mass, &back.mass), (&s.damping, &back.damping)] {
                assert_eq!(a.symbolic().col_ptr(), b.symbolic().col_ptr());
                assert_eq!(a.symbolic().row_idx(), b.symbolic().row_idx());
                assert_eq!(bits(a), bits(b));
                let all = |m: &SparseColMat<usize, f64>| m.val().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(all(a), all(b), "both triangles");
            }
            let ops = read_columns(&dir.path().join("operators.mtx")).unwrap();
            let seat = faer::Mat::from_fn(s.n(), 1, |i, _| ops[(i, 0)]);
            // Column 1: the rail over the middle seat (seat 7 of 13).
            let op = model.point(crate::analysis::Line::Rail, model.seat_x(7)).unwrap();
            let expected = crate::assembly::unit_loads(s.n(), [&op]);
            assert!(expected.col(0).iter().zip(seat.col(0).iter()).all(|(a, b)| a.to_bits() == b.to_bits()));
            let deflection = |k| StaticSolver::new(k).unwrap().solve(&seat);
            let (u, v) = (deflection(&s.stiffness), deflection(&back.stiffness));
            assert!(u.col(0).iter().zip(v.col(0).iter()).all(|(a, b)| a.to_bits() == b.to_bits()));
            let lambda_max = (2.0 * std::f64::consts::PI * 200.0).powi(2);
            let modes = |k, m| modes_below(k, m, lambda_max, &EigenOptions::default()).unwrap().values;
            let (a, b) = (modes(&s.stiffness, &s.mass), modes(&back.stiffness, &back.mass));
            assert!(!a.is_empty() && a.len() == b.len());
            assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()), "{a:?} {b:?}");
            let rhs = faer::Mat::from_fn(s.n(), 1, |i, _| faer::c64::new(seat[(i, 0)], 0.0));
            let h = |sys| {
                let solver = HarmonicSolver::new(sys).unwrap();
                solver.solve(&mut solver.workspace(), 80.0, &rhs).unwrap()
            };
            let (a, b) = (h(s), h(&back));
            assert!(
                a.col(0)
                    .iter()
                    .zip(b.col(0).iter())
                    .all(|(x, y)| x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits())
            );
        }
    }
}
