//! Local → global: element blocks are scattered through the DOF map into sparse K, C and M
//! that share one sparsity pattern, built once; values are refilled for new parameters. The
//! symbolic step reads only the elements' DOFs; the numeric step forms each element's dense
//! matrices when it scatters them, a chunk at a time ([`Elements`]), so that the matrices of a
//! solid mesh never all exist at once.

pub mod elements3d;
pub mod error;
pub mod operator;
pub mod track2d;
pub mod track3d;

use crate::mesh::{Dof, DofMap, NodeId};
pub use error::{Error, Result};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
pub use operator::{PointOperator, apply, unit_loads};
use std::borrow::Cow;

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

/// Element contributions by index: the DOFs of each (all the pattern needs) and its dense
/// matrices, borrowed where they are stored or formed on demand.
pub trait Elements: Sync {
    fn count(&self) -> usize;
    fn dofs(&self, e: usize) -> Cow<'_, [(NodeId, Dof)]>;
    fn block(&self, e: usize) -> Cow<'_, Block>;
}

impl Elements for Vec<Block> {
    fn count(&self) -> usize {
        self.len()
    }
    fn dofs(&self, e: usize) -> Cow<'_, [(NodeId, Dof)]> {
        Cow::Borrowed(&self[e].dofs)
    }
    fn block(&self, e: usize) -> Cow<'_, Block> {
        Cow::Borrowed(&self[e])
    }
}

/// Elements whose matrices are formed at once, on the rayon pool, per chunk of this many.
const CHUNK: usize = 1024;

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

/// The sparsity pattern of element sets, computed once from their DOFs and reused to refill
/// values.
#[derive(Debug, Clone)]
pub struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    /// The stored index of every scattered entry, in the order [`scatter_dofs`] and [`scatter_block`] emits them.
    positions: Vec<usize>,
    /// For each stored entry below the diagonal, (its index, the index of its mirror above).
    mirror: Vec<(usize, usize)>,
    /// A hash of every element's DOFs in order ([`Fingerprint`]): a pattern reused for other
    /// element values checks that they are the same elements.
    fingerprint: u64,
}

/// A running hash of the elements' DOFs, set by set and element by element, in order.
#[derive(Default)]
struct Fingerprint(std::collections::hash_map::DefaultHasher);

