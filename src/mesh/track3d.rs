//! The solid section of the 3D slab track's concrete panel (thesis section 3.2.2, Figures
//! 3.10–3.11): the half panel (symmetry at the track centre line y = 0) from y = 0 to the
//! half width, z = 0 (bottom, on the bed) to the panel height, with the elevated rail seats on
//! top, meshed with ten-node tetrahedra module by module, one module per bay.
//!
//! A module's coordinate lines are symmetric in x about its middle, so modules join node to
//! node whatever their number (the thesis's TIE between modules). In x a bay runs from one
//! seat centre to the next: half a seat (`rail_seat` elements), the panel body between the
//! seats (`2 longitudinal` elements, so that the mid-span is a line), half a seat. The
//! section's ends are therefore either at seat centres or at mid-spans, both lines. Across
//! (y) the seat has `2 rail_seat` elements about the rail's line, the panel body either side
//! `lateral` elements shared in proportion to the widths (at least one each); through the
//! height (z) the body has `vertical` elements and the elevated seat one.
//!
//! The four densities are the thesis's four edge parameters (Fig. 3.10): elements along the
//! rail seat, across the panel, along the panel and through its height.

use super::dofmap::kinds;
use super::solid::SolidMesh;
use super::{Dof, DofMap, DofMapBuilder, NodeId};
pub use crate::model::track3d::PanelDensity;

/// The 3D half track's nodes and DOFs: the rail (3D beam, six DOFs per node) over the whole
/// track; the panel as a 3D beam on the symmetry plane y = 0 outside the solid section, node to
/// node at the same x as in 2D ([`super::Track2dMesh`]); and the solid section, if any. On the
/// symmetry plane the panel's lateral displacement and its rotations about x and z vanish
/// (symmetric loading of the two rails); rail and panel are clamped at the track ends.
#[derive(Debug, Clone)]
pub struct Track3dMesh {
    pub dofs: DofMap,
    /// x of the i-th node of each line.
    pub x: Vec<f64>,
    pub rail_nodes: Vec<NodeId>,
    /// The panel's beam node at line index i (none inside the solid section).
    pub panel_nodes: Vec<Option<NodeId>>,
    /// Line index of each rail seat.
    pub seat_index: Vec<usize>,
    pub element_length: f64,
    pub solid: Option<SolidPart>,
}

/// The solid section: its tetrahedra, their DOF-map nodes, where it ends and its seats.
#[derive(Debug, Clone)]
pub struct SolidPart {
    pub shape: PanelShape,
    pub mesh: SolidMesh,
    /// DOF-map node of each mesh node.
    pub ids: Vec<NodeId>,
    /// Line indices of its ends: the panel's beam nodes there carry the solid's end faces by
    /// rigid links (thesis Fig. 3.13, ABAQUS MPC BEAM), at the section's mid-height.
    pub ends: (usize, usize),
    /// (line index, reference node) of each seat inside: the node at the middle of the seat's
    /// top, to which the top's nodes are tied rigidly and the pad connects (thesis Fig. 3.11).
    pub seats: Vec<(usize, NodeId)>,
    /// (node, master) of every rigid link: the end faces' nodes to the panel's beam nodes, the
    /// seat tops' nodes to the seats' reference nodes.
    pub ties: Vec<(NodeId, NodeId)>,
}

/// Coordinates are equal within this [m].
pub const SAME: f64 = 1e-9;

impl Track3dMesh {
    /// Beam lines over the whole track (no solid section).
    pub fn beams(bays: usize, seat_spacing: f64, elements_per_bay: usize) -> Self {
        Self::new(bays, seat_spacing, elements_per_bay, None)
    }

