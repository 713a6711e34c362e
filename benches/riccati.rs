//! Criterion benches of the matrix-equation core: real Schur decomposition, reordering of
//! the stable eigenvalues to the top, and CARE, at n = 4, 8, 16, 32, 64, 128 (CARE's Hamiltonian is
//! 2n×2n). Problems are `testkit::lqr_problem(seed, n, max(1, n/4))`, the same ones that
//! `benches/compare/care_sb02md.py` times with SLICOT.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hinf_toolkit::riccati::{care, schur, AreOptions};
use std::hint::black_box;

const SIZES: [usize; 6] = [4, 8, 16, 32, 64, 128];

fn bench_schur(c: &mut Criterion) {
    let mut group = c.benchmark_group("schur");
    for &n in &SIZES {
        let a = testkit::Rng::new(n as u64).mat(n, n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &a, |bch, a| {
            bch.iter(|| schur(black_box(a.as_ref())).unwrap())
        });
    }
    group.finish();
}

fn bench_reorder(c: &mut Criterion) {
    let mut group = c.benchmark_group("reorder_stable_first");
    for &n in &SIZES {
        let a = testkit::Rng::new(n as u64).mat(n, n);
        let s = schur(a.as_ref()).unwrap();
        group.bench_with_input(BenchmarkId::from_parameter(n), &s, |bch, s| {
            bch.iter_batched(
                || s.clone(),
                |mut s| s.reorder_by(|l| l.re < 0.0).unwrap(),
                criterion::BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

fn bench_care(c: &mut Criterion) {
    let mut group = c.benchmark_group("care");
    for &n in &SIZES {
        let (a, b, q, r) = testkit::lqr_problem(1, n, (n / 4).max(1));
        group.bench_with_input(
            BenchmarkId::from_parameter(n),
            &(a, b, q, r),
            |bch, (a, b, q, r)| {
                bch.iter(|| {
                    care(
                        a.as_ref(),
                        b.as_ref(),
                        q.as_ref(),
                        r.as_ref(),
                        None,
                        &AreOptions::default(),
                    )
                    .unwrap()
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, bench_schur, bench_reorder, bench_care);
criterion_main!(benches);
