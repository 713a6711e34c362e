use hinf::*;
use std::time::Instant;
fn main() {
    let n = 128;
    let [a, b1, b2, c1, c2, d11, d12, d21, d22] = testkit::hinf_plant(1000 * n as u64 + 10, n, (2, 1, 2, 1), false);
    let p = GeneralizedPlant::new(a.clone(), b1, b2, c1, c2, d11, d12, d21, d22).unwrap();
    let nv = HinfsynOptions { verify: false, ..Default::default() };
    let s = hinfsyn_plant(&p, &nv).unwrap();
    for t in &s.trace { println!("{:.6} {} {:?}", t.gamma, t.feasible, t.failure.as_ref().map(|f| format!("{f}").chars().take(40).collect::<String>())); }
    let t0 = Instant::now();
    let _ = hinfsyn_plant_at(&p, 0.5 * s.gamma, &nv);
    println!("infeasible test {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    let t0 = Instant::now();
    let _ = hinfsyn_plant_at(&p, 1.5 * s.gamma, &nv);
    println!("feasible test {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    let z = faer::Mat::<f64>::zeros(n, n);
    let t0 = Instant::now();
    let _ = riccati::hamiltonian_eigenvalues(a.as_ref(), z.as_ref(), z.as_ref());
    println!("van loan {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
}
