//! One case: build the track, run the requested analyses, return summaries and long tables.

use crate::analysis::modal::modal_basis;
use crate::analysis::model3d::{Geometry3d, TrackModel3d};
use crate::analysis::receptance::{self, ReceptanceCurve};
use crate::analysis::resonance;
use crate::analysis::slab::{Envelope, SlabProbe};
use crate::analysis::stiffness::{self, TrackStiffness};
use crate::analysis::{TrackModel, TrackModel2d};
use crate::dynamics::fe_track::FeTrack;
use crate::dynamics::interaction::{History, LocalDeflection, RunSettings, TrackStep, run_with_wheels};
use crate::dynamics::irregularity::{harmonic, interpolate, iso3095, iso3095_sources, wheel_flat};
use crate::dynamics::modal_track::ModalTrack;
use crate::dynamics::spectrum::{dft, lowpass};
use crate::error::{Error, Result};
use crate::model::analyses::{ContactMethod, ContactSettings};
use crate::model::vehicle::IrregularityKind;
use crate::model::{CaseConfig, ModelKind};
pub use crate::output::CaseOutput;
use crate::output::{Scalar, Table};
use crate::solve::modal::ModalBasis;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

fn put(out: &mut CaseOutput, name: &str, v: Option<f64>) {
    out.summaries.push((name.to_string(), v.map_or(Scalar::Null, Scalar::F64)));
}

fn stiffness_table(s: &TrackStiffness) -> Table {
    Table::default().f64("x_m", s.x.clone()).f64("stiffness_n_per_m", s.stiffness.clone())
}

fn receptance_table(curves: &[ReceptanceCurve]) -> Table {
    let mut t = Table::default();
    for c in curves {
        let n = c.frequency.len();
        t.append(
            Table::default()
                .str("response", vec![c.response.name().to_string(); n])
                .str("excitation", vec![c.excitation.name().to_string(); n])
                .f64("freq_hz", c.frequency.clone())
                .f64("re_m_per_n", c.value.iter().map(|z| z.re).collect())
                .f64("im_m_per_n", c.value.iter().map(|z| z.im).collect())
                .f64("abs_m_per_n", c.value.iter().map(|z| z.norm()).collect())
                .f64("phase_rad", c.value.iter().map(|z| z.im.atan2(z.re)).collect()),
        );
    }
    t
}

/// Real modes (kind `ritz` for the augmentation vectors of an augmented basis, with their Rayleigh
/// quotients), then the complex modes with Im(lambda) >= 0 (one of each conjugate pair).
fn modes_table(b: &ModalBasis) -> Table {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut kind = Vec::new();
    let mut mode = Vec::new();
    let (mut freq, mut zeta, mut re, mut im) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, &l) in b.real.values.iter().enumerate() {
        kind.push(Some(if i < b.eigenpairs() { "real" } else { "ritz" }.to_string()));
        mode.push(Some(i as i64 + 1));
        freq.push(Some(l.sqrt() / two_pi));
        zeta.push(None);
        re.push(None);
        im.push(None);
    }
    let cm = &b.complex;
    for (k, (n, l)) in cm.lambda.iter().enumerate().filter(|(_, l)| l.im >= 0.0).enumerate() {
        let (f, z) = cm.frequency_and_damping(n);
        kind.push(Some("complex".to_string()));
        mode.push(Some(k as i64 + 1));
        freq.push(Some(f));
        zeta.push(Some(z));
        re.push(Some(l.re));
        im.push(Some(l.im));
    }
    use crate::output::Column;
    Table::default()
        .with("kind", Column::Str(kind))
        .with("mode", Column::I64(mode))
        .with("freq_hz", Column::F64(freq))
        .with("damping_ratio", Column::F64(zeta))
        .with("re_rad_per_s", Column::F64(re))
        .with("im_rad_per_s", Column::F64(im))
}

/// One result computed once for every case that asks for it by the same key, kept until the
/// last case that needs it is done.
struct Once<T> {
    entries: Mutex<HashMap<String, (Slot<T>, usize)>>,
    computed: std::sync::atomic::AtomicUsize,
}

