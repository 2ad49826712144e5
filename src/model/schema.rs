//! The parameter registry: every parameter a study can set, by its dotted path, with its
//! dimension, default, allowed range and meaning. `study params` prints this table, the study
//! reader checks against it, and grids vary any entry by its path.

use super::CaseConfig;
use super::ModelKind;
use super::analyses::{
    ContactMethod, ContactSettings, Excitation, ReceptanceMethod, ReceptanceSettings, StiffnessWindow,
};
use super::track2d::{FoundationFormulation, VariationKind, Zone};
use super::track3d::MeshPreset;
use super::units::Dimension;
use super::vehicle::IrregularityKind;

/// A parameter value after unit conversion (SI).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i64),
    Text(String),
    Texts(Vec<String>),
    Zones(Vec<Zone>),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Int(v) => write!(f, "{v}"),
            Value::Text(s) => f.write_str(s),
            Value::Texts(v) => write!(f, "[{}]", v.join(", ")),
            Value::Zones(z) => {
                let parts: Vec<String> =
                    z.iter().map(|z| format!("{{from: {}, to: {}, factor: {}}}", z.from, z.to, z.factor)).collect();
                write!(f, "[{}]", parts.join(", "))
            }
        }
    }
}

/// One end of an allowed interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Unbounded,
    Inclusive(f64),
    Exclusive(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: Bound,
    pub max: Bound,
}

impl Range {
    pub const POSITIVE: Range = Range { min: Bound::Exclusive(0.0), max: Bound::Unbounded };
    pub const NON_NEGATIVE: Range = Range { min: Bound::Inclusive(0.0), max: Bound::Unbounded };

    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.min {
            Bound::Unbounded => true,
            Bound::Inclusive(m) => v >= m,
            Bound::Exclusive(m) => v > m,
        };
        let hi = match self.max {
            Bound::Unbounded => true,
            Bound::Inclusive(m) => v <= m,
            Bound::Exclusive(m) => v < m,
        };
        (v.is_finite() || matches!(self.max, Bound::Inclusive(m) if m == v)) && lo && hi
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.min {
            Bound::Unbounded => write!(f, "(-inf, ")?,
            Bound::Inclusive(m) => write!(f, "[{m}, ")?,
            Bound::Exclusive(m) => write!(f, "({m}, ")?,
        }
        match self.max {
            Bound::Unbounded => write!(f, "inf)"),
            Bound::Inclusive(m) => write!(f, "{m}]"),
            Bound::Exclusive(m) => write!(f, "{m})"),
        }
    }
}

/// The type of a parameter and what it accepts.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    Real {
        dim: Dimension,
        range: Range,
    },
    Int {
        range: Range,
    },
    Choice(&'static [&'static str]),
    ChoiceList(&'static [&'static str]),
    /// A list of `{from, to, factor}` maps (lengths in m).
    Zones,
    /// A file path, relative to the study file.
    File,
}

impl Kind {
    /// Unit and range as shown to users.
    pub fn describe(&self) -> (String, String) {
        match self {
            Kind::Real { dim, range } => (dim.si_unit().to_string(), range.to_string()),
            Kind::Int { range } => ("integer".into(), range.to_string()),
            Kind::Choice(c) => ("choice".into(), c.join(" | ")),
            Kind::File => ("path".into(), "a file".into()),
            Kind::ChoiceList(c) => ("list".into(), format!("subset of {}", c.join(", "))),
            Kind::Zones => ("zones".into(), "list of {from: m, to: m, factor: > 0}".into()),
        }
    }
}

pub struct ParamDef {
    pub path: &'static str,
    pub kind: Kind,
    pub doc: &'static str,
    pub get: fn(&CaseConfig) -> Value,
    pub set: fn(&mut CaseConfig, Value),
}

fn real(v: Value) -> f64 {
    match v {
        Value::Real(x) => x,
        Value::Int(i) => i as f64,
        other => unreachable!("registry setter got {other:?}"),
    }
}
fn int(v: Value) -> usize {
    match v {
        Value::Int(i) => i as usize,
        other => unreachable!("registry setter got {other:?}"),
    }
}
fn text(v: Value) -> String {
    match v {
        Value::Text(s) => s,
        other => unreachable!("registry setter got {other:?}"),
    }
}

/// The variant named `v` of a choice whose names and variants are listed in the same order
/// (the names are the choice's allowed values, so `check` has refused any other text).
fn pick<T: Copy>(v: Value, names: &[&str], variants: &[T]) -> T {
    let t = text(v);
    match names.iter().position(|n| *n == t) {
        Some(i) => variants[i],
        None => unreachable!("`{t}` is not one of {names:?}, which `check` allows"),
    }
}

const IRREGULARITY_NAMES: &[&str] = &["none", "harmonic", "iso3095", "wheel_flat", "profile"];
const IRREGULARITY_KINDS: &[IrregularityKind] = &[
    IrregularityKind::None,
    IrregularityKind::Harmonic,
    IrregularityKind::Iso3095,
    IrregularityKind::WheelFlat,
    IrregularityKind::Profile,
];
const FORMULATION_NAMES: &[&str] = &["consistent", "lumped"];
const FORMULATIONS: &[FoundationFormulation] = &[FoundationFormulation::Consistent, FoundationFormulation::Lumped];
const VARIATION_NAMES: &[&str] = &["uniform", "zones", "random"];
const VARIATIONS: &[VariationKind] = &[VariationKind::Uniform, VariationKind::Zones, VariationKind::Random];

const fn pos(dim: Dimension) -> Kind {
    Kind::Real { dim, range: Range::POSITIVE }
}
const fn nonneg(dim: Dimension) -> Kind {
    Kind::Real { dim, range: Range::NON_NEGATIVE }
}
const SEAT: Kind = Kind::Int { range: Range { min: Bound::Inclusive(1.0), max: Bound::Unbounded } };

fn stiffness_window(c: &mut CaseConfig) -> &mut StiffnessWindow {
    c.analyses.track_stiffness.get_or_insert_with(Default::default)
}
fn receptance(c: &mut CaseConfig) -> &mut ReceptanceSettings {
    c.analyses.receptance.get_or_insert_with(Default::default)
}
fn contact(c: &mut CaseConfig) -> &mut ContactSettings {
    c.analyses.contact.get_or_insert_with(Default::default)
}
fn contact_or_default(c: &CaseConfig) -> ContactSettings {
    c.analyses.contact.clone().unwrap_or_default()
}

