//! Point operators: a displacement at a point as a sparse row over the equations,
//! w(x) = Σ c_i u_i (the element's shape functions at x, thesis eq. 2.9, through the DOF map's
//! constraints). Their transposes are the consistent nodal loads of a unit point force, so a
//! load and a response at the same point are reciprocal by construction.

/// A sparse row vector over equations: w(x) = Σ c_i u_i.
pub type PointOperator = Vec<(usize, f64)>;

/// Σ c_i u_i for a real or complex solution column.
pub fn apply<T>(op: &PointOperator, u: impl Fn(usize) -> T) -> T
where
    T: std::ops::Mul<f64, Output = T> + std::iter::Sum,
{
    op.iter().map(|&(eq, c)| u(eq) * c).sum()
}

/// The operators as columns of an n-row matrix: unit forces at the points they describe.
pub fn unit_loads<'a>(n: usize, ops: impl IntoIterator<Item = &'a PointOperator>) -> faer::Mat<f64> {
    let ops: Vec<&PointOperator> = ops.into_iter().collect();
    let mut loads = faer::Mat::<f64>::zeros(n, ops.len());
    for (j, op) in ops.iter().enumerate() {
        for &(eq, c) in op.iter() {
            loads[(eq, j)] += c;
        }
    }
    loads
}
