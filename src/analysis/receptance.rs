//! Receptance H(f) = u / F of the track (thesis eqs. 3.2–3.3, section 4.1.1): a unit harmonic
//! force on the rail over a seat or at midspan; the direct receptance on the rail at that point
//! and the cross receptance on the slab at the same x. One LU per frequency serves every
//! excitation; frequencies run in parallel.

use super::model2d::{Line, PointOperator, TrackModel2d, apply, unit_loads};
use crate::error::Result;
use crate::model::analyses::{Excitation, ReceptanceMethod, ReceptanceSettings};
use crate::solve::harmonic::HarmonicSolver;
use crate::solve::modal::ModalBasis;
use faer::{Mat, c64};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    RailDirect,
    SlabCross,
}

impl Response {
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

/// x of an excitation on the rail.
pub fn excitation_x(model: &TrackModel2d, seat: usize, excitation: Excitation) -> f64 {
    let x = model.track.seat_x(seat);
    match excitation {
        Excitation::Seat => x,
        Excitation::Midspan => x + 0.5 * model.track.geometry.seat_spacing,
    }
}

/// Harmonic responses `outputs` to unit forces `inputs` (each a point operator) at `frequencies`:
/// result[f][(input, output)].
pub fn transfer(
    model: &TrackModel2d,
    inputs: &[PointOperator],
    outputs: &[PointOperator],
    frequencies: &[f64],
) -> Result<Vec<Vec<Vec<c64>>>> {
    let real = unit_loads(model.system.n(), inputs);
    let rhs = Mat::<c64>::from_fn(real.nrows(), real.ncols(), |i, j| c64::new(real[(i, j)], 0.0));
    let solver = HarmonicSolver::new(&model.system)?;
    solver.sweep(frequencies, &rhs, |u| {
        (0..inputs.len()).map(|j| outputs.iter().map(|op| apply(op, |eq| u[(eq, j)])).collect()).collect()
    })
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
/// output points matter as much as the inputs).
pub fn augmented_basis(model: &TrackModel2d, basis: &ModalBasis, points: &[&PointOperator]) -> Result<ModalBasis> {
    let s = &model.system;
    basis.augmented(&s.stiffness, &s.mass, &s.damping, &unit_loads(s.n(), points.iter().copied()))
}

/// Receptance curves; `basis` (and `static_correction`) are used with the modal method.
pub fn receptance(
    model: &TrackModel2d,
    settings: &ReceptanceSettings,
    basis: Option<(&ModalBasis, bool)>,
) -> Result<Vec<ReceptanceCurve>> {
    let frequencies = settings.frequencies();
    let xs: Vec<f64> = settings.excitations.iter().map(|&e| excitation_x(model, settings.seat, e)).collect();
    let rail = xs.iter().map(|&x| model.point(Line::Rail, x)).collect::<Result<Vec<_>>>()?;
    let slab = xs.iter().map(|&x| model.point(Line::Slab, x)).collect::<Result<Vec<_>>>()?;
    let outputs: Vec<PointOperator> = rail.iter().chain(slab.iter()).cloned().collect();
    let h = match (settings.method, basis) {
        (ReceptanceMethod::Modal, Some((b, false))) => transfer_modal(b, &rail, &outputs, &frequencies),
        (ReceptanceMethod::Modal, Some((b, true))) => {
            let augmented = augmented_basis(model, b, &outputs.iter().collect::<Vec<_>>())?;
            transfer_modal(&augmented, &rail, &outputs, &frequencies)
        }
        _ => transfer(model, &rail, &outputs, &frequencies)?,
    };
    let m = xs.len();
    let mut curves = Vec::new();
    for (j, &excitation) in settings.excitations.iter().enumerate() {
        for (response, out) in [(Response::RailDirect, j), (Response::SlabCross, m + j)] {
            let value = h.iter().map(|hf| hf[j][out]).collect();
            curves.push(ReceptanceCurve { response, excitation, frequency: frequencies.clone(), value });
        }
    }
    Ok(curves)
}

/// A local extremum of |H|, refined by a parabola through the three samples around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    pub frequency: f64,
    pub magnitude: f64,
}

fn refine(f: &[f64], a: &[f64], i: usize) -> Extremum {
    let (y0, y1, y2) = (a[i - 1], a[i], a[i + 1]);
    let denom = y0 - 2.0 * y1 + y2;
    let d = if denom != 0.0 { 0.5 * (y0 - y2) / denom } else { 0.0 };
    Extremum { frequency: f[i] + d * (f[i + 1] - f[i]), magnitude: y1 - 0.25 * (y0 - y2) * d }
}

impl ReceptanceCurve {
    fn magnitude(&self) -> Vec<f64> {
        self.value.iter().map(|z| z.norm()).collect()
    }

    /// Local maxima of |H|, lowest frequency first.
    pub fn peaks(&self) -> Vec<Extremum> {
        let a = self.magnitude();
        (1..a.len().saturating_sub(1))
            .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
            .map(|i| refine(&self.frequency, &a, i))
            .collect()
    }

    /// Local minima of |H|, lowest frequency first.
    pub fn dips(&self) -> Vec<Extremum> {
        let a = self.magnitude();
        (1..a.len().saturating_sub(1))
            .filter(|&i| a[i] < a[i - 1] && a[i] <= a[i + 1])
            .map(|i| refine(&self.frequency, &a, i))
            .collect()
    }
}

/// Lower edge of the band searched for the pinned–pinned mode: far above the track's
/// rail-on-pad resonances, far below the second pinned–pinned mode.
pub const PINNED_PINNED_SEARCH_FROM_HZ: f64 = 400.0;

/// Scalar summaries of a receptance analysis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReceptanceSummary {
    /// The two lowest peaks of the direct receptance over the seat (or midspan if no seat).
    pub peaks: [Option<Extremum>; 2],
    /// Peak of the midspan direct receptance above 400 Hz.
    pub pinned_pinned_peak: Option<Extremum>,
    /// Deepest dip of the over-seat direct receptance above 400 Hz.
    pub pinned_pinned_dip: Option<Extremum>,
}

pub fn summarize(curves: &[ReceptanceCurve]) -> ReceptanceSummary {
    let direct = |e: Excitation| curves.iter().find(|c| c.response == Response::RailDirect && c.excitation == e);
    let main = direct(Excitation::Seat).or_else(|| direct(Excitation::Midspan));
    let mut s = ReceptanceSummary::default();
    if let Some(c) = main {
        let p = c.peaks();
        s.peaks = [p.first().copied(), p.get(1).copied()];
    }
    let above = |v: Vec<Extremum>| v.into_iter().filter(|e| e.frequency >= PINNED_PINNED_SEARCH_FROM_HZ);
    s.pinned_pinned_peak =
        direct(Excitation::Midspan).and_then(|c| above(c.peaks()).max_by(|a, b| a.magnitude.total_cmp(&b.magnitude)));
    s.pinned_pinned_dip =
        direct(Excitation::Seat).and_then(|c| above(c.dips()).min_by(|a, b| a.magnitude.total_cmp(&b.magnitude)));
    s
}
