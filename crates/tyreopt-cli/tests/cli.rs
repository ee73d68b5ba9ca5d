//! CLI tests of the scenario commands (compare, evaluate, bench, rrc, wear): the real `tyreopt`
//! binary, happy paths checked against independent values (the input files' own numbers, energy
//! balances, closed forms, the RBF interpolation property), and the bad-input contract: exit code
//! 2, exactly one stderr line `tyreopt: error: ...` naming the file (and line) or the field, no
//! panic, and no output file left behind. The study commands are covered in `study_cli.rs`.
//!
//! Fixtures: `tests/fixtures/` (small roads, broken tyre files, a short engine map); truck files
//! are derived at run time from `data/truck.toml` by one textual change each.
//!
//! Each bad-input test states the contract: exit 2, one line naming the file/line or field, no output left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures");

fn repo(rel: &str) -> PathBuf {
    Path::new(REPO).join(rel)
}

fn fixture(name: &str) -> String {
    Path::new(FIXTURES).join(name).display().to_string()
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tyreopt"))
        .args(args)
        .output()
        .expect("run tyreopt")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Run and require success; return stdout.
fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?} failed ({:?}): {}",
        o.status.code(),
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    stdout(&o)
}

/// Run and parse stdout as JSON.
fn ok_json(args: &[&str]) -> serde_json::Value {
    let s = ok(args);
    serde_json::from_str(&s).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {s}"))
}

fn num(v: &serde_json::Value, path: &str) -> f64 {
    let mut x = v;
    for k in path.split('.') {
        x = &x[k];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{path} is not a number: {x}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// The bad-input contract: exit code 2, nothing on stdout, exactly one stderr line that starts
/// `tyreopt: error:`, no panic, and every `needle` in that line. Returns the line.
fn input_error(args: &[&str], needles: &[&str]) -> String {
    let o = run(args);
    let e = stderr(&o);
    assert!(!e.contains("panicked"), "{args:?} panicked: {e}");
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: exit code; stderr {e:?}"
    );
    assert!(o.stdout.is_empty(), "{args:?}: stdout {:?}", stdout(&o));
    let e = e.trim_end_matches('\n');
    assert_eq!(e.lines().count(), 1, "{args:?}: one stderr line, got {e:?}");
    assert!(e.starts_with("tyreopt: error: "), "{args:?}: {e:?}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: {e:?} should name {n:?}");
    }
    e.to_string()
}

