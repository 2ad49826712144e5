//! One case: build the track, run the requested analyses, and return their typed results.
//! Only dispatch: each analysis lives in its layer (`analysis`, `dynamics`), the tables come
//! from the analyses' own types, and the work cases share (modal bases, 3D geometries) is
//! computed once per key ([`OncePerKey`]).

use crate::analysis::model3d::{Geometry3d, TrackModel3d};
use crate::analysis::track_model::{ModelSummary, foundation_table};
use crate::analysis::{TrackModel, TrackModel2d, modal, receptance, resonance, stiffness, visual};
use crate::dynamics::analysis::contact_analysis;
use crate::error::{Error, Result};
use crate::model::{CaseConfig, ModelKind};
pub use crate::output::CaseOutput;
use crate::solve::modal::ModalBasis;
use crate::study::summaries::{CaseResults, CaseSummary};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// A keyed cache of shared work: the result for each key is computed once, by the first case
/// that asks for it, and dropped when the last case expected to ask for it is done
/// (reference-counted by the expected requests).
struct OncePerKey<T> {
    entries: Mutex<HashMap<String, (Slot<T>, usize)>>,
    computed: std::sync::atomic::AtomicUsize,
}

type Slot<T> = Arc<OnceLock<std::result::Result<Arc<T>, crate::analysis::Error>>>;

impl<T> Default for OncePerKey<T> {
    fn default() -> Self {
        OncePerKey { entries: Default::default(), computed: Default::default() }
    }
}

impl<T> OncePerKey<T> {
    /// Expecting one request per key given (with repeats).
    fn expecting(keys: impl IntoIterator<Item = String>) -> Self {
        let mut entries = HashMap::new();
        for key in keys {
            entries.entry(key).or_insert_with(|| (Slot::default(), 0)).1 += 1;
        }
        OncePerKey { entries: Mutex::new(entries), computed: Default::default() }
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
    bases: OncePerKey<ModalBasis>,
    geometries: OncePerKey<Geometry3d>,
    /// The pool the shared work is computed on, as many threads as the cases' pool
    /// ([`OncePerKey::get`]); made when first needed.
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
            bases: OncePerKey::expecting(configs.iter().filter_map(|c| modal_key(c))),
            geometries: OncePerKey::expecting(configs.iter().filter_map(|c| geometry_key(c))),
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
        self.bases.get(key, self.side()?, || modal::modal_basis(model, &config.modes)).map_err(Error::ModalBasis)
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

pub use crate::output::cache::DRAWING;

/// The case's track model, of the kind its study names (on its own geometry).
pub fn build_model(config: &CaseConfig) -> Result<Box<dyn TrackModel>> {
    SharedWork::default().model(config)
}

/// Runs one case's analyses. Pure: the same configuration gives the same results (the store
/// only shares work between cases with the same track).
pub fn compute_case(config: &CaseConfig, store: &SharedWork) -> Result<CaseResults> {
    let model = store.model(config)?;
    let model = model.as_ref();
    let mut tables = vec![("foundation", foundation_table(model))];
    let basis = match modal_key(config) {
        Some(_) => Some(store.basis(config, model)?),
        None => None,
    };
    if let Some(b) = basis.as_deref()
        && config.analyses.modes
    {
        tables.push(("modes", modal::modes_table(b)));
    }
    let drawing = visual::snapshot(model, basis.as_deref())?;
    let stiffness = match &config.analyses.track_stiffness {
        Some(window) => {
            let s = stiffness::track_stiffness(model, window)?;
            tables.push(("track_stiffness", s.table()));
            Some(s.summary())
        }
        None => None,
    };
    let receptance = match &config.analyses.receptance {
        Some(settings) => {
            let modal = basis.as_deref().map(|b| (b, config.modes.static_correction));
            let r = receptance::Receptance::new(model, settings, modal)?;
            let curves = r.curves()?;
            let summary = resonance::summarize(&r, &curves)?;
            tables.push(("receptance", receptance::table(&curves)));
            Some(summary)
        }
        None => None,
    };
    let contact = match &config.analyses.contact {
        Some(c) => {
            let run = contact_analysis(config, model, basis.as_deref(), c)?;
            tables.extend(run.tables);
            Some(run.summary)
        }
        None => None,
    };
    let summary = CaseSummary {
        model: ModelSummary::of(model),
        modes: basis.as_deref().map(modal::ModesSummary::of),
        drawing: drawing.as_ref().map(|d| d.summary()),
        stiffness,
        receptance,
        contact,
    };
    Ok(CaseResults { summary, tables, drawing })
}

/// Runs one case and returns its results as they are cached and written.
pub fn run_case(config: &CaseConfig, store: &SharedWork) -> Result<CaseOutput> {
    compute_case(config, store).map(CaseOutput::from_results)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::analyses::{ContactMethod, ContactSettings, ReceptanceMethod, ReceptanceSettings};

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
                let store: OncePerKey<u64> = OncePerKey::expecting(keys.iter().cloned());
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
