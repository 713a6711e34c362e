//! A randomized campaign: seeded seabeds, missions, speeds, thrust limits and sensor noise,
//! each flown and judged against what was physically avoidable.
//!
//! # The cases
//!
//! [`generate`] turns a run seed into a [`Case`]: a seabed of one to three [`Feature`]s in
//! sequence (vertical walls and fins 1–12 m high and 0.3 m wide or more, staircases of 2–5
//! steps up or down, pinnacles with 60–85° sides and shoals with 30–80° sides reaching up to
//! 0.1 m below the surface, trenches, 30–80° slopes, rough terrain of ±0.2–2 m), on a base
//! level 6–30 m deep, after a flat run-in of 30 m and before a flat run-out of 25 m; the
//! mode (depth or altitude, half each); the target 0.5–3 m (altitude mode: h_d; depth mode:
//! z_d that far above the seabed at the start, so that the features rise into the path);
//! the speed 0.2–1.2 m/s; the thrust limit 250–500 N (twice to four times the peak thrust of
//! the paper's four cases, ≈ 130 N); altimeter noise up to 0.1 m and outliers up to 10 %
//! (each present in part of the cases). The vehicle starts on its target; the duration
//! covers the whole seabed. Everything else is the scenario files' default: the paper's
//! vehicle ([`HeaveModel::default`](crate::HeaveModel)), 30 m altimeters, the default
//! [`Guards`](crate::Guards), look-ahead on, dt = 0.01 s, a guidance period of 0.1 s, and
//! the controller given (the CLI flies the paper's H∞ controller, `"hinf"`).
//!
//! # Feasibility
//!
//! [`feasibility`] decides, from the scenario alone, whether a collision or a surfacing is
//! avoidable at all. The model, generous to the guidance only where physics is:
//!
//! - the vehicle flies its mission path until it sees an obstacle: z_d in depth mode,
//!   z_b(x) + h_d in altitude mode (held at or above z_max), below the surface
//!   ([`mission_depth`]);
//! - an obstacle point is any point of a rising seabed segment (sampled every 0.25 m); it
//!   is first seen at the first guidance instant at which an altimeter ray cast from the
//!   mission path (LH down, LS 45° ahead, LF forward, with their ranges, no noise) echoes
//!   anywhere on the rise it belongs to (the run of rising segments before it: the face of
//!   a wall, the flank of a pinnacle, one step of a staircase);
//! - it demands a climb of its height + [`CLEARANCE`] (0.1 m) − the path's
//!   depth there; the vehicle can climb at most what full upward thrust (the thrust limit)
//!   gives from rest through the nonlinear heave dynamics ([`HeaveModel::acceleration`]
//!   integrated by RK4, not a steady rate) in the time it takes to reach the point at its
//!   speed, less one guidance period to react;
//! - a seabed point within [`MIN_GAP`] (0.35 m, the height of the paper's vehicle) of the
//!   surface leaves no passage: unavoidable (as a collision or a surfacing, whichever the
//!   vehicle chooses);
//! - z_max: in altitude mode the guidance is expected to follow the seabed down to z_max
//!   and no further (it may always hold a depth above z_max: the seabed below it is no
//!   obstacle), so a z_max violation is never unavoidable unless the vehicle starts below
//!   z_max;
//! - without a thrust limit any climb is possible: only the surface rules apply.
//!
//! A run that collides, surfaces or goes below z_max where feasibility says avoidable is a
//! failure of the guidance; where it says unavoidable it is counted apart, with the
//! reason.
//!
//! [`HeaveModel::acceleration`]: crate::HeaveModel::acceleration

mod feasibility;
mod generator;

pub use feasibility::{mission_depth, CLEARANCE, MIN_GAP};
pub use generator::{RUN_IN, RUN_OUT, TOP_MAX};

