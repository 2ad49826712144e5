//! Sparse eigen solve at the size of the 3D model: a synthetic problem of 10^5 DOFs (the
//! Dirichlet five-point Laplacian on a 250 x 400 grid, M = I; unequal sides avoid exactly
//! double eigenvalues) and its 300 lowest modes, by shift-invert Lanczos with Sturm-count
//! slicing. The closed-form spectrum 4 sin^2(pi i / 2(NX+1)) + 4 sin^2(pi j / 2(NY+1)) places
//! the bound and checks the count.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use slabtrack::solve::lanczos::{EigenOptions, modes_below};

const NX: usize = 250;
const NY: usize = 400;
const MODES: usize = 300;

fn problem() -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>, f64) {
    let id = |i: usize, j: usize| i * NY + j;
    let (mut k, mut m) = (Vec::new(), Vec::new());
    for i in 0..NX {
        for j in 0..NY {
            k.push(Triplet::new(id(i, j), id(i, j), 4.0));
            m.push(Triplet::new(id(i, j), id(i, j), 1.0));
            let mut link = |a: usize, b: usize| {
                k.push(Triplet::new(a, b, -1.0));
                m.push(Triplet::new(a, b, 0.0));
            };
            if i + 1 < NX {
                link(id(i, j), id(i + 1, j));
                link(id(i + 1, j), id(i, j));
            }
            if j + 1 < NY {
                link(id(i, j), id(i, j + 1));
                link(id(i, j + 1), id(i, j));
            }
        }
    }
    let s = |x: usize, n: usize| (std::f64::consts::PI * x as f64 / (2.0 * (n + 1) as f64)).sin().powi(2);
    let mut exact: Vec<f64> = (1..=100).flat_map(|i| (1..=100).map(move |j| 4.0 * s(i, NX) + 4.0 * s(j, NY))).collect();
    exact.sort_by(f64::total_cmp);
    let bound = 0.5 * (exact[MODES - 1] + exact[MODES]);
    let n = NX * NY;
    (
        SparseColMat::try_new_from_triplets(n, n, &k).unwrap(),
        SparseColMat::try_new_from_triplets(n, n, &m).unwrap(),
        bound,
    )
}

fn eigen(c: &mut Criterion) {
    let (k, m, bound) = problem();
    let mut g = c.benchmark_group("eigen_1e5_dofs");
    g.sample_size(10);
    g.bench_function("lowest_300_modes", |b| {
        b.iter(|| {
            let modes = modes_below(&k, &m, bound, &EigenOptions::default()).unwrap();
            assert_eq!(modes.values.len(), MODES);
            modes
        })
    });
    g.finish();
}

criterion_group!(benches, eigen);
criterion_main!(benches);
