//! Slab bending moments and foundation forces along the 2D track, the post-processing the
//! thesis proposes as further work (section 5) for design criteria of the panel and the
//! foundation.
//!
//! Sign convention: displacements positive downwards. The bending moment at an element's
//! midpoint is M = -EI dpsi/dx, with dpsi/dx = (psi_2 - psi_1) / l exact there for the
//! interdependent interpolation (thesis eq. 2.9), so sagging (tension at the bottom of the
//! slab) is positive. The foundation force per length at a slab node is
//! q = k_w f(x) b w + c_w b w' (positive pressing the ground), k_w f(x) the bed modulus used.

use crate::assembly::PointOperator;
use crate::assembly::track2d::bed_modulus_at_nodes;
use crate::mesh::Dof;
use crate::mesh::Track2dMesh;
use crate::model::track2d::Track2d;

/// Where the slab fields are evaluated and how, for the slab nodes in a stretch of track.
#[derive(Debug, Clone)]
pub struct SlabProbe {
    /// x of the foundation stations (nodes) and of the moment stations (element midpoints of a
    /// beam line, cross-sections of a solid) [m], ascending.
    pub node_x: Vec<f64>,
    pub element_x: Vec<f64>,
    /// Operators of the displacements the fields are made of.
    operators: Vec<PointOperator>,
    fields: Fields,
}

/// How the fields follow from the displacements at the operators.
#[derive(Debug, Clone)]
enum Fields {
    /// A beam line: (w, psi) of each node interleaved; M = -EI dpsi/dx at the midpoints and
    /// q = k b w + c b w' at the nodes.
    Beam {
        bending_stiffness: f64,
        element_length: f64,
        bed_stiffness_per_length: Vec<f64>,
        bed_damping_per_length: f64,
        width: f64,
    },
    /// Operators that give each moment directly (the first `element_x.len()`), then the
    /// downward displacements of bed points; each foundation station integrates its points,
    /// q = Σ_p a_p (k_p w_p + c w_p') [N/m], and its pressure is the largest k_p w_p + c w_p'.
    Stations { stations: Vec<Vec<BedPoint>>, damping: f64 },
}

/// A point of the bed: its operator (index into the probe's operators), its weight across the
/// width [m] and its bed modulus [N/m^3].
#[derive(Debug, Clone, Copy)]
pub struct BedPoint {
    pub operator: usize,
    pub weight: f64,
    pub modulus: f64,
}

/// A moment station or a foundation station of a probe built by parts ([`SlabProbe::stations`]).
pub enum Station {
    /// The moment at x: its operator [N m per unit of the state].
    Moment(f64, PointOperator),
    /// The foundation at x: (operator of the downward displacement, weight across the width,
    /// bed modulus) of each bed point.
    Foundation(f64, Vec<(PointOperator, f64, f64)>),
}

impl SlabProbe {
    /// The slab nodes with from <= x <= to.
    pub fn new(t: &Track2d, mesh: &Track2dMesh, from: f64, to: f64) -> Self {
        let bed = bed_modulus_at_nodes(t, mesh);
        Self::on_line(t, &mesh.x, &bed, mesh.element_length, from, to, |i| {
            [Dof::Uz, Dof::Ry].map(|d| mesh.dofs.terms(mesh.slab_nodes[i], d).to_vec())
        })
    }

    /// The nodes with from <= x <= to of a slab beam line with nodes at `x`, bed modulus `bed`
    /// at them, and `operators(i)` = the operators of (w, psi) of node i.
    pub fn on_line(
        t: &Track2d,
        x: &[f64],
        bed: &[f64],
        element_length: f64,
        from: f64,
        to: f64,
        operators: impl Fn(usize) -> [PointOperator; 2],
    ) -> Self {
        let nodes: Vec<usize> = (0..x.len()).filter(|&i| x[i] >= from && x[i] <= to).collect();
        let node_x: Vec<f64> = nodes.iter().map(|&i| x[i]).collect();
        SlabProbe {
            element_x: node_x.windows(2).map(|p| 0.5 * (p[0] + p[1])).collect(),
            node_x,
            operators: nodes.iter().flat_map(|&i| operators(i)).collect(),
            fields: Fields::Beam {
                bending_stiffness: t.slab.bending_stiffness,
                element_length,
                bed_stiffness_per_length: nodes.iter().map(|&i| bed[i] * t.slab.width).collect(),
                bed_damping_per_length: t.foundation.damping * t.slab.width,
                width: t.slab.width,
            },
        }
    }

