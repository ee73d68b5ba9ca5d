//! CLI tests of the study commands: the real `tyreopt` binary, run into temporary folders
//! (coarse `--step-m 200` so that debug runs stay short).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tyreopt"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run tyreopt")
}

/// A fresh, unique temporary folder (removed on drop).
struct Tmp(PathBuf);
impl Tmp {
    fn new(tag: &str) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "tyreopt-study-cli-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&p);
        Tmp(p)
    }
    fn path(&self) -> &Path {
        &self.0
    }
    fn s(&self) -> &str {
        self.0.to_str().unwrap()
    }
}
impl Drop for Tmp {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// PNG signature and IHDR chunk → (width, height); also checks the IEND trailer.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert!(
        b.len() > 10_000,
        "{}: suspiciously small PNG",
        path.display()
    );
    assert_eq!(&b[..8], &[0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A]);
    assert_eq!(&b[12..16], b"IHDR");
    assert_eq!(&b[b.len() - 8..b.len() - 4], b"IEND");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    (w, h)
}

fn check_svg(path: &Path) {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(
        s.contains("<svg") && s.trim_end().ends_with("</svg>"),
        "{}",
        path.display()
    );
    assert!(s.contains("<text"), "{}: no text", path.display());
}

fn stderr_line(o: &Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(e.lines().count(), 1, "one-line error expected, got {e:?}");
    e
}

