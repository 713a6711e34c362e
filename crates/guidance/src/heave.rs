//! The heave dynamics of the paper's eq. (41) with its Tables 1–2, and the linearisation of
//! its eq. (42).
//!
//! Pure heave (θ = φ = 0, p = q = r = 0), z up (negative under water):
//! `(m − Z_ẇ)·ẇ = (Z_w + Z_w|w|·|w|)·w − (W − B) + F_z`, `ż = w`.

/// Physical parameters of the heave model.
#[derive(Clone, Debug, PartialEq)]
pub struct HeaveModel {
    /// Mass m (kg).
    pub mass: f64,
    /// Added mass Z_ẇ (kg, negative).
    pub added_mass: f64,
    /// Linear damping Z_w (N·s/m, negative).
    pub linear_damping: f64,
    /// Quadratic damping Z_w|w| (N·s²/m², negative).
    pub quadratic_damping: f64,
    /// Weight W (N).
    pub weight: f64,
    /// Buoyancy B (N).
    pub buoyancy: f64,
}

impl Default for HeaveModel {
    /// The paper's vehicle: m = 60 kg, W = B = 588.6 N (Table 1), Z_ẇ = −44.63,
    /// Z_w = −100.8, Z_w|w| = −154.3 (Table 2).
    fn default() -> Self {
        Self {
            mass: 60.0,
            added_mass: -44.63,
            linear_damping: -100.8,
            quadratic_damping: -154.3,
            weight: 588.6,
            buoyancy: 588.6,
        }
    }
}

impl HeaveModel {
    /// The heave acceleration ẇ for heave rate w and thrust F_z.
    pub fn acceleration(&self, w: f64, thrust: f64) -> f64 {
        let inertia = self.mass - self.added_mass;
        ((self.linear_damping + self.quadratic_damping * w.abs()) * w
            - (self.weight - self.buoyancy)
            + thrust)
            / inertia
    }

    /// The linearisation about w = 0 (the paper's eq. 42 without the |w| term):
    /// `ẇ = a·w + b·F_z` with `a = Z_w/(m − Z_ẇ)` and `b = 1/(m − Z_ẇ)`; the paper rounds
    /// them to −0.96 and 0.0095. Returns (a, b).
    pub fn linearised(&self) -> (f64, f64) {
        let inertia = self.mass - self.added_mass;
        (self.linear_damping / inertia, 1.0 / inertia)
    }

    /// The linear model `[ẇ; ż] = [a 0; 1 0]·[w; z] + [b; 0]·F_z`, `y = z`, as a state-space
    /// model (the plant the H∞ controller is designed for).
    ///
    /// # Errors
    /// Never for finite parameters.
    pub fn linear_model(&self) -> lti::Result<lti::StateSpace> {
        let (a, b) = self.linearised();
        lti::StateSpace::new(
            faer::mat![[a, 0.0], [1.0, 0.0]],
            faer::mat![[b], [0.0]],
            faer::mat![[0.0, 1.0]],
            faer::mat![[0.0]],
        )
    }
}
