use hinf::*;
fn main() {
    let n = 128;
    let [a, b1, b2, c1, c2, d11, d12, d21, d22] = testkit::hinf_plant(1000 * n as u64 + 10, n, (2, 1, 2, 1), false);
    let p = GeneralizedPlant::new(a, b1, b2, c1, c2, d11, d12, d21, d22).unwrap();
    let nv = HinfsynOptions { verify: false, ..Default::default() };
    let s = hinfsyn_plant(&p, &nv).unwrap();
    println!("gamma {} bracket {:?}", s.gamma, s.gamma_bracket);
    for k in [0.0, 1e-5, 1e-4, 1e-3, 1e-2, 0.1] {
        let g = s.gamma * (1.0 + k);
        let r = hinfsyn_plant_at(&p, g, &nv).unwrap();
        let h = lti::hinf_norm(&r.closed_loop).unwrap();
        let grid = lti::logspace(-3.0, 3.0, 4000);
        let gm = lti::sigma(&r.closed_loop, &grid).unwrap().iter().zip(&grid).map(|(v, w)| (v[0], *w)).fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        println!("{k:e}: norm/g-1 {:e} at {} ; grid max/g-1 {:e} at {}; stable {}", h.norm / g - 1.0, h.peak_frequency, gm.0 / g - 1.0, gm.1, lti::is_stable(&r.closed_loop).unwrap());
    }
}