/// A real parameter stored in the field `c.<field path>` of the case.
macro_rules! real {
    ($path:literal, $kind:expr, $doc:literal, $($field:ident).+) => {
        ParamDef {
            path: $path,
            kind: $kind,
            doc: $doc,
            get: |c| Value::Real(c.$($field).+),
            set: |c, v| c.$($field).+ = real(v),
        }
    };
}

/// One of the four densities of the solid section's mesh: the preset's unless set.
macro_rules! density {
    ($path:literal, $min:literal, $doc:literal, $field:ident) => {
        ParamDef {
            path: $path,
            kind: Kind::Int { range: Range { min: Bound::Inclusive($min), max: Bound::Inclusive(MAX_DENSITY) } },
            doc: $doc,
            get: |c| Value::Int(c.solid.density().$field as i64),
            set: |c, v| c.solid.$field = Some(int(v)),
        }
    };
}

/// Largest density of the solid section's mesh a study may ask for (the memory estimate
/// refuses most cases long before).
const MAX_DENSITY: f64 = 64.0;

/// A real setting of the contact analysis (setting it requests the analysis).
macro_rules! contact_real {
    ($path:literal, $kind:expr, $doc:literal, $field:ident) => {
        ParamDef {
            path: $path,
            kind: $kind,
            doc: $doc,
            get: |c| Value::Real(contact_or_default(c).$field),
            set: |c, v| contact(c).$field = real(v),
        }
    };
}

/// An on / off setting of the contact analysis.
macro_rules! contact_switch {
    ($path:literal, $doc:literal, $field:ident) => {
        ParamDef {
            path: $path,
            kind: Kind::Choice(&["off", "on"]),
            doc: $doc,
            get: |c| Value::Text(if contact_or_default(c).$field { "on" } else { "off" }.into()),
            set: |c, v| contact(c).$field = text(v) == "on",
        }
    };
}

