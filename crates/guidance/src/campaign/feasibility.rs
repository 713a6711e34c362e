//! Whether a collision is avoidable at all: the obstacles' first echoes along the mission
//! path, the climb each demands, and the climb the vehicle can make in the time it has.

use super::Feasibility;
use crate::fields::Mode;
use crate::{HeaveModel, Scenario, Seabed};

/// Clearance (m) a climb must reach above an obstacle's top: the order of the altimeter
/// noise, below which "over it" and "on it" are the same to the vehicle.
pub const CLEARANCE: f64 = 0.1;
/// The narrowest passage (m) between a seabed top and the surface a vehicle can fly
/// through: the height of the paper's vehicle (1.1 × 0.385 × 0.35 m). The simulation's
/// vehicle is a point; a real hull in a narrower gap touches the seabed or breaks the
/// surface wherever it is put.
pub const MIN_GAP: f64 = 0.35;
/// Spacing (m) of the points sampled on rising seabed segments.
const SAMPLE: f64 = 0.25;
/// Non-rising seabed (m) that separates two obstacles (see [`rising_points`]).
const MERGE: f64 = 3.0;
/// Integration step (s) of the climb curve.
const CLIMB_DT: f64 = 0.01;

/// The largest climb (m) from rest with full upward thrust `f_max`, at each multiple of
/// [`CLIMB_DT`] up to `t_end`: RK4 on `ẇ = acceleration(w, f_max)`, `ż = w`.
fn climb_curve(model: &HeaveModel, f_max: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / CLIMB_DT).ceil() as usize + 1;
    let mut out = Vec::with_capacity(n);
    let (mut w, mut z) = (0.0f64, 0.0f64);
    let a = |w: f64| model.acceleration(w, f_max);
    let h = CLIMB_DT;
    for _ in 0..n {
        out.push(z);
        let k1 = a(w);
        let k2 = a(w + 0.5 * h * k1);
        let k3 = a(w + 0.5 * h * k2);
        let k4 = a(w + h * k3);
        let w1 = w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        // ż = w: Simpson on the stage rates (w is smooth and monotone here).
        z += h / 6.0 * (w + 4.0 * (w + 0.5 * h * k1 + w + 0.5 * h * k2) / 2.0 + w1);
        w = w1;
    }
    out
}

/// The climb available after `tau` seconds (linear between the curve's samples).
fn climb_at(curve: &[f64], tau: f64) -> f64 {
    if tau <= 0.0 {
        return 0.0;
    }
    let s = tau / CLIMB_DT;
    let i = s.floor() as usize;
    if i + 1 >= curve.len() {
        return curve[curve.len() - 1];
    }
    curve[i] + (s - i as f64) * (curve[i + 1] - curve[i])
}

/// The height of a disc of radius `r` rolled along the seabed at x: the highest
/// `z_b(ξ) + √(r² − (ξ − x)²)` over |ξ − x| ≤ r (the seabed's offset curve at distance r:
/// a vehicle r from the seabed in every direction, not only straight down).
fn offset(seabed: &Seabed, x: f64, r: f64) -> f64 {
    let lift = |xi: f64, zb: f64| zb + (r * r - (xi - x) * (xi - x)).max(0.0).sqrt();
    let mut best = lift(x, seabed.height(x));
    for xi in [x - r, x + r] {
        best = best.max(lift(xi, seabed.height(xi)));
    }
    for w in seabed.points().windows(2) {
        let ((x1, z1), (x2, z2)) = (w[0], w[1]);
        if x2 < x - r || x1 > x + r {
            continue;
        }
        for (xi, zi) in [(x1, z1), (x2, z2)] {
            if (xi - x).abs() <= r {
                best = best.max(lift(xi, zi));
            }
        }
        if x2 > x1 {
            // The tangent point of the segment (slope m): ξ − x = m·r/√(1 + m²).
            let m = (z2 - z1) / (x2 - x1);
            let xi = x + m * r / (1.0 + m * m).sqrt();
            if (x1..=x2).contains(&xi) {
                best = best.max(lift(xi, z1 + m * (xi - x1)));
            }
        }
    }
    best
}

