//! The vehicle's sensors (the paper's §4.1, Figure 12): three altimeters — LH straight down,
//! LS 45° ahead and down, LF forward — ray-cast against the seabed with a maximum range,
//! and the depth gauge; optional Gaussian noise and outliers from a seeded generator.

use crate::Seabed;

/// SplitMix64 with Box–Muller normals: small, seeded, reproducible across platforms.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let u1 = self.uniform().max(f64::MIN_POSITIVE);
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let th = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * th.sin());
        r * th.cos()
    }
}

/// Altimeter ranges (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Altimeters {
    /// LH, straight down.
    pub range_down: f64,
    /// LS, 45° ahead and down.
    pub range_slant: f64,
    /// LF, forward.
    pub range_forward: f64,
}

impl Default for Altimeters {
    /// 30 m for each (a typical small-AUV echo sounder).
    fn default() -> Self {
        Self {
            range_down: 30.0,
            range_slant: 30.0,
            range_forward: 30.0,
        }
    }
}

/// Measurement noise.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Noise {
    /// Standard deviation of the depth gauge (m).
    pub depth_std: f64,
    /// Standard deviation of each altimeter range (m).
    pub altimeter_std: f64,
    /// Probability that an altimeter sample is an outlier: a uniformly random range or a
    /// dropout (no echo), half each.
    pub outlier_rate: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// One sample of the sensors.
#[derive(Clone, Debug, PartialEq)]
pub struct Readings {
    /// Measured depth z (m).
    pub depth: f64,
    /// LH range (m), `None` without an echo within range.
    pub lh: Option<f64>,
    /// LS range along its 45° ray.
    pub ls: Option<f64>,
    /// LF range ahead.
    pub lf: Option<f64>,
}

/// Samples the sensors of a vehicle at (x, z).
pub fn read(
    seabed: &Seabed,
    x: f64,
    z: f64,
    alt: &Altimeters,
    noise: &Noise,
    rng: &mut Rng,
) -> Readings {
    let range = |d: Option<f64>, max: f64, rng: &mut Rng| -> Option<f64> {
        if noise.outlier_rate > 0.0 && rng.uniform() < noise.outlier_rate {
            return if rng.uniform() < 0.5 {
                Some(rng.uniform() * max)
            } else {
                None
            };
        }
        let d = d?;
        Some((d + noise.altimeter_std * rng.normal()).max(0.0))
    };
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let lh = range(
        seabed.ray(x, z, 0.0, -1.0, alt.range_down),
        alt.range_down,
        rng,
    );
    let ls = range(
        seabed.ray(x, z, s, -s, alt.range_slant),
        alt.range_slant,
        rng,
    );
    let lf = range(
        seabed.ray(x, z, 1.0, 0.0, alt.range_forward),
        alt.range_forward,
        rng,
    );
    Readings {
        depth: z + noise.depth_std * rng.normal(),
        lh,
        ls,
        lf,
    }
}