/// The parameters both model kinds read. Paths under `analyses.` belong to an analysis;
/// setting one requests it.
pub static SHARED: &[ParamDef] = &[
    ParamDef {
        path: "model",
        kind: Kind::Choice(ModelKind::NAMES),
        doc: "track2d: rail and slab as beams (thesis 3.2.1); track3d: the half track with the panel's solid section as ten-node tetrahedra (thesis 3.2.2)",
        get: |c| Value::Text(c.model.name().into()),
        set: |c, v| c.model = pick(v, ModelKind::NAMES, ModelKind::ALL),
    },
    real!("vehicle.speed", pos(Dimension::SPEED), "running speed of the bogie", vehicle.speed),
    real!(
        "vehicle.axle_load",
        pos(Dimension::MASS),
        "axle load; the static wheel load is axle load x g / 2",
        vehicle.axle_load
    ),
    real!("vehicle.wheelset_mass", pos(Dimension::MASS), "mass of each wheelset (Table 3.2)", vehicle.wheelset_mass),
    real!("vehicle.frame_mass", pos(Dimension::MASS), "bogie frame mass", vehicle.frame_mass),
    real!(
        "vehicle.frame_pitch_inertia",
        pos(Dimension::MOMENT_OF_INERTIA),
        "bogie frame pitch inertia",
        vehicle.frame_pitch_inertia
    ),
    real!(
        "vehicle.wheelset_spacing",
        pos(Dimension::LENGTH),
        "distance between the wheelsets",
        vehicle.wheelset_spacing
    ),
    ParamDef {
        path: "vehicle.bogies",
        kind: Kind::Int { range: Range { min: Bound::Inclusive(1.0), max: Bound::Inclusive(8.0) } },
        doc: "bogies in a row, each of Table 3.2 (1: the thesis's; 2: a car, or the adjacent bogies of two cars)",
        get: |c| Value::Int(c.train.bogies as i64),
        set: |c, v| c.train.bogies = int(v),
    },
    real!(
        "vehicle.bogie_spacing",
        pos(Dimension::LENGTH),
        "distance between successive bogie centres, with vehicle.bogies > 1",
        train.bogie_spacing
    ),
    real!(
        "vehicle.suspension_stiffness",
        pos(Dimension::STIFFNESS),
        "primary suspension stiffness per wheelset",
        vehicle.suspension_stiffness
    ),
    real!(
        "vehicle.suspension_damping",
        pos(Dimension::DAMPING),
        "primary suspension damping per wheelset",
        vehicle.suspension_damping
    ),
    real!(
        "contact.hertz_constant",
        pos(Dimension::HERTZ_CONSTANT),
        "Hertz constant C_H in F = C_H delta^1.5",
        vehicle.hertz_constant
    ),
    ParamDef {
        path: "irregularity.kind",
        kind: Kind::Choice(IRREGULARITY_NAMES),
        doc: "irregularity: none, harmonic, ISO 3095 limit broadband roughness, a flat on the leading wheel, or a measured profile (CSV)",
        get: |c| {
            Value::Text(
                match c.irregularity.kind {
                    IrregularityKind::None => "none",
                    IrregularityKind::Harmonic => "harmonic",
                    IrregularityKind::Iso3095 => "iso3095",
                    IrregularityKind::WheelFlat => "wheel_flat",
                    IrregularityKind::Profile => "profile",
                }
                .into(),
            )
        },
        set: |c, v| c.irregularity.kind = pick(v, IRREGULARITY_NAMES, IRREGULARITY_KINDS),
    },
    real!("irregularity.amplitude", nonneg(Dimension::LENGTH), "harmonic: amplitude", irregularity.amplitude),
    real!("irregularity.wavelength", pos(Dimension::LENGTH), "harmonic: wavelength", irregularity.wavelength),
    real!(
        "irregularity.from",
        nonneg(Dimension::LENGTH),
        "harmonic: start of the irregular stretch along the track",
        irregularity.from
    ),
    real!(
        "irregularity.to",
        Kind::Real {
            dim: Dimension::LENGTH,
            range: Range { min: Bound::Exclusive(0.0), max: Bound::Inclusive(f64::INFINITY) },
        },
        "harmonic: end of the irregular stretch (inf or beyond the track: its end)",
        irregularity.to
    ),
    real!("irregularity.ramp", nonneg(Dimension::LENGTH), "harmonic: length of the cosine ramps", irregularity.ramp),
    ParamDef {
        path: "irregularity.profile_file",
        kind: Kind::File,
        doc: "profile: CSV file with columns x_m, z_m (x from the track start), relative to the study file",
        get: |c| Value::Text(c.irregularity.profile_file.clone()),
        set: |c, v| c.irregularity.profile_file = text(v),
    },
    real!(
        "irregularity.flat_length",
        pos(Dimension::LENGTH),
        "wheel_flat: length of the flat",
        irregularity.flat_length
    ),
    real!("irregularity.flat_depth", pos(Dimension::LENGTH), "wheel_flat: depth of the flat", irregularity.flat_depth),
    real!(
        "vehicle.wheel_radius",
        pos(Dimension::LENGTH),
        "nominal wheel radius (a flat repeats every 2 pi R)",
        vehicle.wheel_radius
    ),
    real!(
        "irregularity.lambda_min",
        Kind::Real {
            dim: Dimension::LENGTH,
            range: Range { min: Bound::Inclusive(0.0008), max: Bound::Inclusive(2.0) },
        },
        "iso3095: shortest band centre wavelength (ISO 3095:2013 gives 40 cm to 0.315 cm; the bands below, to 0.08 cm, are CNOSSOS-EU's continuation, Directive (EU) 2015/996 Table G-1)",
        irregularity.lambda_min
    ),
    real!(
        "irregularity.lambda_max",
        Kind::Real {
            dim: Dimension::LENGTH,
            range: Range { min: Bound::Inclusive(0.0008), max: Bound::Inclusive(2.0) },
        },
        "iso3095: longest band centre wavelength (bands over 40 cm, to 2 m, are CNOSSOS-EU's flat continuation at 17.1 dB, Directive (EU) 2015/996 Table G-1; the standard stops at 40 cm)",
        irregularity.lambda_max
    ),
    ParamDef {
        path: "irregularity.seed",
        kind: Kind::Int { range: Range::NON_NEGATIVE },
        doc: "iso3095: seed of the random phases",
        get: |c| Value::Int(c.irregularity.seed as i64),
        set: |c, v| c.irregularity.seed = int(v) as u64,
    },
    contact_real!(
        "analyses.contact.distance",
        pos(Dimension::LENGTH),
        "distance run by the bogie, centred on the track",
        distance
    ),
    contact_real!(
        "analyses.contact.dt",
        Kind::Real { dim: Dimension::TIME, range: Range { min: Bound::Exclusive(0.0), max: Bound::Inclusive(1e-3) } },
        "time step",
        dt
    ),
    contact_real!(
        "analyses.contact.lowpass",
        nonneg(Dimension::FREQUENCY),
        "cut-off of the zero-phase low-pass filter of the output force (0: none); adds force_filtered_n",
        lowpass
    ),
    contact_real!(
        "analyses.contact.step_tolerance",
        Kind::Real { dim: Dimension::NONE, range: Range { min: Bound::Inclusive(0.0), max: Bound::Inclusive(0.1) } },
        "time-step control: halve dt until the force changes by less than this fraction of Q RMS (0: off)",
        step_tolerance
    ),
    contact_real!(
        "analyses.contact.hht_alpha",
        Kind::Real {
            dim: Dimension::NONE,
            range: Range { min: Bound::Inclusive(-1.0 / 3.0), max: Bound::Inclusive(0.0) },
        },
        "method direct: HHT-alpha numerical damping of the track (0: average acceleration; ABAQUS uses -0.05)",
        hht_alpha
    ),
    contact_switch!(
        "analyses.contact.slab_response",
        "envelopes of the slab bending moment and the foundation force along the run (slab_moment, foundation_force)",
        slab_response
    ),
    contact_real!(
        "analyses.contact.slab_rate",
        pos(Dimension::FREQUENCY),
        "samples per second of the slab envelopes",
        slab_rate
    ),
    contact_switch!(
        "analyses.contact.local_deflection",
        "add the exact local deflection of the loaded rail element (off: shape functions only, as DIFF)",
        local_deflection
    ),
    ParamDef {
        path: "analyses.contact.method",
        kind: Kind::Choice(&["modal", "direct"]),
        doc: "modal: complex modes of the track (DIFF); direct: Newmark on the full FE model",
        get: |c| {
            Value::Text(if contact_or_default(c).method == ContactMethod::Direct { "direct" } else { "modal" }.into())
        },
        set: |c, v| contact(c).method = if text(v) == "direct" { ContactMethod::Direct } else { ContactMethod::Modal },
    },
    contact_real!(
        "analyses.contact.output_rate",
        pos(Dimension::FREQUENCY),
        "samples per second written to contact_force",
        output_rate
    ),
    contact_real!(
        "analyses.contact.margin",
        nonneg(Dimension::LENGTH),
        "metres left out of the evaluation window at each end of the run",
        margin
    ),
    real!(
        "modes.f_max",
        pos(Dimension::FREQUENCY),
        "every real mode below this frequency is kept in the modal basis",
        modes.f_max
    ),
    ParamDef {
        path: "modes.augmentation",
        kind: Kind::Choice(&["none", "seats"]),
        doc: "seats: add the static responses to a rail force at every seat to the modal basis (Ritz vectors)",
        get: |c| Value::Text(if c.modes.augment_seats { "seats" } else { "none" }.into()),
        set: |c, v| c.modes.augment_seats = text(v) == "seats",
    },
    ParamDef {
        path: "modes.static_correction",
        kind: Kind::Choice(&["on", "off"]),
        doc: "static correction of the truncated modal basis: augmentation vectors (receptance), residual flexibility (contact)",
        get: |c| Value::Text(if c.modes.static_correction { "on" } else { "off" }.into()),
        set: |c, v| c.modes.static_correction = text(v) == "on",
    },
    ParamDef {
        path: "analyses.receptance.method",
        kind: Kind::Choice(&["direct", "modal"]),
        doc: "direct solution per frequency, or superposition of the complex modes",
        get: |c| {
            let m = c.analyses.receptance.clone().unwrap_or_default().method;
            Value::Text(if m == ReceptanceMethod::Modal { "modal" } else { "direct" }.into())
        },
        set: |c, v| {
            receptance(c).method = if text(v) == "modal" { ReceptanceMethod::Modal } else { ReceptanceMethod::Direct }
        },
    },
    real!("rail.bending_stiffness", pos(Dimension::BENDING_STIFFNESS), "EI of the rail", track.rail.bending_stiffness),
    real!("rail.shear_stiffness", pos(Dimension::FORCE), "k'GA of the rail", track.rail.shear_stiffness),
    real!("rail.mass_per_length", pos(Dimension::MASS_PER_LENGTH), "rail mass per metre", track.rail.mass_per_length),
    real!(
        "rail.rotary_inertia",
        nonneg(Dimension::ROTARY_INERTIA_PER_LENGTH),
        "rotary inertia per metre rho I (default 60 kg/m x I/A of a 60E1 rail)",
        track.rail.rotary_inertia
    ),
    real!(
        "slab.bending_stiffness",
        pos(Dimension::BENDING_STIFFNESS),
        "EI of the slab (3D with a solid section: E b h^3 / 12 unless set)",
        track.slab.bending_stiffness
    ),
    real!("slab.shear_stiffness", pos(Dimension::FORCE), "k'GA of the slab", track.slab.shear_stiffness),
    real!(
        "slab.mass_per_length",
        pos(Dimension::MASS_PER_LENGTH),
        "slab mass per metre (3D with a solid section: rho b h unless set)",
        track.slab.mass_per_length
    ),
    real!("slab.width", pos(Dimension::LENGTH), "slab width b_s; multiplies the bed modulus", track.slab.width),
    real!("slab.height", pos(Dimension::LENGTH), "slab height h_s; rotary inertia is m h^2/12", track.slab.height),
    real!("pads.stiffness", pos(Dimension::STIFFNESS), "rail pad stiffness per rail seat", track.pads.stiffness),
    real!("pads.damping", nonneg(Dimension::DAMPING), "rail pad viscous damping per rail seat", track.pads.damping),
    real!(
        "foundation.stiffness",
        pos(Dimension::BED_MODULUS),
        "Winkler bed modulus k_w (per unit area)",
        track.foundation.stiffness
    ),
    real!(
        "foundation.damping",
        nonneg(Dimension::BED_DAMPING),
        "Winkler bed damping c_w (per unit area)",
        track.foundation.damping
    ),
    ParamDef {
        path: "foundation.formulation",
        kind: Kind::Choice(FORMULATION_NAMES),
        doc: "consistent: integrated with the shape functions; lumped: one spring-dashpot per slab node",
        get: |c| {
            Value::Text(match c.track.foundation.formulation {
                FoundationFormulation::Consistent => "consistent".into(),
                FoundationFormulation::Lumped => "lumped".into(),
            })
        },
        set: |c, v| c.track.foundation.formulation = pick(v, FORMULATION_NAMES, FORMULATIONS),
    },
    ParamDef {
        path: "foundation.variation",
        kind: Kind::Choice(VARIATION_NAMES),
        doc: "variation of the bed modulus along the track",
        get: |c| {
            Value::Text(match c.track.foundation.variation {
                VariationKind::Uniform => "uniform".into(),
                VariationKind::Zones => "zones".into(),
                VariationKind::Random => "random".into(),
            })
        },
        set: |c, v| c.track.foundation.variation = pick(v, VARIATION_NAMES, VARIATIONS),
    },
    ParamDef {
        path: "foundation.zones",
        kind: Kind::Zones,
        doc: "with variation: zones, factors on the bed modulus over x-ranges (overlaps multiply)",
        get: |c| Value::Zones(c.track.foundation.zones.clone()),
        set: |c, v| {
            if let Value::Zones(z) = v {
                c.track.foundation.zones = z
            }
        },
    },
    real!(
        "foundation.random.cov",
        Kind::Real { dim: Dimension::NONE, range: Range { min: Bound::Inclusive(0.0), max: Bound::Inclusive(2.0) } },
        "with variation: random, coefficient of variation of the lognormal factor",
        track.foundation.random.cov
    ),
    real!(
        "foundation.random.correlation_length",
        pos(Dimension::LENGTH),
        "with variation: random, correlation length of exp(-|dx|/L)",
        track.foundation.random.correlation_length
    ),
    ParamDef {
        path: "foundation.random.seed",
        kind: Kind::Int { range: Range::NON_NEGATIVE },
        doc: "with variation: random, seed of the field",
        get: |c| Value::Int(c.track.foundation.random.seed as i64),
        set: |c, v| c.track.foundation.random.seed = int(v) as u64,
    },
    ParamDef {
        path: "geometry.bays",
        kind: Kind::Int { range: Range { min: Bound::Inclusive(2.0), max: Bound::Inclusive(10000.0) } },
        doc: "number of rail-seat spacings; seats = bays + 1",
        get: |c| Value::Int(c.track.geometry.bays as i64),
        set: |c, v| c.track.geometry.bays = int(v),
    },
    real!("geometry.seat_spacing", pos(Dimension::LENGTH), "rail-seat spacing", track.geometry.seat_spacing),
    ParamDef {
        path: "mesh.elements_per_bay",
        kind: Kind::Int { range: Range { min: Bound::Inclusive(1.0), max: Bound::Inclusive(256.0) } },
        doc: "beam elements per rail-seat spacing (rail and slab)",
        get: |c| Value::Int(c.track.mesh.elements_per_bay as i64),
        set: |c, v| c.track.mesh.elements_per_bay = int(v),
    },
    ParamDef {
        path: "analyses.track_stiffness.first_seat",
        kind: SEAT,
        doc: "first rail seat of the stiffness window (default: the middle seat less 6, 55 of 121)",
        get: |c| Value::Int(c.analyses.track_stiffness.clone().unwrap_or_default().first_seat as i64),
        set: |c, v| stiffness_window(c).first_seat = int(v),
    },
    ParamDef {
        path: "analyses.track_stiffness.last_seat",
        kind: SEAT,
        doc: "last rail seat of the stiffness window (default: the middle seat plus 6, 67 of 121)",
        get: |c| Value::Int(c.analyses.track_stiffness.clone().unwrap_or_default().last_seat as i64),
        set: |c, v| stiffness_window(c).last_seat = int(v),
    },
    ParamDef {
        path: "analyses.receptance.seat",
        kind: SEAT,
        doc: "excitation seat (midspan: between it and the next; default: the middle seat, 61 of 121)",
        get: |c| Value::Int(c.analyses.receptance.clone().unwrap_or_default().seat as i64),
        set: |c, v| receptance(c).seat = int(v),
    },
    ParamDef {
        path: "analyses.receptance.excitations",
        kind: Kind::ChoiceList(Excitation::NAMES),
        doc: "where the force acts: over the seat and/or at midspan",
        get: |c| {
            Value::Texts(
                c.analyses
                    .receptance
                    .clone()
                    .unwrap_or_default()
                    .excitations
                    .iter()
                    .map(|e| e.name().to_string())
                    .collect(),
            )
        },
        set: |c, v| {
            if let Value::Texts(t) = v {
                receptance(c).excitations = t.iter().filter_map(|s| Excitation::from_name(s)).collect()
            }
        },
    },
    ParamDef {
        path: "analyses.receptance.f_min",
        kind: nonneg(Dimension::FREQUENCY),
        doc: "lowest frequency",
        get: |c| Value::Real(c.analyses.receptance.clone().unwrap_or_default().f_min),
        set: |c, v| receptance(c).f_min = real(v),
    },
    ParamDef {
        path: "analyses.receptance.f_max",
        kind: pos(Dimension::FREQUENCY),
        doc: "highest frequency",
        get: |c| Value::Real(c.analyses.receptance.clone().unwrap_or_default().f_max),
        set: |c, v| receptance(c).f_max = real(v),
    },
    ParamDef {
        path: "analyses.receptance.f_step",
        kind: pos(Dimension::FREQUENCY),
        doc: "frequency step",
        get: |c| Value::Real(c.analyses.receptance.clone().unwrap_or_default().f_step),
        set: |c, v| receptance(c).f_step = real(v),
    },
];

