//! The campaign: the generator's determinism and sanity, feasibility on hand-made cases
//! with known answers (against an independent integration of the heave model), and the
//! campaign's independence of the thread count.

use super::common::{lookahead_scenario, paper_k};
use guidance::campaign::{campaign, feasibility, generate, Feasibility, Feature, TOP_MAX};
use guidance::sensors::Altimeters;
use guidance::{AltitudeMode, DepthMode, HeaveModel, Mode, Scenario, Seabed};

fn base(mode: Mode, seabed: Seabed, z0: f64, speed: f64, thrust: Option<f64>) -> Scenario {
    let mut s = lookahead_scenario(mode, seabed, z0, speed, 100.0 / speed);
    s.thrust_limit = thrust;
    s
}

fn altitude(h_d: f64) -> Mode {
    Mode::Altitude(AltitudeMode {
        h_d,
        ..AltitudeMode::default()
    })
}

/// A flat seabed at `z` with a vertical fin to `top`, `w` wide, at x = `x`.
fn fin(z: f64, x: f64, top: f64, w: f64) -> Seabed {
    Seabed::new(&[
        (0.0, z),
        (x, z),
        (x, top),
        (x + w, top),
        (x + w, z),
        (150.0, z),
    ])
    .unwrap()
}

/// The climb from rest at full thrust `f` after `tau` s, by explicit Euler with a 10 µs
/// step (an integration independent of the library's RK4).
fn climb(f: f64, tau: f64) -> f64 {
    let m = HeaveModel::default();
    let h = 1e-5;
    let (mut w, mut z) = (0.0, 0.0);
    for _ in 0..(tau / h).round() as usize {
        z += h * w;
        w += h * m.acceleration(w, f);
    }
    z
}

#[test]
fn the_same_seed_gives_the_same_case() {
    let k = paper_k();
    for seed in [0, 1, 42, 1 << 52] {
        let (a, b) = (generate(seed, &k).unwrap(), generate(seed, &k).unwrap());
        assert_eq!(a.features, b.features);
        let (s, t) = (&a.scenario, &b.scenario);
        assert_eq!(s.seabed, t.seabed);
        assert_eq!(s.mode, t.mode);
        assert_eq!(
            (s.speed, s.start, s.duration),
            (t.speed, t.start, t.duration)
        );
        assert_eq!((&s.noise, s.thrust_limit), (&t.noise, t.thrust_limit));
    }
    let (a, b) = (generate(1, &k).unwrap(), generate(2, &k).unwrap());
    assert_ne!(a.scenario.seabed, b.scenario.seabed);
}

#[test]
fn every_case_is_sensible_and_every_feature_is_drawn_its_share() {
    let k = paper_k();
    let n = 2000;
    let mut count = [0usize; 8];
    let mut altitude_mode = 0;
    for seed in 0..n {
        let c = generate(seed, &k).unwrap();
        let s = &c.scenario;
        let pts = s.seabed.points();
        let (x0, z0) = s.start;
        // Starts above the seabed, below the surface, on its target.
        assert!(z0 > s.seabed.height(x0) && z0 < 0.0, "seed {seed}");
        let target = match &s.mode {
            Mode::Altitude(p) => {
                altitude_mode += 1;
                assert!(p.z_max < z0, "seed {seed}: z_max {} ≥ start {z0}", p.z_max);
                p.h_d
            }
            Mode::Depth(p) => p.z_d - s.seabed.height(x0),
        };
        assert!((0.5..3.0).contains(&target), "seed {seed}: target {target}");
        assert!((0.2..1.2).contains(&s.speed), "seed {seed}");
        assert!(
            pts.iter().all(|p| p.1 <= TOP_MAX && p.1 > -60.0),
            "seed {seed}"
        );
        // The run flies over the whole seabed, the run-out included.
        assert!(
            x0 + s.speed * s.duration >= pts[pts.len() - 1].0,
            "seed {seed}"
        );
        assert!(s.thrust_limit.is_some_and(|f| (250.0..500.0).contains(&f)));
        assert!(s.lookahead && (1..=3).contains(&c.features.len()));
        assert!(s.noise.altimeter_std <= 0.1 && s.noise.outlier_rate <= 0.1);
        for f in &c.features {
            count[Feature::ALL.iter().position(|g| g == f).unwrap()] += 1;
        }
    }
    // 1–3 features a case, uniform: 2 on average, each feature 1/8 of them (≈ 500 of
    // 4000, standard deviation ≈ 21); and half the cases in altitude mode (sd ≈ 22).
    let total: usize = count.iter().sum();
    for (i, &c) in count.iter().enumerate() {
        let expected = total as f64 / 8.0;
        assert!(
            (c as f64 - expected).abs() < 0.2 * expected,
            "{:?}: {c} of {total}",
            Feature::ALL[i]
        );
    }
    assert!(
        (altitude_mode as f64 - 1000.0).abs() < 100.0,
        "{altitude_mode}"
    );
}

