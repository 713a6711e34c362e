//! Monte-Carlo flights: a scenario flown many times with the heave model's coefficients
//! drawn from their ranges, and the distribution of the outcomes.
//!
//! The heave model of eq. (41), `(m − Z_ẇ)·ẇ = (Z_w + Z_w|w|·|w|)·w − (W − B) + F_z`, rests
//! on coefficients measured in a towing tank (the paper's Table 2). A [`HeaveRanges`] gives
//! each of Z_ẇ, Z_w and Z_w|w| a nominal value and a range (m, W and B stay fixed); run i of
//! [`monte_carlo`] draws the three uniformly and independently from their ranges, re-seeds
//! the sensor noise, flies the scenario and keeps its [`Metrics`]. The runs are independent,
//! so they are flown in parallel (rayon's global pool), and each depends only on its run
//! seed: the result is the same for any number of threads, and [`replay`] flies one run
//! again, bit for bit.
//!
//! Run seeds: `run_seed(seed, i)` is the top 53 bits of the (i + 1)-th output of SplitMix64
//! started at `seed` (Steele, Lea & Flood, *Fast splittable pseudorandom number
//! generators*, OOPSLA 2014), computed directly as `mix(seed + (i + 1)·γ) >> 11` with
//! γ = 0x9E3779B97F4A7C15 and `mix` the SplitMix64 finaliser. 53 bits, so that a seed
//! written to JSON survives any reader (an IEEE double holds every integer up to 2⁵³).
//! From the run seed r, the coefficients are drawn by
//! [`sensors::Rng::new(r)`](crate::sensors::Rng) (one uniform each, in the order Z_ẇ, Z_w,
//! Z_w|w|, also for ranges of zero width, so widening one range does not move the others'
//! draws), and the sensor noise seed is `mix(r ⊕ 0x6E6F697365) >> 11`
//! (`scenario.noise.seed` replaced). The disturbance keeps the scenario's seed: its
//! realisation is part of the scenario, the same in every run.

use crate::sensors::Rng;
use crate::{simulate, Error, HeaveModel, Metrics, Result, Scenario, SimResult};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most runs one call flies (a bound on the work, about an hour on one core).
pub const MAX_RUNS: usize = 1_000_000;

/// A coefficient's nominal value and its range `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The nominal value (the model's).
    pub nominal: f64,
    /// The smallest value drawn.
    pub min: f64,
    /// The largest value drawn.
    pub max: f64,
}

impl Range {
    /// A range; [`HeaveRanges::check`] requires `min ≤ nominal ≤ max`, all finite.
    /// `min = max` (then also `= nominal`) is a coefficient held fixed.
    pub const fn new(nominal: f64, min: f64, max: f64) -> Self {
        Self { nominal, min, max }
    }

    /// The value at `u ∈ [0, 1)`: `min + u·(max − min)` (exactly `min` for a fixed one).
    fn at(&self, u: f64) -> f64 {
        self.min + u * (self.max - self.min)
    }
}

/// The ranges of the heave model's uncertain coefficients. `mass` is fixed; weight and
/// buoyancy are kept from the scenario's [`HeaveModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeaveRanges {
    /// Mass m (kg), fixed.
    pub mass: f64,
    /// Added mass Z_ẇ (kg).
    pub added_mass: Range,
    /// Linear damping Z_w (N·s/m).
    pub linear_damping: Range,
    /// Quadratic damping Z_w|w| (N·s²/m²).
    pub quadratic_damping: Range,
}

impl Default for HeaveRanges {
    /// The ranges of `examples/heave_uncertain.json` (its `"heave"` section and
    /// description): m = 60 kg fixed, the paper's Table 2 values as nominals, the added mass
    /// Z_ẇ = −44.63 kg ±30 % (estimates of added mass by different methods scatter by this
    /// much), the damping Z_w = −100.8 and Z_w|w| = −154.3 ±20 %.
    fn default() -> Self {
        Self {
            mass: 60.0,
            added_mass: Range::new(-44.63, -58.019, -31.241),
            linear_damping: Range::new(-100.8, -120.96, -80.64),
            quadratic_damping: Range::new(-154.3, -185.16, -123.44),
        }
    }
}