/// A fresh, unique temporary folder (created; removed on drop).
struct Tmp(PathBuf);
impl Tmp {
    fn new(tag: &str) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "tyreopt-cli-test-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("create temp dir");
        Tmp(p)
    }
    fn join(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
    fn write(&self, name: &str, text: &str) -> String {
        let p = self.join(name);
        std::fs::write(&p, text).expect("write fixture");
        p
    }
    /// File names in the folder, sorted.
    fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .expect("read temp dir")
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .to_string()
            })
            .collect();
        v.sort();
        v
    }
}
impl Drop for Tmp {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `data/truck.toml` with `from` replaced by `to` (which must occur exactly once).
fn truck_variant(from: &str, to: &str) -> String {
    let t = std::fs::read_to_string(repo("data/truck.toml")).expect("data/truck.toml");
    assert_eq!(t.matches(from).count(), 1, "{from:?} in data/truck.toml");
    t.replacen(from, to, 1)
}

/// A numeric value `key = VALUE` from a flat TOML text (first occurrence).
fn toml_number(text: &str, key: &str) -> f64 {
    text.lines()
        .find_map(|l| {
            let (k, v) = l.split_once('=')?;
            (k.trim() == key).then(|| v.trim().parse::<f64>().ok())?
        })
        .unwrap_or_else(|| panic!("{key} not found"))
}

/// Rows of a CSV file (header skipped, `#` comment lines skipped), as strings.
fn csv_rows(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let text = text.trim_start_matches('\u{feff}');
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter()
        .map(|r| {
            r[i].parse::<f64>()
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Happy paths: compare
// ---------------------------------------------------------------------------------------------

#[test]
fn compare_table_lists_three_tyres_on_both_roads() {
    let s = ok(&["compare"]);
    for t in ["Tyre 1", "Tyre 2", "Tyre 3"] {
        // Per road: the row's name, and the tyre under the steer and drive positions.
        assert!(s.matches(t).count() >= 6, "{t} in\n{s}");
    }
    for r in ["LongHaul", "RegionalDelivery"] {
        assert!(s.contains(r), "{r} in\n{s}");
    }
}

/// The nine energy sinks that add up to the engine's positive work (`tyre_slip` is an
/// informational part of `driveline_loss`, so it is left out).
const SINKS: [&str; 11] = [
    "roll_steer",
    "roll_drive",
    "roll_trailer",
    "air",
    "grade",
    "inertia",
    "brake",
    "engine_drag",
    "driveline_loss",
    "retarder",
    "aux",
];

#[test]
fn compare_json_six_reports_with_energy_balance_and_cost_arithmetic() {
    let truck = std::fs::read_to_string(repo("data/truck.toml")).unwrap();
    let curb_kg = toml_number(&truck, "curb_mass_kg");
    let v = ok_json(&["compare", "--format", "json"]);
    let a = v.as_array().expect("array");
    assert_eq!(a.len(), 6);
    let mut seen = Vec::new();
    for r in a {
        seen.push(format!(
            "{}@{}",
            r["subject"]["tyre"].as_str().unwrap(),
            r["subject"]["road"].as_str().unwrap()
        ));
        let fuel = num(r, "fuel.l_per_100km");
        assert!((15.0..=40.0).contains(&fuel), "fuel {fuel}");
        // Energy balance: positive engine work = the sinks (energies in kWh).
        let e = &r["energy_kwh"];
        let sum: f64 = SINKS.iter().map(|k| num(e, k)).sum();
        let engine = num(e, "engine_positive");
        assert!(
            close(engine, sum, 1e-6),
            "engine_positive {engine} vs sinks {sum}"
        );
        // tyre_slip is part of driveline_loss.
        assert!(num(e, "tyre_slip") >= 0.0 && num(e, "tyre_slip") < num(e, "driveline_loss"));
        // Litres over distance, fuel price times consumption, total = fuel + tyres.
        let d_km = num(r, "distance_km");
        assert!(close(num(r, "fuel.litres") / d_km * 100.0, fuel, 1e-9));
        let price = num(r, "cost.fuel_price_per_l");
        assert!(close(num(r, "cost.fuel_per_100km"), fuel * price, 1e-9));
        assert!(close(
            num(r, "cost.total_per_100km"),
            num(r, "cost.fuel_per_100km") + num(r, "cost.tyre_per_100km"),
            1e-9
        ));
        // Gross mass = curb + payload + the fitment's tyre mass over the 6 × 62 kg the curb
        // includes = front + rear axle loads.
        let m = num(r, "subject.mass_kg");
        let tyre_kg = num(r, "subject.tyre_data.front.mass_kg");
        assert!(close(
            m,
            curb_kg + num(r, "subject.payload_kg") + 6.0 * (tyre_kg - 62.0),
            1e-12
        ));
        assert!(close(
            m,
            num(r, "subject.front_axle_kg") + num(r, "subject.rear_axle_kg"),
            1e-9
        ));
    }
    seen.sort();
    let mut want = Vec::new();
    for t in ["Tyre 1", "Tyre 2", "Tyre 3"] {
        for road in ["LongHaul", "RegionalDelivery"] {
            want.push(format!("{t}@{road}"));
        }
    }
    want.sort();
    assert_eq!(seen, want);
}

#[test]
fn compare_csv_has_a_header_and_six_rows_matching_json() {
    let s = ok(&["compare", "--format", "csv"]);
    let mut rd = csv::Reader::from_reader(s.as_bytes());
    let header = rd.headers().expect("header").clone();
    let i = header
        .iter()
        .position(|h| h == "fuel.l_per_100km")
        .expect("fuel.l_per_100km column");
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.expect("CSV row")).collect();
    assert_eq!(rows.len(), 6);
    // Same numbers as the JSON output (same row order).
    let json = ok_json(&["compare", "--format", "json"]);
    for (row, r) in rows.iter().zip(json.as_array().unwrap()) {
        assert_eq!(row.len(), header.len());
        let f: f64 = row[i].parse().unwrap();
        assert!(close(f, num(r, "fuel.l_per_100km"), 1e-12), "{f}");
    }
}

// ---------------------------------------------------------------------------------------------
// Happy paths: evaluate
// ---------------------------------------------------------------------------------------------

#[test]
fn evaluate_default_text_and_json_agree() {
    let v = ok_json(&["evaluate", "--json"]);
    assert_eq!(v["subject"]["tyre"], "Tyre 1");
    assert_eq!(v["subject"]["road"], "LongHaul");
    // The text is for people: `Fuel  22.41 L/100 km (…)`, rounded to 0.01 L/100 km.
    let text = ok(&["evaluate"]);
    let line = text
        .lines()
        .find(|l| l.split_whitespace().next() == Some("Fuel"))
        .expect("fuel line in text output");
    let mut words = line.split_whitespace().skip(1);
    let f: f64 = words.next().unwrap().parse().unwrap();
    assert_eq!(words.next(), Some("L/100"), "{line}");
    assert!(
        (f - num(&v, "fuel.l_per_100km")).abs() <= 0.005 + 1e-12,
        "{line}"
    );
}

#[test]
fn evaluate_trace_csv_matches_the_cycle_and_the_report() {
    let t = Tmp::new("trace");
    let trace = t.join("trace.csv");
    let r = ok_json(&["evaluate", "--json", "--trace", &trace]);
    assert_eq!(t.names(), vec!["trace.csv".to_string()], "no temp files");
    let (h, rows) = csv_rows(&trace);
    let s = column(&h, &rows, "distance_m");
    let time = column(&h, &rows, "time_s");
    // The LongHaul cycle's own last <s> and total <stop> time.
    let (vh, vrows) = csv_rows(
        repo("data/vecto/mission-cycles/LongHaul.vdri")
            .to_str()
            .unwrap(),
    );
    let end_m = *column(&vh, &vrows, "<s>").last().unwrap();
    let last_stop_s: f64 = *column(&vh, &vrows, "<stop>").last().unwrap();
    assert!((s.last().unwrap() - end_m).abs() < 1e-3, "{:?}", s.last());
    assert!((end_m - 100185.0).abs() < 1e-9);
    assert!(close(num(&r, "distance_km") * 1000.0, end_m, 1e-9));
    assert!(time.windows(2).all(|w| w[1] > w[0]), "time increasing");
    assert!(s.windows(2).all(|w| w[1] > w[0]), "distance increasing");
    // The trace's clock includes the stops: duration = its last time + a stop at the very end.
    assert!(close(
        num(&r, "duration_s"),
        time.last().unwrap() + last_stop_s,
        1e-9
    ));
    // Per-step energies add up to the report's (J → kWh); braking and driveline losses
    // happen only while driving.
    for (k, col) in [("brake", "brake_j"), ("driveline_loss", "driveline_loss_j")] {
        let sum: f64 = column(&h, &rows, col).iter().sum::<f64>() / 3.6e6;
        assert!(close(sum, num(&r, &format!("energy_kwh.{k}")), 1e-6), "{k}");
    }
    // Auxiliaries run for the whole duration at the truck's aux power (data/truck.toml).
    let truck = std::fs::read_to_string(repo("data/truck.toml")).unwrap();
    let aux_kw = toml_number(&truck, "aux_power_kw");
    assert!(close(
        num(&r, "energy_kwh.aux"),
        aux_kw * num(&r, "duration_s") / 3600.0,
        1e-9
    ));
}

#[test]
fn evaluate_road_csv_reports_the_roads_length() {
    let road = fixture("road_small.csv");
    let (h, rows) = csv_rows(&road);
    let end_m = *column(&h, &rows, "distance_m").last().unwrap();
    let r = ok_json(&["evaluate", "--json", "--road", &road]);
    assert!(close(num(&r, "distance_km") * 1000.0, end_m, 1e-9));
    assert_eq!(r["subject"]["road"], "road_small");
    let fuel = num(&r, "fuel.l_per_100km");
    assert!(fuel.is_finite() && fuel > 0.0);
    // Duration at least the standing time plus the road at its highest target speed.
    let vmax = column(&h, &rows, "speed_kmh")
        .into_iter()
        .fold(0.0, f64::max);
    let stops: f64 = column(&h, &rows, "stop_s").iter().sum();
    assert!(num(&r, "duration_s") > stops + end_m / (vmax / 3.6));
}

#[test]
fn evaluate_vdri_road_reports_the_cycles_length() {
    let road = fixture("cycle_small.vdri");
    let (h, rows) = csv_rows(&road);
    let end_m = *column(&h, &rows, "<s>").last().unwrap();
    let r = ok_json(&["evaluate", "--json", "--road", &road]);
    assert!(close(num(&r, "distance_km") * 1000.0, end_m, 1e-9));
    assert_eq!(r["subject"]["road"], "cycle_small");
    assert!(num(&r, "fuel.l_per_100km") > 0.0);
}

#[test]
fn evaluate_empty_solid_load_weighs_the_curb_mass_and_uses_less_fuel() {
    let truck = std::fs::read_to_string(repo("data/truck.toml")).unwrap();
    let curb_kg = toml_number(&truck, "curb_mass_kg");
    let args = ["evaluate", "--json", "--step-m", "50"];
    let full = ok_json(&args);
    let empty = ok_json(&[&args[..], &["--payload-kg", "0", "--load", "solid"]].concat());
    assert_eq!(empty["subject"]["load_type"], "solid");
    assert_eq!(num(&empty, "subject.payload_kg"), 0.0);
    assert!(close(num(&empty, "subject.mass_kg"), curb_kg, 1e-12));
    assert!(num(&empty, "fuel.l_per_100km") < num(&full, "fuel.l_per_100km"));
}

#[test]
fn evaluate_constant_speed_drives_at_that_speed() {
    let r = ok_json(&[
        "evaluate",
        "--json",
        "--step-m",
        "50",
        "--constant-speed-kmh",
        "60",
    ]);
    let v = num(&r, "mean_speed_kmh");
    assert!((v - 60.0).abs() < 0.1, "mean speed {v}");
    // Mean speed is distance over driving time.
    assert!(close(
        v,
        num(&r, "distance_km") / (num(&r, "duration_s") / 3600.0),
        0.01
    ));
}

#[test]
fn evaluate_declared_rrc_model_uses_the_label_value() {
    let r = ok_json(&[
        "evaluate",
        "--json",
        "--step-m",
        "50",
        "--rrc-model",
        "declared",
    ]);
    assert_eq!(r["rrc"]["model"], "declared");
    // Tyre 1's label: 6.0 kg/t (data/tyres.toml) = 0.0060; VECTO's load law moves it a little.
    let tyres = std::fs::read_to_string(repo("data/tyres.toml")).unwrap();
    let label = toml_number(&tyres, "declared_rrc_kg_per_t") / 1000.0;
    for k in ["rrc.front_mean", "rrc.rear_mean"] {
        let c = num(&r, k);
        assert!(close(c, label, 0.05), "{k} {c} vs label {label}");
    }
    let s = ok_json(&[
        "evaluate",
        "--json",
        "--step-m",
        "50",
        "--rrc-model",
        "surrogate",
    ]);
    assert_eq!(s["rrc"]["model"], "surrogate");
    assert_ne!(num(&r, "fuel.l_per_100km"), num(&s, "fuel.l_per_100km"));
    // The default: the label anchored by the surrogate.
    let a = ok_json(&["evaluate", "--json", "--step-m", "50"]);
    assert_eq!(a["rrc"]["model"], "anchored");
}

// ---------------------------------------------------------------------------------------------
// Happy paths: bench, rrc, wear
// ---------------------------------------------------------------------------------------------

#[test]
fn bench_json_has_the_documented_keys_and_consistent_timings() {
    let b = ok_json(&["bench", "--json", "--seconds", "0.2"]);
    let eps = num(&b, "evaluations_per_s");
    let us = num(&b, "us_per_evaluate");
    let ns = num(&b, "ns_per_step");
    let steps = num(&b, "steps");
    assert!(eps > 0.0 && us > 0.0 && ns > 0.0);
    assert!(close(eps * us, 1e6, 1e-6), "{eps} evals/s × {us} µs");
    assert!(
        close(ns * steps / 1000.0, us, 1e-6),
        "{ns} ns × {steps} steps"
    );
    // The same scenario as `evaluate`: as many steps as trace rows.
    let t = Tmp::new("bench");
    let trace = t.join("t.csv");
    ok(&["evaluate", "--trace", &trace]);
    let (_, rows) = csv_rows(&trace);
    assert_eq!(steps as usize, rows.len());
}

#[test]
fn rrc_fit_reports_all_samples_and_a_small_loocv_error() {
    let samples = repo("data/rrc/reference_samples.csv");
    let samples = samples.to_str().unwrap();
    let (_, rows) = csv_rows(samples);
    let s = ok(&["rrc", "fit", "--samples", samples]);
    let n_line = s
        .lines()
        .find(|l| l.starts_with("samples:"))
        .expect("samples line");
    let n: usize = n_line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert_eq!(n, rows.len());
    let loocv = s
        .lines()
        .find(|l| l.starts_with("LOOCV:"))
        .expect("LOOCV line");
    let rms: f64 = loocv.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!(rms > 0.0 && rms < 5.0, "LOOCV RMS {rms} %");
    assert!(s.contains("held-out:"));
}

/// The surrogate is an RBF interpolation of its samples (thesis §2.2): predicting at a sample
/// point returns that sample's RRC.
#[test]
fn rrc_predict_reproduces_reference_samples_by_flags_and_points() {
    let samples = repo("data/rrc/reference_samples.csv");
    let (h, rows) = csv_rows(samples.to_str().unwrap());
    assert_eq!(
        h,
        [
            "load_lbs",
            "speed_kmh",
            "pressure_psi",
            "diameter_mm",
            "width_mm",
            "groove_mm",
            "rrc"
        ]
    );
    let r0 = &rows[0];
    let s = ok(&[
        "rrc",
        "predict",
        "--load-lbs",
        &r0[0],
        "--speed-kmh",
        &r0[1],
        "--pressure-psi",
        &r0[2],
        "--diameter-mm",
        &r0[3],
        "--width-mm",
        &r0[4],
        "--groove-mm",
        &r0[5],
    ]);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 2, "{s}");
    assert!(lines[0].starts_with("load_lbs,") && lines[0].contains(",rrc"));
    let rrc_i = lines[0].split(',').position(|c| c == "rrc").unwrap();
    let got: f64 = lines[1].split(',').nth(rrc_i).unwrap().parse().unwrap();
    let want: f64 = r0[6].parse().unwrap();
    assert!(close(got, want, 1e-6), "{got} vs sample {want}");

    // --points: three sample rows (first, middle, last) in one file.
    let t = Tmp::new("points");
    let picks = [0, rows.len() / 2, rows.len() - 1];
    let mut text = String::from("load_lbs,speed_kmh,pressure_psi,diameter_mm,width_mm,groove_mm\n");
    for &i in &picks {
        text.push_str(&rows[i][..6].join(","));
        text.push('\n');
    }
    let pts = t.write("points.csv", &text);
    let s = ok(&["rrc", "predict", "--points", &pts]);
    let mut lines = s.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let ri = head.iter().position(|c| *c == "rrc").unwrap();
    let out: Vec<&str> = lines.collect();
    assert_eq!(out.len(), picks.len());
    for (line, &i) in out.iter().zip(&picks) {
        let got: f64 = line.split(',').nth(ri).unwrap().parse().unwrap();
        let want: f64 = rows[i][6].parse().unwrap();
        assert!(close(got, want, 1e-6), "row {i}: {got} vs {want}");
    }
}

#[test]
fn rrc_check_shows_each_axles_load_per_tyre() {
    let s = ok(&["rrc", "check"]);
    for k in [
        "Tyre 1",
        "Tyre 2",
        "Tyre 3",
        "LongHaul",
        "RegionalDelivery",
        "front",
        "rear",
    ] {
        assert!(s.contains(k), "{k} in\n{s}");
    }
    // Load per tyre [lbs] = axle load / tyres on the axle (data/truck.toml), kg → lbs.
    let r = ok_json(&["evaluate", "--json"]);
    let truck = std::fs::read_to_string(repo("data/truck.toml")).unwrap();
    let lbs_per_kg = 1.0 / 0.453_592_37;
    for (axle, n) in [("front", "tyres_front"), ("rear", "tyres_rear")] {
        let per = num(&r, &format!("subject.{axle}_axle_kg")) / toml_number(&truck, n) * lbs_per_kg;
        let want = format!("{:.0}", per);
        assert!(s.contains(&want), "{axle}: {want} lbs in\n{s}");
    }
}

#[test]
fn rrc_generate_writes_n_samples_inside_table_1_deterministically() {
    let t = Tmp::new("gen");
    let out = t.join("gen.csv");
    ok(&["rrc", "generate", "--n", "20", "--out", &out]);
    assert_eq!(t.names(), vec!["gen.csv".to_string()], "no temp files");
    let (h, rows) = csv_rows(&out);
    let (ref_h, _) = csv_rows(repo("data/rrc/reference_samples.csv").to_str().unwrap());
    assert_eq!(h, ref_h);
    assert_eq!(rows.len(), 20);
    // Thesis Table 1 ranges (load lbs, speed km/h, psi, D mm, W mm, groove mm).
    let ranges = [
        (3000.0, 9000.0),
        (10.0, 100.0),
        (55.0, 165.0),
        (917.0, 1120.0),
        (228.0, 455.0),
        (0.0, 24.0),
    ];
    for r in &rows {
        for (j, (lo, hi)) in ranges.iter().enumerate() {
            let x: f64 = r[j].parse().unwrap();
            assert!((*lo..=*hi).contains(&x), "column {j}: {x}");
        }
        let rrc: f64 = r[6].parse().unwrap();
        assert!((0.001..0.02).contains(&rrc), "rrc {rrc}");
    }
    // Seeded: stdout gives the same bytes; the file fits.
    let again = ok(&["rrc", "generate", "--n", "20"]);
    assert_eq!(again, std::fs::read_to_string(&out).unwrap());
    ok(&["rrc", "fit", "--samples", &out, "--holdout-fraction", "0"]);
}

#[test]
fn wear_calibrate_k_gives_the_target_life_when_put_in_the_tyre_file() {
    let target = 150_000.0;
    // JSON: the wear rate is proportional to K (thesis eq. 28), so K · life is constant.
    let j = ok_json(&[
        "wear",
        "calibrate",
        "--target-life-km",
        "150000",
        "--json",
        "--lateral-accel-rms-m-s2",
        "0.3",
    ]);
    assert!(close(
        num(&j, "k_nm_per_j") * num(&j, "life_km"),
        num(&j, "k_before_nm_per_j") * num(&j, "life_before_km"),
        1e-6
    ));
    assert!(close(num(&j, "life_km"), target, 1e-6));
    // Text: take the printed K, write it into Tyre 1's file, rerun evaluate.
    let s = ok(&[
        "wear",
        "calibrate",
        "--target-life-km",
        "150000",
        "--lateral-accel-rms-m-s2",
        "0.3",
    ]);
    let k: f64 = s
        .split("wear_constant_k_nm_per_j = ")
        .nth(1)
        .and_then(|x| x.split(|c: char| !(c.is_ascii_digit() || c == '.')).next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no K in {s}"));
    assert!(close(k, num(&j, "k_nm_per_j"), 1e-3), "{k}");
    let t = Tmp::new("wear");
    let tyre = t.write(
        "tyre.toml",
        &format!(
            "name = \"Tyre 1\"\nsize = \"315/70 R22.5\"\npressure_kpa = 800.0\ntread_depth_mm = 15.8\nprice = 2876.0\ndeclared_rrc_kg_per_t = 6.0\n\n[wear]\nwear_constant_k_nm_per_j = {k}\n"
        ),
    );
    let r = ok_json(&["evaluate", "--json", "--tyre", &tyre]);
    let life = num(&r, "wear.front_life_km");
    assert!(close(life, target, 0.005), "front life {life} km");
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, one line naming the file/line or field, no output file left behind
// ---------------------------------------------------------------------------------------------

/// `evaluate` with `extra` args and `--trace` into a fresh folder: the input-error contract, and
/// the folder holds only what was put there (no trace, no temporary file).
fn evaluate_rejects(t: &Tmp, extra: &[&str], needles: &[&str]) -> String {
    let before = t.names();
    let trace = t.join("trace.csv");
    let mut args = vec!["evaluate", "--step-m", "50", "--trace", &trace];
    args.extend_from_slice(extra);
    let e = input_error(&args, needles);
    assert_eq!(t.names(), before, "{extra:?} left files behind");
    e
}

#[test]
fn missing_truck_file_is_named() {
    let t = Tmp::new("missing");
    let nope = t.join("nope.toml");
    evaluate_rejects(&t, &["--truck", &nope], &[&nope]);
    // Relative path too, as given.
    input_error(
        &["evaluate", "--truck", "nope-does-not-exist.toml"],
        &["nope-does-not-exist.toml"],
    );
}

#[test]
fn malformed_tyre_toml_names_file_and_line() {
    let t = Tmp::new("syntax");
    let f = fixture("tyre_syntax_error.toml");
    evaluate_rejects(&t, &["--tyre", &f], &[&format!("{f}:4:")]);
}

#[test]
fn negative_curb_mass_names_the_field() {
    let t = Tmp::new("negmass");
    let truck = t.write(
        "truck.toml",
        &truck_variant("curb_mass_kg = 6950.0", "curb_mass_kg = -5"),
    );
    evaluate_rejects(&t, &["--truck", &truck], &["truck.curb_mass_kg", "-5"]);
}

#[test]
fn unknown_truck_key_is_named() {
    let t = Tmp::new("unknown");
    let truck = t.write(
        "truck.toml",
        &truck_variant(
            "wheelbase_m = 5.3\n",
            "wheelbase_m = 5.3\nwheel_base_typo = 5.3\n",
        ),
    );
    // The line of the unknown key in the changed file.
    let text = std::fs::read_to_string(&truck).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("wheel_base_typo"))
        .unwrap()
        + 1;
    evaluate_rejects(
        &t,
        &["--truck", &truck],
        &["wheel_base_typo", &format!("{truck}:{line}:")],
    );
}

#[test]
fn road_csv_with_non_increasing_distance_names_file_and_line() {
    let t = Tmp::new("nonincr");
    let f = fixture("road_non_increasing.csv");
    // Line 4 repeats line 3's distance (line 1 is the header).
    evaluate_rejects(&t, &["--road", &f], &[&format!("{f}:4:"), "distance_m"]);
}

#[test]
fn road_csv_with_a_non_numeric_cell_names_file_line_and_value() {
    let t = Tmp::new("malformed");
    let f = fixture("road_malformed.csv");
    evaluate_rejects(
        &t,
        &["--road", &f],
        &[&format!("{f}:3:"), "sixty", "speed_kmh"],
    );
}

#[test]
fn vdri_with_a_missing_column_names_file_and_column() {
    let t = Tmp::new("vdri");
    let f = fixture("cycle_missing_v.vdri");
    evaluate_rejects(&t, &["--road", &f], &[&f, "<v>"]);
}

#[test]
fn engine_map_below_full_load_is_rejected() {
    let t = Tmp::new("vmap");
    let vmap = fixture("engine_below_full_load.vmap");
    let vfld = repo("data/vecto/generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vfld");
    assert!(vfld.exists());
    let text = truck_variant(
        "fuel_map = \"embedded:vecto-12.7l\"",
        &format!("fuel_map = \"{vmap}\""),
    )
    .replacen(
        "full_load_curve = \"embedded:vecto-12.7l\"",
        &format!("full_load_curve = \"{}\"", vfld.display()),
        1,
    );
    let truck = t.write("truck.toml", &text);
    evaluate_rejects(&t, &["--truck", &truck], &[&vmap, "full"]);
    // Control: the same truck with the matching full map works.
    let full = text.replacen(
        &vmap,
        &repo("data/vecto/generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vmap")
            .display()
            .to_string(),
        1,
    );
    let ok_truck = t.write("truck-ok.toml", &full);
    ok(&["evaluate", "--step-m", "50", "--truck", &ok_truck]);
}

#[test]
fn bad_flag_values_are_named() {
    let t = Tmp::new("flags");
    evaluate_rejects(&t, &["--load", "gas"], &["load", "gas", "liquid or solid"]);
    evaluate_rejects(&t, &["--rrc-policy", "maybe"], &["--rrc-policy", "maybe"]);
    evaluate_rejects(&t, &["--roughness", "bumpy"], &["roughness", "bumpy"]);
    evaluate_rejects(&t, &["--payload-kg=-1"], &["payload_kg", "-1"]);
    evaluate_rejects(&t, &["--rrc-model", "fea"], &["rrc model", "fea"]);
    evaluate_rejects(&t, &["--shift", "auto"], &["--shift", "auto"]);
    input_error(&["evaluate", "--step-m", "nan"], &["step_m", "NaN"]);
    evaluate_rejects(&t, &["--constant-speed-kmh", "0"], &["constant_speed_kmh"]);
    input_error(
        &[
            "wear",
            "calibrate",
            "--target-life-km",
            "nan",
            "--lateral-accel-rms-m-s2",
            "0.3",
        ],
        &["target_life_km", "NaN"],
    );
    input_error(
        &[
            "wear",
            "calibrate",
            "--target-life-km",
            "150000",
            "--axle",
            "middle",
            "--lateral-accel-rms-m-s2",
            "0.3",
        ],
        &["--axle", "middle"],
    );
}

#[test]
fn trace_into_a_missing_directory_is_rejected_without_creating_it() {
    let t = Tmp::new("nodir");
    let trace = t.join("nodir/trace.csv");
    input_error(
        &["evaluate", "--step-m", "50", "--trace", &trace],
        &[&trace],
    );
    assert!(t.names().is_empty(), "{:?}", t.names());
    // A directory as the trace path: no temporary file left next to it.
    std::fs::create_dir(t.0.join("adir")).unwrap();
    input_error(
        &["evaluate", "--step-m", "50", "--trace", &t.join("adir")],
        &["adir"],
    );
    assert_eq!(t.names(), vec!["adir".to_string()]);
}

#[test]
fn malformed_tyre_size_names_the_field() {
    let t = Tmp::new("size");
    evaluate_rejects(
        &t,
        &["--tyre", &fixture("tyre_bad_size.toml")],
        &["tyre_bad_size.toml:2", "key `size`", "315-70 R22.5"],
    );
}

#[test]
fn tyre_outside_the_rrc_region_errors_by_default_and_clamps_with_a_warning() {
    let t = Tmp::new("region");
    let f = fixture("tyre_low_pressure.toml");
    // 300 kPa / 6.894757 kPa/psi = 43.51 psi, below Table 1's 55 psi.
    let psi = format!("{:.2}", 300.0 / 6.894_757);
    assert_eq!(psi, "43.51");
    let sur = ["--rrc-model", "surrogate"];
    evaluate_rejects(
        &t,
        &["--tyre", &f, sur[0], sur[1]],
        &["pressure", "43.51", "55"],
    );
    evaluate_rejects(
        &t,
        &["--tyre", &f, "--rrc-policy", "error", sur[0], sur[1]],
        &["pressure"],
    );
    // The default (anchored) model carries the tyre's label by VECTO's load law there, says so,
    // and the set pressure makes the tyre overloaded.
    let a = ok_json(&["evaluate", "--json", "--step-m", "50", "--tyre", &f]);
    assert_eq!(a["rrc"]["model"], "declared");
    assert!(
        a["warnings"].to_string().contains("load law"),
        "{}",
        a["warnings"]
    );
    assert_eq!(a["feasible"], false);
    assert!(a["violations"].to_string().contains("tyre load"));
    let r = ok_json(&[
        "evaluate",
        "--json",
        "--step-m",
        "50",
        "--tyre",
        &f,
        "--rrc-policy",
        "clamp",
        sur[0],
        sur[1],
    ]);
    let w = r["warnings"].as_array().expect("warnings");
    assert!(
        w.iter().any(|x| x.as_str().unwrap_or("").contains("clamp")),
        "{w:?}"
    );
    assert!(num(&r, "rrc.outside_validity_fraction") > 0.0);
}

// ---------------------------------------------------------------------------------------------
// Clap usage errors
// ---------------------------------------------------------------------------------------------

#[test]
fn clap_usage_errors_exit_2() {
    for (args, token) in [
        (vec!["frobnicate"], "frobnicate"),
        (vec!["evaluate", "--frobnicate"], "--frobnicate"),
        (vec!["compare", "--format", "xml"], "xml"),
        (vec!["wear", "calibrate"], "--target-life-km"),
        (vec!["rrc", "fit"], "--samples"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.contains(token) && !e.contains("panicked"),
            "{args:?}: {e}"
        );
        assert!(o.stdout.is_empty());
    }
}

// ---------------------------------------------------------------------------------------------
// Known bugs (expected behaviour; see the report to the lead)
// ---------------------------------------------------------------------------------------------

#[test]
fn negative_payload_with_a_space_names_the_field() {
    input_error(&["evaluate", "--payload-kg", "-1"], &["payload_kg"]);
}

#[test]
fn rrc_generate_zero_samples_is_an_input_error() {
    input_error(&["rrc", "generate", "--n", "0"], &["--n"]);
}

#[test]
fn rrc_generate_into_a_missing_directory_names_the_target() {
    let t = Tmp::new("gen-nodir");
    let out = t.join("nodir/gen.csv");
    let e = input_error(&["rrc", "generate", "--n", "20", "--out", &out], &[&out]);
    assert!(!e.contains(".tmp"), "{e}");
    assert!(t.names().is_empty());
}

#[test]
fn rrc_missing_files_are_input_errors() {
    let t = Tmp::new("rrc-missing");
    let nope = t.join("nope.csv");
    input_error(&["rrc", "predict", "--points", &nope], &[&nope]);
    input_error(&["rrc", "fit", "--samples", &nope], &[&nope]);
}

#[test]
fn rrc_predict_missing_flags_is_an_input_error() {
    input_error(&["rrc", "predict", "--load-lbs", "6000"], &["--speed-kmh"]);
}

#[test]
fn rrc_fit_bad_holdout_fraction_is_an_input_error() {
    let samples = repo("data/rrc/reference_samples.csv");
    let samples = samples.to_str().unwrap();
    input_error(
        &[
            "rrc",
            "fit",
            "--samples",
            samples,
            "--holdout-fraction",
            "1",
        ],
        &["--holdout-fraction"],
    );
    input_error(
        &[
            "rrc",
            "fit",
            "--samples",
            samples,
            "--holdout-fraction",
            "nan",
        ],
        &["--holdout-fraction"],
    );
}

#[test]
fn bench_bad_seconds_is_an_input_error() {
    input_error(&["bench", "--seconds", "nan"], &["--seconds"]);
    input_error(&["bench", "--seconds=-1"], &["--seconds"]);
}

#[test]
fn empty_sample_csv_is_reported_at_line_1() {
    let t = Tmp::new("empty");
    let f = t.write("empty.csv", "");
    input_error(&["rrc", "fit", "--samples", &f], &[&format!("{f}:1:")]);
}

#[test]
fn wear_calibrate_text_k_keeps_its_precision_for_long_lives() {
    let s = ok(&[
        "wear",
        "calibrate",
        "--target-life-km",
        "1e9",
        "--lateral-accel-rms-m-s2",
        "0.3",
    ]);
    let j = ok_json(&[
        "wear",
        "calibrate",
        "--target-life-km",
        "1e9",
        "--json",
        "--lateral-accel-rms-m-s2",
        "0.3",
    ]);
    let k: f64 = s
        .split("wear_constant_k_nm_per_j = ")
        .nth(1)
        .and_then(|x| x.split_whitespace().next())
        .and_then(|x| x.trim_end_matches('`').parse().ok())
        .unwrap_or_else(|| panic!("no K in {s}"));
    assert!(close(k, num(&j, "k_nm_per_j"), 1e-3), "{k}");
}

/// `vecto-check` prints every term per vsum payload row; a wrong cycle is a usage error (exit 2).
#[test]
fn vecto_check_prints_terms_per_payload_and_refuses_a_bad_cycle() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/vecto");
    let job = format!("{dir}/class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vecto");
    let vsum = format!("{dir}/class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vsum");
    let files = format!("{dir}/class5-parity.toml");
    let v = ok_json(&[
        "vecto-check",
        &job,
        &vsum,
        "--vecto-files",
        &files,
        "--format",
        "json",
    ]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let terms = r["terms"].as_array().unwrap();
        let roll = terms.iter().find(|t| t["term"] == "e_roll_kwh").unwrap();
        let rel = roll["rel"].as_f64().unwrap();
        assert!(rel.abs() < 0.01, "{rel}");
        assert!(r["loss_maps_missing"].as_array().unwrap().is_empty());
        // AMT_12.vgbx: TracInt 1 s, so the clutch is open 1 s per opening (none cut short by a
        // stop on LongHaul at these loads)
        let ti = &r["traction_interruption"];
        let n = ti["shifts"].as_f64().unwrap();
        assert!(n > 10.0 && n <= r["gear_shifts"].as_f64().unwrap());
        assert!((ti["clutch_open_s"].as_f64().unwrap() - n).abs() < 1e-6 * n);
        assert!(ti["delay_s"].as_f64().unwrap() > 0.0);
    }
    // The Class 2 vsum also holds the Class 5 job's rows: only the job's own three are taken.
    let v2 = ok_json(&[
        "vecto-check",
        &format!("{dir}/class2-parity/Class2_RigidTruck_DECL.vecto"),
        &format!("{dir}/class2-rigid-4x2_vecto3.x/Class2_RigidTruck_DECL.vsum"),
        "--vecto-files",
        &format!("{dir}/class2-parity.toml"),
        "--format",
        "json",
    ]);
    let jobs: Vec<&str> = v2
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["job"].as_str().unwrap())
        .collect();
    assert_eq!(jobs, ["1-0", "1-1", "1-2"]);
    // MT_6.vgbx: TracInt 2 s
    for r in v2.as_array().unwrap() {
        let ti = &r["traction_interruption"];
        let n = ti["shifts"].as_f64().unwrap();
        assert!(ti["clutch_open_s"].as_f64().unwrap() <= 2.0 * n + 1e-9);
        assert!(ti["clutch_open_s"].as_f64().unwrap() > 1.5 * n);
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tyreopt"))
        .args(["vecto-check", &job, &vsum, "--cycle", "Urban"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--cycle"));
}
