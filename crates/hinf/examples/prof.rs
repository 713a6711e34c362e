use hinf::*;
use std::time::Instant;
fn best(f: &mut dyn FnMut()) -> f64 { let mut t = f64::MAX; for _ in 0..5 { let s = Instant::now(); f(); t = t.min(s.elapsed().as_secs_f64()); } t * 1e3 }
fn main() {
    for n in [16usize, 32, 64, 128] {
        let [a, b1, b2, c1, c2, d11, d12, d21, d22] = testkit::hinf_plant(1000 * n as u64 + 10, n, (2, 1, 2, 1), false);
        let p = GeneralizedPlant::new(a, b1, b2, c1, c2, d11, d12, d21, d22).unwrap();
        let opt = hinfsyn_plant(&p, &Default::default()).unwrap();
        let g = 1.2 * opt.gamma;
        let nv = HinfsynOptions { verify: false, ..Default::default() };
        let t_fixed = best(&mut || { hinfsyn_plant_at(&p, g, &Default::default()).unwrap(); });
        let t_fixed_nv = best(&mut || { hinfsyn_plant_at(&p, g, &nv).unwrap(); });
        let t_assum = best(&mut || { check_assumptions(&p, &Default::default()).unwrap(); });
        let t_full = best(&mut || { hinfsyn_plant(&p, &Default::default()).unwrap(); });
        let t_full_nv = best(&mut || { hinfsyn_plant(&p, &nv).unwrap(); });
        println!("n={n}: fixed {t_fixed:.2} ms (no verify {t_fixed_nv:.2}), assumptions {t_assum:.2}, full {t_full:.1} ms (no verify {t_full_nv:.1}), tests {}", opt.trace.len());
    }
}