pub use crate::monte_carlo::Outcome;
use crate::monte_carlo::{run_seed, Quantiles, MAX_RUNS};
use crate::{simulate, Error, Metrics, Result, Scenario};
use lti::StateSpace;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A seabed feature of the generator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    /// A vertical step up, a plateau, and half the time the step back down.
    Wall,
    /// A thin vertical fin (0.3–5 m wide).
    Fin,
    /// 2–5 vertical steps up (70 %) or down.
    Staircase,
    /// A steep (60–85°) pinnacle up to near the surface.
    Pinnacle,
    /// A flat-topped bank with 30–80° sides, 4 m to 0.1 m below the surface.
    Shoal,
    /// A trench 2–10 m deep, vertical or steep sides.
    Trench,
    /// A 30–80° slope up (60 %) or down to a new level.
    Slope,
    /// Rough random terrain.
    Rough,
}

impl Feature {
    /// Every feature, in the generator's order.
    pub const ALL: [Feature; 8] = [
        Feature::Wall,
        Feature::Fin,
        Feature::Staircase,
        Feature::Pinnacle,
        Feature::Shoal,
        Feature::Trench,
        Feature::Slope,
        Feature::Rough,
    ];

    /// Its name, lower case ("wall", "fin", …).
    pub fn name(self) -> &'static str {
        match self {
            Feature::Wall => "wall",
            Feature::Fin => "fin",
            Feature::Staircase => "staircase",
            Feature::Pinnacle => "pinnacle",
            Feature::Shoal => "shoal",
            Feature::Trench => "trench",
            Feature::Slope => "slope",
            Feature::Rough => "rough",
        }
    }
}

/// A generated case: its run seed, the scenario and the seabed's features in order.
#[derive(Clone, Debug)]
pub struct Case {
    /// The run seed it was generated from.
    pub seed: u64,
    /// The scenario to fly.
    pub scenario: Scenario,
    /// The features of its seabed, along the track.
    pub features: Vec<Feature>,
}

/// Whether a collision (or surfacing, or z_max violation) is avoidable at all.
#[derive(Clone, Debug, PartialEq)]
pub enum Feasibility {
    /// A vehicle reacting within one guidance period to the first echo can avoid every
    /// obstacle.
    Avoidable,
    /// It cannot.
    Unavoidable {
        /// Why, with the numbers.
        reason: String,
        /// Where (m along the track).
        x: f64,
    },
}

/// The case of run seed `run_seed`, flown with `controller` (see the module's notes for
/// what is drawn). The same seed gives the same case on every platform.
///
/// ```
/// let k = lti::tf(&[1078.17, 3911.77, 2765.90, 4.03088],
///                 &[1.0, 7.72212, 24.5783, 30.7526, 0.305075])?.to_ss()?;
/// let c = guidance::campaign::generate(7, &k)?;
/// let s = &c.scenario;
/// assert!(s.start.1 > s.seabed.height(s.start.0)); // starts above the seabed
/// assert!((0.2..1.2).contains(&s.speed) && !c.features.is_empty());
/// assert_eq!(guidance::campaign::generate(7, &k)?.scenario.seabed, s.seabed);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`Error::Seabed`] never for the generator's seabeds (it is returned rather than hidden).
pub fn generate(run_seed: u64, controller: &StateSpace) -> Result<Case> {
    generator::generate(run_seed, controller)
}

/// Whether a collision is avoidable at all in scenario `s`: for every point of a rising
/// seabed, the first echo of its rise along the mission path, the climb it demands and the
/// climb full thrust gives from rest in the time left (see the module's notes).
///
/// A vertical 7 m fin 2 m wide at x = 40 m on a flat seabed at −12 m, bottom following at
/// 1 m and 0.8 m/s (the case of issue 15): the forward altimeter sees it from x = 10 m,
/// 37 s before it, ample to climb 6 m at 400 N. The same fin 12 m tall with a 2 m range:
///
/// ```
/// use guidance::campaign::{feasibility, Feasibility};
/// use guidance::{AltitudeMode, Mode, Seabed};
/// let k = lti::tf(&[1.0], &[1.0, 1.0])?.to_ss()?;
/// let mut s = guidance::campaign::generate(1, &k)?.scenario;
/// s.mode = Mode::Altitude(AltitudeMode { h_d: 1.0, ..Default::default() });
/// s.seabed = Seabed::new(&[(0.0, -12.0), (40.0, -12.0), (40.0, -5.0), (42.0, -5.0),
///                          (42.0, -12.0), (100.0, -12.0)])?;
/// (s.start, s.speed, s.duration, s.thrust_limit) = ((0.0, -11.0), 0.8, 120.0, Some(400.0));
/// assert_eq!(feasibility(&s), Feasibility::Avoidable);
/// s.seabed = Seabed::new(&[(0.0, -14.0), (40.0, -14.0), (40.0, -1.0), (100.0, -1.0)])?;
/// (s.start, s.altimeters.range_forward, s.altimeters.range_slant) = ((0.0, -13.0), 2.0, 2.0);
/// assert!(matches!(feasibility(&s), Feasibility::Unavoidable { x, .. } if x == 40.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn feasibility(s: &Scenario) -> Feasibility {
    feasibility::feasibility(s)
}