#[test]
fn sweep_writes_csv_png_svg_and_stdout_matches() {
    let t = Tmp::new("sweep");
    let o = run(&[
        "sweep",
        "--param",
        "pressure",
        "--from",
        "500",
        "--to",
        "1000",
        "--steps",
        "5",
        "--step-m",
        "200",
        "--out",
        t.s(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("pressure_kpa") && err.contains("kPa"), "{err}");
    let csv = std::fs::read_to_string(t.path().join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "pressure_kpa,fuel_l_per_100km,front_wear_mm_per_100km,total_cost_per_100km,startability_max_grade_pct,handling_k_us_deg_per_g,ride_aw_rms_m_s2,feasible"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 5);
    assert!(rows[0].starts_with("500,") && rows[4].starts_with("1000,"));
    assert_eq!(png_size(&t.path().join("sweep.png")), (1680, 940));
    check_svg(&t.path().join("sweep.svg"));
    // Without --out the same CSV goes to stdout.
    let o2 = run(&[
        "sweep", "--param", "pressure", "--from", "500", "--to", "1000", "--steps", "5",
        "--step-m", "200",
    ]);
    assert!(o2.status.success());
    assert_eq!(String::from_utf8_lossy(&o2.stdout), csv);
}

#[test]
fn sweep_bad_input_exits_2_with_one_line_and_no_files() {
    let t = Tmp::new("sweep-bad");
    for args in [
        vec![
            "sweep",
            "--param",
            "presure",
            "--steps",
            "3",
            "--out",
            t.s(),
        ],
        vec![
            "sweep",
            "--param",
            "pressure",
            "--steps",
            "0",
            "--out",
            t.s(),
        ],
        vec![
            "sweep",
            "--param",
            "truck.no_such_key",
            "--from",
            "1",
            "--to",
            "2",
            "--out",
            t.s(),
        ],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr_line(&o);
        assert!(e.starts_with("tyreopt: error:"), "{e}");
        assert!(
            e.contains("presure") || e.contains("steps") || e.contains("truck.no_such_key"),
            "{e}"
        );
        assert!(o.stdout.is_empty());
        assert!(!t.path().exists() || std::fs::read_dir(t.path()).unwrap().next().is_none());
    }
}

#[test]
fn select_json_is_ranked_and_malformed_catalogue_is_rejected() {
    let o = run(&[
        "select", "--step-m", "200", "--format", "json", "--top", "6",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 6);
    let mut last = f64::NEG_INFINITY;
    for (i, r) in a.iter().enumerate() {
        assert_eq!(r["rank"].as_u64().unwrap() as usize, i + 1);
        assert!(r["evaluable"].as_bool().unwrap());
        let c = r["total_per_100km"].as_f64().unwrap();
        assert!(c >= last);
        last = c;
        for k in ["startability", "handling", "ride"] {
            assert!(r["constraints"][k].is_object(), "{k}");
        }
        assert!(r["ride_margin_m_s2"].is_number());
    }
    // A malformed line: exit 2, one line naming the file and line, nothing on stdout.
    let t = Tmp::new("cat");
    std::fs::create_dir_all(t.path()).unwrap();
    let cat = t.path().join("cat.csv");
    std::fs::write(
        &cat,
        "name,size,pressure_kpa,tread_depth_mm,price,declared_rrc_kg_per_t\nA,315/70 R22.5,800,15,2800,6.0\nB,315/70 R22.5,eight hundred,15,2800,6.0\n",
    )
    .unwrap();
    let o = run(&[
        "select",
        "--catalogue",
        cat.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr_line(&o);
    assert!(e.contains(&format!("{}:3:", cat.display())), "{e}");
    assert!(o.stdout.is_empty());
    assert_eq!(std::fs::read_dir(t.path()).unwrap().count(), 1);
}

#[test]
fn optimize_json_has_the_documented_keys_and_saving() {
    let o = run(&[
        "optimize",
        "--step-m",
        "200",
        "--starts",
        "2",
        "--max-evals",
        "30",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["pressure_kpa", "diameter_mm", "width_mm", "groove_mm"] {
        assert!(v["design"][k].is_number(), "{k}");
    }
    let p = v["design"]["pressure_kpa"].as_f64().unwrap();
    assert!((379.2..=1137.7).contains(&p));
    assert!(v["feasible"].is_boolean());
    assert!(v["active_constraints"].is_array());
    assert!(v["evaluations"].as_u64().unwrap() > 2);
    let total = v["total_per_100km"].as_f64().unwrap();
    let best = v["best_catalogue"]["total_per_100km"].as_f64().unwrap();
    let saving = v["saving_per_100km"].as_f64().unwrap();
    assert!((saving - (best - total)).abs() < 1e-9);
    // The reported total is the report's own.
    assert_eq!(
        v["report"]["cost"]["total_per_100km"].as_f64().unwrap(),
        total
    );
}

#[test]
fn optimize_pareto_writes_files() {
    let t = Tmp::new("pareto");
    let o = run(&[
        "optimize",
        "--pareto",
        "--points",
        "3",
        "--step-m",
        "200",
        "--starts",
        "2",
        "--max-evals",
        "20",
        "--out",
        t.s(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(t.path().join("pareto.csv")).unwrap();
    assert!(csv.starts_with("fuel_max_l_per_100km,"), "{csv}");
    assert_eq!(png_size(&t.path().join("pareto.png")), (900, 640));
    check_svg(&t.path().join("pareto.svg"));
}

#[test]
fn validate_writes_report_and_all_figures() {
    let t = Tmp::new("validate");
    let o = run(&[
        "validate",
        "--out",
        t.s(),
        "--step-m",
        "200",
        "--points",
        "3",
        "--vecto-data",
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/vecto"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("trends agree"));
    let md = std::fs::read_to_string(t.path().join("report.md")).unwrap();
    assert!(md.contains("| trend | source | thesis | ours | agrees |"));
    // The VECTO parity section: the Class 5's fuel row at its three payloads, each gap under 2 %.
    let fuel = md
        .lines()
        .find(|l| l.starts_with("| fuel_g_per_km |"))
        .unwrap_or_else(|| panic!("no VECTO parity fuel row:\n{md}"));
    let gaps: Vec<f64> = fuel
        .split('(')
        .skip(1)
        .map(|c| c.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(gaps.len(), 3, "{fuel}");
    assert!(gaps.iter().all(|g: &f64| g.abs() < 2.0), "{fuel}");
    for n in 13..=22 {
        let (w, h) = png_size(&t.path().join(format!("fig{n}.png")));
        assert!(w >= 900 && h >= 640, "fig{n}: {w}x{h}");
        check_svg(&t.path().join(format!("fig{n}.svg")));
    }
    // No temporary files left behind.
    for e in std::fs::read_dir(t.path()).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.starts_with('.'), "{name}");
    }
    // A bad setting is an input error.
    let o = run(&["validate", "--out", t.s(), "--points", "1"]);
    assert_eq!(o.status.code(), Some(2));
    stderr_line(&o);
}
