//! Harder seabeds than the paper's, flown with look-ahead: vertical steps, steep slopes at
//! up to 1 m/s, narrow trenches, shoals near the surface, noisy altimeters with outliers.

use guidance::*;

use crate::common::lookahead_scenario;

fn fly(mode: Mode, seabed: &[(f64, f64)], speed: f64, noise: sensors::Noise) -> Metrics {
    let length = seabed.last().unwrap().0 + 10.0;
    let mut s = lookahead_scenario(
        mode,
        Seabed::new(seabed).unwrap(),
        -0.5,
        speed,
        length / speed,
    );
    s.noise = noise;
    simulate(&s).unwrap().metrics
}

fn seabeds() -> Vec<(&'static str, Vec<(f64, f64)>)> {
    vec![
        (
            "step up 6 m",
            vec![(0.0, -12.0), (40.0, -12.0), (40.0, -6.0), (90.0, -6.0)],
        ),
        (
            "step down and up",
            vec![
                (0.0, -8.0),
                (30.0, -8.0),
                (30.0, -14.0),
                (50.0, -14.0),
                (50.0, -5.0),
                (100.0, -5.0),
            ],
        ),
        (
            "45° slope",
            vec![(0.0, -14.0), (30.0, -14.0), (40.0, -4.0), (70.0, -4.0)],
        ),
        (
            "60° wall",
            vec![(0.0, -14.0), (30.0, -14.0), (35.0, -5.0), (70.0, -5.0)],
        ),
        (
            "narrow trench",
            vec![
                (0.0, -6.0),
                (30.0, -6.0),
                (30.0, -14.0),
                (32.0, -14.0),
                (32.0, -6.0),
                (80.0, -6.0),
            ],
        ),
        (
            "narrow ridge",
            vec![
                (0.0, -12.0),
                (30.0, -12.0),
                (30.0, -4.0),
                (31.0, -4.0),
                (31.0, -12.0),
                (80.0, -12.0),
            ],
        ),
        (
            "shoal near the surface",
            vec![
                (0.0, -10.0),
                (30.0, -10.0),
                (40.0, -1.6),
                (45.0, -1.6),
                (55.0, -10.0),
                (90.0, -10.0),
            ],
        ),
        (
            "saw teeth",
            vec![
                (0.0, -10.0),
                (10.0, -10.0),
                (15.0, -6.0),
                (20.0, -10.0),
                (25.0, -6.0),
                (30.0, -10.0),
                (35.0, -6.0),
                (40.0, -10.0),
                (80.0, -10.0),
            ],
        ),
    ]
}

#[test]
fn look_ahead_survives_hard_seabeds() {
    let modes = [
        ("depth −5", Mode::Depth(DepthMode::default())),
        (
            "depth −9",
            Mode::Depth(DepthMode {
                z_d: -9.0,
                ..DepthMode::default()
            }),
        ),
        (
            "altitude 2 m",
            Mode::Altitude(AltitudeMode {
                z_max: -13.0,
                ..AltitudeMode::default()
            }),
        ),
    ];
    let noises = [
        sensors::Noise::default(),
        sensors::Noise {
            depth_std: 0.02,
            altimeter_std: 0.05,
            outlier_rate: 0.05,
            seed: 7,
        },
    ];
    let mut failures = Vec::new();
    for (sname, bed) in seabeds() {
        for (mname, mode) in &modes {
            for speed in [0.5, 1.0] {
                for (k, noise) in noises.iter().enumerate() {
                    let m = fly(mode.clone(), &bed, speed, noise.clone());
                    let ok = !m.collided && !m.surfaced && !m.z_max_violated;
                    println!("{sname:24} {mname:12} u = {speed} noise {k}: min h {:6.3} at {:5.1}  z ∈ [{:6.2}, {:6.2}] {}", m.min_altitude, m.min_altitude_x, m.deepest_z, m.shallowest_z, if ok { "" } else { "FAIL" });
                    if !ok {
                        failures.push(format!("{sname} / {mname} / {speed} / noise {k}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