/// The parameters of the 3D model alone (thesis section 3.2.2): the rail's lateral,
/// torsional and axial properties, the pads' other stiffnesses, the panel's concrete and
/// rail seats, the solid section and its mesh. The panel's beam part in 3D is the 2D slab,
/// so everything else is [`SHARED`].
pub static TRACK3D: &[ParamDef] = &[
    real!("rail.axial_stiffness", pos(Dimension::FORCE), "EA of the rail (60E1)", rail3d.axial_stiffness),
    real!(
        "rail.lateral_bending_stiffness",
        pos(Dimension::BENDING_STIFFNESS),
        "EI about the vertical axis (60E1: 210 GPa x 512.3 cm^4)",
        rail3d.lateral_bending_stiffness
    ),
    real!(
        "rail.lateral_shear_stiffness",
        pos(Dimension::FORCE),
        "k GA for lateral shear (0.4 x 81 GPa x 76.70 cm^2)",
        rail3d.lateral_shear_stiffness
    ),
    real!(
        "rail.torsional_stiffness",
        pos(Dimension::BENDING_STIFFNESS),
        "GJ of the rail (81 GPa x 213 cm^4)",
        rail3d.torsional_stiffness
    ),
    real!(
        "rail.lateral_rotary_inertia",
        nonneg(Dimension::ROTARY_INERTIA_PER_LENGTH),
        "rho I about the vertical axis per metre",
        rail3d.lateral_rotary_inertia
    ),
    real!(
        "rail.polar_inertia",
        pos(Dimension::ROTARY_INERTIA_PER_LENGTH),
        "rho I_p per metre (torsional inertia)",
        rail3d.polar_inertia
    ),
    real!(
        "rail.lateral_position",
        pos(Dimension::LENGTH),
        "distance of the rail from the track centre line (half the 1.435 m gauge)",
        panel3d.rail_y
    ),
    real!(
        "slab.elastic_modulus",
        pos(Dimension::PRESSURE),
        "E of the solid section's concrete (37.5 GPa gives E b h^3/12 = slab.bending_stiffness on the default panel)",
        panel3d.young
    ),
    real!(
        "slab.poisson_ratio",
        Kind::Real { dim: Dimension::NONE, range: Range { min: Bound::Inclusive(0.0), max: Bound::Exclusive(0.5) } },
        "Poisson's ratio of the concrete",
        panel3d.poisson
    ),
    real!(
        "slab.density",
        pos(Dimension::DENSITY),
        "density of the concrete (2416.7 kg/m^3 gives slab.mass_per_length on the default panel)",
        panel3d.density
    ),
    real!(
        "slab.seat_length",
        pos(Dimension::LENGTH),
        "length of an elevated rail seat along the track",
        panel3d.seat_length
    ),
    real!("slab.seat_width", pos(Dimension::LENGTH), "width of an elevated rail seat", panel3d.seat_width),
    real!(
        "slab.seat_height",
        pos(Dimension::LENGTH),
        "height of an elevated rail seat above the panel",
        panel3d.seat_height
    ),
    real!(
        "pads.longitudinal_stiffness",
        pos(Dimension::STIFFNESS),
        "pad stiffness along the rail (an assumed 20 MN/m; the thesis gives the vertical pad only)",
        pads3d.longitudinal
    ),
    real!(
        "pads.lateral_stiffness",
        pos(Dimension::STIFFNESS),
        "pad stiffness across the rail (an assumed 30 MN/m)",
        pads3d.lateral
    ),
    real!(
        "pads.torsional_stiffness",
        pos(Dimension::TORSIONAL_STIFFNESS),
        "pad stiffness about the rail's axis (an assumed 50 kN m/rad)",
        pads3d.torsional
    ),
    real!(
        "solid.length",
        nonneg(Dimension::LENGTH),
        "length of the panel's solid section, a whole number of bays centred on the middle seat (0: all beams)",
        solid.length
    ),
    ParamDef {
        path: "mesh.preset",
        kind: Kind::Choice(MeshPreset::NAMES),
        doc: "the solid section's mesh (thesis 4.2.3): low, medium, high = 518, 1362, 2262 nodes per bay (the thesis's 532, 1374, 2284)",
        get: |c| Value::Text(c.solid.preset.name().into()),
        set: |c, v| c.solid.preset = pick(v, MeshPreset::NAMES, MeshPreset::ALL),
    },
    density!(
        "mesh.rail_seat",
        1.0,
        "elements along half a rail seat, in x and in y (thesis Fig. 3.10; overrides the preset)",
        rail_seat
    ),
    density!(
        "mesh.lateral",
        2.0,
        "elements across the panel beside the seat, both sides together (overrides the preset)",
        lateral
    ),
    density!(
        "mesh.longitudinal",
        1.0,
        "elements along the panel between a seat's edge and mid-span (overrides the preset)",
        longitudinal
    ),
    density!("mesh.vertical", 1.0, "elements through the panel's height (overrides the preset)", vertical),
];