#[test]
fn the_issues_fins_are_avoidable() {
    // Issue 15: h_d = 1 m, 0.8 m/s over −12 m with a fin 7 m high, 2 m wide at x = 40 (LF
    // sees its face from x = 10, 37 s ahead); 0.6 m/s over an 8 m fin 1 m wide.
    for (speed, top, w) in [(0.8, -5.0, 2.0), (0.6, -4.0, 1.0)] {
        let s = base(
            altitude(1.0),
            fin(-12.0, 40.0, top, w),
            -11.0,
            speed,
            Some(250.0),
        );
        assert_eq!(feasibility(&s), Feasibility::Avoidable);
    }
}

#[test]
fn a_wall_seen_too_late_for_the_climb_it_demands_is_unavoidable() {
    // 3 m altimeter ranges at 1 m/s: the wall's face is first echoed (LF) from x = 37,
    // 3 s before it, less one guidance period to react: 2.9 s of full thrust from rest.
    let f = 300.0;
    let reach = climb(f, 2.9);
    let short = Altimeters {
        range_down: 30.0,
        range_slant: 3.0,
        range_forward: 3.0,
    };
    let mode = Mode::Depth(DepthMode {
        z_d: -18.5,
        ..DepthMode::default()
    });
    // The climb demanded: top + 0.1 m clearance − z_d (1.5 m above the seabed, above the
    // 1.08 m where its repulsion would hold the vehicle); on either side of the reach.
    for (margin, avoidable) in [(-0.01, true), (0.01, false)] {
        let top = -18.5 + reach - 0.1 + margin;
        let mut s = base(
            mode.clone(),
            fin(-20.0, 40.0, top, 5.0),
            -18.5,
            1.0,
            Some(f),
        );
        s.altimeters = short.clone();
        match feasibility(&s) {
            Feasibility::Avoidable => assert!(avoidable, "top {top}, reach {reach}"),
            Feasibility::Unavoidable { reason, x } => {
                assert!(!avoidable, "top {top}, reach {reach}: {reason}");
                assert_eq!(x, 40.0);
                assert!(reason.contains("first echoed from x = 37.0 m"), "{reason}");
            }
        }
        // With 30 m ranges the same wall is seen 30 s ahead: avoidable.
        s.altimeters = Altimeters::default();
        assert_eq!(feasibility(&s), Feasibility::Avoidable);
    }
    // A wall 18 m tall seen 3 m ahead is far beyond the reach (≈ 3 m); unlimited thrust
    // climbs it.
    let mut s = base(mode, fin(-20.0, 40.0, -1.0, 5.0), -18.5, 1.0, Some(f));
    s.altimeters = short;
    assert!(matches!(feasibility(&s), Feasibility::Unavoidable { .. }));
    s.thrust_limit = None;
    assert_eq!(feasibility(&s), Feasibility::Avoidable);
}

#[test]
fn a_shoal_within_a_few_decimetres_of_the_surface_is_unavoidable() {
    let shoal = |top: f64| {
        Seabed::new(&[
            (0.0, -8.0),
            (40.0, -8.0),
            (45.0, top),
            (60.0, top),
            (65.0, -8.0),
        ])
        .unwrap()
    };
    let mode = Mode::Depth(DepthMode {
        z_d: -6.0,
        ..DepthMode::default()
    });
    let s = base(mode.clone(), shoal(-0.2), -6.0, 0.5, Some(400.0));
    match feasibility(&s) {
        Feasibility::Unavoidable { reason, x } => {
            assert_eq!(x, 45.0);
            assert!(reason.contains("surface"), "{reason}");
        }
        f => panic!("{f:?}"),
    }
    // 1 m below the surface there is room, and 40 m of sight to climb the 5 m.
    let s = base(mode, shoal(-1.0), -6.0, 0.5, Some(400.0));
    assert_eq!(feasibility(&s), Feasibility::Avoidable);
    // The same in altitude mode.
    let s = base(altitude(1.0), shoal(-0.15), -7.0, 0.5, Some(400.0));
    assert!(matches!(feasibility(&s), Feasibility::Unavoidable { x, .. } if x == 45.0));
}