    /// The track with `solid` = (panel shape, densities, bays) of solid section centred on the
    /// middle seat (bays even: its ends at seats; odd: at mid-spans, which needs an even number
    /// of elements per bay; the caller checks).
    pub fn new(
        bays: usize,
        seat_spacing: f64,
        elements_per_bay: usize,
        solid: Option<(PanelShape, PanelDensity, usize)>,
    ) -> Self {
        let n_el = bays * elements_per_bay;
        let le = seat_spacing / elements_per_bay as f64;
        let x: Vec<f64> = (0..=n_el).map(|i| i as f64 * le).collect();
        let solid = solid.filter(|s| s.2 > 0);
        let ends = solid.map(|(_, _, n)| {
            let (mid, half) = ((bays / 2) * elements_per_bay, n * elements_per_bay / 2);
            (mid - half, mid + half)
        });
        let inside = |i: usize| ends.is_some_and(|(a, b)| i > a && i < b);
        let mut b = DofMapBuilder::default();
        let mut rail_nodes = Vec::with_capacity(n_el + 1);
        let mut panel_nodes = Vec::with_capacity(n_el + 1);
        for i in 0..=n_el {
            rail_nodes.push(b.add_node(kinds::BEAM_3D));
            panel_nodes.push((!inside(i)).then(|| b.add_node(kinds::BEAM_3D)));
        }
        for (i, node) in panel_nodes.iter().enumerate() {
            let Some(node) = *node else { continue };
            let fixed: &[Dof] = if i == 0 || i == n_el { kinds::BEAM_3D } else { &[Dof::Uy, Dof::Rx, Dof::Rz] };
            for &dof in fixed {
                b.fix(node, dof).expect("beam nodes carry six DOFs");
            }
        }
        for end in [0, n_el] {
            for &dof in kinds::BEAM_3D {
                b.fix(rail_nodes[end], dof).expect("beam nodes carry six DOFs");
            }
        }
        let seat_index: Vec<usize> = (0..=bays).map(|s| s * elements_per_bay).collect();
        let solid = solid.zip(ends).map(|((shape, density, n), (i0, i1))| {
            let mesh = shape.mesh(&density, x[i0], n, n % 2 == 0);
            let ids: Vec<NodeId> = mesh.nodes.iter().map(|_| b.add_node(kinds::SOLID)).collect();
            let (top, z_mid) = (shape.height + shape.seat_height, 0.5 * shape.height);
            let seats: Vec<(usize, NodeId)> =
                seat_index.iter().filter(|&&i| i > i0 && i < i1).map(|&i| (i, b.add_node(kinds::BEAM_3D))).collect();
            let mut ties = Vec::new();
            for (k, p) in mesh.nodes.iter().enumerate() {
                let end = [i0, i1].into_iter().find(|&i| (p[0] - x[i]).abs() < SAME);
                if let Some(i) = end {
                    let master = panel_nodes[i].expect("beam nodes at the section's ends");
                    b.tie_rigid_to_held(ids[k], master, [p[0] - x[i], p[1], p[2] - z_mid]).expect("a solid node");
                    ties.push((ids[k], master));
                    continue;
                }
                let seat = seats.iter().find(|(i, _)| {
                    (p[2] - top).abs() < SAME
                        && (p[0] - x[*i]).abs() <= 0.5 * shape.seat_length + SAME
                        && (p[1] - shape.rail_y).abs() <= 0.5 * shape.seat_width + SAME
                });
                if let Some(&(i, r)) = seat {
                    b.tie_rigid(ids[k], r, [p[0] - x[i], p[1] - shape.rail_y, 0.0]).expect("a solid node");
                    ties.push((ids[k], r));
                } else if p[1].abs() < SAME {
                    b.fix(ids[k], Dof::Uy).expect("a solid node");
                }
            }
            SolidPart { shape, mesh, ids, ends: (i0, i1), seats, ties }
        });
        let dofs = b.build().expect("ties only to free DOFs or to DOFs held by symmetry");
        Track3dMesh { dofs, x, rail_nodes, panel_nodes, seat_index, element_length: le, solid }
    }

    /// The element containing x and the local coordinate, as [`super::Track2dMesh::locate`].
    pub fn locate(&self, x: f64) -> super::track2d::LinePoint {
        super::track2d::locate_on_line(&self.x, self.element_length, x)
    }
}

/// The panel's cross-section and seats [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelShape {
    pub seat_spacing: f64,
    /// Half width of the panel, from the track centre line.
    pub half_width: f64,
    pub height: f64,
    /// Lateral position of the rail (and of the seats' centres) from the centre line.
    pub rail_y: f64,
    /// Length (along x) and width (along y) of an elevated rail seat.
    pub seat_length: f64,
    pub seat_width: f64,
    pub seat_height: f64,
}