type Slot<T> = Arc<OnceLock<std::result::Result<Arc<T>, crate::analysis::Error>>>;

impl<T> Default for Once<T> {
    fn default() -> Self {
        Once { entries: Default::default(), computed: Default::default() }
    }
}

impl<T> Once<T> {
    /// Expecting one request per key given (with repeats).
    fn expecting(keys: impl IntoIterator<Item = String>) -> Self {
        let mut entries = HashMap::new();
        for key in keys {
            entries.entry(key).or_insert_with(|| (Slot::default(), 0)).1 += 1;
        }
        Once { entries: Mutex::new(entries), computed: Default::default() }
    }

    /// One more request for `key` than expected (a cached case whose files turned out damaged
    /// is computed after all).
    fn expect_one(&self, key: String) {
        self.entries.lock().expect("shared work lock").entry(key).or_insert_with(|| (Slot::default(), 0)).1 += 1;
    }

    /// The result for `key`, computed by `compute` on `side` (a pool apart from the cases').
    ///
    /// Why apart: the cases run on a rayon pool, and `compute` uses rayon itself. A worker that
    /// waits for its own parallel jobs steals other jobs meanwhile, which can be another case
    /// asking for the same key; its wait in the cell it is filling, or two workers each in the
    /// other's cell, never ends (rayon's documented work stealing while a worker waits in
    /// `join` or `scope`). On a plain thread in a pool with no case jobs, the waiting worker only
    /// blocks.
    fn get(
        &self,
        key: String,
        side: &rayon::ThreadPool,
        compute: impl FnOnce() -> std::result::Result<T, crate::analysis::Error> + Send,
    ) -> std::result::Result<Arc<T>, crate::analysis::Error>
    where
        T: Send + Sync,
    {
        let slot = {
            let mut map = self.entries.lock().expect("shared work lock");
            map.entry(key.clone()).or_insert_with(|| (Slot::default(), 1)).0.clone()
        };
        let result = slot
            .get_or_init(|| {
                self.computed.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                std::thread::scope(|s| {
                    s.spawn(|| side.install(|| compute().map(Arc::new)))
                        .join()
                        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
                })
            })
            .clone();
        let mut map = self.entries.lock().expect("shared work lock");
        if let Some(entry) = map.get_mut(&key) {
            entry.1 = entry.1.saturating_sub(1);
            if entry.1 == 0 {
                map.remove(&key);
            }
        }
        result
    }

    fn computed(&self) -> usize {
        self.computed.load(std::sync::atomic::Ordering::SeqCst)
    }
}

/// Work shared by the cases of a study: the modal basis of each distinct track and modal
/// settings, and the mesh and sparsity pattern of each distinct 3D geometry
/// ([`crate::analysis::model3d::geometry_key`]), each computed once and dropped when the last
/// case that needs it is done.
#[derive(Default)]
pub struct SharedWork {
    bases: Once<ModalBasis>,
    geometries: Once<Geometry3d>,
    /// The pool the shared work is computed on, as many threads as the cases' pool
    /// ([`Once::get`]); made when first needed.
    side: OnceLock<rayon::ThreadPool>,
}

/// The key of a case's modal basis, if it needs one: the canonical text of the parameters the
/// model and the modal settings are made of ([`crate::study::plan::model_canonical`]).
pub fn modal_key(config: &CaseConfig) -> Option<String> {
    config.needs_modal_basis().then(|| crate::study::plan::model_canonical(config))
}

/// The key of a 3D case's geometry.
fn geometry_key(config: &CaseConfig) -> Option<String> {
    (config.model == ModelKind::Track3d).then(|| crate::analysis::model3d::geometry_key(&config.track3d()))
}

/// What a case shares with others (its 3D geometry and its modal basis), to run the cases
/// that share them one after another: each shared result then lives a short while, not the
/// whole study.
pub fn sharing_key(config: &CaseConfig) -> (Option<String>, Option<String>) {
    (geometry_key(config), modal_key(config))
}