#[test]
fn a_seabed_below_z_max_is_no_obstacle() {
    // Altitude mode over a trench below z_max = −15: the vehicle is expected to hold
    // z_max, which the seabed never reaches; nothing rises above the path.
    let trench = Seabed::new(&[(0.0, -12.0), (40.0, -12.0), (45.0, -25.0), (80.0, -25.0)]);
    let s = base(altitude(2.0), trench.unwrap(), -10.0, 0.5, Some(300.0));
    assert_eq!(feasibility(&s), Feasibility::Avoidable);
}

#[test]
fn a_campaign_is_the_same_on_any_number_of_threads() {
    let k = paper_k();
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| campaign(24, 5, &k, &|_| {}).unwrap())
    };
    let (a, b) = (on(1), on(2));
    assert_eq!(a, b);
    assert_eq!(a.runs, 24);
    // The counts agree with the runs, the failures are avoidable runs that failed.
    let failed = a
        .flights
        .iter()
        .filter(|r| r.avoidable() && r.failed())
        .count();
    assert_eq!(a.failures.len(), failed);
    assert!(a.collided + a.surfaced + a.z_max_violated + a.diverged >= failed);
    assert_eq!(
        a.unavoidable,
        a.flights.iter().filter(|r| !r.avoidable()).count()
    );
    // The worst seeds: avoidable runs, smallest minimum altitude first.
    let h: Vec<f64> = a
        .worst_seeds
        .iter()
        .map(|s| {
            let r = a.flights.iter().find(|r| r.seed == *s).unwrap();
            assert!(r.avoidable());
            r.min_altitude().unwrap()
        })
        .collect();
    assert!(h.windows(2).all(|w| w[0] <= w[1]), "{h:?}");
    assert!(h[0] <= a.min_altitude_quantiles.p01);
    // Run i is generate(run_seed(5, i)).
    assert_eq!(a.flights[3].seed, guidance::run_seed(5, 3));
    let c = generate(a.flights[3].seed, &k).unwrap();
    assert_eq!(c.features, a.flights[3].features);
}

#[test]
fn no_runs_is_an_error_naming_the_argument() {
    assert!(matches!(
        campaign(0, 1, &paper_k(), &|_| {}),
        Err(guidance::Error::Scenario { field: "runs", .. })
    ));
}

/// Generated cases that once failed, one per class the law was changed for (campaign
/// seeds 1–5, 10 000 runs each), each avoidable and now flown without touching the seabed
/// or the surface: descending onto a fin or a trench's far wall whose top is below the
/// forward ray (6761932729307142, 1370757831128030, 5219438881617439); a face measured
/// across a jump of the forward hit point (17263371959382: an outlier anchor on a 76°
/// flank); a pinnacle behind a trench's far wall taken for a slope (1398325508699988); a
/// 33 m climb at 1.18 m/s planned at the capability (2058332065136052); a narrow shoal
/// whose middle was taken below the top guard (8865788948442252); the vehicle sagging
/// below a free reference over a crest after a long climb (185396077650805,
/// 6368357125128068, 6912261755762764); passages 1–2 cm deeper than the hull, with
/// altimeter noise, crossed too low while the controller's slow mode held the vehicle
/// below its reference (4195854957272951, 6508722685096077); a fast descent from a shoal
/// onto a staircase whose next step, below the forward ray, the slant altimeter saw too
/// late to stop (2175538333023244, campaign seed 11; 1458493989455053, seed 16); a slow
/// descent onto a step whose top was 0.13 m below the vehicle, which went on down for the
/// loop's lag after the slant altimeter saw the face (8288452122246822, seed 16); a climb
/// towards a pinnacle 0.59 m below the surface stopped because the LH–LS line across a
/// trench's far wall predicted the echo, though the face it traced was a wall
/// (3220121808891769, seed 16).
#[test]
fn the_cases_that_taught_the_law_fly_safely() {
    let k = paper_k();
    let seeds = [
        6761932729307142u64,
        1370757831128030,
        5219438881617439,
        17263371959382,
        1398325508699988,
        2058332065136052,
        8865788948442252,
        185396077650805,
        6368357125128068,
        6912261755762764,
        4195854957272951,
        6508722685096077,
        2175538333023244,
        1458493989455053,
        8288452122246822,
        3220121808891769,
    ];
    for seed in seeds {
        let s = generate(seed, &k).unwrap().scenario;
        assert_eq!(feasibility(&s), Feasibility::Avoidable, "seed {seed}");
        let m = guidance::simulate(&s).unwrap().metrics;
        assert!(
            !m.collided && !m.surfaced && !m.z_max_violated,
            "seed {seed}: {m:?}"
        );
    }
}
