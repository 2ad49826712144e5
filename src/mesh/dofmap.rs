//! Degrees of freedom: which DOFs each node carries, which are prescribed (zero), which are
//! tied to others by linear multi-point constraints, and the equation numbers of the rest.
//!
//! A node DOF maps to a linear combination of equations: a free DOF to itself, a prescribed
//! DOF to nothing, a constrained DOF u_s = Σ c_i u_i to its masters' combination. Assembly
//! scatters through these combinations, which gives Tᵀ K T for the transformation T.

/// A nodal degree of freedom: translations and rotations about the global axes
/// (x along the track, y lateral, z vertical).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    Ux,
    Uy,
    Uz,
    Rx,
    Ry,
    Rz,
}

impl Dof {
    /// The DOF's name as the exported tables write it (`ux` … `rz`).
    pub fn name(self) -> &'static str {
        match self {
            Dof::Ux => "ux",
            Dof::Uy => "uy",
            Dof::Uz => "uz",
            Dof::Rx => "rx",
            Dof::Ry => "ry",
            Dof::Rz => "rz",
        }
    }
}

/// DOF sets of the node kinds used by the models.
pub mod kinds {
    use super::Dof;
    /// 2D beam in the x–z plane: deflection w and rotation psi.
    pub const BEAM_2D: &[Dof] = &[Dof::Uz, Dof::Ry];
    /// 3D solid node: three translations.
    pub const SOLID: &[Dof] = &[Dof::Ux, Dof::Uy, Dof::Uz];
    /// 3D beam node: three translations and three rotations.
    pub const BEAM_3D: &[Dof] = &[Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx, Dof::Ry, Dof::Rz];
}

pub type NodeId = usize;

#[derive(Debug, Clone, PartialEq)]
enum Status {
    Free,
    Fixed,
    /// Masters and whether a master that is itself prescribed (u = 0) is taken as zero
    /// rather than rejected.
    Tied(Vec<(NodeId, Dof, f64)>, bool),
}

/// Collects nodes, prescribed DOFs and constraints, then numbers the equations.
#[derive(Debug, Default)]
pub struct DofMapBuilder {
    node_dofs: Vec<&'static [Dof]>,
    status: Vec<Vec<Status>>,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DofError {
    #[error("node {node} has no DOF {dof:?}")]
    NoSuchDof { node: NodeId, dof: Dof },
    #[error("constraint on node {node} {dof:?} refers to a DOF that is itself constrained or prescribed")]
    ChainedConstraint { node: NodeId, dof: Dof },
}

impl DofMapBuilder {
    pub fn add_node(&mut self, dofs: &'static [Dof]) -> NodeId {
        self.node_dofs.push(dofs);
        self.status.push(vec![Status::Free; dofs.len()]);
        self.node_dofs.len() - 1
    }

    fn slot(&mut self, node: NodeId, dof: Dof) -> Result<&mut Status, DofError> {
        let i = self.node_dofs[node].iter().position(|&d| d == dof).ok_or(DofError::NoSuchDof { node, dof })?;
        Ok(&mut self.status[node][i])
    }

    /// Prescribes u = 0.
    pub fn fix(&mut self, node: NodeId, dof: Dof) -> Result<(), DofError> {
        *self.slot(node, dof)? = Status::Fixed;
        Ok(())
    }

    /// Ties u(node, dof) = Σ c_i u(master_i); masters must stay free.
    pub fn tie(&mut self, node: NodeId, dof: Dof, masters: Vec<(NodeId, Dof, f64)>) -> Result<(), DofError> {
        *self.slot(node, dof)? = Status::Tied(masters, false);
        Ok(())
    }

    /// Ties the translations of `node` to a rigid link from the 6-DOF `master` (ABAQUS
    /// MPC BEAM): u = u_m + θ_m × r, r = x_node - x_master.
    pub fn tie_rigid(&mut self, node: NodeId, master: NodeId, r: [f64; 3]) -> Result<(), DofError> {
        self.rigid(node, master, r, false)
    }