/// One run of a campaign.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Its run seed: `generate(seed, …)` gives its case again.
    pub seed: u64,
    /// Its seabed's features.
    pub features: Vec<Feature>,
    /// Whether a collision was avoidable.
    pub feasibility: Feasibility,
    /// How it ended.
    pub outcome: Outcome,
}

impl Run {
    /// Whether it failed: collided, surfaced, went below z_max, or diverged.
    pub fn failed(&self) -> bool {
        match &self.outcome {
            Outcome::Completed(m) => m.collided || m.surfaced || m.z_max_violated,
            Outcome::Diverged { .. } => true,
        }
    }

    /// Whether feasibility found it avoidable.
    pub fn avoidable(&self) -> bool {
        self.feasibility == Feasibility::Avoidable
    }

    /// Its minimum altitude (m), `None` if it diverged.
    pub fn min_altitude(&self) -> Option<f64> {
        match &self.outcome {
            Outcome::Completed(m) => Some(m.min_altitude),
            Outcome::Diverged { .. } => None,
        }
    }
}

/// The result of a campaign. The counts of failures are over the avoidable runs; the
/// unavoidable ones are counted apart, whatever they did.
#[derive(Clone, Debug, PartialEq)]
pub struct Campaign {
    /// Number of runs.
    pub runs: usize,
    /// The campaign's seed (run i has the seed `run_seed(seed, i)`).
    pub seed: u64,
    /// Avoidable runs that touched the seabed.
    pub collided: usize,
    /// Avoidable runs that broke the surface.
    pub surfaced: usize,
    /// Avoidable runs below z_max.
    pub z_max_violated: usize,
    /// Avoidable runs whose loop diverged.
    pub diverged: usize,
    /// Runs whose collision was unavoidable.
    pub unavoidable: usize,
    /// Unavoidable runs that did collide or surface.
    pub unavoidable_failed: usize,
    /// Quantiles of the minimum altitude over the avoidable runs that completed (all
    /// completed runs if none is avoidable), as in [`crate::MonteCarlo`].
    pub min_altitude_quantiles: Quantiles,
    /// The seeds of the (up to) ten avoidable runs with the smallest minimum altitudes,
    /// smallest first.
    pub worst_seeds: Vec<u64>,
    /// The seeds of every avoidable run that failed, in run order.
    pub failures: Vec<u64>,
    /// Every run, in run order.
    pub flights: Vec<Run>,
}

/// One run: its case, feasibility and outcome.
fn fly(seed: u64, controller: &StateSpace) -> Result<Run> {
    let case = generate(seed, controller)?;
    let feasibility = feasibility(&case.scenario);
    let outcome = match simulate(&case.scenario) {
        Ok(r) => Outcome::Completed(r.metrics),
        Err(Error::Diverged { t }) => Outcome::Diverged { t },
        Err(e) => return Err(e),
    };
    Ok(Run {
        seed,
        features: case.features,
        feasibility,
        outcome,
    })
}