/// `n` equal intervals from a to b, without b.
fn split(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / n as f64)
}

impl PanelShape {
    /// The shape of a 3D track's panel solid section.
    pub fn of(params: &crate::model::track3d::Track3d) -> Self {
        let (t, p) = (&params.track, &params.panel);
        PanelShape {
            seat_spacing: t.geometry.seat_spacing,
            half_width: t.slab.width,
            height: t.slab.height,
            rail_y: p.rail_y,
            seat_length: p.seat_length,
            seat_width: p.seat_width,
            seat_height: p.seat_height,
        }
    }

    /// x-lines of one bay relative to its first seat centre, from 0 to the seat spacing.
    pub fn bay_x_lines(&self, d: &PanelDensity) -> Vec<f64> {
        let (s, h) = (self.seat_spacing, 0.5 * self.seat_length);
        let mut x: Vec<f64> = split(0.0, h, d.rail_seat)
            .chain(split(h, s - h, 2 * d.longitudinal))
            .chain(split(s - h, s, d.rail_seat))
            .collect();
        x.push(s);
        x
    }

    /// y-lines from the centre line to the half width; the seat's lines are
    /// `[first, first + 2 rail_seat]`.
    pub fn y_lines(&self, d: &PanelDensity) -> (Vec<f64>, usize) {
        let (inner, outer) = (self.rail_y - 0.5 * self.seat_width, self.rail_y + 0.5 * self.seat_width);
        let body = inner + (self.half_width - outer);
        let n_inner = ((d.lateral as f64 * inner / body).round() as usize).clamp(1, d.lateral.max(2) - 1);
        let n_outer = d.lateral.saturating_sub(n_inner).max(1);
        let mut y: Vec<f64> = split(0.0, inner, n_inner)
            .chain(split(inner, outer, 2 * d.rail_seat))
            .chain(split(outer, self.half_width, n_outer))
            .collect();
        y.push(self.half_width);
        (y, n_inner)
    }

    /// z-lines: the body, then the elevated seat.
    pub fn z_lines(&self, d: &PanelDensity) -> Vec<f64> {
        let mut z: Vec<f64> = split(0.0, self.height, d.vertical).collect();
        z.extend([self.height, self.height + self.seat_height]);
        z
    }

