//! Element blocks of the 3D half track's beam lines (thesis section 3.2.2): 3D Timoshenko
//! rail and panel beams, pads with their vertical spring and dashpot and their horizontal and
//! torsional springs, and the Winkler bed under the panel's beam part.
//!
//! With z upwards, the vertical deflection (positive downwards) and the bending angle of the
//! 2D model are (w, psi) = (-u_z, theta_y) on a beam along x: the 2D element in (w, psi) is the
//! 3D element's x–z plane in (u_z, -theta_y) (both signs flipped, the same matrix), so the 2D
//! bed on (w, psi) enters as T K T with T = diag(-1, 1) on (u_z, theta_y).

use super::Block;
use super::track2d::Bed;
use crate::fem::beam3d::Section3d;
use crate::fem::{quadrature::GAUSS4, spring, timoshenko2d};
use crate::mesh::track3d::Track3dMesh;
use crate::mesh::{Dof, NodeId};
use crate::model::track2d::FoundationFormulation;
use crate::model::track3d::Track3d;

/// The rail's 3D section: its vertical plane from the 2D rail, the rest from [`crate::model::track3d::Rail3d`].
pub fn rail_section(t: &Track3d) -> Section3d {
    let (v, r) = (&t.track.rail, &t.rail);
    Section3d {
        axial_stiffness: r.axial_stiffness,
        torsional_stiffness: r.torsional_stiffness,
        bending_stiffness_y: v.bending_stiffness,
        bending_stiffness_z: r.lateral_bending_stiffness,
        shear_stiffness_y: r.lateral_shear_stiffness,
        shear_stiffness_z: v.shear_stiffness,
        mass_per_length: v.mass_per_length,
        rotary_inertia_y: v.rotary_inertia,
        rotary_inertia_z: r.lateral_rotary_inertia,
        polar_inertia: r.polar_inertia,
    }
}

/// The panel's beam section: its vertical plane the 2D slab's; axially E b h of the half
/// panel (its lateral bending and torsion are held by the symmetry plane).
pub fn panel_section(t: &Track3d) -> Section3d {
    let (s, p) = (t.track.slab.section(), &t.panel);
    let (b, h) = (t.track.slab.width, t.track.slab.height);
    let shear_modulus = p.young / (2.0 * (1.0 + p.poisson));
    Section3d {
        axial_stiffness: p.young * b * h,
        torsional_stiffness: shear_modulus * b * h.powi(3) / 3.0,
        bending_stiffness_y: s.bending_stiffness,
        bending_stiffness_z: p.young * h * b.powi(3) / 12.0,
        shear_stiffness_y: s.shear_stiffness,
        shear_stiffness_z: s.shear_stiffness,
        mass_per_length: s.mass_per_length,
        rotary_inertia_y: s.rotary_inertia,
        rotary_inertia_z: s.mass_per_length * b * b / 12.0,
        polar_inertia: s.mass_per_length * (b * b + h * h) / 12.0,
    }
}

fn beam_line(nodes: &[NodeId], mesh: &Track3dMesh, section: &Section3d, y: f64) -> Vec<Block> {
    nodes
        .windows(2)
        .enumerate()
        .map(|(e, pair)| {
            let (xa, xb) = (mesh.x[e], mesh.x[e + 1]);
            super::elements3d::beam3d_block(section, (pair[0], [xa, y, 0.0]), (pair[1], [xb, y, 0.0]), [0.0, 0.0, 1.0])
        })
        .collect()
}

/// All blocks of the beam lines.
pub fn blocks(t: &Track3d, mesh: &Track3dMesh) -> Vec<Block> {
    let track = &t.track;
    let mut out = beam_line(&mesh.rail_nodes, mesh, &rail_section(t), t.panel.rail_y);
    let panel = panel_section(t);
    out.extend(beam_line(&mesh.panel_nodes, mesh, &panel, 0.0));
    for &i in &mesh.seat_index {
        let (r, p) = (mesh.rail_nodes[i], mesh.panel_nodes[i]);
        let pad = &track.pads;
        out.push(
            Block::new(vec![(r, Dof::Uz), (p, Dof::Uz)])
                .with_stiffness(&spring(pad.stiffness))
                .with_damping(&spring(pad.damping)),
        );
        out.push(Block::new(vec![(r, Dof::Ux), (p, Dof::Ux)]).with_stiffness(&spring(t.pads.longitudinal)));
        // The seat moves with the panel's node, which the symmetry plane holds laterally and
        // in torsion: the rail's lateral and torsional pad springs act against a fixed seat.
        out.push(Block::new(vec![(r, Dof::Uy)]).with_stiffness(&[[t.pads.lateral]]));
        out.push(Block::new(vec![(r, Dof::Rx)]).with_stiffness(&[[t.pads.torsional]]));
    }
    let bed = Bed::new(track);
    let le = mesh.element_length;
    match track.foundation.formulation {
        FoundationFormulation::Consistent => {
            let section = track.slab.section();
            let beta = timoshenko2d::shear_parameter(section.bending_stiffness, section.shear_stiffness, le);
            let flip = |m: [[f64; 4]; 4]| -> [[f64; 4]; 4] {
                let sign = [-1.0, 1.0, -1.0, 1.0];
                std::array::from_fn(|i| std::array::from_fn(|j| sign[i] * m[i][j] * sign[j]))
            };
            for (e, pair) in mesh.panel_nodes.windows(2).enumerate() {
                let k_at = GAUSS4.0.map(|g| bed.stiffness_per_length * bed.factor.at(mesh.x[e] + g * le));
                let dofs = vec![(pair[0], Dof::Uz), (pair[0], Dof::Ry), (pair[1], Dof::Uz), (pair[1], Dof::Ry)];
                out.push(
                    Block::new(dofs)
                        .with_stiffness(&flip(timoshenko2d::weighted_nn(beta, le, k_at, 0.0)))
                        .with_damping(&flip(timoshenko2d::weighted_nn(beta, le, [bed.damping_per_length; 4], 0.0))),
                );
            }
        }
        FoundationFormulation::Lumped => {
            out.extend(super::track2d::lumped_bed_blocks(&bed, &mesh.x, le, &mesh.panel_nodes))
        }
    }
    out
}