/// Field names of the ranges' parts, `[range][nominal, min, max]` (`Error::Scenario` takes
/// a `&'static str`).
const FIELDS: [[&str; 3]; 3] = [
    ["added_mass.nominal", "added_mass.min", "added_mass.max"],
    [
        "linear_damping.nominal",
        "linear_damping.min",
        "linear_damping.max",
    ],
    [
        "quadratic_damping.nominal",
        "quadratic_damping.min",
        "quadratic_damping.max",
    ],
];

fn bad<T>(field: &'static str, reason: String) -> Result<T> {
    Err(Error::Scenario { field, reason })
}

impl HeaveRanges {
    /// Checks the ranges: every number finite, `min ≤ nominal ≤ max` in each range, `m > 0`
    /// and a positive inertia `m − Z_ẇ > 0` over the whole added-mass range.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the field, e.g. `added_mass.min`.
    pub fn check(&self) -> Result<()> {
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return bad(
                "mass",
                format!("must be positive and finite, got {}", self.mass),
            );
        }
        let ranges = [self.added_mass, self.linear_damping, self.quadratic_damping];
        for (r, f) in ranges.iter().zip(FIELDS) {
            for (v, name) in [r.nominal, r.min, r.max].into_iter().zip(f) {
                if !v.is_finite() {
                    return bad(name, format!("must be finite, got {v}"));
                }
            }
            if r.min > r.max {
                return bad(f[1], format!("{} is above max = {}", r.min, r.max));
            }
            if !(r.min..=r.max).contains(&r.nominal) {
                let reason = format!(
                    "{} lies outside [min, max] = [{}, {}]",
                    r.nominal, r.min, r.max
                );
                return bad(f[0], reason);
            }
        }
        if self.mass - self.added_mass.max <= 0.0 {
            let reason = format!(
                "the inertia m − Z_ẇ = {} − {} must be positive over the whole range",
                self.mass, self.added_mass.max
            );
            return bad(FIELDS[0][2], reason);
        }
        Ok(())
    }

    /// A heave model with the coefficients drawn uniformly and independently from their
    /// ranges (one `rng.uniform()` each, in the order Z_ẇ, Z_w, Z_w|w|); the mass is
    /// `self.mass`, weight and buoyancy are `base`'s.
    pub fn draw(&self, rng: &mut Rng, base: &HeaveModel) -> HeaveModel {
        HeaveModel {
            mass: self.mass,
            added_mass: self.added_mass.at(rng.uniform()),
            linear_damping: self.linear_damping.at(rng.uniform()),
            quadratic_damping: self.quadratic_damping.at(rng.uniform()),
            ..base.clone()
        }
    }

    /// The nominal heave model (weight and buoyancy `base`'s).
    pub fn nominal(&self, base: &HeaveModel) -> HeaveModel {
        HeaveModel {
            mass: self.mass,
            added_mass: self.added_mass.nominal,
            linear_damping: self.linear_damping.nominal,
            quadratic_damping: self.quadratic_damping.nominal,
            ..base.clone()
        }
    }
}

const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
const NOISE_SALT: u64 = 0x006E_6F69_7365; // "noise" in ASCII

/// The SplitMix64 finaliser (Stafford's mix 13).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `i` of a Monte-Carlo set started at `seed`: the top 53 bits of the
/// (i + 1)-th output of SplitMix64 seeded with `seed`,
/// `mix(seed + (i + 1)·0x9E3779B97F4A7C15) >> 11` (wrapping), below 2⁵³ so that it is
/// exact in any JSON reader. It determines the run's coefficients and its sensor noise
/// (see [`flight`]).
///
/// ```
/// // The first outputs of SplitMix64 from seed 0 (the reference sequence
/// // 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, …), shifted right by 11 bits.
/// assert_eq!(guidance::run_seed(0, 0), 0xE220_A839_7B1D_CDAF >> 11);
/// assert_eq!(guidance::run_seed(0, 1), 0x6E78_9E6A_A1B9_65F4 >> 11);
/// assert!(guidance::run_seed(7, 1000) < 1 << 53);
/// ```
pub fn run_seed(seed: u64, i: usize) -> u64 {
    mix(seed.wrapping_add((i as u64).wrapping_add(1).wrapping_mul(GAMMA))) >> 11
}

