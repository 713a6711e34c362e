//! Piecewise-linear seabed profiles z_b(x) (vertical steps allowed) and ray casting for the
//! altimeters.

use crate::{Error, Result};

/// A seabed profile through points (x, z) with non-decreasing x; two points with the same x
/// make a vertical step. Beyond the first and last point the seabed is flat.
#[derive(Clone, Debug, PartialEq)]
pub struct Seabed {
    pts: Vec<(f64, f64)>,
}

impl Seabed {
    /// A profile from its points.
    ///
    /// # Errors
    /// [`Error::Seabed`] for fewer than one point, non-finite values or decreasing x.
    pub fn new(points: &[(f64, f64)]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::Seabed("needs at least one point".into()));
        }
        for (i, &(x, z)) in points.iter().enumerate() {
            if !(x.is_finite() && z.is_finite()) {
                return Err(Error::Seabed(format!("point {i} ({x}, {z}) is not finite")));
            }
            if i > 0 && x < points[i - 1].0 {
                return Err(Error::Seabed(format!(
                    "x must not decrease: point {i} has x = {x} after x = {}",
                    points[i - 1].0
                )));
            }
        }
        Ok(Self {
            pts: points.to_vec(),
        })
    }

    /// The points.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.pts
    }

    /// The seabed height z_b(x); at a vertical step the higher side.
    pub fn height(&self, x: f64) -> f64 {
        let p = &self.pts;
        if x <= p[0].0 {
            // At x = x₀ a vertical step may start: take the highest point there.
            return p
                .iter()
                .take_while(|q| q.0 <= x)
                .map(|q| q.1)
                .fold(p[0].1, f64::max);
        }
        let last = p[p.len() - 1];
        if x >= last.0 {
            return p
                .iter()
                .rev()
                .take_while(|q| q.0 >= x)
                .map(|q| q.1)
                .fold(last.1, f64::max);
        }
        let mut best = f64::NEG_INFINITY;
        for w in p.windows(2) {
            let ((x1, z1), (x2, z2)) = (w[0], w[1]);
            if x1 <= x && x <= x2 {
                let z = if x2 == x1 {
                    z1.max(z2)
                } else {
                    z1 + (z2 - z1) * (x - x1) / (x2 - x1)
                };
                best = best.max(z);
            }
        }
        best
    }

    /// The distance along the ray from (x0, z0) in the direction (dx, dz) (normalised here)
    /// to the first point on or below the seabed, if within `max_range`.
    pub fn ray(&self, x0: f64, z0: f64, dx: f64, dz: f64, max_range: f64) -> Option<f64> {
        let norm = (dx * dx + dz * dz).sqrt();
        if norm == 0.0 || max_range <= 0.0 {
            return None;
        }
        let (dx, dz) = (dx / norm, dz / norm);
        if z0 <= self.height(x0) {
            return Some(0.0);
        }
        // The segments, with flat extensions beyond the ends.
        let p = &self.pts;
        let far = 1e9;
        let mut segs = Vec::with_capacity(p.len() + 1);
        segs.push(((p[0].0 - far, p[0].1), p[0]));
        for w in p.windows(2) {
            segs.push((w[0], w[1]));
        }
        let last = p[p.len() - 1];
        segs.push((last, (last.0 + far, last.1)));
        let mut best: Option<f64> = None;
        for ((x1, z1), (x2, z2)) in segs {
            // x0 + t·dx = x1 + s·(x2 − x1), z0 + t·dz = z1 + s·(z2 − z1).
            let (ex, ez) = (x2 - x1, z2 - z1);
            let det = dx * (-ez) - dz * (-ex);
            if det.abs() < 1e-300 {
                continue;
            }
            let (rx, rz) = (x1 - x0, z1 - z0);
            let t = (rx * (-ez) - rz * (-ex)) / det;
            let s = (dx * rz - dz * rx) / det;
            if t >= 0.0 && t <= max_range && (-1e-12..=1.0 + 1e-12).contains(&s) {
                best = Some(best.map_or(t, |b: f64| b.min(t)));
            }
        }
        best
    }
}
