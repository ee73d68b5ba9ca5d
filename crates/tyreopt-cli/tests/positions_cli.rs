//! Per-position tyres in every command (`--tyre`, `--steer-tyre`, `--drive-tyre`/`--rear-tyre`,
//! `--trailer-tyre`, `--position`): each study's numbers are checked against `evaluate`'s JSON
//! for the same fitment, bad combinations exit 2 with one line naming the flag, and the tables
//! group their tyre columns under the positions.

use std::process::{Command, Output};

const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const TRACTOR: &str = "tractor-semitrailer-40t";
/// A tyre of the embedded catalogue, by name.
const WIDE: &str = "RegionLine 385/65 R22.5";

fn longhaul() -> String {
    format!("{REPO}/data/missions/longhaul.toml")
}

fn tyres_toml() -> String {
    format!("{REPO}/data/tyres.toml")
}

fn run_env(args: &[&str], cols: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tyreopt"))
        .args(args)
        .env("COLUMNS", cols)
        .output()
        .expect("runs")
}

fn run(args: &[&str]) -> Output {
    run_env(args, "100")
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).expect("JSON")
}

/// `evaluate --json` with the common flags and `extra`.
fn evaluate(extra: &[&str]) -> serde_json::Value {
    let m = longhaul();
    let mut a = vec!["evaluate", "--mission", &m, "--step-m", "200", "--json"];
    a.extend_from_slice(extra);
    json(&a)
}

/// The tyre of a report at a position.
fn tyre_at<'a>(r: &'a serde_json::Value, position: &str) -> &'a str {
    r["axles"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["position"] == position)
        .unwrap_or_else(|| panic!("no {position} axle in {}", r["axles"]))["tyre"]
        .as_str()
        .unwrap()
}

/// The same evaluation: costs, fuel and every axle's numbers.
fn same_numbers(a: &serde_json::Value, b: &serde_json::Value) {
    assert_eq!(a["cost"], b["cost"]);
    assert_eq!(a["fuel"], b["fuel"]);
    assert_eq!(a["axles"], b["axles"]);
    assert_eq!(a["feasible"], b["feasible"]);
}

/// Exit 2, one stderr line naming `flag`.
fn usage_error(args: &[&str], flag: &str) {
    let o = run(args);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains(flag), "{flag} not named: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(o.stdout.is_empty());
}