    /// A probe of moment and foundation stations given one by one (a panel of beams and a
    /// solid section), each kind sorted by x; `damping` is the bed's c [N s/m^3].
    pub fn stations(stations: Vec<Station>, damping: f64) -> Self {
        let (mut moments, mut beds): (Vec<_>, Vec<_>) = (Vec::new(), Vec::new());
        for s in stations {
            match s {
                Station::Moment(x, op) => moments.push((x, op)),
                Station::Foundation(x, points) => beds.push((x, points)),
            }
        }
        moments.sort_by(|a, b| a.0.total_cmp(&b.0));
        beds.sort_by(|a, b| a.0.total_cmp(&b.0));
        let element_x = moments.iter().map(|m| m.0).collect();
        let node_x = beds.iter().map(|b| b.0).collect();
        let mut operators: Vec<PointOperator> = moments.into_iter().map(|m| m.1).collect();
        let mut list = Vec::new();
        for (_, points) in beds {
            let mut station = Vec::new();
            for (op, weight, modulus) in points {
                operators.push(op);
                station.push(BedPoint { operator: operators.len() - 1, weight, modulus });
            }
            list.push(station);
        }
        SlabProbe { node_x, element_x, operators, fields: Fields::Stations { stations: list, damping } }
    }

    /// The operators whose displacement and velocity [`Self::fields`] needs.
    pub fn operators(&self) -> &[PointOperator] {
        &self.operators
    }

    /// Moments at the moment stations [N m], foundation forces per length [N/m] and the
    /// largest foundation pressure across the width [Pa] at the foundation stations, from the
    /// displacements `u` and velocities `v` of [`Self::operators`].
    pub fn fields(&self, u: &[f64], v: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        match &self.fields {
            Fields::Beam {
                bending_stiffness,
                element_length,
                bed_stiffness_per_length,
                bed_damping_per_length,
                width,
            } => {
                let nodes = self.node_x.len();
                let moment = (0..nodes.saturating_sub(1))
                    .map(|e| -bending_stiffness * (u[2 * e + 3] - u[2 * e + 1]) / element_length)
                    .collect();
                let force: Vec<f64> = (0..nodes)
                    .map(|i| bed_stiffness_per_length[i] * u[2 * i] + bed_damping_per_length * v[2 * i])
                    .collect();
                let pressure = force.iter().map(|f| f / width).collect();
                (moment, force, pressure)
            }
            Fields::Stations { stations, damping } => {
                let moment = u[..self.element_x.len()].to_vec();
                let at = |p: &BedPoint| p.modulus * u[p.operator] + damping * v[p.operator];
                let force = stations.iter().map(|s| s.iter().map(|p| p.weight * at(p)).sum()).collect();
                let pressure = stations.iter().map(|s| s.iter().map(at).fold(f64::MIN, f64::max)).collect();
                (moment, force, pressure)
            }
        }
    }
}

/// Running maxima and minima of a field.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    pub max: Vec<f64>,
    pub min: Vec<f64>,
}

impl Envelope {
    pub fn add(&mut self, values: &[f64]) {
        if self.max.is_empty() {
            self.max = values.to_vec();
            self.min = values.to_vec();
            return;
        }
        for (i, &v) in values.iter().enumerate() {
            self.max[i] = self.max[i].max(v);
            self.min[i] = self.min[i].min(v);
        }
    }
}
