//! The 3D half track (thesis section 3.2.2) with the default solid section (10 bays, medium
//! mesh unless `SLABTRACK_PRESET` says otherwise), on the machine's threads: each phase timed
//! `SLABTRACK_RUNS` times (default 3), medians printed; `SLABTRACK_SLICE` sets the Lanczos slice
//! size, `SLABTRACK_ONLY=breakdown` times the basis phase's pieces on the modes. A one-off driver, not criterion: the
//! phases take seconds to minutes.

use slabtrack::analysis::modal::modal_basis;
use slabtrack::analysis::model3d::{Geometry3d, TrackModel3d};
use slabtrack::analysis::{TrackModel, receptance, stiffness};
use slabtrack::dynamics::interaction::{RunSettings, run};
use slabtrack::dynamics::modal_track::ModalTrack;
use slabtrack::dynamics::vehicle::Bogie;
use slabtrack::model::CaseConfig;
use slabtrack::model::analyses::{ModalSettings, ReceptanceMethod, ReceptanceSettings, StiffnessWindow};
use slabtrack::model::track3d::MeshPreset;
use slabtrack::solve::lanczos::{self, EigenOptions};
use slabtrack::solve::modal;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(name: &str, runs: usize, mut f: impl FnMut() -> T) -> T {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed().as_secs_f64());
    }
    println!("{name:<45} median {:>9.3} s  (runs: {times:.3?})", median(times.clone()));
    last.expect("at least one run")
}

/// The real modes as raw little-endian f64: count, then the values, then the vectors by column.
fn write_modes(file: &str, modes: &lanczos::Modes) {
    let mut bytes = Vec::new();
    bytes.extend((modes.values.len() as f64).to_le_bytes());
    modes.values.iter().for_each(|v| bytes.extend(v.to_le_bytes()));
    for j in 0..modes.vectors.ncols() {
        modes.vectors.col(j).iter().for_each(|v| bytes.extend(v.to_le_bytes()));
    }
    std::fs::write(file, bytes).unwrap();
}

fn read_modes(file: &str, n: usize) -> Option<lanczos::Modes> {
    let bytes = std::fs::read(file).ok()?;
    let f: Vec<f64> = bytes.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let m = f[0] as usize;
    if f.len() != 1 + m + m * n {
        return None;
    }
    Some(lanczos::Modes {
        values: f[1..=m].to_vec(),
        vectors: faer::Mat::from_fn(n, m, |i, j| f[1 + m + j * n + i]),
        factorizations: 0,
        lanczos_steps: 0,
        slices: 0,
        max_residual: 0.0,
        max_orthogonality_error: 0.0,
    })
}

