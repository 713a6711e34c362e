use faer::linalg::solvers::Solve;
fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let reps: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let (a, b, q, r) = testkit::lqr_problem(1, n, (n / 4).max(1));
    let g = &b * r.partial_piv_lu().solve(b.transpose());
    let h = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -g[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    });
    let (mut ts, mut tr, mut tc) = (
        std::time::Duration::MAX,
        std::time::Duration::MAX,
        std::time::Duration::MAX,
    );
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let mut s = hinf_toolkit::riccati::schur(h.as_ref()).unwrap();
        ts = ts.min(t.elapsed());
        let t = std::time::Instant::now();
        s.reorder_by(|l| l.re < 0.0).unwrap();
        tr = tr.min(t.elapsed());
        let t = std::time::Instant::now();
        let _ = hinf_toolkit::riccati::care(
            a.as_ref(),
            b.as_ref(),
            q.as_ref(),
            r.as_ref(),
            None,
            &Default::default(),
        )
        .unwrap();
        tc = tc.min(t.elapsed());
    }
    eprintln!("n={n} schur(H) {ts:?} reorder {tr:?} care {tc:?}");
}
