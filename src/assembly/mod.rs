//! Local → global: element blocks are scattered through the DOF map into sparse K, C and M
//! that share one sparsity pattern, built once; values are refilled for new parameters.

pub mod elements3d;
pub mod error;
pub mod operator;
pub mod track2d;
pub mod track3d;

use crate::mesh::{Dof, DofMap, NodeId};
pub use error::{Error, Matrix, Result};
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};
pub use operator::{PointOperator, apply, unit_loads};

/// One element's contribution: its node DOFs and dense local matrices (row-major n x n).
/// A matrix left empty contributes nothing.
#[derive(Debug, Clone, Default)]
pub struct Block {
    pub dofs: Vec<(NodeId, Dof)>,
    pub stiffness: Vec<f64>,
    pub damping: Vec<f64>,
    pub mass: Vec<f64>,
}

impl Block {
    pub fn new(dofs: Vec<(NodeId, Dof)>) -> Self {
        Block { dofs, ..Default::default() }
    }
    pub fn with_stiffness<const N: usize>(mut self, k: &[[f64; N]; N]) -> Self {
        self.stiffness = k.iter().flatten().copied().collect();
        self
    }
    pub fn with_damping<const N: usize>(mut self, c: &[[f64; N]; N]) -> Self {
        self.damping = c.iter().flatten().copied().collect();
        self
    }
    pub fn with_mass<const N: usize>(mut self, m: &[[f64; N]; N]) -> Self {
        self.mass = m.iter().flatten().copied().collect();
        self
    }
}

/// The assembled K, C and M on one shared pattern (so their value arrays align).
#[derive(Debug, Clone)]
pub struct System {
    pub stiffness: SparseColMat<usize, f64>,
    pub damping: SparseColMat<usize, f64>,
    pub mass: SparseColMat<usize, f64>,
}

impl System {
    pub fn n(&self) -> usize {
        self.stiffness.nrows()
    }
}

/// The sparsity pattern of a block list, computed once and reused to refill values.
#[derive(Debug, Clone)]
pub struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    argsort: faer::sparse::Argsort<usize>,
    n_entries: usize,
    /// For each stored entry below the diagonal, (its index, the index of its mirror above).
    mirror: Vec<(usize, usize)>,
}

/// The stored entries (i, j), i > j, of a structurally symmetric pattern with their mirrors
/// (j, i); `None` when some mirror is missing.
fn mirror_entries(symbolic: &SymbolicSparseColMat<usize>) -> Option<Vec<(usize, usize)>> {
    let (cols, rows) = (symbolic.col_ptr(), symbolic.row_idx());
    let mut out = Vec::new();
    for j in 0..symbolic.ncols() {
        for k in cols[j]..cols[j + 1] {
            let i = rows[k];
            if i > j {
                let t = rows[cols[i]..cols[i + 1]].binary_search(&j).ok()? + cols[i];
                out.push((k, t));
            }
        }
    }
    Some(out)
}

/// Scatters every block through the DOF map, calling `emit(row, col, k, c, m)` per entry.
fn scatter(dofs: &DofMap, blocks: &[Block], mut emit: impl FnMut(usize, usize, f64, f64, f64)) {
    for b in blocks {
        let n = b.dofs.len();
        let terms: Vec<&[(usize, f64)]> = b.dofs.iter().map(|&(node, dof)| dofs.terms(node, dof)).collect();
        let at = |v: &Vec<f64>, i: usize, j: usize| if v.is_empty() { 0.0 } else { v[i * n + j] };
        for i in 0..n {
            for j in 0..n {
                let (k, c, m) = (at(&b.stiffness, i, j), at(&b.damping, i, j), at(&b.mass, i, j));
                for &(ei, ci) in terms[i] {
                    for &(ej, cj) in terms[j] {
                        let s = ci * cj;
                        emit(ei, ej, k * s, c * s, m * s);
                    }
                }
            }
        }
    }
}

impl Pattern {
    pub fn new(dofs: &DofMap, blocks: &[Block]) -> Result<Self> {
        let n = dofs.n_equations();
        let mut pairs = Vec::new();
        scatter(dofs, blocks, |i, j, _, _, _| pairs.push(Pair::new(i, j)));
        let n_entries = pairs.len();
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|source| Error::Pattern { n, entries: n_entries, source })?;
        let mirror = mirror_entries(&symbolic).ok_or(Error::Unsymmetric { n })?;
        Ok(Pattern { symbolic, argsort, n_entries, mirror })
    }

    /// Assembles K, C, M for blocks with the same structure as those the pattern was built from.
    pub fn assemble(&self, dofs: &DofMap, blocks: &[Block]) -> Result<System> {
        let mut k = Vec::with_capacity(self.n_entries);
        let mut c = Vec::with_capacity(self.n_entries);
        let mut m = Vec::with_capacity(self.n_entries);
        scatter(dofs, blocks, |_, _, kv, cv, mv| {
            k.push(kv);
            c.push(cv);
            m.push(mv);
        });
        if k.len() != self.n_entries {
            return Err(Error::EntryCount { entries: k.len(), pattern: self.n_entries });
        }
        // Exactly symmetric values: the two triangles sum the same contributions in different
        // orders (and ties scale them), so they differ at round-off; each pair gets their mean.
        let build = |matrix: Matrix, v: &[f64]| {
            let mut a = SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, v)
                .map_err(|source| Error::Values { matrix, source })?;
            let values = a.val_mut();
            for &(k, t) in &self.mirror {
                let mean = 0.5 * (values[k] + values[t]);
                values[k] = mean;
                values[t] = mean;
            }
            Ok(a)
        };
        Ok(System {
            stiffness: build(Matrix::Stiffness, &k)?,
            damping: build(Matrix::Damping, &c)?,
            mass: build(Matrix::Mass, &m)?,
        })
    }
}

/// Pattern and values in one call.
pub fn assemble(dofs: &DofMap, blocks: &[Block]) -> Result<System> {
    Pattern::new(dofs, blocks)?.assemble(dofs, blocks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{DofMapBuilder, dofmap::kinds};

    /// Two springs in series with one end fixed and a tie: duplicates are summed, prescribed
    /// DOFs vanish, and a tie u_c = 2 u_b scatters as Tᵀ K T.
    #[test]
    fn springs_in_series_with_fixed_end_and_tie() {
        let mut b = DofMapBuilder::default();
        let n: Vec<_> = (0..4).map(|_| b.add_node(kinds::BEAM_2D)).collect();
        for &node in &n {
            b.fix(node, Dof::Ry).unwrap();
        }
        b.fix(n[0], Dof::Uz).unwrap();
        b.tie(n[3], Dof::Uz, vec![(n[2], Dof::Uz, 2.0)]).unwrap();
        let map = b.build().unwrap();
        let s = |a, c, k| Block::new(vec![(a, Dof::Uz), (c, Dof::Uz)]).with_stiffness(&crate::fem::spring(k));
        let blocks = vec![s(n[0], n[1], 3.0), s(n[1], n[2], 5.0), s(n[2], n[3], 7.0)];
        let sys = assemble(&map, &blocks).unwrap();
        let k = sys.stiffness.to_dense();
        assert_eq!(sys.n(), 2);
        // Third spring with u3 = 2 u2 is 7 (2u2 - u2)^2 / 2 → adds 7 to K22.
        let expected = [[8.0, -5.0], [-5.0, 12.0]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((k[(i, j)] - expected[i][j]).abs() < 1e-14, "K[{i},{j}] = {}", k[(i, j)]);
            }
        }
    }
}