/// The parameters only the 3D model's solid section reads: without one (`solid.length: 0`)
/// they change nothing. (The concrete's modulus and Poisson's ratio are not among them: the
/// panel's beams take their axial and torsional stiffness from them.)
pub const SOLID_ONLY: &[&str] = &[
    "slab.density",
    "slab.seat_length",
    "slab.seat_width",
    "slab.seat_height",
    "mesh.preset",
    "mesh.rail_seat",
    "mesh.lateral",
    "mesh.longitudinal",
    "mesh.vertical",
];

/// The registry of a model kind: the shared parameters, then its own.
pub fn registry(kind: ModelKind) -> impl Iterator<Item = &'static ParamDef> {
    let own: &'static [ParamDef] = match kind {
        ModelKind::Track2d => &[],
        ModelKind::Track3d => TRACK3D,
    };
    SHARED.iter().chain(own)
}

/// Every parameter of every model kind (to recognise a parameter's column in a table).
pub fn all_params() -> impl Iterator<Item = &'static ParamDef> {
    SHARED.iter().chain(TRACK3D)
}

/// Whether a model of `kind` reads the parameter at `path` (`model` itself belongs to both).
pub fn applies(path: &str, kind: ModelKind) -> bool {
    registry(kind).any(|d| d.path == path)
}