#[test]
fn compare_with_a_trailer_tyre_is_evaluate_with_each_tyre_on_the_tractor() {
    let m = longhaul();
    let c = json(&[
        "compare",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--trailer-tyre",
        WIDE,
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    let rows = c.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let t = tyre_at(r, "steer");
        assert_eq!(tyre_at(r, "drive"), t);
        assert_eq!(tyre_at(r, "trailer"), WIDE);
        let e = evaluate(&["--vehicle", TRACTOR, "--tyre", t, "--trailer-tyre", WIDE]);
        same_numbers(r, &e);
    }
}

#[test]
fn compare_at_one_position_keeps_the_first_tyre_elsewhere() {
    let m = longhaul();
    let tt = tyres_toml();
    let c = json(&[
        "compare",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--tyre",
        &tt,
        "--position",
        "drive",
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    let rows = c.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for r in rows {
        // the trailer keeps the first tyre (it does not follow the compared drive tyre)
        assert_eq!(tyre_at(r, "steer"), "Tyre 1");
        assert_eq!(tyre_at(r, "trailer"), "Tyre 1");
        let t = tyre_at(r, "drive");
        let e = evaluate(&[
            "--vehicle",
            TRACTOR,
            "--tyre",
            "Tyre 1",
            "--drive-tyre",
            t,
            "--trailer-tyre",
            "Tyre 1",
        ]);
        same_numbers(r, &e);
    }
    // --baseline names the compared tyre
    let s = ok(&[
        "compare",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--tyre",
        &tt,
        "--position",
        "drive",
        "--step-m",
        "200",
        "--baseline",
        "Tyre 2",
    ]);
    assert!(s.contains("savings against Tyre 2"), "{s}");
}

#[test]
fn compare_with_a_steer_tyre_on_the_rigid_varies_the_drive_tyre() {
    let m = longhaul();
    let c = json(&[
        "compare",
        "--mission",
        &m,
        "--steer-tyre",
        WIDE,
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    for r in c.as_array().unwrap() {
        assert_eq!(tyre_at(r, "steer"), WIDE);
        let t = tyre_at(r, "drive");
        same_numbers(r, &evaluate(&["--tyre", t, "--steer-tyre", WIDE]));
    }
}

/// The first tyre of data/tyres.toml at another pressure, as its own file.
fn tyre1_at(kpa: f64, tag: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(tyres_toml()).unwrap();
    let first = text.split("[[tyre]]").nth(1).unwrap();
    let first = first.replace("pressure_kpa = 800.0", &format!("pressure_kpa = {kpa:.1}"));
    assert!(first.contains(&format!("pressure_kpa = {kpa:.1}")));
    let p = std::env::temp_dir().join(format!(
        "tyreopt-positions-{}-{tag}.toml",
        std::process::id()
    ));
    std::fs::write(&p, format!("[[tyre]]{first}")).unwrap();
    p
}

/// The sweep's total cost column at its one value.
fn sweep_total(args: &[&str]) -> f64 {
    let s = ok(args);
    let mut lines = s.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = head
        .iter()
        .position(|h| *h == "total_cost_per_100km")
        .unwrap();
    row[i].parse().unwrap()
}

#[test]
fn sweep_a_tyre_parameter_at_one_position() {
    let m = longhaul();
    let p = tyre1_at(700.0, "sweep");
    let ps = p.to_str().unwrap();
    let sweep = |pos: Option<&str>| {
        let mut a = vec![
            "sweep",
            "--param",
            "pressure",
            "--from",
            "700",
            "--to",
            "700",
            "--steps",
            "1",
            "--mission",
            &m,
            "--step-m",
            "200",
        ];
        if let Some(pos) = pos {
            a.extend(["--position", pos]);
        }
        sweep_total(&a)
    };
    let cost = |r: &serde_json::Value| r["cost"]["total_per_100km"].as_f64().unwrap();
    // drive only: Tyre 1 at 800 kPa on the steer axle, at 700 kPa on the drive axle
    let drive = evaluate(&["--drive-tyre", ps]);
    assert_eq!(sweep(Some("drive")), cost(&drive));
    // every position (the default): Tyre 1 at 700 kPa everywhere
    let all = evaluate(&["--tyre", ps]);
    assert_eq!(sweep(None), cost(&all));
    assert_ne!(cost(&drive), cost(&all));
    // the tractor's trailer alone
    let t = sweep_total(&[
        "sweep",
        "--param",
        "pressure",
        "--from",
        "700",
        "--to",
        "700",
        "--steps",
        "1",
        "--mission",
        &m,
        "--step-m",
        "200",
        "--vehicle",
        TRACTOR,
        "--position",
        "trailer",
    ]);
    let e = evaluate(&["--vehicle", TRACTOR, "--trailer-tyre", ps]);
    assert_eq!(t, cost(&e));
    let _ = std::fs::remove_file(&p);
}

#[test]
fn select_with_a_trailer_tyre_ranks_the_tractor_tyres() {
    let m = longhaul();
    let v = json(&[
        "select",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--trailer-tyre",
        WIDE,
        "--top",
        "2",
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        assert_eq!(r["trailer"], WIDE);
        assert_eq!(r["front"], r["rear"]);
        let e = evaluate(&[
            "--vehicle",
            TRACTOR,
            "--tyre",
            r["front"].as_str().unwrap(),
            "--trailer-tyre",
            WIDE,
        ]);
        assert_eq!(r["total_per_100km"], e["cost"]["total_per_100km"]);
    }
    // --fitment keeps the given trailer tyre
    let f = json(&[
        "select",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--trailer-tyre",
        WIDE,
        "--fitment",
        "--keep",
        "1",
        "--top",
        "3",
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    assert!(f.as_array().unwrap().iter().all(|r| r["trailer"] == WIDE));
}

#[test]
fn optimize_designs_the_trailer_tyre_only() {
    let m = longhaul();
    let v = json(&[
        "optimize",
        "--vehicle",
        TRACTOR,
        "--mission",
        &m,
        "--position",
        "trailer",
        "--starts",
        "2",
        "--max-evals",
        "20",
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    assert_eq!(v["positions"], serde_json::json!(["trailer"]));
    let r = &v["report"];
    assert_eq!(tyre_at(r, "steer"), "Tyre 1");
    assert_eq!(tyre_at(r, "drive"), "Tyre 1");
    assert_eq!(tyre_at(r, "trailer"), "optimum");
    // the catalogue comparison runs at the same position
    let best = v["best_catalogue"]["name"].as_str().unwrap();
    assert!(best.starts_with("Tyre 1 + Tyre 1 + "), "{best}");
}

#[test]
fn fleet_keeps_a_given_tyre() {
    let m = longhaul();
    let v = json(&[
        "fleet",
        "--mission",
        &m,
        "--steer-tyre",
        "Tyre 2",
        "--step-m",
        "200",
        "--format",
        "json",
    ]);
    let f = v["fleet_tyre"].as_str().unwrap();
    assert!(f.starts_with("Tyre 2 + "), "{f}");
    // the fleet fitment on its one mission is evaluate's
    let drive = f.rsplit(" + ").next().unwrap();
    let e = evaluate(&["--tyre", drive, "--steer-tyre", "Tyre 2"]);
    assert_eq!(
        v["fleet_tyre_total_per_100km"],
        e["cost"]["total_per_100km"]
    );
}

#[test]
fn senseless_combinations_are_one_line_usage_errors() {
    let tt = tyres_toml();
    for cmd in [
        "evaluate", "compare", "select", "sweep", "optimize", "fleet",
    ] {
        let mut a = vec![cmd, "--trailer-tyre", tt.as_str()];
        if cmd == "sweep" {
            a.extend(["--param", "pressure"]);
        }
        usage_error(&a, "--trailer-tyre");
    }
    for cmd in ["compare", "select", "optimize"] {
        usage_error(&[cmd, "--position", "trailer"], "--position trailer");
        usage_error(
            &[cmd, "--position", "steer", "--steer-tyre", "Tyre 2"],
            "--steer-tyre",
        );
    }
    usage_error(
        &["sweep", "--param", "pressure", "--position", "trailer"],
        "--position trailer",
    );
    usage_error(
        &["sweep", "--param", "payload", "--position", "drive"],
        "--position drive",
    );
    // every position fixed: nothing left to compare
    usage_error(
        &[
            "compare",
            "--steer-tyre",
            "Tyre 2",
            "--drive-tyre",
            "Tyre 3",
        ],
        "--steer-tyre, --drive-tyre",
    );
    usage_error(&["select", "--pairs", "--steer-tyre", "Tyre 2"], "--pairs");
    usage_error(&["compare", "--position", "axle"], "--position");
}

#[test]
fn tables_group_the_tyre_columns_by_position() {
    let m = longhaul();
    let wide = |args: &[&str]| {
        let o = run_env(args, "400");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let tractor = ["--vehicle", TRACTOR, "--mission", &m, "--step-m", "200"];
    let rigid = ["--mission", &m, "--step-m", "200"];
    for cmd in ["compare", "select"] {
        let mut a = vec![cmd];
        a.extend(tractor);
        let s = wide(&a);
        // the header: each position's label over its columns, in order
        let head = s
            .lines()
            .find(|l| l.contains("STEER"))
            .unwrap_or_else(|| panic!("{s}"));
        let (st, dr, tr) = (
            head.find("STEER").unwrap(),
            head.find("DRIVE").unwrap(),
            head.find("TRAILER").unwrap(),
        );
        assert!(st < dr && dr < tr, "{head}");
        let names = s.lines().find(|l| l.contains("RRC")).unwrap();
        assert_eq!(names.matches("RRC").count(), 3, "{names}");
        assert_eq!(names.matches("life").count(), 3, "{names}");
        assert_eq!(names.matches("tyre cost").count(), 3, "{names}");
        let mut a = vec![cmd];
        a.extend(rigid);
        let s = wide(&a);
        assert!(s.contains("STEER") && s.contains("DRIVE"), "{s}");
        assert!(!s.contains("TRAILER"), "{s}");
        // narrow terminals still fit, every position still named
        for cols in ["100", "80"] {
            let mut a = vec![cmd];
            a.extend(tractor);
            let o = run_env(&a, cols);
            let s = String::from_utf8(o.stdout).unwrap();
            let w: usize = cols.parse().unwrap();
            assert!(s.lines().all(|l| l.chars().count() <= w), "{s}");
            for p in ["steer", "drive", "trailer"] {
                assert!(s.to_lowercase().contains(p), "{p} at {cols}: {s}");
            }
        }
    }
    // evaluate: one row (or column) per position
    let mut a = vec!["evaluate", "--trailer-tyre", WIDE];
    a.extend(tractor);
    let s = wide(&a);
    for p in ["steer", "drive", "trailer"] {
        assert!(
            s.lines().any(|l| l.contains(&format!("│ {p} "))),
            "{p}: {s}"
        );
    }
    assert!(s.contains(WIDE), "{s}");
}
