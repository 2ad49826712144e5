//! Receptance H(f) = u / F of the track (thesis eqs. 3.2–3.3, section 4.1.1): a unit harmonic
//! force on the rail over a seat or at midspan; the direct receptance on the rail at that point
//! and the cross receptance on the slab at the same x. One LU per frequency serves every
//! excitation; frequencies run in parallel. The scalar summaries (resonances) are in
//! [`super::resonance`].

use super::error::Result;
use super::track_model::{Line, TrackModel, excitation_x};
use crate::assembly::{PointOperator, apply, unit_loads};
use crate::model::analyses::{Excitation, ReceptanceMethod, ReceptanceSettings};
use crate::solve::harmonic::HarmonicSolver;
use crate::solve::modal::{BorderedBasis, ModalBasis};
use faer::{Mat, c64};
use rayon::prelude::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    RailDirect,
    SlabCross,
}

impl Response {
    pub const NAMES: &'static [&'static str] = &["rail_direct", "slab_cross"];
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "rail_direct" => Some(Response::RailDirect),
            "slab_cross" => Some(Response::SlabCross),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Response::RailDirect => "rail_direct",
            Response::SlabCross => "slab_cross",
        }
    }
}

#[derive(Debug, Clone)]
pub struct ReceptanceCurve {
    pub response: Response,
    pub excitation: Excitation,
    pub frequency: Vec<f64>,
    pub value: Vec<c64>,
}

/// Harmonic responses `outputs` to unit forces `inputs` (each a point operator) at `frequencies`:
/// result[f][(input, output)].
pub fn transfer(
    model: &dyn TrackModel,
    inputs: &[PointOperator],
    outputs: &[PointOperator],
    frequencies: &[f64],
) -> Result<Vec<Vec<Vec<c64>>>> {
    transfer_with(&HarmonicSolver::new(model.system())?, inputs, outputs, frequencies)
}

/// [`transfer`] with a solver made once for the model (its symbolic analysis or band kept
/// from one call to the next).
fn transfer_with(
    solver: &HarmonicSolver<'_>,
    inputs: &[PointOperator],
    outputs: &[PointOperator],
    frequencies: &[f64],
) -> Result<Vec<Vec<Vec<c64>>>> {
    let real = unit_loads(solver.n(), inputs);
    let rhs = Mat::<c64>::from_fn(real.nrows(), real.ncols(), |i, j| c64::new(real[(i, j)], 0.0));
    let reads: Vec<usize> = outputs.iter().flat_map(|op| op.iter().map(|&(eq, _)| eq)).collect();
    Ok(solver.sweep(frequencies, &rhs, &reads, |u| {
        (0..inputs.len()).map(|j| outputs.iter().map(|op| apply(op, |eq| u.get(eq, j))).collect()).collect()
    })?)
}

/// The same transfer functions by complex modal superposition (module [`crate::solve::modal`])
/// on `basis`, which [`augmented_basis`] extends for these points.
pub fn transfer_modal(
    basis: &ModalBasis,
    inputs: &[PointOperator],
    outputs: &[PointOperator],
    frequencies: &[f64],
) -> Vec<Vec<Vec<c64>>> {
    let participations = |ops: &[PointOperator]| -> Vec<Vec<c64>> {
        ops.iter().map(|op| basis.participation(&basis.reduce(op))).collect()
    };
    let (pin, pout) = (participations(inputs), participations(outputs));
    frequencies
        .iter()
        .map(|&f| {
            let omega = 2.0 * std::f64::consts::PI * f;
            pin.iter().map(|i| pout.iter().map(|o| basis.receptance(i, o, omega)).collect()).collect()
        })
        .collect()
}

/// The static correction of the modal receptance: `basis` extended by the static responses to
/// unit forces at every input and output point ([`ModalBasis::augmented`]; by reciprocity the
/// output points matter as much as the inputs), with the complex modes of the extended basis.
pub fn augmented_basis(model: &dyn TrackModel, basis: &ModalBasis, points: &[&PointOperator]) -> Result<ModalBasis> {
    let s = model.system();
    Ok(basis.augmented(&s.stiffness, &s.mass, &s.damping, &unit_loads(s.n(), points.iter().copied()))?)
}

/// The same extension as [`augmented_basis`] without its complex modes: the receptance is
/// solved per frequency by block elimination on the base's complex modes ([`BorderedBasis`]).
pub fn bordered_basis<'a>(
    model: &dyn TrackModel,
    basis: &'a ModalBasis,
    points: &[&PointOperator],
) -> Result<BorderedBasis<'a>> {
    let s = model.system();
    Ok(BorderedBasis::new(basis, &s.stiffness, &s.mass, &s.damping, &unit_loads(s.n(), points.iter().copied()))?)
}

/// The transfer functions of [`transfer_modal`] on a bordered basis, frequencies in parallel.
pub fn transfer_bordered(
    basis: &BorderedBasis,
    inputs: &[PointOperator],
    outputs: &[PointOperator],
    frequencies: &[f64],
) -> Result<Vec<Vec<Vec<c64>>>> {
    let reduce = |ops: &[PointOperator]| -> Vec<_> { ops.iter().map(|op| basis.reduce(op)).collect() };
    let (rin, rout) = (reduce(inputs), reduce(outputs));
    Ok(frequencies
        .par_iter()
        .map(|&f| basis.receptance(&rin, &rout, 2.0 * std::f64::consts::PI * f))
        .collect::<crate::solve::Result<Vec<_>>>()?)
}