    /// As [`Self::tie_rigid`], to a master some of whose DOFs are prescribed (a node on a
    /// symmetry plane): those contribute nothing.
    pub fn tie_rigid_to_held(&mut self, node: NodeId, master: NodeId, r: [f64; 3]) -> Result<(), DofError> {
        self.rigid(node, master, r, true)
    }

    fn rigid(&mut self, node: NodeId, master: NodeId, r: [f64; 3], held: bool) -> Result<(), DofError> {
        use Dof::*;
        for (dof, masters) in [
            (Ux, vec![(master, Ux, 1.0), (master, Ry, r[2]), (master, Rz, -r[1])]),
            (Uy, vec![(master, Uy, 1.0), (master, Rz, r[0]), (master, Rx, -r[2])]),
            (Uz, vec![(master, Uz, 1.0), (master, Rx, r[1]), (master, Ry, -r[0])]),
        ] {
            *self.slot(node, dof)? = Status::Tied(masters, held);
        }
        Ok(())
    }

    pub fn build(self) -> Result<DofMap, DofError> {
        let mut offsets = Vec::with_capacity(self.node_dofs.len() + 1);
        let mut equation = Vec::new();
        let mut n_eq = 0;
        let mut owners = Vec::new();
        offsets.push(0);
        for (node, st) in self.status.iter().enumerate() {
            for (k, s) in st.iter().enumerate() {
                equation.push(if *s == Status::Free {
                    owners.push((node, self.node_dofs[node][k]));
                    n_eq += 1;
                    Some(n_eq - 1)
                } else {
                    None
                });
            }
            offsets.push(equation.len());
        }
        let mut terms = Vec::with_capacity(equation.len());
        for (node, st) in self.status.iter().enumerate() {
            for (k, s) in st.iter().enumerate() {
                let t = match s {
                    Status::Free => vec![(equation[offsets[node] + k].unwrap_or(usize::MAX), 1.0)],
                    Status::Fixed => Vec::new(),
                    Status::Tied(masters, held) => {
                        let mut v = Vec::with_capacity(masters.len());
                        for &(m, d, c) in masters {
                            let i = self.node_dofs[m]
                                .iter()
                                .position(|&x| x == d)
                                .ok_or(DofError::NoSuchDof { node: m, dof: d })?;
                            match (equation[offsets[m] + i], &self.status[m][i]) {
                                (Some(eq), _) => v.push((eq, c)),
                                (None, Status::Fixed) if *held => {}
                                _ => return Err(DofError::ChainedConstraint { node, dof: self.node_dofs[node][k] }),
                            }
                        }
                        v
                    }
                };
                terms.push(t);
            }
        }
        Ok(DofMap { node_dofs: self.node_dofs, offsets, terms, n_eq, owners })
    }
}

/// The numbered DOFs of a model.
#[derive(Debug, Clone)]
pub struct DofMap {
    node_dofs: Vec<&'static [Dof]>,
    offsets: Vec<usize>,
    terms: Vec<Vec<(usize, f64)>>,
    n_eq: usize,
    /// The node and DOF of each equation (its own free DOF).
    owners: Vec<(NodeId, Dof)>,
}

impl DofMap {
    pub fn n_equations(&self) -> usize {
        self.n_eq
    }
    pub fn n_nodes(&self) -> usize {
        self.node_dofs.len()
    }

    /// The equations (with coefficients) that make up u(node, dof); empty if prescribed.
    ///
    /// # Panics
    /// If the node does not carry `dof` (a bug in the mesh generator, not an input error).
    pub fn terms(&self, node: NodeId, dof: Dof) -> &[(usize, f64)] {
        let i =
            self.node_dofs[node].iter().position(|&d| d == dof).unwrap_or_else(|| panic!("node {node} has no {dof:?}"));
        &self.terms[self.offsets[node] + i]
    }