/// The scenario of the run with seed `run_seed`: the heave model drawn by
/// [`HeaveRanges::draw`] with `Rng::new(run_seed)` (weight and buoyancy the scenario's)
/// and the sensor noise re-seeded with `mix(run_seed ⊕ 0x6E6F697365) >> 11`.
///
/// # Errors
/// [`Error::Scenario`] naming an invalid range (see [`HeaveRanges::check`]).
pub fn flight(scenario: &Scenario, ranges: &HeaveRanges, run_seed: u64) -> Result<Scenario> {
    ranges.check()?;
    let mut s = scenario.clone();
    s.model = ranges.draw(&mut Rng::new(run_seed), &scenario.model);
    s.noise.seed = mix(run_seed ^ NOISE_SALT) >> 11;
    Ok(s)
}

/// Flies the run with seed `run_seed` (e.g. a [`MonteCarlo::worst_seed`]) again: the same
/// coefficients, noise and metrics as in the Monte-Carlo set, bit for bit. Returns the
/// drawn model and the run.
///
/// # Errors
/// As [`flight`] and [`simulate`] ([`Error::Diverged`] for a run whose loop diverges).
pub fn replay(
    scenario: &Scenario,
    ranges: &HeaveRanges,
    run_seed: u64,
) -> Result<(HeaveModel, SimResult)> {
    let s = flight(scenario, ranges, run_seed)?;
    let r = simulate(&s)?;
    Ok((s.model, r))
}

/// Quantiles of the runs' minimum altitudes (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantiles {
    /// The 1 % quantile.
    pub p01: f64,
    /// The 5 % quantile.
    pub p05: f64,
    /// The median.
    pub p50: f64,
}

/// How one run (of a Monte-Carlo set or a campaign) ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It flew to the end; its metrics.
    Completed(Metrics),
    /// Its state stopped being finite at `t` (s): the loop is unstable (for a Monte-Carlo
    /// flight, with its coefficients).
    Diverged {
        /// Time (s).
        t: f64,
    },
}

/// One run of a Monte-Carlo set.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    /// Its run seed ([`run_seed`]); `replay` with it flies the run again.
    pub seed: u64,
    /// The drawn heave model.
    pub model: HeaveModel,
    /// How it ended.
    pub outcome: Outcome,
}

/// The outcome distribution of a Monte-Carlo set. Fractions are over all runs; the
/// quantiles and the worst run over the runs that completed.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarlo {
    /// Number of runs.
    pub runs: usize,
    /// The seed of the set (run i has seed `run_seed(seed, i)`).
    pub seed: u64,
    /// Fraction of the runs that touched the seabed (h ≤ 0).
    pub collided_fraction: f64,
    /// Fraction that broke the surface (z > 0).
    pub surfaced_fraction: f64,
    /// Fraction that went below z_max (altitude mode; 0 in depth mode).
    pub z_max_violated_fraction: f64,
    /// Fraction whose loop diverged (no metrics).
    pub diverged_fraction: f64,
    /// Quantiles of the minimum altitude, by linear interpolation between order statistics
    /// (numpy's default): with the n values sorted x₀ ≤ … ≤ x₍ₙ₋₁₎ and h = (n − 1)·p, the
    /// p-quantile is `x⌊h⌋ + (h − ⌊h⌋)·(x⌊h⌋₊₁ − x⌊h⌋)`.
    pub min_altitude_quantiles: Quantiles,
    /// The worst run: the completed run with the smallest minimum altitude (the first by
    /// run index among equals). Its run seed, for [`replay`].
    pub worst_seed: u64,
    /// Its index in the set.
    pub worst_run: usize,
    /// Its minimum altitude (m): the smallest over the set.
    pub worst_min_altitude: f64,
    /// The first diverged run's seed, if any.
    pub diverged_seed: Option<u64>,
    /// Every run, in run order.
    pub flights: Vec<Flight>,
}