impl Fingerprint {
    fn element(&mut self, dofs: &[(NodeId, Dof)]) {
        use std::hash::Hash;
        dofs.hash(&mut self.0);
    }
    fn set(&mut self, count: usize) {
        use std::hash::Hash;
        (usize::MAX, count).hash(&mut self.0);
    }
    fn value(&self) -> u64 {
        use std::hash::Hasher;
        self.0.finish()
    }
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

/// The global (row, col, coefficient) of each local entry (i, j) of an element with `dofs`,
/// in the order [`scatter_block`] emits them.
fn scatter_dofs(dofs: &DofMap, b: &[(NodeId, Dof)], mut emit: impl FnMut(usize, usize)) {
    let terms: Vec<&[(usize, f64)]> = b.iter().map(|&(node, dof)| dofs.terms(node, dof)).collect();
    for i in 0..b.len() {
        for j in 0..b.len() {
            for &(ei, _) in terms[i] {
                for &(ej, _) in terms[j] {
                    emit(ei, ej);
                }
            }
        }
    }
}

/// The entries of one block, calling `emit(row, col, k, c, m)` per entry.
fn scatter_block(dofs: &DofMap, b: &Block, mut emit: impl FnMut(usize, usize, f64, f64, f64)) {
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

impl Pattern {
    /// The rows of each column (sorted, each once, columns side by side on the rayon pool),
    /// then the stored index of each scattered entry by a search in its column.
    pub fn new(dofs: &DofMap, sets: &[&dyn Elements]) -> Result<Self> {
        use rayon::prelude::*;
        let n = dofs.n_equations();
        let mut columns: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut fingerprint = Fingerprint::default();
        for set in sets {
            fingerprint.set(set.count());
            for e in 0..set.count() {
                let element = set.dofs(e);
                fingerprint.element(&element);
                scatter_dofs(dofs, &element, |i, j| columns[j].push(i));
            }
        }
        columns.par_iter_mut().for_each(|rows| {
            rows.sort_unstable();
            rows.dedup();
        });
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        for rows in &columns {
            col_ptr.push(col_ptr[col_ptr.len() - 1] + rows.len());
        }
        let row_idx: Vec<usize> = columns.concat();
        drop(columns);
        let mut positions: Vec<usize> = Vec::new();
        for set in sets {
            positions.par_extend((0..set.count()).into_par_iter().flat_map_iter(|e| {
                let mut positions = Vec::new();
                scatter_dofs(dofs, &set.dofs(e), |i, j| {
                    let column = &row_idx[col_ptr[j]..col_ptr[j + 1]];
                    positions
                        .push(col_ptr[j] + column.binary_search(&i).expect("every scattered row is in its column"));
                });
                positions
            }));
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let mirror = mirror_entries(&symbolic).ok_or(Error::Unsymmetric { n })?;
        Ok(Pattern { symbolic, positions, mirror, fingerprint: fingerprint.value() })
    }

    /// Assembles K, C, M for elements with the same structure as those the pattern was built
    /// from: each scattered value added at its stored index, in the order scattered. The
    /// elements' matrices are formed [`CHUNK`] at a time on the rayon pool.
    pub fn assemble(&self, dofs: &DofMap, sets: &[&dyn Elements]) -> Result<System> {
        use rayon::prelude::*;
        let nnz = self.symbolic.row_idx().len();
        let (mut k, mut c, mut m) = (vec![0.0; nnz], vec![0.0; nnz], vec![0.0; nnz]);
        let mut entries = 0;
        let mut fingerprint = Fingerprint::default();
        for set in sets {
            fingerprint.set(set.count());
            for start in (0..set.count()).step_by(CHUNK) {
                let chunk: Vec<Cow<'_, Block>> =
                    (start..(start + CHUNK).min(set.count())).into_par_iter().map(|e| set.block(e)).collect();
                for b in &chunk {
                    fingerprint.element(&b.dofs);
                    scatter_block(dofs, b, |_, _, kv, cv, mv| {
                        if let Some(&p) = self.positions.get(entries) {
                            k[p] += kv;
                            c[p] += cv;
                            m[p] += mv;
                        }
                        entries += 1;
                    });
                }
            }
        }
        if fingerprint.value() != self.fingerprint {
            return Err(Error::OtherElements);
        }
        if entries != self.positions.len() {
            return Err(Error::EntryCount { entries, pattern: self.positions.len() });
        }
        // Exactly symmetric values: the two triangles sum the same contributions in different
        // orders (and ties scale them), so they differ at round-off; each pair gets their mean.
        let build = |mut values: Vec<f64>| {
            for &(k, t) in &self.mirror {
                let mean = 0.5 * (values[k] + values[t]);
                values[k] = mean;
                values[t] = mean;
            }
            SparseColMat::new(self.symbolic.clone(), values)
        };
        Ok(System { stiffness: build(k), damping: build(c), mass: build(m) })
    }
}

/// Pattern and values in one call.
pub fn assemble(dofs: &DofMap, sets: &[&dyn Elements]) -> Result<System> {
    Pattern::new(dofs, sets)?.assemble(dofs, sets)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{DofMapBuilder, dofmap::kinds};

    /// A pattern refuses elements other than those it was built from (same entry count, other
    /// DOFs), rather than adding their values at the wrong places.
    #[test]
    fn pattern_refuses_other_elements() {
        let mut builder = DofMapBuilder::default();
        let nodes: Vec<NodeId> = (0..3).map(|_| builder.add_node(&[Dof::Uz])).collect();
        let map = builder.build().unwrap();
        let spring = |a: NodeId, b: NodeId| {
            Block::new(vec![(a, Dof::Uz), (b, Dof::Uz)]).with_stiffness(&crate::fem::spring(1.0))
        };
        let first = vec![spring(nodes[0], nodes[1]), spring(nodes[1], nodes[2])];
        let other = vec![spring(nodes[0], nodes[2]), spring(nodes[1], nodes[2])];
        let pattern = Pattern::new(&map, &[&first]).unwrap();
        assert!(pattern.assemble(&map, &[&first]).is_ok());
        assert!(matches!(pattern.assemble(&map, &[&other]), Err(Error::OtherElements)));
    }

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
        let sys = assemble(&map, &[&blocks]).unwrap();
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