/// The parameters of a case: those its model kind reads. A 2D case lists neither `model` nor
/// the 3D parameters, so its canonical text and id are those of the 2D-only engine.
pub fn case_params(c: &CaseConfig) -> impl Iterator<Item = &'static ParamDef> + '_ {
    registry(c.model).filter(move |d| d.path != "model" || c.model != ModelKind::Track2d)
}

/// The parameter at `path` in any model kind's registry.
pub fn find(path: &str) -> Option<&'static ParamDef> {
    all_params().find(|p| p.path == path)
}

/// The analysis names that may appear under `analyses:`.
pub const ANALYSES: &[&str] = &["track_stiffness", "receptance", "modes", "contact"];

/// Requests analysis `name` with its default settings.
pub fn enable_analysis(c: &mut CaseConfig, name: &str) {
    match name {
        "track_stiffness" => drop(stiffness_window(c)),
        "receptance" => drop(receptance(c)),
        "modes" => c.analyses.modes = true,
        "contact" => drop(contact(c)),
        _ => {}
    }
}

/// Checks a value against a parameter's kind; the message names the allowed range.
pub fn check(def: &ParamDef, value: &Value) -> Result<(), String> {
    match (&def.kind, value) {
        (Kind::Real { dim, range }, Value::Real(v)) => {
            if range.contains(*v) {
                Ok(())
            } else {
                Err(format!("{v} {dim} is outside the allowed range {range} {dim}"))
            }
        }
        (Kind::Int { range }, Value::Int(v)) => {
            if range.contains(*v as f64) {
                Ok(())
            } else {
                Err(format!("{v} is outside the allowed range {range}"))
            }
        }
        (Kind::Choice(c), Value::Text(s)) => {
            if c.contains(&s.as_str()) {
                Ok(())
            } else {
                Err(format!("`{s}` is not one of {}", c.join(", ")))
            }
        }
        (Kind::ChoiceList(c), Value::Texts(list)) => {
            if list.is_empty() {
                return Err(format!("the list is empty; allowed: {}", c.join(", ")));
            }
            match list.iter().find(|s| !c.contains(&s.as_str())) {
                Some(bad) => Err(format!("`{bad}` is not one of {}", c.join(", "))),
                None => Ok(()),
            }
        }
        (Kind::Zones, Value::Zones(zones)) => zones.iter().enumerate().try_for_each(|(i, z)| {
            if !(z.from.is_finite() && z.to.is_finite() && z.from < z.to) {
                Err(format!("zone {i}: needs from < to (got {} to {})", z.from, z.to))
            } else if !(z.factor.is_finite() && z.factor > 0.0) {
                Err(format!("zone {i}: factor {} is outside the allowed range (0, inf)", z.factor))
            } else {
                Ok(())
            }
        }),
        (Kind::File, Value::Text(_)) => Ok(()),
        (kind, v) => Err(format!("expected {}, got {v}", kind.describe().0)),
    }
}

/// Checks that need several parameters at once. Returns (path, message) pairs.
/// Whether any analysis the case requests reads the parameter at `path` (the track and mesh are
/// read by every analysis; vehicle, irregularity and contact settings only by `contact`; the
/// modal settings by `modes` and by the modal methods).
pub fn used_by_analyses(c: &CaseConfig, path: &str) -> bool {
    use super::analyses::ContactMethod;
    let a = &c.analyses;
    let modal = a.modes
        || a.receptance.as_ref().is_some_and(|r| r.method == super::analyses::ReceptanceMethod::Modal)
        || a.contact.as_ref().is_some_and(|r| r.method == ContactMethod::Modal);
    let one_bogie = path == "vehicle.bogie_spacing" && c.train.bogies <= 1;
    if !applies(path, c.model) || (SOLID_ONLY.contains(&path) && c.solid.length == 0.0) || one_bogie {
        false
    } else if path.starts_with("vehicle.") || path.starts_with("irregularity.") || path.starts_with("analyses.contact.")
    {
        a.contact.is_some()
    } else if path.starts_with("modes.") {
        modal
    } else if path.starts_with("analyses.receptance.") {
        a.receptance.is_some()
    } else if path.starts_with("analyses.track_stiffness.") {
        a.track_stiffness.is_some()
    } else {
        true
    }
}

/// A rate for a message: to a thousandth of a hertz (1 / 1e-5 s prints as 100000).
fn rounded(hz: f64) -> f64 {
    (hz * 1e3).round() / 1e3
}

/// Seats either side of the middle seat in the default stiffness window.
pub const STIFFNESS_WINDOW_HALF: usize = 6;

/// Settings whose defaults follow the track, unless `given` (the study sets them): the
/// stiffness window is the middle seat ± 6 (55–67 of the 121 seats of the default track,
/// clipped to the track) and the receptance seat is the middle seat (61), the thesis's choice.
pub fn centre_on_track(c: &mut CaseConfig, given: &dyn Fn(&str) -> bool) {
    let seats = c.track.seats();
    let middle = c.track.geometry.bays / 2 + 1;
    if let Some(w) = c.analyses.track_stiffness.as_mut() {
        if !given("analyses.track_stiffness.first_seat") {
            w.first_seat = middle.saturating_sub(STIFFNESS_WINDOW_HALF).max(1);
        }
        if !given("analyses.track_stiffness.last_seat") {
            w.last_seat = (middle + STIFFNESS_WINDOW_HALF).min(seats);
        }
    }
    if let Some(r) = c.analyses.receptance.as_mut()
        && !given("analyses.receptance.seat")
    {
        r.seat = middle.min(seats - 1).max(1);
    }
}

/// One panel (thesis section 3.2.2): in a 3D case with a solid section the beam part's
/// bending stiffness and mass per length follow the solid's, E b h^3 / 12 and rho b h (b the
/// half panel's width), unless `given`, so that a study may vary the concrete (its modulus,
/// density or section) and both parts move together. A given value that disagrees is refused
/// by [`cross_check`].
pub fn panel_follows_solid(c: &mut CaseConfig, given: &dyn Fn(&str) -> bool) {
    if c.model != ModelKind::Track3d || c.solid.bays(c.track.geometry.seat_spacing).is_none_or(|n| n == 0) {
        return;
    }
    let (p, slab) = (&c.panel3d, &mut c.track.slab);
    if !given("slab.bending_stiffness") {
        slab.bending_stiffness = p.young * slab.width * slab.height.powi(3) / 12.0;
    }
    if !given("slab.mass_per_length") {
        slab.mass_per_length = p.density * slab.width * slab.height;
    }
}

