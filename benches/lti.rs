//! Criterion benches of the LTI analysis: `hinf_norm` and a 200-point frequency response on
//! `testkit::stable_system(n, 2, 2, D ≠ 0)` at n = 4, 8, 16, 32, 64, 128 — the systems that
//! `benches/compare/hinf_ab13dd.py` times with SLICOT AB13DD.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hinf_toolkit::lti::{freqresp, hinf_norm, logspace, ss, StateSpace};
use std::hint::black_box;

const SIZES: [usize; 6] = [4, 8, 16, 32, 64, 128];

fn system(n: usize) -> StateSpace {
    let (a, b, c, d) = testkit::stable_system(42 + n as u64, n, 2, 2, true);
    ss(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()).unwrap()
}

fn bench_hinf(c: &mut Criterion) {
    let mut group = c.benchmark_group("hinf_norm");
    for &n in &SIZES {
        let sys = system(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &sys, |b, sys| {
            b.iter(|| hinf_norm(black_box(sys)).unwrap())
        });
    }
    group.finish();
}

fn bench_freqresp(c: &mut Criterion) {
    let mut group = c.benchmark_group("freqresp_200");
    let w = logspace(-2.0, 2.0, 200);
    for &n in &SIZES {
        let sys = system(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &sys, |b, sys| {
            b.iter(|| freqresp(black_box(sys), &w).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_hinf, bench_freqresp);
criterion_main!(benches);
