fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let reps: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let (a, b, c, d) = testkit::stable_system(42 + n as u64, n, 2, 2, true);
    let sys = hinf_toolkit::lti::ss(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()).unwrap();
    let mut best = std::time::Duration::MAX;
    let mut it = 0;
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let h = hinf_toolkit::lti::hinf_norm(&sys).unwrap();
        it = h.iterations;
        best = best.min(t.elapsed());
    }
    let h2n = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n && j < n {
            a[(i, j)]
        } else if i >= n && j >= n {
            -a[(j - n, i - n)]
        } else {
            0.1 * b[(i % n, 0)] * c[(0, j % n)]
        }
    });
    let mut be = std::time::Duration::MAX;
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let _ = hinf_toolkit::riccati::eigenvalues(h2n.as_ref()).unwrap();
        be = be.min(t.elapsed());
    }
    let mut bp = std::time::Duration::MAX;
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let _ = hinf_toolkit::lti::poles(&sys).unwrap();
        bp = bp.min(t.elapsed());
    }
    eprintln!("n={n} hinf {best:?} iterations {it}; one 2n eigenvalue solve {be:?}; poles {bp:?}");
}