/// How the receptances of a [`Receptance`] are computed.
enum Method<'a> {
    /// The harmonic solver, made once: the summaries' refinements call it again and again.
    Direct(Box<HarmonicSolver<'a>>),
    Modal(&'a ModalBasis),
    /// The basis extended for the receptance's points (the static correction).
    Augmented(Box<BorderedBasis<'a>>),
}

/// The receptance analysis of one case: the load and observation points of its excitations and
/// the method, so that the same transfer functions can be evaluated on the sweep and, for the
/// summaries, at any other frequency.
pub struct Receptance<'a> {
    pub model: &'a dyn TrackModel,
    pub settings: &'a ReceptanceSettings,
    /// x of each excitation of `settings.excitations`.
    pub x: Vec<f64>,
    rail: Vec<PointOperator>,
    slab: Vec<PointOperator>,
    method: Method<'a>,
}

impl<'a> Receptance<'a> {
    /// `basis` (and whether to apply the static correction) is used with the modal method.
    pub fn new(
        model: &'a dyn TrackModel,
        settings: &'a ReceptanceSettings,
        basis: Option<(&'a ModalBasis, bool)>,
    ) -> Result<Self> {
        let x: Vec<f64> = settings.excitations.iter().map(|&e| excitation_x(model, settings.seat, e)).collect();
        let rail = x.iter().map(|&x| model.point(Line::Rail, x)).collect::<Result<Vec<_>>>()?;
        let slab = x.iter().map(|&x| model.point(Line::Slab, x)).collect::<Result<Vec<_>>>()?;
        let method = match (settings.method, basis) {
            (ReceptanceMethod::Modal, Some((b, false))) => Method::Modal(b),
            (ReceptanceMethod::Modal, Some((b, true))) => {
                let points: Vec<&PointOperator> = rail.iter().chain(slab.iter()).collect();
                Method::Augmented(Box::new(bordered_basis(model, b, &points)?))
            }
            _ => Method::Direct(Box::new(HarmonicSolver::new(model.system())?)),
        };
        Ok(Receptance { model, settings, x, rail, slab, method })
    }

    /// result[f][input][output] for unit forces at `inputs` and responses at `outputs`.
    fn transfer(
        &self,
        inputs: &[PointOperator],
        outputs: &[PointOperator],
        frequencies: &[f64],
    ) -> Result<Vec<Vec<Vec<c64>>>> {
        match &self.method {
            Method::Direct(solver) => transfer_with(solver, inputs, outputs, frequencies),
            Method::Modal(b) => Ok(transfer_modal(b, inputs, outputs, frequencies)),
            Method::Augmented(b) => transfer_bordered(b, inputs, outputs, frequencies),
        }
    }

    /// The direct and cross receptances of every excitation over the settings' frequencies.
    pub fn curves(&self) -> Result<Vec<ReceptanceCurve>> {
        let frequencies = self.settings.frequencies();
        let outputs: Vec<PointOperator> = self.rail.iter().chain(self.slab.iter()).cloned().collect();
        let h = self.transfer(&self.rail, &outputs, &frequencies)?;
        let m = self.x.len();
        let mut curves = Vec::new();
        for (j, &excitation) in self.settings.excitations.iter().enumerate() {
            for (response, out) in [(Response::RailDirect, j), (Response::SlabCross, m + j)] {
                let value = h.iter().map(|hf| hf[j][out]).collect();
                curves.push(ReceptanceCurve { response, excitation, frequency: frequencies.clone(), value });
            }
        }
        Ok(curves)
    }

    /// Index of an excitation in the settings, if computed.
    pub fn excitation_index(&self, excitation: Excitation) -> Option<usize> {
        self.settings.excitations.iter().position(|&e| e == excitation)
    }

    /// The direct rail receptance of excitation `index` (into the settings' excitations) at
    /// `frequencies`, by the same method as the curves.
    pub fn direct(&self, index: usize, frequencies: &[f64]) -> Result<Vec<c64>> {
        let op = std::slice::from_ref(&self.rail[index]);
        Ok(self.transfer(op, op, frequencies)?.into_iter().map(|hf| hf[0][0]).collect())
    }
}

/// Receptance curves; `basis` (and `static_correction`) are used with the modal method.
pub fn receptance(
    model: &dyn TrackModel,
    settings: &ReceptanceSettings,
    basis: Option<(&ModalBasis, bool)>,
) -> Result<Vec<ReceptanceCurve>> {
    Receptance::new(model, settings, basis)?.curves()
}

impl ReceptanceCurve {
    /// ln |H| at every frequency.
    pub fn log_magnitude(&self) -> Vec<f64> {
        self.value.iter().map(|z| z.norm().ln()).collect()
    }
}

/// The table `receptance`: every curve, one row per frequency.
pub fn table(curves: &[ReceptanceCurve]) -> crate::results::Table {
    use crate::results::Table;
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