impl SharedWork {
    /// Work expected by the given cases (it counts how many need each basis and geometry).
    pub fn for_cases<'a>(configs: impl IntoIterator<Item = &'a CaseConfig>) -> Self {
        let configs: Vec<&CaseConfig> = configs.into_iter().collect();
        SharedWork {
            bases: Once::expecting(configs.iter().filter_map(|c| modal_key(c))),
            geometries: Once::expecting(configs.iter().filter_map(|c| geometry_key(c))),
            side: OnceLock::new(),
        }
    }

    /// Registers a case not counted in [`Self::for_cases`] that is about to run.
    pub fn expect(&self, config: &CaseConfig) {
        if let Some(key) = modal_key(config) {
            self.bases.expect_one(key);
        }
        if let Some(key) = geometry_key(config) {
            self.geometries.expect_one(key);
        }
    }

    fn side(&self) -> Result<&rayon::ThreadPool> {
        if let Some(pool) = self.side.get() {
            return Ok(pool);
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(rayon::current_num_threads())
            .thread_name(|i| format!("shared-work-{i}"))
            .build()
            .map_err(Error::ThreadPool)?;
        Ok(self.side.get_or_init(|| pool))
    }

    /// How many modal bases were computed so far.
    pub fn computed(&self) -> usize {
        self.bases.computed()
    }

    /// How many 3D geometries were built so far.
    pub fn geometries_built(&self) -> usize {
        self.geometries.computed()
    }

    fn basis(&self, config: &CaseConfig, model: &dyn TrackModel) -> Result<Arc<ModalBasis>> {
        let key = modal_key(config).expect("only cases that need a basis ask for one");
        self.bases.get(key, self.side()?, || modal_basis(model, &config.modes)).map_err(Error::ModalBasis)
    }

    /// The case's track model, of the kind its study names; a 3D one on its shared geometry.
    pub fn model(&self, config: &CaseConfig) -> Result<Box<dyn TrackModel>> {
        Ok(match config.model {
            ModelKind::Track2d => Box::new(TrackModel2d::new(&config.track)?),
            ModelKind::Track3d => {
                let params = config.track3d();
                let key = geometry_key(config).expect("a 3D case");
                let geometry = self.geometries.get(key, self.side()?, || Geometry3d::new(&params))?;
                Box::new(TrackModel3d::on_geometry(&params, &geometry)?)
            }
        })
    }
}

/// One run of the bogie: the histories and, if asked for, the slab envelopes (moment, force).
struct Run {
    history: History,
    slab: Option<SlabEnvelopes>,
}

/// Envelopes of the slab moment, the foundation force per length and the foundation pressure.
#[derive(Default)]
struct SlabEnvelopes {
    moment: Envelope,
    force: Envelope,
    pressure: Envelope,
}

/// Metres of slab beyond the wheels at the ends of the run whose envelopes are recorded.
const SLAB_REACH: f64 = 5.0;

/// Tables `slab_moment` and `foundation_force` and their extreme values in `cases`.
fn slab_tables(p: &SlabProbe, e: &SlabEnvelopes, out: &mut CaseOutput) {
    let extreme = |v: &[f64], f: fn(f64, f64) -> f64| v.iter().cloned().reduce(f);
    put(out, "slab_moment_max_nm", extreme(&e.moment.max, f64::max));
    put(out, "slab_moment_min_nm", extreme(&e.moment.min, f64::min));
    put(out, "foundation_force_max_n_per_m", extreme(&e.force.max, f64::max));
    put(out, "foundation_pressure_max_pa", extreme(&e.pressure.max, f64::max));
    out.tables.push((
        "slab_moment".into(),
        Table::default()
            .f64("x_m", p.moment_x.clone())
            .f64("moment_max_nm", e.moment.max.clone())
            .f64("moment_min_nm", e.moment.min.clone()),
    ));
    out.tables.push((
        "foundation_force".into(),
        Table::default()
            .f64("x_m", p.node_x.clone())
            .f64("force_max_n_per_m", e.force.max.clone())
            .f64("force_min_n_per_m", e.force.min.clone())
            .f64("pressure_max_pa", e.pressure.max.clone()),
    ));
}