    /// The node and DOF whose own (free) equation is `equation`.
    pub fn locate(&self, equation: usize) -> Option<(NodeId, Dof)> {
        self.owners.get(equation).copied()
    }

    /// The node and DOF of every equation, in equation order.
    pub fn owners(&self) -> &[(NodeId, Dof)] {
        &self.owners
    }

    /// The DOFs node `node` carries.
    pub fn node_dofs(&self, node: NodeId) -> &'static [Dof] {
        self.node_dofs[node]
    }

    /// u(node, dof) from a solution vector of the equations.
    pub fn value<T>(&self, u: &[T], node: NodeId, dof: Dof) -> T
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::iter::Sum,
    {
        self.terms(node, dof).iter().map(|&(eq, c)| u[eq] * c).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_dofs_get_no_equation_and_ties_map_to_masters() {
        let mut b = DofMapBuilder::default();
        let a = b.add_node(kinds::BEAM_2D);
        let s = b.add_node(kinds::SOLID);
        b.fix(a, Dof::Ry).unwrap();
        b.tie(s, Dof::Uz, vec![(a, Dof::Uz, 1.0), (s, Dof::Ux, 0.5)]).unwrap();
        assert_eq!(b.fix(a, Dof::Rx), Err(DofError::NoSuchDof { node: a, dof: Dof::Rx }));
        let m = b.build().unwrap();
        assert_eq!(m.n_equations(), 3);
        assert_eq!(m.terms(a, Dof::Uz), &[(0, 1.0)]);
        assert!(m.terms(a, Dof::Ry).is_empty());
        assert_eq!(m.terms(s, Dof::Uz), &[(0, 1.0), (1, 0.5)]);
        let u = [2.0, 4.0, 8.0];
        assert_eq!(m.value(&u, s, Dof::Uz), 4.0);
        assert_eq!(m.locate(0), Some((a, Dof::Uz)));
        assert_eq!(m.locate(2), Some((s, Dof::Uy)));
        assert_eq!(m.locate(3), None);
    }

    #[test]
    fn a_tie_to_a_fixed_dof_is_rejected() {
        let mut b = DofMapBuilder::default();
        let a = b.add_node(kinds::BEAM_2D);
        b.fix(a, Dof::Uz).unwrap();
        b.tie(a, Dof::Ry, vec![(a, Dof::Uz, 1.0)]).unwrap();
        assert!(matches!(b.build(), Err(DofError::ChainedConstraint { .. })));
    }

    /// A rigid link to a master with prescribed DOFs: `tie_rigid` refuses it, `tie_rigid_to_held`
    /// drops the prescribed masters (their contribution is zero) and keeps the free ones.
    #[test]
    fn rigid_links_to_held_masters_drop_the_prescribed_dofs() {
        let build = |held: bool| {
            let mut b = DofMapBuilder::default();
            let m = b.add_node(kinds::BEAM_3D);
            let s = b.add_node(kinds::SOLID);
            for d in [Dof::Uy, Dof::Rx, Dof::Rz] {
                b.fix(m, d).unwrap();
            }
            let r = [0.5, 0.2, 0.1];
            if held {
                b.tie_rigid_to_held(s, m, r).unwrap()
            } else {
                b.tie_rigid(s, m, r).unwrap()
            }
            b.build().map(|map| (map, m, s))
        };
        assert!(matches!(build(false), Err(DofError::ChainedConstraint { .. })));
        let (map, m, s) = build(true).unwrap();
        assert!(map.terms(s, Dof::Uy).is_empty(), "u_y = u_y,m + theta_z r_x - theta_x r_z, all held");
        let eq = |d| map.terms(m, d)[0].0;
        assert_eq!(map.terms(s, Dof::Ux), [(eq(Dof::Ux), 1.0), (eq(Dof::Ry), 0.1)]);
        assert_eq!(map.terms(s, Dof::Uz), [(eq(Dof::Uz), 1.0), (eq(Dof::Ry), -0.5)]);
    }
}