    /// The solid section of `bays` modules starting at `x0`, which is a seat centre when
    /// `starts_at_seat`, else a mid-span (the section is then shifted by half a bay).
    pub fn mesh(&self, d: &PanelDensity, x0: f64, bays: usize, starts_at_seat: bool) -> SolidMesh {
        let bay = self.bay_x_lines(d);
        let per_bay = bay.len() - 1;
        // One period of lines from a seat centre; a section that starts at a mid-span starts
        // half a period later (the mid-span is line d.rail_seat + d.longitudinal).
        let shift = if starts_at_seat { 0 } else { d.rail_seat + d.longitudinal };
        let s = self.seat_spacing;
        let line = |i: usize| -> f64 {
            let k = i + shift;
            (k / per_bay) as f64 * s + bay[k % per_bay]
        };
        let offset = line(0);
        let xs: Vec<f64> = (0..=bays * per_bay).map(|i| x0 + line(i) - offset).collect();
        let (ys, seat_y0) = self.y_lines(d);
        let zs = self.z_lines(d);
        let top = zs.len() - 2;
        let seat_y = seat_y0..seat_y0 + 2 * d.rail_seat;
        // Cells of the elevated seat in x: within half a seat of a seat centre.
        let in_seat_x = |i: usize| -> bool {
            let k = (i + shift) % per_bay;
            k < d.rail_seat || k >= per_bay - d.rail_seat
        };
        SolidMesh::grid(&xs, &ys, &zs, |i, j, k| k < top || (seat_y.contains(&j) && in_seat_x(i)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::tet10;
    use std::collections::HashMap;

    fn shape() -> PanelShape {
        PanelShape {
            seat_spacing: 0.65,
            half_width: 1.2,
            height: 0.2,
            rail_y: 0.7175,
            seat_length: 0.3,
            seat_width: 0.3,
            seat_height: 0.04,
        }
    }

    /// The mesh fills exactly the panel and the seats (volume to round-off), every element is
    /// positively oriented, and it is conforming: every corner face is shared by two elements
    /// or lies on the outer surface (x, y or z at a bound, or the seat's sides and top).
    #[test]
    fn solid_section_volume_orientation_and_conformity() {
        let d = PanelDensity { rail_seat: 2, lateral: 5, longitudinal: 2, vertical: 2 };
        let p = shape();
        for (bays, at_seat) in [(4, true), (3, false), (1, true)] {
            let m = p.mesh(&d, 10.0, bays, at_seat);
            let volume: f64 = (0..m.elements.len()).map(|e| tet10::volume(&m.element_nodes(e))).sum();
            // One seat per bay: whole seats, or half seats at both ends of a section that ends at
            // seat centres.
            let expected =
                bays as f64 * (p.seat_spacing * p.half_width * p.height + p.seat_length * p.seat_width * p.seat_height);
            assert!((volume - expected).abs() < 1e-12 * expected, "{bays} bays: {volume} vs {expected}");
            let mut faces: HashMap<[usize; 3], usize> = HashMap::new();
            for e in &m.elements {
                for f in [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]] {
                    let mut key = f.map(|i| e[i]);
                    key.sort_unstable();
                    *faces.entry(key).or_default() += 1;
                }
            }
            let x1 = 10.0 + bays as f64 * p.seat_spacing;
            let first_seat = if at_seat { 10.0 } else { 10.0 + 0.5 * p.seat_spacing };
            for (key, count) in faces {
                assert!(count <= 2, "a face of three elements");
                if count == 1 {
                    let pts = key.map(|n| m.nodes[n]);
                    let on = |d: usize, v: f64| pts.iter().all(|q| (q[d] - v).abs() < 1e-12);
                    let outer = on(0, 10.0) || on(0, x1) || on(1, 0.0) || on(1, p.half_width) || on(2, 0.0);
                    // The top of the body, and the tops and sides of the seats.
                    let same = |d: usize| pts.iter().all(|q| (q[d] - pts[0][d]).abs() < 1e-12);
                    let seat_edge_x = |x: f64| {
                        let r = (x - first_seat).rem_euclid(p.seat_spacing);
                        (r - 0.5 * p.seat_length).abs() < 1e-9
                            || (r - (p.seat_spacing - 0.5 * p.seat_length)).abs() < 1e-9
                    };
                    let seat_edge_y = |y: f64| (y - p.rail_y).abs() - 0.5 * p.seat_width;
                    let top = on(2, p.height)
                        || on(2, p.height + p.seat_height)
                        || (same(0) && seat_edge_x(pts[0][0]))
                        || (same(1) && seat_edge_y(pts[0][1]).abs() < 1e-12);
                    assert!(outer || top, "an inner face of one element: {pts:?}");
                }
            }
        }
    }

    /// Nodes per bay of the presets (a long section's nodes over its bays, the shared face of
    /// two modules counted once): 518, 1362, 2262 against the thesis's 532, 1374, 2284.
    #[test]
    fn presets_have_about_the_thesis_node_counts() {
        for (d, expected, thesis) in
            [(PanelDensity::LOW, 518, 532), (PanelDensity::MEDIUM, 1362, 1374), (PanelDensity::HIGH, 2262, 2284)]
        {
            let (a, b) = (shape().mesh(&d, 0.0, 6, true), shape().mesh(&d, 0.0, 5, true));
            let per_bay = a.nodes.len() - b.nodes.len();
            assert_eq!(per_bay, expected, "{d:?}");
            assert!((per_bay as f64 / thesis as f64 - 1.0).abs() < 0.03, "{d:?}");
        }
    }

    /// Each bay's lines are symmetric about its middle (modules join node to node).
    #[test]
    fn bay_lines_are_symmetric() {
        let d = PanelDensity { rail_seat: 3, lateral: 7, longitudinal: 3, vertical: 3 };
        let x = shape().bay_x_lines(&d);
        let n = x.len();
        for i in 0..n {
            assert!((x[i] + x[n - 1 - i] - 0.65).abs() < 1e-15, "{x:?}");
        }
    }
}