pub fn cross_check(c: &CaseConfig) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    let seats = c.track.seats();
    if let Some(w) = &c.analyses.track_stiffness {
        if w.last_seat > seats {
            out.push((
                "analyses.track_stiffness.last_seat",
                format!("seat {} is outside the track (seats 1 to {seats})", w.last_seat),
            ));
        }
        if w.first_seat > w.last_seat {
            out.push((
                "analyses.track_stiffness.first_seat",
                format!("first seat {} is after last seat {}", w.first_seat, w.last_seat),
            ));
        }
    }
    if let Some(r) = &c.analyses.receptance {
        let max_seat = if r.excitations.contains(&Excitation::Midspan) { seats - 1 } else { seats };
        if r.seat > max_seat {
            out.push((
                "analyses.receptance.seat",
                format!("seat {} is outside the allowed range [1, {max_seat}] for this track", r.seat),
            ));
        }
        if r.f_max <= r.f_min {
            out.push(("analyses.receptance.f_max", format!("f_max {} Hz must exceed f_min {} Hz", r.f_max, r.f_min)));
        }
        if r.f_step > 0.0 && (r.f_max - r.f_min) / r.f_step > 1.0e6 {
            out.push(("analyses.receptance.f_step", "more than 10^6 frequencies requested".to_string()));
        }
    }
    if let Some(run) = &c.analyses.contact {
        let room = c.track.length() - c.train.extent(&c.vehicle) - 1.0;
        if run.distance > room {
            let what = if c.train.bogies > 1 {
                "the bogies need distance + their extent from first to last wheelset + 1 m"
            } else {
                "the bogie needs distance + wheelset spacing + 1 m"
            };
            out.push((
                "analyses.contact.distance",
                format!("{} m does not fit: {what} <= track length, so at most {room} m", run.distance),
            ));
        }
        if c.train.bogies > 1 && c.train.bogie_spacing <= c.vehicle.wheelset_spacing {
            out.push((
                "vehicle.bogie_spacing",
                format!(
                    "{} m would put the bogies' wheelsets on or past each other: it must exceed vehicle.wheelset_spacing ({} m)",
                    c.train.bogie_spacing, c.vehicle.wheelset_spacing
                ),
            ));
        }
        if 2.0 * run.margin >= run.distance {
            out.push((
                "analyses.contact.margin",
                format!("margins of 2 x {} m leave no evaluation window in a run of {} m", run.margin, run.distance),
            ));
        }
        if run.hht_alpha != 0.0 && run.method != super::analyses::ContactMethod::Direct {
            out.push((
                "analyses.contact.hht_alpha",
                format!("{} applies to method direct only (the modal integrator is exact per mode)", run.hht_alpha),
            ));
        }
        // Rates are compared with a relative tolerance: 1 / 1e-5 s is 99999.99999999999 Hz.
        let step_rate = 1.0 / run.dt;
        if run.slab_response && run.slab_rate > step_rate * (1.0 + 1e-9) {
            out.push((
                "analyses.contact.slab_rate",
                format!("{} Hz exceeds the time-step rate {} Hz", run.slab_rate, rounded(step_rate)),
            ));
        }
        if run.output_rate > step_rate * (1.0 + 1e-9) {
            out.push((
                "analyses.contact.output_rate",
                format!("{} Hz exceeds the time-step rate {} Hz", run.output_rate, rounded(step_rate)),
            ));
        } else {
            // The output keeps every k-th step: the rate must divide the step rate.
            let k = step_rate / run.output_rate;
            if (k - k.round()).abs() > 1e-6 * k {
                let below = (k.ceil() as usize).max(1);
                out.push((
                    "analyses.contact.output_rate",
                    format!(
                        "{} Hz does not divide the time-step rate {} Hz (every k-th step is written): e.g. {} Hz or {} Hz",
                        run.output_rate,
                        rounded(step_rate),
                        rounded(step_rate / (below.max(2) - 1) as f64),
                        rounded(step_rate / below as f64)
                    ),
                ));
            }
        }
        if run.distance / (c.vehicle.speed * run.dt) > 5e6 {
            out.push(("analyses.contact.dt", "more than 5 million time steps".to_string()));
        }
    }
    let ir = &c.irregularity;
    let circumference = std::f64::consts::TAU * c.vehicle.wheel_radius;
    if ir.kind == super::vehicle::IrregularityKind::WheelFlat && ir.flat_length >= circumference {
        out.push((
            "irregularity.flat_length",
            format!("{} m is not shorter than the wheel circumference {circumference:.3} m", ir.flat_length),
        ));
    }
    if ir.kind == super::vehicle::IrregularityKind::Harmonic && ir.from >= ir.to.min(c.track.length()) {
        out.push((
            "irregularity.from",
            format!("{} m leaves no irregular stretch before {} m", ir.from, ir.to.min(c.track.length())),
        ));
    }
    if ir.kind == super::vehicle::IrregularityKind::Profile {
        match (&ir.profile, c.analyses.contact.as_ref()) {
            _ if ir.profile_file.is_empty() => out.push((
                "irregularity.profile_file",
                "irregularity.kind = profile needs a CSV file (columns x_m, z_m)".to_string(),
            )),
            (Some(p), Some(run)) => {
                let (first, last) = (p.x[0], p.x[p.x.len() - 1]);
                let half = 0.5 * c.train.extent(&c.vehicle);
                let start = 0.5 * (c.track.length() - run.distance);
                let (need_from, need_to) = (start - half, start + run.distance + half);
                if first > need_from || last < need_to {
                    out.push((
                        "irregularity.profile_file",
                        format!(
                            "`{}` covers x = {first} to {last} m; the wheels run over {need_from} to {need_to} m",
                            ir.profile_file
                        ),
                    ));
                }
            }
            _ => {}
        }
    }
    if ir.lambda_min > ir.lambda_max {
        out.push(("irregularity.lambda_min", format!("{} m exceeds lambda_max {} m", ir.lambda_min, ir.lambda_max)));
    }
    let f = &c.track.foundation;
    if f.variation == VariationKind::Zones && f.zones.is_empty() {
        out.push(("foundation.zones", "variation is `zones` but no zones are given".to_string()));
    }
    if c.model == ModelKind::Track3d {
        out.extend(cross_check_3d(c));
    }
    let length = c.track.length();
    for (i, z) in f.zones.iter().enumerate() {
        if z.to <= 0.0 || z.from >= length {
            out.push((
                "foundation.zones",
                format!("zone {i} ({} to {} m) lies outside the track [0, {length}] m", z.from, z.to),
            ));
        }
    }
    out
}

