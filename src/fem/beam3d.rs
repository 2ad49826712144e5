//! Two-node Rayleigh–Timoshenko beam in space, six DOFs per node (the rail and the beam part of
//! the panel in the 3D model, thesis section 3.2.2, ABAQUS B31).
//!
//! Local axes: x along the element, y and z its principal axes (z from a reference vector).
//! Local DOFs (u, v, w, θx, θy, θz) per node, rotations by the right-hand rule. In local axes
//! the element uncouples into axial (EA), torsion (GJ) and two bending planes, each bending
//! plane the exact 2D Timoshenko element of [`super::timoshenko2d`] with its consistent
//! Rayleigh–Timoshenko mass: in the x–y plane (v, θz) with θz = dv/dx, in the x–z plane
//! (w, -θy) since θy = -dw/dx. Axial and torsional masses are the consistent linear ones,
//! rho A l / 6 [[2, 1], [1, 2]] and rho I_p l / 6 [[2, 1], [1, 2]]. Global matrices are
//! Tᵀ K T with T = diag(R, R, R, R), R the rows of the local axes.

use super::timoshenko2d;

pub type Mat12 = [[f64; 12]; 12];
pub type Vec3 = [f64; 3];

/// Cross-section of a 3D beam, about its principal axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section3d {
    /// EA [N]
    pub axial_stiffness: f64,
    /// GJ [N m^2]
    pub torsional_stiffness: f64,
    /// EI_y, bending in the x–z plane [N m^2]
    pub bending_stiffness_y: f64,
    /// EI_z, bending in the x–y plane [N m^2]
    pub bending_stiffness_z: f64,
    /// k'GA for shear along y (x–y plane) [N]
    pub shear_stiffness_y: f64,
    /// k'GA for shear along z (x–z plane) [N]
    pub shear_stiffness_z: f64,
    /// rho A [kg/m]
    pub mass_per_length: f64,
    /// rho I_y, rho I_z [kg m]
    pub rotary_inertia_y: f64,
    pub rotary_inertia_z: f64,
    /// rho I_p (polar) [kg m]
    pub polar_inertia: f64,
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn unit(a: Vec3) -> Vec3 {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Length and local axes (rows x, y, z) of the element from `a` to `b`; local z lies in the
/// plane of the axis and `up`, which must not be parallel to the axis.
pub fn frame(a: Vec3, b: Vec3, up: Vec3) -> (f64, [Vec3; 3]) {
    let d = sub(b, a);
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let x = unit(d);
    let y = unit(cross(up, x));
    (length, [x, y, cross(x, y)])
}

/// Scatters a 4 x 4 bending-plane matrix into the 12 x 12 local matrix at `dofs`, with signs.
fn place(out: &mut Mat12, m: &[[f64; 4]; 4], dofs: [usize; 4], signs: [f64; 4]) {
    for i in 0..4 {
        for j in 0..4 {
            out[dofs[i]][dofs[j]] += signs[i] * signs[j] * m[i][j];
        }
    }
}

/// Places the axial/torsion pair matrix c [[1, -1], [-1, 1]] or c [[2, 1], [1, 2]].
fn place_pair(out: &mut Mat12, dof: usize, diagonal: f64, off: f64) {
    out[dof][dof] += diagonal;
    out[dof + 6][dof + 6] += diagonal;
    out[dof][dof + 6] += off;
    out[dof + 6][dof] += off;
}

const XY: ([usize; 4], [f64; 4]) = ([1, 5, 7, 11], [1.0, 1.0, 1.0, 1.0]);
const XZ: ([usize; 4], [f64; 4]) = ([2, 4, 8, 10], [1.0, -1.0, 1.0, -1.0]);

/// Local stiffness matrix.
pub fn local_stiffness(s: &Section3d, length: f64) -> Mat12 {
    let mut k = [[0.0; 12]; 12];
    let (ea, gj) = (s.axial_stiffness / length, s.torsional_stiffness / length);
    place_pair(&mut k, 0, ea, -ea);
    place_pair(&mut k, 3, gj, -gj);
    let kxy = timoshenko2d::stiffness(s.bending_stiffness_z, s.shear_stiffness_y, length);
    let kxz = timoshenko2d::stiffness(s.bending_stiffness_y, s.shear_stiffness_z, length);
    place(&mut k, &kxy, XY.0, XY.1);
    place(&mut k, &kxz, XZ.0, XZ.1);
    k
}

/// Local consistent mass matrix.
pub fn local_mass(s: &Section3d, length: f64) -> Mat12 {
    let mut m = [[0.0; 12]; 12];
    let (axial, polar) = (s.mass_per_length * length / 6.0, s.polar_inertia * length / 6.0);
    place_pair(&mut m, 0, 2.0 * axial, axial);
    place_pair(&mut m, 3, 2.0 * polar, polar);
    let mxy =
        timoshenko2d::mass(s.bending_stiffness_z, s.shear_stiffness_y, length, s.mass_per_length, s.rotary_inertia_z);
    let mxz =
        timoshenko2d::mass(s.bending_stiffness_y, s.shear_stiffness_z, length, s.mass_per_length, s.rotary_inertia_y);
    place(&mut m, &mxy, XY.0, XY.1);
    place(&mut m, &mxz, XZ.0, XZ.1);
    m
}

/// Tᵀ A T for T = diag(R, R, R, R).
pub fn to_global(local: &Mat12, axes: &[Vec3; 3]) -> Mat12 {
    let t = |i: usize, j: usize| if i / 3 == j / 3 { axes[i % 3][j % 3] } else { 0.0 };
    let mut at = [[0.0; 12]; 12];
    for i in 0..12 {
        for j in 0..12 {
            at[i][j] = (0..12).map(|k| local[i][k] * t(k, j)).sum();
        }
    }
    let mut g = [[0.0; 12]; 12];
    for i in 0..12 {
        for j in 0..12 {
            g[i][j] = (0..12).map(|k| t(k, i) * at[k][j]).sum();
        }
    }
    g
}

/// Global stiffness and mass of the element from `a` to `b` (local z towards `up`).
pub fn matrices(s: &Section3d, a: Vec3, b: Vec3, up: Vec3) -> (Mat12, Mat12) {
    let (length, axes) = frame(a, b, up);
    (to_global(&local_stiffness(s, length), &axes), to_global(&local_mass(s, length), &axes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section() -> Section3d {
        Section3d {
            axial_stiffness: 1.6e9,
            torsional_stiffness: 0.4e6,
            bending_stiffness_y: 6.4e6,
            bending_stiffness_z: 1.1e6,
            shear_stiffness_y: 250e6,
            shear_stiffness_z: 200e6,
            mass_per_length: 60.0,
            rotary_inertia_y: 0.24,
            rotary_inertia_z: 0.04,
            polar_inertia: 0.28,
        }
    }

    const A: Vec3 = [0.3, -0.2, 0.5];
    const B: Vec3 = [0.3 + 1.0 / 3.0, -0.2 + 2.0 / 3.0, 0.5 + 2.0 / 3.0];
    const UP: Vec3 = [0.0, 0.0, 1.0];

    /// Rigid translations and rotations (about any point) produce no nodal forces.
    #[test]
    fn rigid_body_motions_are_force_free() {
        let (k, _) = matrices(&section(), A, B, UP);
        let scale = k.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        for mode in 0..6 {
            let omega: Vec3 = std::array::from_fn(|i| f64::from(u8::from(mode >= 3 && i == mode - 3)));
            let shift: Vec3 = std::array::from_fn(|i| f64::from(u8::from(mode < 3 && i == mode)));
            let mut u = [0.0; 12];
            for (node, p) in [A, B].iter().enumerate() {
                let r = cross(omega, *p);
                for c in 0..3 {
                    u[6 * node + c] = shift[c] + r[c];
                    u[6 * node + 3 + c] = omega[c];
                }
            }
            for row in &k {
                let f: f64 = row.iter().zip(&u).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-10 * scale, "mode {mode}: {f}");
            }
        }
    }

    /// A cantilever along a skew axis, clamped at A, loaded at B: tip displacements equal the
    /// closed forms F l^3 / (3 EI) + F l / (k'GA) in each principal plane, F l / EA axially and
    /// T l / GJ in torsion (one exact element).
    #[test]
    fn skew_cantilever_closed_forms() {
        let s = section();
        let (k, _) = matrices(&s, A, B, UP);
        let (l, axes) = frame(A, B, UP);
        let free = faer::Mat::<f64>::from_fn(6, 6, |i, j| k[6 + i][6 + j]);
        let lu = free.partial_piv_lu();
        let tip = |force: Vec3, moment: Vec3| -> [f64; 6] {
            let f = faer::Mat::<f64>::from_fn(6, 1, |i, _| if i < 3 { force[i] } else { moment[i - 3] });
            let u = faer::linalg::solvers::Solve::solve(&lu, &f);
            // Back to local axes.
            std::array::from_fn(|i| {
                let (block, c) = (i / 3, i % 3);
                (0..3).map(|d| axes[c][d] * u[(3 * block + d, 0)]).sum()
            })
        };
        let along = |axis: usize, value: f64| -> Vec3 { std::array::from_fn(|d| value * axes[axis][d]) };
        let p = 1e4;
        let y = tip(along(1, p), [0.0; 3]);
        let expect_y = p * l.powi(3) / (3.0 * s.bending_stiffness_z) + p * l / s.shear_stiffness_y;
        assert!((y[1] - expect_y).abs() < 1e-10 * expect_y, "{} vs {expect_y}", y[1]);
        assert!((y[5] - p * l * l / (2.0 * s.bending_stiffness_z)).abs() < 1e-9 * y[5].abs());
        let z = tip(along(2, p), [0.0; 3]);
        let expect_z = p * l.powi(3) / (3.0 * s.bending_stiffness_y) + p * l / s.shear_stiffness_z;
        assert!((z[2] - expect_z).abs() < 1e-10 * expect_z, "{} vs {expect_z}", z[2]);
        assert!((z[4] + p * l * l / (2.0 * s.bending_stiffness_y)).abs() < 1e-9 * z[4].abs(), "θy = -dw/dx");
        let x = tip(along(0, p), [0.0; 3]);
        assert!((x[0] - p * l / s.axial_stiffness).abs() < 1e-10 * x[0]);
        let t = tip([0.0; 3], along(0, p));
        assert!((t[3] - p * l / s.torsional_stiffness).abs() < 1e-10 * t[3]);
    }

    /// The mass of a rigid translation is rho A l in every direction, of a rigid rotation about
    /// the element axis rho I_p l.
    #[test]
    fn rigid_masses() {
        let s = section();
        let (_, m) = matrices(&s, A, B, UP);
        let (l, axes) = frame(A, B, UP);
        let quadratic =
            |u: &[f64; 12]| -> f64 { (0..12).map(|i| (0..12).map(|j| u[i] * m[i][j] * u[j]).sum::<f64>()).sum() };
        for c in 0..3 {
            let mut u = [0.0; 12];
            u[c] = 1.0;
            u[6 + c] = 1.0;
            assert!((quadratic(&u) - s.mass_per_length * l).abs() < 1e-12 * s.mass_per_length * l);
        }
        let mut u = [0.0; 12];
        u[3..6].copy_from_slice(&axes[0]);
        u[9..12].copy_from_slice(&axes[0]);
        assert!((quadratic(&u) - s.polar_inertia * l).abs() < 1e-12 * s.polar_inertia * l);
    }
}