/// Flies `runs` generated cases with `controller` in parallel and classifies them.
///
/// Run i has the seed [`run_seed`]`(seed, i)` and flies [`generate`]`(run_seed, controller)`;
/// each run is judged by [`feasibility`] first. The runs are flown on rayon's global pool;
/// each depends on its seed alone and the statistics are taken in run order, so the result
/// does not depend on the number of threads. `progress` is called with the number of runs
/// finished after each (from worker threads); the library never prints.
///
/// ```
/// let k = lti::tf(&[1078.17, 3911.77, 2765.90, 4.03088],
///                 &[1.0, 7.72212, 24.5783, 30.7526, 0.305075])?.to_ss()?;
/// let c = guidance::campaign::campaign(4, 3, &k, &|_| {})?;
/// assert_eq!(c.flights.len(), 4);
/// assert!(c.collided + c.unavoidable <= 4);
/// assert!(c.worst_seeds.iter().all(|s| c.flights.iter().any(|r| r.seed == *s)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`Error::Scenario`] naming `runs` (0 or more than [`MAX_RUNS`]); the first run's error
/// by run index if one fails otherwise than by diverging; [`Error::Diverged`] if every run
/// diverged.
pub fn campaign(
    runs: usize,
    seed: u64,
    controller: &StateSpace,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Campaign> {
    if runs == 0 || runs > MAX_RUNS {
        return Err(Error::Scenario {
            field: "runs",
            reason: format!("must lie in 1..={MAX_RUNS}, got {runs}"),
        });
    }
    let done = AtomicUsize::new(0);
    let results: Vec<Result<Run>> = (0..runs)
        .into_par_iter()
        .map(|i| {
            let r = fly(run_seed(seed, i), controller);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            r
        })
        .collect();
    let flights = results.into_iter().collect::<Result<Vec<_>>>()?;
    summarise(seed, flights)
}

/// The p-quantile of sorted values by linear interpolation (numpy's default).
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

fn summarise(seed: u64, flights: Vec<Run>) -> Result<Campaign> {
    let count = |p: &dyn Fn(&Metrics) -> bool| {
        flights
            .iter()
            .filter(|r| r.avoidable())
            .filter(|r| matches!(&r.outcome, Outcome::Completed(m) if p(m)))
            .count()
    };
    let avoidable_h: Vec<(usize, f64)> = flights
        .iter()
        .enumerate()
        .filter(|(_, r)| r.avoidable())
        .filter_map(|(i, r)| r.min_altitude().map(|h| (i, h)))
        .collect();
    let mut h: Vec<f64> = if avoidable_h.is_empty() {
        flights.iter().filter_map(Run::min_altitude).collect()
    } else {
        avoidable_h.iter().map(|p| p.1).collect()
    };
    if h.is_empty() {
        let t = match flights[0].outcome {
            Outcome::Diverged { t } => t,
            Outcome::Completed(_) => 0.0,
        };
        return Err(Error::Diverged { t });
    }
    h.sort_by(f64::total_cmp);
    let mut worst = avoidable_h.clone();
    // Smallest first, the first by run index among equals.
    worst.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let worst_seeds = worst.iter().take(10).map(|p| flights[p.0].seed).collect();
    let failures = flights
        .iter()
        .filter(|r| r.avoidable() && r.failed())
        .map(|r| r.seed)
        .collect();
    let unavoidable = flights.iter().filter(|r| !r.avoidable()).count();
    let unavoidable_failed = flights
        .iter()
        .filter(|r| !r.avoidable() && r.failed())
        .count();
    let diverged = flights
        .iter()
        .filter(|r| r.avoidable() && matches!(r.outcome, Outcome::Diverged { .. }))
        .count();
    Ok(Campaign {
        runs: flights.len(),
        seed,
        collided: count(&|m| m.collided),
        surfaced: count(&|m| m.surfaced),
        z_max_violated: count(&|m| m.z_max_violated),
        diverged,
        unavoidable,
        unavoidable_failed,
        min_altitude_quantiles: Quantiles {
            p01: quantile(&h, 0.01),
            p05: quantile(&h, 0.05),
            p50: quantile(&h, 0.5),
        },
        worst_seeds,
        failures,
        flights,
    })
}