/// Most halvings of the time step the step control tries.
const MAX_STEP_HALVINGS: usize = 4;

/// Runs `simulate` at `c.dt` and, with `c.step_tolerance` > 0, halves the step until the run
/// at dt / 2 differs from the run at dt by less than the tolerance (RMS over the evaluation
/// window, in units of Q): step doubling on a second-order scheme, whose difference bounds the
/// error of the finer run (about a third of it). Keeps the finer run; records the step used and
/// the last difference.
fn controlled(
    simulate: &dyn Fn(f64) -> Result<Run>,
    c: &ContactSettings,
    q: f64,
    (t0, t1): (f64, f64),
    out: &mut CaseOutput,
) -> Result<(Run, f64)> {
    let (mut h, mut dt) = (simulate(c.dt)?, c.dt);
    if c.step_tolerance > 0.0 {
        let tolerance = c.step_tolerance * q;
        let mut estimate = f64::INFINITY;
        let mut halvings = 0;
        while estimate > tolerance && halvings < MAX_STEP_HALVINGS {
            let finer = simulate(0.5 * dt)?;
            estimate = h.history.step_difference(&finer.history, t0, t1);
            (h, dt, halvings) = (finer, 0.5 * dt, halvings + 1);
        }
        if estimate > tolerance {
            return Err(Error::StepControl { estimate_n: estimate, tolerance_n: tolerance, dt_s: 2.0 * dt, halvings });
        }
        put(out, "contact_step_difference_n", Some(estimate));
    }
    put(out, "contact_dt_s", Some(dt));
    Ok((h, dt))
}