/// A length for a message, to a nanometre (80.60000000000001 m prints as 80.6 m).
fn tidy(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The 3D model's own checks (thesis section 3.2.2): the solid section a whole number of bays
/// that leaves at least a bay of beams at each end, a mid-span end only with a node there, and
/// the seats inside the panel.
fn cross_check_3d(c: &CaseConfig) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    let (g, s, p) = (&c.track.geometry, &c.solid, &c.panel3d);
    let track_length = g.bays as f64 * g.seat_spacing;
    match s.bays(g.seat_spacing) {
        _ if s.length > track_length => out.push((
            "solid.length",
            format!(
                "{} m is longer than the track ({} bays of {} m, {} m); with a bay of beams at each end at most {} m",
                s.length,
                g.bays,
                g.seat_spacing,
                tidy(track_length),
                tidy(g.bays.saturating_sub(2) as f64 * g.seat_spacing)
            ),
        )),
        None => out.push((
            "solid.length",
            format!(
                "{} m is not a whole number of bays of {} m (e.g. {} m or {} m)",
                s.length,
                g.seat_spacing,
                tidy((s.length / g.seat_spacing).floor() * g.seat_spacing),
                tidy((s.length / g.seat_spacing).ceil() * g.seat_spacing)
            ),
        )),
        Some(n) if n + 2 > g.bays => out.push((
            "solid.length",
            format!(
                "{} m ({n} bays) leaves less than a bay of beams at each end of the {}-bay track; at most {} m",
                s.length,
                g.bays,
                tidy(g.bays.saturating_sub(2) as f64 * g.seat_spacing)
            ),
        )),
        Some(n) if !n.is_multiple_of(2) && !c.track.mesh.elements_per_bay.is_multiple_of(2) => out.push((
            "solid.length",
            format!(
                "{n} bays (odd) end at mid-spans, where the beams need a node: mesh.elements_per_bay must be even, not {}",
                c.track.mesh.elements_per_bay
            ),
        )),
        Some(_) => {}
    }
    // One panel: the beam part's bending stiffness and mass per length are the solid
    // section's, E b h^3 / 12 and rho b h (b the half panel's width), or the panel would change
    // at the joints without anyone asking for it.
    let slab = &c.track.slab;
    // Reported at the first of the parameters involved that the case moved off its default
    // (that is where the study file set it).
    let defaults = CaseConfig::default();
    let moved = |paths: &[&'static str]| -> &'static str {
        paths
            .iter()
            .copied()
            .find(|&path| find(path).is_some_and(|d| (d.get)(c) != (d.get)(&defaults)))
            .unwrap_or(paths[0])
    };
    if s.bays(g.seat_spacing).is_some_and(|n| n > 0) {
        let (b, h) = (slab.width, slab.height);
        let ei = p.young * b * h.powi(3) / 12.0;
        if (slab.bending_stiffness - ei).abs() > 1e-3 * ei {
            out.push((
                moved(&["slab.bending_stiffness", "slab.elastic_modulus", "slab.height", "slab.width"]),
                format!(
                    "slab.bending_stiffness {:.6e} N m^2 for the beam part, but the solid section has E b h^3 / 12 = {ei:.6e} N m^2 \
                     (slab.elastic_modulus {:.6e} Pa, slab.width {b} m, slab.height {h} m): the panel would change \
                     stiffness at the solid/beam joints; leave slab.bending_stiffness out (the beam part then follows the \
                     solid) or set slab.elastic_modulus: {:.6e} Pa",
                    slab.bending_stiffness,
                    p.young,
                    12.0 * slab.bending_stiffness / (b * h.powi(3))
                ),
            ));
        }
        let m = p.density * b * h;
        if (slab.mass_per_length - m).abs() > 1e-3 * m {
            out.push((
                moved(&["slab.mass_per_length", "slab.density", "slab.height", "slab.width"]),
                format!(
                    "slab.mass_per_length {} kg/m for the beam part, but the solid section has rho b h = {m:.4} kg/m (slab.density {} kg/m^3, \
                     slab.width {b} m, slab.height {h} m); leave slab.mass_per_length out (the beam part then follows the solid) \
                     or set slab.density: {:.4} kg/m^3",
                    slab.mass_per_length,
                    p.density,
                    slab.mass_per_length / (b * h)
                ),
            ));
        }
    }
    let w = &c.track.slab.width;
    if p.rail_y - 0.5 * p.seat_width <= 0.0 || p.rail_y + 0.5 * p.seat_width >= *w {
        out.push((
            "rail.lateral_position",
            format!(
                "the seat ({} m wide) at {} m from the centre line does not lie inside the half panel (0 to {w} m)",
                p.seat_width, p.rail_y
            ),
        ));
    }
    if p.seat_length >= g.seat_spacing {
        out.push((
            "slab.seat_length",
            format!("{} m leaves no panel between seats {} m apart", p.seat_length, g.seat_spacing),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every registry entry reads back what it writes, and defaults pass their own checks.
    #[test]
    fn registry_round_trips_and_defaults_are_valid() {
        let mut c = CaseConfig::default();
        for def in all_params() {
            let v = (def.get)(&c);
            check(def, &v).unwrap_or_else(|e| panic!("{}: default {v} fails: {e}", def.path));
            (def.set)(&mut c, v.clone());
            assert_eq!((def.get)(&c), v, "{}", def.path);
        }
        assert!(cross_check(&c).is_empty());
        let mut paths: Vec<_> = all_params().map(|p| p.path).collect();
        let count = paths.len();
        paths.sort();
        paths.dedup();
        assert_eq!(paths.len(), count, "duplicate path in the registries");
    }

    /// Every allowed value of every choice sets a value that reads back as itself (so no two
    /// names share a variant and no variant is left without its name).
    #[test]
    fn every_choice_round_trips() {
        for def in all_params() {
            if let Kind::Choice(names) = def.kind {
                for name in names {
                    let mut c = CaseConfig::default();
                    let v = Value::Text((*name).into());
                    (def.set)(&mut c, v.clone());
                    assert_eq!((def.get)(&c), v, "{}", def.path);
                }
            }
        }
    }

    #[test]
    fn range_messages_name_the_range() {
        let def = find("pads.stiffness").unwrap();
        let e = check(def, &Value::Real(-1.0)).unwrap_err();
        assert!(e.contains("(0, inf)") && e.contains("N/m"), "{e}");
    }
}