/// The p-quantile of sorted values by linear interpolation (numpy's default).
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// One run: its flight, or the error that is not a divergence.
fn fly(scenario: &Scenario, ranges: &HeaveRanges, seed: u64) -> Result<Flight> {
    let s = flight(scenario, ranges, seed)?;
    let outcome = match simulate(&s) {
        Ok(r) => Outcome::Completed(r.metrics),
        Err(Error::Diverged { t }) => Outcome::Diverged { t },
        Err(e) => return Err(e),
    };
    Ok(Flight {
        seed,
        model: s.model,
        outcome,
    })
}

/// Flies `scenario` `runs` times with the heave coefficients drawn from `ranges`, in
/// parallel, and returns the outcome distribution.
///
/// Run i has the seed `run_seed(seed, i)`, which fixes its coefficients (uniform in each
/// range, independent) and its sensor noise (see [`flight`] and the module's notes). The
/// runs are flown on rayon's global thread pool (set `RAYON_NUM_THREADS`, or call this
/// inside a pool's `install`, to choose the threads); each depends on its seed alone and
/// the statistics are taken in run order, so the result does not depend on the number of
/// threads. `progress` is called with the number of runs finished after each run (from
/// the worker threads, so not always in increasing order); the library never prints.
///
/// A run whose loop diverges is counted in `diverged_fraction`; the quantiles and the
/// worst run are over the runs that completed.
///
/// The paper's depth case 1 shortened to the first 20 s, 16 runs over the default ranges:
///
/// ```
/// use guidance::{monte_carlo, replay, DepthMode, HeaveRanges, Mode, Pid, Scenario, Seabed};
/// let s = Scenario {
///     mode: Mode::Depth(DepthMode::default()),
///     speed: 0.5,
///     duration: 20.0,
///     dt: 0.01,
///     guidance_period: 0.1,
///     seabed: Seabed::new(&[(0.0, -11.0), (20.0, -11.0), (30.0, -5.5), (100.0, -5.5)])?,
///     start: (0.0, -0.5),
///     controller: Pid::default().to_ss()?,
///     disturbance: Default::default(),
///     noise: Default::default(),
///     thrust_limit: None,
///     lookahead: true,
///     model: Default::default(),
///     altimeters: Default::default(),
///     guards: Default::default(),
///     sampling: None,
/// };
/// let ranges = HeaveRanges::default();
/// let mc = monte_carlo(&s, &ranges, 16, 42, &|_done| {})?;
/// assert_eq!(mc.runs, 16);
/// assert_eq!(mc.collided_fraction, 0.0);
/// let q = &mc.min_altitude_quantiles;
/// assert!(mc.worst_min_altitude <= q.p01 && q.p01 <= q.p05 && q.p05 <= q.p50);
/// // The worst run, flown again.
/// let (model, run) = replay(&s, &ranges, mc.worst_seed)?;
/// assert_eq!(run.metrics.min_altitude, mc.worst_min_altitude);
/// assert!((-58.019..=-31.241).contains(&model.added_mass));
/// // No runs is an error naming the argument.
/// assert!(matches!(
///     monte_carlo(&s, &ranges, 0, 42, &|_| {}),
///     Err(guidance::Error::Scenario { field: "runs", .. })
/// ));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`Error::Scenario`] naming `runs` (0 or more than [`MAX_RUNS`]), an invalid range or
/// scenario field; the first run's error by run index if a run fails otherwise than by
/// diverging; [`Error::Diverged`] (of the first run) if every run diverged.
pub fn monte_carlo(
    scenario: &Scenario,
    ranges: &HeaveRanges,
    runs: usize,
    seed: u64,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<MonteCarlo> {
    if runs == 0 || runs > MAX_RUNS {
        return bad("runs", format!("must lie in 1..={MAX_RUNS}, got {runs}"));
    }
    ranges.check()?;
    crate::sim::check(scenario)?;
    let done = AtomicUsize::new(0);
    let results: Vec<Result<Flight>> = (0..runs)
        .into_par_iter()
        .map(|i| {
            let f = fly(scenario, ranges, run_seed(seed, i));
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            f
        })
        .collect();
    // The first error by run index, whichever thread met one first.
    let flights = results.into_iter().collect::<Result<Vec<_>>>()?;
    summarise(seed, flights)
}

/// The statistics of the flights, in run order.
fn summarise(seed: u64, flights: Vec<Flight>) -> Result<MonteCarlo> {
    let n = flights.len() as f64;
    let completed: Vec<(usize, &Metrics)> = flights
        .iter()
        .enumerate()
        .filter_map(|(i, f)| match &f.outcome {
            Outcome::Completed(m) => Some((i, m)),
            Outcome::Diverged { .. } => None,
        })
        .collect();
    let diverged_seed = flights
        .iter()
        .find(|f| matches!(f.outcome, Outcome::Diverged { .. }))
        .map(|f| f.seed);
    let Some(&(first, _)) = completed.first() else {
        let t = match flights[0].outcome {
            Outcome::Diverged { t } => t,
            Outcome::Completed(_) => 0.0,
        };
        return Err(Error::Diverged { t });
    };
    let fraction =
        |p: fn(&Metrics) -> bool| completed.iter().filter(|(_, m)| p(m)).count() as f64 / n;
    let (mut worst, mut worst_h) = (first, f64::INFINITY);
    for &(i, m) in &completed {
        if m.min_altitude < worst_h {
            (worst, worst_h) = (i, m.min_altitude);
        }
    }
    let mut h: Vec<f64> = completed.iter().map(|(_, m)| m.min_altitude).collect();
    h.sort_by(f64::total_cmp);
    Ok(MonteCarlo {
        runs: flights.len(),
        seed,
        collided_fraction: fraction(|m| m.collided),
        surfaced_fraction: fraction(|m| m.surfaced),
        z_max_violated_fraction: fraction(|m| m.z_max_violated),
        diverged_fraction: (flights.len() - completed.len()) as f64 / n,
        min_altitude_quantiles: Quantiles {
            p01: quantile(&h, 0.01),
            p05: quantile(&h, 0.05),
            p50: quantile(&h, 0.5),
        },
        worst_seed: flights[worst].seed,
        worst_run: worst,
        worst_min_altitude: worst_h,
        diverged_seed,
        flights,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        // numpy.quantile([1, 2, 3, 4, 5], [0.01, 0.05, 0.5]) = [1.04, 1.2, 3.0]
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((quantile(&x, 0.01) - 1.04).abs() < 1e-15);
        assert!((quantile(&x, 0.05) - 1.2).abs() < 1e-15);
        assert_eq!(quantile(&x, 0.5), 3.0);
        assert_eq!(quantile(&[7.0], 0.01), 7.0);
    }

    #[test]
    fn ranges_name_the_bad_field() {
        let field = |change: fn(&mut HeaveRanges)| {
            let mut r = HeaveRanges::default();
            change(&mut r);
            match r.check() {
                Err(Error::Scenario { field, .. }) => field,
                other => panic!("{other:?}"),
            }
        };
        assert_eq!(
            field(|r| r.linear_damping.min = -50.0),
            "linear_damping.min"
        );
        assert_eq!(
            field(|r| r.quadratic_damping.nominal = -100.0),
            "quadratic_damping.nominal"
        );
        assert_eq!(field(|r| r.added_mass.max = f64::NAN), "added_mass.max");
        // m − Z_ẇ ≤ 0 for Z_ẇ = 80 kg.
        assert_eq!(
            field(|r| r.added_mass = Range::new(70.0, 0.0, 80.0)),
            "added_mass.max"
        );
        assert_eq!(field(|r| r.mass = 0.0), "mass");
        assert!(HeaveRanges::default().check().is_ok());
    }
}