/// The bogie's run (thesis section 3.3.2): contact-force histories (decimated to the output
/// rate), their spectra over the evaluation window, and the summaries of each wheelset.
fn contact_analysis(
    config: &CaseConfig,
    model: &dyn TrackModel,
    basis: Option<&ModalBasis>,
    c: &ContactSettings,
    out: &mut CaseOutput,
) -> Result<()> {
    let bogie = &config.vehicle;
    let length = config.track.length();
    let ir = &config.irregularity;
    let profile = (ir.kind == IrregularityKind::Iso3095)
        .then(|| iso3095(length, ir.lambda_min / 10.0, ir.lambda_min, ir.lambda_max, ir.seed));
    if profile.is_some() {
        // Which published source each band of the limit spectrum comes from.
        out.summaries.push(("irregularity_sources".into(), Scalar::Str(iso3095_sources(ir.lambda_min, ir.lambda_max))));
    }
    let irregularity = |x: f64| match ir.kind {
        IrregularityKind::None => 0.0,
        IrregularityKind::Harmonic => harmonic(x, ir.amplitude, ir.wavelength, ir.from, ir.to.min(length), ir.ramp),
        IrregularityKind::Profile => ir.profile.as_ref().map_or(0.0, |p| interpolate(&p.x, &p.z, x)),
        IrregularityKind::Iso3095 => profile.as_ref().map_or(0.0, |p| p.at(x)),
        IrregularityKind::WheelFlat => 0.0,
    };
    // The flat meets the rail first after half a revolution.
    let circumference = std::f64::consts::TAU * bogie.wheel_radius;
    let wheel = |i: usize, rolled: f64| {
        if ir.kind == IrregularityKind::WheelFlat && i == 0 {
            wheel_flat(rolled + 0.5 * circumference, circumference, ir.flat_length, ir.flat_depth)
        } else {
            0.0
        }
    };
    let vehicle = crate::dynamics::vehicle::of_train(bogie, &config.train);
    let loads = vehicle.static_wheel_loads();
    // The step control and `contact_static_load_n` use the largest static wheel load.
    let q = loads.iter().cloned().fold(0.0, f64::max);
    let (t0, t1) = (c.margin / bogie.speed, (c.distance - c.margin) / bogie.speed);
    let start = 0.5 * (length - c.distance);
    let reach = 0.5 * config.train.extent(bogie) + SLAB_REACH;
    let probe = c.slab_response.then(|| model.slab_probe(start - reach, start + c.distance + reach)).transpose()?;
    let simulate = |dt: f64| -> Result<Run> {
        let inner: Box<dyn TrackStep + '_> = match (c.method, basis) {
            (ContactMethod::Modal, Some(b)) => Box::new(ModalTrack::new(model, b, dt, config.modes.static_correction)?),
            _ => Box::new(FeTrack::new(model, dt, c.hht_alpha)?),
        };
        let mut track: Box<dyn TrackStep + '_> = if c.local_deflection {
            Box::new(LocalDeflection::new(inner, Box::new(|x: f64| model.rail_local_compliance(x))))
        } else {
            inner
        };
        let settings =
            RunSettings { speed: bogie.speed, start, distance: c.distance, dt, hertz_constant: bogie.hertz_constant };
        let every = ((1.0 / (dt * c.slab_rate)).round() as usize).max(1);
        let mut slab = probe.as_ref().map(|_| SlabEnvelopes::default());
        let mut observe = |t: f64, track: &dyn TrackStep| {
            if let (Some(p), Some(e)) = (&probe, slab.as_mut())
                && t >= t0
                && t <= t1
                && ((t / dt).round() as usize).is_multiple_of(every)
            {
                let (u, v) = track.state(p.operators());
                let (m, f, pressure) = p.fields(&u, &v);
                e.moment.add(&m);
                e.force.add(&f);
                e.pressure.add(&pressure);
            }
        };
        let history =
            run_with_wheels(track.as_mut(), vehicle.as_ref(), &settings, &irregularity, &wheel, &mut observe)?;
        Ok(Run { history, slab })
    };
    let (run, dt) = controlled(&simulate, c, q, (t0, t1), out)?;
    if let (Some(p), Some(e)) = (&probe, &run.slab) {
        slab_tables(p, e, out);
    }
    let h = run.history;
    put(out, "contact_static_load_n", Some(q));
    put(out, "contact_lowpass_hz", (c.lowpass > 0.0).then_some(c.lowpass));
    let stride = ((1.0 / (dt * c.output_rate)).round() as usize).max(1);
    let mut table = Table::default();
    let mut spectrum = Table::default();
    for w in 0..h.force.len() {
        let rows: Vec<usize> = (0..h.t.len()).step_by(stride).collect();
        let pick = |v: &Vec<f64>| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let step = stride as f64 * dt;
        let raw = pick(&h.force[w]);
        let force = if c.lowpass > 0.0 { lowpass(&raw, step, c.lowpass) } else { raw.clone() };
        let in_window = |i: usize| h.t[rows[i]] >= t0 && h.t[rows[i]] <= t1;
        // Loss of contact from the unfiltered force.
        let lost: Vec<bool> = (0..rows.len()).filter(|&i| in_window(i)).map(|i| raw[i] <= 0.0).collect();
        let mut part = Table::default()
            .i64("wheelset", vec![w as i64 + 1; rows.len()])
            .f64("t_s", pick(&h.t))
            .f64("x_m", pick(&h.x[w]))
            .f64("force_n", raw.clone());
        if c.lowpass > 0.0 {
            part = part.f64("force_filtered_n", force.clone());
        }
        table.append(
            part.f64("wheel_disp_m", pick(&h.wheel[w]))
                .f64("rail_disp_m", pick(&h.rail[w]))
                .f64("irregularity_m", pick(&h.irregularity[w])),
        );
        // Summaries and spectrum over the evaluation window (of the filtered force if filtered).
        let f: Vec<f64> = (0..rows.len()).filter(|&i| in_window(i)).map(|i| force[i]).collect();
        let n = f.len().max(1) as f64;
        let mean = f.iter().sum::<f64>() / n;
        let std = (f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let max = f.iter().cloned().fold(f64::MIN, f64::max);
        let min = f.iter().cloned().fold(f64::MAX, f64::min);
        let events = lost.windows(2).filter(|p| !p[0] && p[1]).count() + usize::from(lost.first() == Some(&true));
        let sfx = format!("w{}", w + 1);
        put(out, &format!("contact_force_max_n_{sfx}"), Some(max));
        put(out, &format!("contact_force_min_n_{sfx}"), Some(min));
        put(out, &format!("contact_force_mean_n_{sfx}"), Some(mean));
        put(out, &format!("contact_force_std_n_{sfx}"), Some(std));
        put(out, &format!("dynamic_amplification_{sfx}"), Some(max / loads[w]));
        put(out, &format!("contact_loss_s_{sfx}"), Some(lost.iter().filter(|&&l| l).count() as f64 * step));
        out.summaries.push((format!("contact_loss_events_{sfx}"), Scalar::I64(events as i64)));
        // Amplitude of the line at the rail-seat passing frequency v / spacing (DFT at that frequency).
        let omega = std::f64::consts::TAU * bogie.speed / config.track.geometry.seat_spacing;
        let line: faer::c64 =
            f.iter().enumerate().map(|(k, x)| faer::c64::from_polar(x - mean, -omega * k as f64 * step)).sum();
        put(out, &format!("seat_passing_amplitude_n_{sfx}"), Some(2.0 * line.norm() / n));
        let z = dft(&f.iter().map(|x| x - mean).collect::<Vec<f64>>());
        let bins = f.len() / 2;
        spectrum.append(
            Table::default()
                .i64("wheelset", vec![w as i64 + 1; bins])
                .f64("freq_hz", (0..bins).map(|k| k as f64 / (n * step)).collect())
                .f64("amplitude_n", (0..bins).map(|k| if k == 0 { 0.0 } else { 2.0 * z[k].norm() / n }).collect()),
        );
    }
    out.tables.push(("contact_force".into(), table));
    out.tables.push(("contact_spectrum".into(), spectrum));
    Ok(())
}

