//! The artificial potential fields of the paper's §2.2–2.3, with z up (negative under
//! water), altitude h = z − z_b(x), and every force along +z equal to −dU/dz.

/// The attractive force of eqs. (7) and (13): `−k·sgn(e)` where `|e| > l`, `−(k/l)·e`
/// inside, with e the error from the target (z − z_d or h − h_d).
pub fn attractive(error: f64, gain: f64, switch: f64) -> f64 {
    if error.abs() > switch {
        -gain * error.signum()
    } else {
        -gain / switch * error
    }
}

/// The repulsive force of eqs. (9) and (15) at distance ρ from the obstacle (the altitude h
/// above the seabed, or z − z_max above the maximum depth): `k·(1/ρ − 1/ρ₀)/ρ²` for
/// `0 < ρ ≤ ρ₀`, 0 beyond. It points away from the obstacle (up, for both). For ρ below
/// `rho_min` (and at or through the obstacle, ρ ≤ 0) the force is held at its value at
/// `rho_min`: finite, and largest there, where the literal formula diverges.
pub fn repulsive(rho: f64, gain: f64, range: f64, rho_min: f64) -> f64 {
    if rho > range {
        return 0.0;
    }
    let r = rho.max(rho_min).min(range);
    gain * (1.0 / r - 1.0 / range) / (r * r)
}

/// Parameters of the depth mode (eqs. 6–11): attraction to z_d, repulsion from the seabed.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMode {
    /// Desired depth z_d (m, negative).
    pub z_d: f64,
    /// Attractive gain k_az.
    pub k_az: f64,
    /// Switching distance l_z (m).
    pub l_z: f64,
    /// Repulsive gain k_rh.
    pub k_rh: f64,
    /// Range of the seabed's repulsive field h₀ (m).
    pub h0: f64,
    /// Command gain k_z: the reference moves as dz_ref/dt = k_z·F.
    pub k_z: f64,
}

impl Default for DepthMode {
    /// The paper's §3.5.1 case 1: z_d = −5 m, k_az = 0.5, l_z = 2 m, k_rh = 0.8, h₀ = 5 m;
    /// k_z (not given in the paper) = 2 (m/s per unit force: a 2 s time constant of the
    /// attraction near z_d).
    fn default() -> Self {
        Self {
            z_d: -5.0,
            k_az: 0.5,
            l_z: 2.0,
            k_rh: 0.8,
            h0: 5.0,
            k_z: 2.0,
        }
    }
}

/// Parameters of the altitude mode (eqs. 12–17): attraction to h_d, repulsion from z_max.
#[derive(Clone, Debug, PartialEq)]
pub struct AltitudeMode {
    /// Desired altitude h_d (m).
    pub h_d: f64,
    /// Attractive gain k_ah.
    pub k_ah: f64,
    /// Switching distance l_h (m).
    pub l_h: f64,
    /// Repulsive gain k_rz.
    pub k_rz: f64,
    /// Range of the maximum depth's repulsive field r₀ (m).
    pub r0: f64,
    /// Maximum operating depth z_max (m, negative).
    pub z_max: f64,
    /// Command gain k_h: the reference moves as dz_ref/dt = k_h·F.
    pub k_h: f64,
}

impl Default for AltitudeMode {
    /// The paper's §3.5.2 case 1: h_d = 2 m, k_ah = 0.5, l_h = 2 m, k_rz = 0.5, r₀ = 5 m,
    /// z_max = −15 m; k_h (not given) = 2.
    fn default() -> Self {
        Self {
            h_d: 2.0,
            k_ah: 0.5,
            l_h: 2.0,
            k_rz: 0.5,
            r0: 5.0,
            z_max: -15.0,
            k_h: 2.0,
        }
    }
}

/// The guidance mode.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// Depth keeping with seabed avoidance.
    Depth(DepthMode),
    /// Bottom following with a maximum depth.
    Altitude(AltitudeMode),
}

impl Mode {
    /// The total force (eq. 10 or 16) at depth z with (effective) altitude h; `rho_min`
    /// bounds the repulsion (see [`repulsive`]).
    pub fn force(&self, z: f64, h: f64, rho_min: f64) -> f64 {
        match self {
            Mode::Depth(p) => {
                attractive(z - p.z_d, p.k_az, p.l_z) + repulsive(h, p.k_rh, p.h0, rho_min)
            }
            Mode::Altitude(p) => {
                attractive(h - p.h_d, p.k_ah, p.l_h) + repulsive(z - p.z_max, p.k_rz, p.r0, rho_min)
            }
        }
    }

    /// The command gain k_z or k_h.
    pub fn command_gain(&self) -> f64 {
        match self {
            Mode::Depth(p) => p.k_z,
            Mode::Altitude(p) => p.k_h,
        }
    }
}
