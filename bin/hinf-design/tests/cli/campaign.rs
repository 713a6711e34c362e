//! `hinf-design campaign`: a few hundred generated runs (the JSON's keys and counts, the
//! same on one thread and two), a case replayed through its scenario file, the report, and
//! bad arguments.

use super::common::{run, scratch};
use assert_cmd::Command;
use serde_json::Value;

fn campaign(args: &[&str], threads: &str) -> Value {
    let out = Command::cargo_bin("hinf-design")
        .unwrap()
        .arg("campaign")
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    serde_json::from_slice(&out.stdout).unwrap()
}

fn count(v: &Value, key: &str) -> u64 {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

#[test]
fn three_hundred_runs_give_the_same_counts_on_one_thread_and_two() {
    let args = ["--runs", "300", "--seed", "11", "--json"];
    let (a, b) = (campaign(&args, "1"), campaign(&args, "2"));
    assert_eq!(a, b);
    assert_eq!(count(&a, "runs"), 300);
    let failures = a["failures"].as_array().unwrap();
    let unavoidable = a["unavoidable_runs"].as_array().unwrap();
    assert_eq!(count(&a, "unavoidable") as usize, unavoidable.len());
    // Every avoidable failure is listed, and counted under what it did: none (the 27
    // unavoidable runs, passages narrower than the hull or climbs too short, apart).
    let collided = failures.iter().filter(|f| f["collided"] == true).count();
    assert_eq!(count(&a, "collided") as usize, collided);
    assert!(count(&a, "surfaced") + count(&a, "z_max_violated") <= failures.len() as u64);
    assert!(failures.is_empty(), "{failures:?}");
    assert_eq!(count(&a, "unavoidable"), 27);
    for u in unavoidable {
        assert!(u["reason"].as_str().is_some_and(|r| !r.is_empty()), "{u}");
    }
    let q = &a["min_altitude_quantiles"];
    let (p01, p05, p50) = (q["p01"].as_f64(), q["p05"].as_f64(), q["p50"].as_f64());
    assert!(p01 <= p05 && p05 <= p50, "{q}");
    assert!(a["worst_seeds"].as_array().unwrap().len() == 10);
    // Every feature is flown (300 runs of 1–3 of 8 features: ≈ 75 each).
    for (name, n) in a["features"].as_object().unwrap() {
        assert!(n.as_u64().unwrap() > 30, "{name}: {n}");
    }
}

#[test]
fn a_case_replays_through_its_scenario_file() {
    let worst = campaign(&["--runs", "20", "--seed", "2", "--json"], "2");
    let seed = worst["worst_seeds"][0].as_u64().unwrap().to_string();
    let file = scratch("campaign_case.json");
    let f = file.display().to_string();
    let case = campaign(&["--case", &seed, "--out", &f, "--json"], "2");
    assert_eq!(case["case"]["seed"].as_u64().unwrap().to_string(), seed);
    let (code, out, err) = run(&["simulate", "--scenario", &f, "--json"]);
    assert_eq!(code, 0, "{err}");
    let sim: Value = serde_json::from_str(&out).unwrap();
    for key in [
        "min_altitude",
        "deepest_z",
        "shallowest_z",
        "peak_thrust",
        "collided",
    ] {
        assert_eq!(sim[key], case[key], "{key}");
    }
}

#[test]
fn the_report_has_the_summary_the_altitudes_and_the_worst_runs() {
    let dir = scratch("campaign_report");
    let d = dir.display().to_string();
    let (code, out, err) = run(&["campaign", "--runs", "12", "--report", &d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("12 generated runs"), "{out}");
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(index.contains("min_altitude.svg") && index.contains("worst1/trajectory.svg"));
    assert!(dir.join("worst3/trajectory.svg").exists());
}

#[test]
fn bad_arguments_exit_2_naming_them() {
    for (args, name) in [
        (&["campaign", "--runs", "0"][..], "--runs"),
        (&["campaign", "--runs", "many"][..], "--runs"),
        (&["campaign", "--seed", "-3"][..], "--seed"),
        (&["campaign", "--out", "s.json"][..], "--case"),
        (&["campaign", "--case", "3", "--runs", "5"][..], "--runs"),
        (
            &["simulate", "--campaign-seed", "3", "--scenario", "s.json"][..],
            "--scenario",
        ),
        (
            &["simulate", "--campaign-seed", "3", "--monte-carlo", "5"][..],
            "--monte-carlo",
        ),
        (&["simulate", "--campaign-seed", "x"][..], "--campaign-seed"),
    ] {
        let (code, _, err) = run(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
    }
}