/// Every long table a case can produce, in the order of the analyses (with `cases`, the
/// tables a results folder can hold; a rerun removes those it did not write).
pub const TABLES: &[&str] = &[
    "foundation",
    "modes",
    "track_stiffness",
    "receptance",
    "contact_force",
    "contact_spectrum",
    "slab_moment",
    "foundation_force",
];

/// The case's drawing for ParaView (a 3D case), written as `vtk/<case id>.vtu`.
pub const DRAWING: &str = "drawing.vtu";

/// The case's track model, of the kind its study names (on its own geometry).
pub fn build_model(config: &CaseConfig) -> Result<Box<dyn TrackModel>> {
    SharedWork::default().model(config)
}

/// Runs one case. Pure: the same configuration gives the same output (the store only shares
/// work between cases with the same track).
pub fn run_case(config: &CaseConfig, store: &SharedWork) -> Result<CaseOutput> {
    let model = store.model(config)?;
    let model = model.as_ref();
    let mut out = CaseOutput::default();
    out.summaries.push(("model_equations".into(), Scalar::I64(model.system().n() as i64)));
    if let Some(n) = model.solid_nodes_per_bay() {
        out.summaries.push(("solid_nodes_per_bay".into(), Scalar::I64(n as i64)));
    }
    let (x, bed) = model.foundation();
    out.tables.push(("foundation".into(), Table::default().f64("x_m", x).f64("bed_modulus_n_per_m3", bed)));
    let basis = match modal_key(config) {
        Some(_) => Some(store.basis(config, model)?),
        None => None,
    };
    if let Some(b) = &basis {
        let r = &b.real;
        let eigen = &r.values[..b.eigenpairs()];
        out.summaries.push(("modes_count".into(), Scalar::I64(eigen.len() as i64)));
        out.summaries.push(("modes_ritz_vectors".into(), Scalar::I64(b.ritz_vectors as i64)));
        put(&mut out, "modes_max_hz", eigen.last().map(|l| l.sqrt() / (2.0 * std::f64::consts::PI)));
        put(&mut out, "modes_max_residual", Some(r.max_residual));
        put(&mut out, "modes_max_orthogonality_error", Some(r.max_orthogonality_error));
        if config.analyses.modes {
            out.tables.push(("modes".into(), modes_table(b)));
        }
    }
    if let Some(snap) = crate::analysis::visual::snapshot(model, basis.as_deref())? {
        out.summaries.push(("vtk_points".into(), Scalar::I64(snap.points.len() as i64)));
        out.summaries.push(("vtk_cells".into(), Scalar::I64(snap.cells.len() as i64)));
        put(&mut out, "vtk_static_max_m_per_n", Some(snap.static_max_m_per_n));
        out.files.push((DRAWING.into(), crate::output::vtk::encode_vtu(&snap)));
    }
    if let Some(window) = &config.analyses.track_stiffness {
        let s = stiffness::track_stiffness(model, window)?;
        let sum = s.summary();
        put(&mut out, "stiffness_min_n_per_m", Some(sum.min));
        put(&mut out, "stiffness_min_x_m", Some(sum.x_min));
        put(&mut out, "stiffness_max_n_per_m", Some(sum.max));
        put(&mut out, "stiffness_max_x_m", Some(sum.x_max));
        put(&mut out, "stiffness_mean_n_per_m", Some(sum.mean));
        out.tables.push(("track_stiffness".into(), stiffness_table(&s)));
    }
    if let Some(settings) = &config.analyses.receptance {
        let modal = basis.as_deref().map(|b| (b, config.modes.static_correction));
        let r = receptance::Receptance::new(model, settings, modal)?;
        let curves = r.curves()?;
        let s = resonance::summarize(&r, &curves)?;
        for (name, found) in [
            ("receptance_peak1", &s.in_phase),
            ("receptance_peak2", &s.out_of_phase),
            ("pinned_pinned", &s.pinned_pinned_peak),
            ("pinned_pinned_dip", &s.pinned_pinned_dip),
        ] {
            put(&mut out, &format!("{name}_hz"), found.ok().map(|p| p.frequency));
            put(&mut out, &format!("{name}_m_per_n"), found.ok().map(|p| p.magnitude));
            out.summaries.push((format!("{name}_status"), Scalar::Str(resonance::status(found).to_string())));
        }
        out.tables.push(("receptance".into(), receptance_table(&curves)));
    }
    if let Some(c) = &config.analyses.contact {
        contact_analysis(config, model, basis.as_deref(), c, &mut out)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::analyses::{ReceptanceMethod, ReceptanceSettings};

    /// Many cases asking for a few shared results on a pool of more threads than cores (as on
    /// a wide node, or `--threads` above the cores), each result computed with rayon as the
    /// pattern and the modal basis are, and each case doing parallel work of its own: 200
    /// rounds of 64 cases over 4 keys on 8 threads, under a watchdog of 120 s. Computed on the
    /// cases' own pool, this hangs within a few rounds (a worker waiting for its jobs steals a
    /// case that then waits in the cell the worker is filling); on the side pool it finishes.
    #[test]
    fn shared_work_does_not_deadlock_on_a_wide_pool() {
        use rayon::prelude::*;
        let (done, finished) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(8).build().unwrap();
            let side = rayon::ThreadPoolBuilder::new().num_threads(8).build().unwrap();
            for _ in 0..200 {
                let keys: Vec<String> = (0..64).map(|i| format!("g{}", i % 4)).collect();
                let store: Once<u64> = Once::expecting(keys.iter().cloned());
                let total: u64 = pool.install(|| {
                    keys.par_iter()
                        .map(|k| {
                            let shared = store
                                .get(k.clone(), &side, || Ok((0..200_000u64).into_par_iter().map(|x| x % 7).sum()));
                            *shared.unwrap() + (0..20_000u64).into_par_iter().map(|x| x % 3).sum::<u64>()
                        })
                        .sum()
                });
                assert_eq!(store.computed(), 4);
                assert!(store.entries.lock().unwrap().is_empty());
                assert!(total > 0);
            }
            done.send(()).unwrap();
        });
        finished.recv_timeout(std::time::Duration::from_secs(120)).expect("every round finished");
    }

    /// 3D cases that differ only in values (pad stiffness, bed modulus, the concrete's modulus)
    /// share one mesh and pattern, and their matrices equal those of models built alone bit for
    /// bit; a case with another solid length gets its own geometry; entries are dropped when
    /// done. A geometry given to a model of another geometry is not used: the model builds its
    /// own (the pattern's fingerprint of the elements differs), and equals one built alone.
    #[test]
    fn geometry_is_built_once_per_3d_mesh() {
        use crate::model::track3d::MeshPreset;
        let mut a = CaseConfig { model: ModelKind::Track3d, ..Default::default() };
        a.track.geometry.bays = 20;
        a.solid.length = 2.0 * a.track.geometry.seat_spacing;
        a.solid.preset = MeshPreset::Low;
        a.analyses.track_stiffness = None;
        let mut b = a.clone();
        b.track.pads.stiffness *= 2.0;
        b.track.foundation.stiffness *= 0.5;
        b.panel3d.young *= 1.1;
        let mut c = a.clone();
        c.solid.length = 4.0 * a.track.geometry.seat_spacing;
        let store = SharedWork::for_cases([&a, &b, &c]);
        let same = |x: &crate::assembly::System, y: &crate::assembly::System| {
            x.stiffness.val() == y.stiffness.val()
                && x.damping.val() == y.damping.val()
                && x.mass.val() == y.mass.val()
                && x.stiffness.symbolic().row_idx() == y.stiffness.symbolic().row_idx()
        };
        for config in [&a, &b, &c] {
            let shared = store.model(config).unwrap();
            let alone = TrackModel3d::new(&config.track3d()).unwrap();
            assert!(same(shared.system(), &alone.system));
        }
        assert_eq!(store.geometries_built(), 2);
        assert!(store.geometries.entries.lock().unwrap().is_empty());
        let other = Geometry3d::new(&c.track3d()).unwrap();
        let model = TrackModel3d::on_geometry(&a.track3d(), &other).unwrap();
        assert!(same(&model.system, &TrackModel3d::new(&a.track3d()).unwrap().system));
        assert_eq!(model.system.n(), TrackModel3d::new(&a.track3d()).unwrap().system.n());
    }

    /// Cases that differ only outside the track (here the receptance seat) share one modal
    /// basis; a case on another track gets its own; the entries are dropped when done.
    #[test]
    fn modal_basis_is_computed_once_per_track() {
        let mut a = CaseConfig::default();
        a.track.geometry.bays = 20;
        a.analyses.receptance = Some(ReceptanceSettings {
            seat: 5,
            f_max: 50.0,
            f_step: 25.0,
            method: ReceptanceMethod::Modal,
            ..Default::default()
        });
        let mut b = a.clone();
        b.analyses.receptance.as_mut().unwrap().seat = 9;
        let mut c = a.clone();
        c.track.pads.stiffness *= 2.0;
        let store = SharedWork::for_cases([&a, &b, &c]);
        for config in [&a, &b, &c] {
            run_case(config, &store).unwrap();
        }
        assert_eq!(store.computed(), 2);
        assert!(store.bases.entries.lock().unwrap().is_empty());
    }

    /// With every analysis on, a case writes only tables of [`TABLES`] (so a rerun that drops
    /// an analysis knows which files to remove).
    #[test]
    fn every_table_is_known() {
        let mut c = CaseConfig::default();
        c.track.geometry.bays = 20;
        c.modes.f_max = 300.0;
        c.analyses.modes = true;
        c.analyses.track_stiffness = Some(crate::model::analyses::StiffnessWindow { first_seat: 5, last_seat: 6 });
        c.analyses.receptance = Some(ReceptanceSettings { seat: 10, f_max: 50.0, f_step: 25.0, ..Default::default() });
        c.analyses.contact = Some(ContactSettings {
            distance: 1.0,
            dt: 1e-4,
            output_rate: 1000.0,
            margin: 0.1,
            method: ContactMethod::Direct,
            slab_response: true,
            ..Default::default()
        });
        let out = run_case(&c, &SharedWork::for_cases([&c])).unwrap();
        let names: Vec<&str> = out.tables.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names.len(), TABLES.len(), "{names:?}");
        assert!(names.iter().all(|n| TABLES.contains(n)), "{names:?}");
    }
}