/// The altitude at which the depth mode's seabed repulsion balances its attraction
/// (`k_rh·(1/h − 1/h₀)/h² = k_az`, by bisection; at least the guards' `rho_min`): where the
/// field holds a vehicle over a seabed above z_d.
fn depth_mode_altitude(s: &Scenario) -> f64 {
    let Mode::Depth(p) = &s.mode else { return 0.0 };
    let rho_min = s.guards.rho_min;
    let excess = |h: f64| crate::fields::repulsive(h, p.k_rh, p.h0, rho_min) - p.k_az;
    let (mut lo, mut hi) = (rho_min, p.h0.max(rho_min));
    if excess(lo) <= 0.0 {
        return lo;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The mission path: the depth the vehicle flies at x when nothing ahead is avoided. Depth
/// mode: z_d, or where the seabed's repulsion holds it over a seabed above z_d; altitude
/// mode: h_d from the seabed (the offset curve at distance h_d), held at or above z_max;
/// both at least [`MIN_GAP`] below the surface.
pub fn mission_depth(s: &Scenario, x: f64) -> f64 {
    let z = match &s.mode {
        Mode::Depth(p) => p.z_d.max(offset(&s.seabed, x, depth_mode_altitude(s))),
        Mode::Altitude(p) => offset(&s.seabed, x, p.h_d).max(p.z_max),
    };
    z.min(-MIN_GAP)
}

/// An obstacle point: a point of a rising seabed segment, and the start of the rise it
/// belongs to (the contiguous run of strictly rising segments before it).
struct Point {
    x: f64,
    z: f64,
    foot: f64,
}

/// Points on the rising segments, every [`SAMPLE`] m and at their tops. A rise starts
/// after at least [`MERGE`] m of seabed that does not rise: rough terrain, or steps closer
/// than that, are one obstacle, seen as soon as any part of it is.
fn rising_points(seabed: &Seabed) -> Vec<Point> {
    let p = seabed.points();
    let mut out = Vec::new();
    let mut foot = p[0].0;
    // Where the current run of non-rising seabed started.
    let mut flat_from = p[0].0;
    for w in p.windows(2) {
        let ((x1, z1), (x2, z2)) = (w[0], w[1]);
        if z2 <= z1 {
            if x2 - flat_from >= MERGE {
                foot = x2;
            }
            continue;
        }
        flat_from = x2;
        let n = ((x2 - x1) / SAMPLE).ceil().max(1.0) as usize;
        for k in 1..=n {
            let s = k as f64 / n as f64;
            out.push(Point {
                x: x1 + s * (x2 - x1),
                z: z1 + s * (z2 - z1),
                foot,
            });
        }
    }
    out
}

/// The x of the seabed point each altimeter echoes at guidance instant k, flying the
/// mission path: `(x_vehicle, [x_hit of LH, LS, LF])`.
fn echoes(s: &Scenario, x_end: f64) -> Vec<(f64, [f64; 3])> {
    let step = s.speed * s.guidance_period;
    let n = ((x_end - s.start.0) / step).ceil().max(0.0) as usize + 1;
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let a = &s.altimeters;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let x = s.start.0 + k as f64 * step;
        let z = if k == 0 {
            s.start.1
        } else {
            mission_depth(s, x)
        };
        let hit = |dx: f64, dz: f64, range: f64| {
            s.seabed
                .ray(x, z, dx, dz, range)
                .map_or(f64::NAN, |d| x + d * dx)
        };
        out.push((
            x,
            [
                hit(0.0, -1.0, a.range_down),
                hit(r, -r, a.range_slant),
                hit(1.0, 0.0, a.range_forward),
            ],
        ));
    }
    out
}

/// See [`super::feasibility`].
pub(super) fn feasibility(s: &Scenario) -> Feasibility {
    let x0 = s.start.0;
    let x_end = x0 + s.speed * s.duration;
    // The shallowest seabed the vehicle passes over.
    for &(x, z) in s.seabed.points() {
        if (x0..=x_end).contains(&x) && z > -MIN_GAP {
            return Feasibility::Unavoidable {
                reason: format!(
                    "the seabed at x = {x:.2} m reaches z = {z:.2} m, within {MIN_GAP} m of \
                     the surface: no passage without surfacing"
                ),
                x,
            };
        }
    }
    if let Mode::Altitude(p) = &s.mode {
        if s.start.1 < p.z_max {
            return Feasibility::Unavoidable {
                reason: format!(
                    "the start z = {} m is below z_max = {} m",
                    s.start.1, p.z_max
                ),
                x: x0,
            };
        }
    }
    if s.speed <= 0.0 {
        return Feasibility::Avoidable;
    }
    let Some(f_max) = s.thrust_limit else {
        // Unlimited thrust climbs any height in any time.
        return Feasibility::Avoidable;
    };
    let curve = climb_curve(&s.model, f_max, s.duration);
    let echoes = echoes(s, x_end);
    for p in rising_points(&s.seabed) {
        if p.x <= x0 || p.x > x_end {
            continue;
        }
        // The first guidance instant with an echo on this rise (or on the point itself).
        let first = echoes.iter().take_while(|e| e.0 < p.x).find(|e| {
            e.1.iter()
                .any(|&xh| xh.is_finite() && xh >= p.foot - 1e-9 && xh <= p.x + 1e-9)
        });
        let (x_e, z_e) = match first {
            Some(e) => (
                e.0,
                if e.0 == x0 {
                    s.start.1
                } else {
                    mission_depth(s, e.0)
                },
            ),
            None => (p.x, mission_depth(s, p.x)),
        };
        let demand = p.z + CLEARANCE - z_e;
        if demand <= 0.0 {
            continue;
        }
        // One guidance period to react, then full thrust up from rest.
        let tau = (p.x - x_e) / s.speed - s.guidance_period;
        let climb = climb_at(&curve, tau);
        if climb < demand {
            let seen = match first {
                Some(_) => format!("first echoed from x = {x_e:.1} m"),
                None => "never echoed before the vehicle reaches it".into(),
            };
            return Feasibility::Unavoidable {
                reason: format!(
                    "the seabed at x = {:.2} m rises to z = {:.2} m, {demand:.2} m above the \
                     vehicle's path at z = {z_e:.2} m; {seen}, {:.1} s at {:.2} m/s allow a climb \
                     of {climb:.2} m at full thrust {f_max:.0} N",
                    p.x,
                    p.z,
                    tau.max(0.0),
                    s.speed
                ),
                x: p.x,
            };
        }
    }
    Feasibility::Avoidable
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn climb_curve_reaches_the_steady_rate() {
        // 154.3 w² + 100.8 w = 400 N: w = 1.3157 m/s, approached with τ ≈ 0.5 s.
        let m = HeaveModel::default();
        let c = climb_curve(&m, 400.0, 30.0);
        let w = (-100.8 + (100.8f64.powi(2) + 4.0 * 154.3 * 400.0).sqrt()) / (2.0 * 154.3);
        let rate = (c[3000] - c[2000]) / 10.0;
        assert!((rate - w).abs() < 1e-6 * w, "{rate} vs {w}");
        assert!(climb_at(&c, 20.0) < w * 20.0);
        assert_eq!(climb_at(&c, -1.0), 0.0);
    }
}