fn main() {
    // `cargo test --all-targets` runs bench targets without `--bench`: nothing to time then.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    // As in a study: faer's kernels on the calling thread, parallelism from rayon.
    slabtrack::solve::sequential_kernels();
    let runs: usize = std::env::var("SLABTRACK_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    let only: Option<String> = std::env::var("SLABTRACK_ONLY").ok();
    let want = |name: &str| only.as_deref().is_none_or(|o| o.split(',').any(|p| name.starts_with(p)));
    let mut config = CaseConfig { model: slabtrack::model::ModelKind::Track3d, ..Default::default() };
    if let Ok(p) = std::env::var("SLABTRACK_PRESET") {
        config.solid.preset = MeshPreset::ALL[MeshPreset::NAMES.iter().position(|n| *n == p).expect("low|medium|high")];
    }
    let params = config.track3d();
    let model = time("assembly", runs, || TrackModel3d::new(&params).unwrap());
    println!("equations {}, solid nodes per bay {:?}", model.system().n(), model.solid_nodes_per_bay());
    if want("geometry") {
        // What a case of a study whose geometry another case built pays: its values alone.
        let geometry =
            time("mesh and pattern (shared by one geometry's cases)", runs, || Geometry3d::new(&params).unwrap());
        time("values on the shared pattern", runs, || TrackModel3d::on_geometry(&params, &geometry).unwrap());
    }
    if want("stiffness") {
        time("stiffness window 55-67", runs, || {
            stiffness::track_stiffness(&model, &StiffnessWindow::default()).unwrap()
        });
    }
    let s = model.system();
    let lambda_max = (2.0 * std::f64::consts::PI * 1500.0f64).powi(2);
    let mut eigen_options = EigenOptions::default();
    if let Some(size) = std::env::var("SLABTRACK_SLICE").ok().and_then(|s| s.parse().ok()) {
        eigen_options.slice_size = size;
    }
    let mut real = None;
    if want("modes") || want("breakdown") {
        let m = time("real modes below 1500 Hz", runs, || {
            lanczos::modes_below(&s.stiffness, &s.mass, lambda_max, &eigen_options).unwrap()
        });
        println!(
            "  {} modes, {} slices, {} factorizations, {} Lanczos steps, max residual {:.1e}",
            m.values.len(),
            m.slices,
            m.factorizations,
            m.lanczos_steps,
            m.max_residual
        );
        real = Some(m);
    }
    if want("breakdown") {
        // The basis phase piece by piece on the modes above: C_r, the complex modes, and faer's
        // dense eigensolver alone on the state matrix (with and without eigenvectors).
        let real = real.as_ref().expect("modes computed");
        let c_r = time("  damping projection C_r", runs, || modal::project(&s.damping, &real.vectors));
        time("  complex modes (state-space eigenproblem)", runs, || modal::complex_modes(&real.values, &c_r).unwrap());
        let m = real.values.len();
        let state = faer::Mat::<f64>::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
            (true, false) if j - m == i => real.values[i].sqrt(),
            (false, true) if j == i - m => -real.values[j].sqrt(),
            (false, false) => -c_r[(i - m, j - m)],
            _ => 0.0,
        });
        println!("  state matrix order {}", 2 * m);
        time("  faer eigen (values and vectors) alone", runs, || state.eigen().unwrap());
        time("  faer eigenvalues alone", runs, || state.eigenvalues().unwrap());
    }
    if !want("basis") && !want("modal_receptance") && !want("contact") {
        return;
    }
    // SLABTRACK_MODES_FILE: the real modes are read from that file when it exists (written
    // there otherwise), so that the phases after the basis can be timed again without the
    // minutes of Lanczos; the complex modes are computed either way.
    let basis = match std::env::var("SLABTRACK_MODES_FILE").ok() {
        None => time("modal basis with complex modes", runs.min(1), || {
            modal_basis(&model, &ModalSettings::default()).unwrap()
        }),
        Some(file) => {
            let real = match read_modes(&file, s.n()) {
                Some(real) => real,
                None => {
                    let real = lanczos::modes_below(&s.stiffness, &s.mass, lambda_max, &eigen_options).unwrap();
                    write_modes(&file, &real);
                    real
                }
            };
            time("complex modes of the read real modes", runs.min(1), || {
                slabtrack::solve::modal::ModalBasis::new(real.clone(), &s.damping).unwrap()
            })
        }
    };
    if want("modal_receptance") {
        let settings = ReceptanceSettings { method: ReceptanceMethod::Modal, ..Default::default() };
        time("modal receptance 0-1500 Hz by 1 Hz", runs, || {
            receptance::receptance(&model, &settings, Some((&basis, true))).unwrap()
        });
    }
    if want("direct_receptance") {
        let settings = ReceptanceSettings { f_min: 100.0, f_max: 101.0, f_step: 1.0, ..Default::default() };
        time("direct receptance, 2 frequencies", runs, || receptance::receptance(&model, &settings, None).unwrap());
    }
    if want("contact") {
        let bogie = Bogie::default();
        let dt = 2e-5;
        let run40 = RunSettings { speed: 250.0 / 3.6, start: 19.0, distance: 40.0, dt, hertz_constant: 93e9 };
        time("  of which the modal track's set-up", runs, || ModalTrack::new(&model, &basis, dt, true).unwrap());
        time("bogie 40 m at 250 km/h, modal", runs, || {
            run(&mut ModalTrack::new(&model, &basis, dt, true).unwrap(), &bogie, &run40, &|_| 0.0).unwrap()
        });
    }
}
