//! CLI tests of the presentation layer (issue 15): terminal output that fits `COLUMNS`, human
//! `evaluate` text, `init` templates that run, `schema`, the HTML report's self-containment, and
//! the help texts. The browser rendering of the HTML is checked by `.ci/browser-test.sh`.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tyreopt"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run tyreopt")
}

fn ok_env(args: &[&str], env: &[(&str, &str)]) -> String {
    let o = run_env(args, env);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{args:?} failed: {err}");
    assert!(!err.contains("panicked"), "{err}");
    String::from_utf8(o.stdout).expect("UTF-8 output")
}

fn ok(args: &[&str]) -> String {
    ok_env(args, &[])
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tyreopt-reports-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn widest(s: &str) -> usize {
    s.lines().map(|l| l.chars().count()).max().unwrap_or(0)
}

#[test]
fn compare_fits_100_and_80_columns_with_every_tyre_and_km_per_mm() {
    for cols in ["100", "80"] {
        let s = ok_env(&["compare"], &[("COLUMNS", cols)]);
        let w: usize = cols.parse().unwrap();
        for l in s.lines() {
            assert!(l.chars().count() <= w, "line over {w} chars:\n{l}\nin\n{s}");
        }
        for t in [
            "Tyre 1",
            "Tyre 2",
            "Tyre 3",
            "km per mm",
            "LongHaul",
            "RegionalDelivery",
        ] {
            assert!(s.contains(t), "{t} missing at {cols} columns:\n{s}");
        }
    }
    // Unset COLUMNS: the default width is 100.
    let s = ok_env(&["compare"], &[("COLUMNS", "")]);
    assert!(widest(&s) <= 100, "{s}");
}

#[test]
fn compare_km_per_mm_is_100_over_the_wear_rate() {
    let v: serde_json::Value =
        serde_json::from_str(&ok(&["compare", "--format", "json"])).expect("json");
    let first = &v[0];
    let wear = first["wear"]["front_mm_per_100km"].as_f64().unwrap();
    let expected = (100.0 / wear).round() as i64;
    let s = ok_env(&["compare"], &[("COLUMNS", "100")]);
    // Digit groups are separated by a narrow no-break space.
    let grouped: String = {
        let d = expected.to_string();
        let mut o = String::new();
        for (i, c) in d.chars().enumerate() {
            if i > 0 && (d.len() - i).is_multiple_of(3) {
                o.push('\u{202f}');
            }
            o.push(c);
        }
        o
    };
    assert!(s.contains(&grouped), "{grouped} (100 / {wear}) not in\n{s}");
}

#[test]
fn evaluate_text_has_units_rounded_numbers_and_no_float_noise() {
    let s = ok_env(&["evaluate"], &[("COLUMNS", "100")]);
    assert!(widest(&s) <= 100, "{s}");
    for unit in [
        "L/100 km",
        "kWh",
        "kg/t",
        "km per mm",
        "m/s²",
        "deg/g",
        "%",
        "km/h",
        "°C",
    ] {
        assert!(s.contains(unit), "{unit} missing:\n{s}");
    }
    // No number with more than 6 significant decimals and no exponent noise like -3.1e-15.
    for w in s.split([' ', '(', ')', ',', ';', '/', '=']) {
        let w = w.trim_end_matches(['.', ':']);
        if w.parse::<f64>().is_ok() {
            let mantissa = w.split('e').next().unwrap_or(w);
            let dec = mantissa.split('.').nth(1).map_or(0, str::len);
            assert!(dec <= 6, "{w} in\n{s}");
            // Scientific notation only for genuinely small inputs (Φ0 = 1.00e-6 m³), never for
            // rounding noise such as -3.1e-15.
            if let Some((_, exp)) = w.split_once('e') {
                let exp: i32 = exp.parse().unwrap();
                assert!(exp >= -9, "{w} in\n{s}");
            }
        }
    }
}

#[test]
fn init_templates_run_as_written_and_document_every_key() {
    let d = tmp("init");
    let ds = d.display().to_string();
    let o = run_env(&["init", &ds], &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "truck.toml",
        "tyre.toml",
        "mission.toml",
        "road.csv",
        "catalogue.csv",
    ] {
        assert!(d.join(f).is_file(), "{f} not written");
    }
    let s = ok(&[
        "evaluate",
        "--truck",
        &format!("{ds}/truck.toml"),
        "--tyre",
        &format!("{ds}/tyre.toml"),
        "--mission",
        &format!("{ds}/mission.toml"),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&s).expect("json");
    // The mission template drives its own 5 km road.csv.
    let km = v["distance_km"].as_f64().unwrap();
    assert!((km - 5.0).abs() < 1e-9, "distance {km} km");
    // The catalogue template ranks.
    ok(&[
        "select",
        "--catalogue",
        &format!("{ds}/catalogue.csv"),
        "--mission",
        &format!("{ds}/mission.toml"),
    ]);
    // Every key line is preceded by a comment that says whether it is required or optional.
    for f in ["truck.toml", "tyre.toml", "mission.toml"] {
        let text = std::fs::read_to_string(d.join(f)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let mut keys = 0;
        for (i, l) in lines.iter().enumerate() {
            let is_key = l.contains(" = ") && !l.starts_with('#') && !l.starts_with('[');
            let unset = l.starts_with("# ") && l.ends_with(" = ");
            if is_key || unset {
                keys += 1;
                let mut block: Vec<&str> = lines[..i]
                    .iter()
                    .rev()
                    .take_while(|c| c.starts_with("# ") && !c.ends_with(" = "))
                    .map(|c| c.trim_start_matches("# "))
                    .collect();
                block.reverse();
                let comment = block.join(" ");
                assert!(
                    comment.contains("Required.") || comment.contains("Optional; default:"),
                    "{f}: {l} has no required/default note: {comment:?}"
                );
            }
        }
        assert!(keys >= 10, "{f}: only {keys} keys");
    }
    // Units and ranges from the library's docs and checks.
    let truck = std::fs::read_to_string(d.join("truck.toml")).unwrap();
    assert!(truck.contains("Wheelbase [m]"), "{truck}");
    assert!(truck.contains("Allowed: -2.0 … 2.0"), "toe range: {truck}");
    // No overwrite without --force (exit 2, one line).
    let o = run_env(&["init", &ds], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&o.stderr).lines().count(), 1);
    assert!(run_env(&["init", &ds, "--force"], &[]).status.success());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn schema_prints_json_schemas() {
    for which in ["input", "truck", "tyre", "mission", "report"] {
        let v: serde_json::Value = serde_json::from_str(&ok(&["schema", which])).expect("json");
        assert!(v["$schema"].as_str().unwrap().contains("2020-12"));
        assert!(v["$defs"].as_object().is_some_and(|d| !d.is_empty()));
    }
    let v: serde_json::Value = serde_json::from_str(&ok(&["schema", "mission"])).unwrap();
    let m = &v["$defs"]["MissionSpec"]["properties"];
    for k in [
        "surface",
        "ambient_temp_c",
        "requirements",
        "economics",
        "roughness",
    ] {
        assert!(m.get(k).is_some(), "mission key {k} not in the schema");
    }
}

#[test]
fn report_html_is_one_self_contained_file_with_figures() {
    let d = tmp("report");
    let ds = d.display().to_string();
    let o = run_env(
        &[
            "report",
            "--out",
            &ds,
            "--annual-km",
            "120000",
            "--sweep-points",
            "3",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let entries: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert_eq!(entries.len(), 1, "only report.html");
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    let figures = html.matches("<figure class=\"fig\">").count();
    // Per mission 3 margins + tread life; drive trace, engine map, energy, 2 sweeps.
    assert!(figures >= 2 * 4 + 5, "{figures} figures");
    assert_eq!(html.matches("<svg").count(), figures);
    for bad in ["<script", "<link", "<img", "@import", "url(", "https://"] {
        assert!(!html.contains(bad), "{bad} in the report");
    }
    let http: Vec<_> = html.match_indices("http://").collect();
    assert!(
        http.iter()
            .all(|(i, _)| html[*i..].starts_with("http://www.w3.org/2000/svg")),
        "only the SVG namespace may appear"
    );
    assert!(html.contains("per year at 120"), "annual savings");
    assert!(html.contains("Recommended:"));
    // Bad input: one line, exit 2, nothing written.
    let e = tmp("report-bad");
    let o = run_env(
        &[
            "report",
            "--out",
            &e.display().to_string(),
            "--annual-km",
            "-5",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(!e.exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn compare_html_writes_the_comparison() {
    let d = tmp("compare-html");
    ok(&["compare", "--html", &d.display().to_string()]);
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    for t in [
        "Tyre 1",
        "Tyre 2",
        "Tyre 3",
        "LongHaul",
        "RegionalDelivery",
        "Energy",
    ] {
        assert!(html.contains(t), "{t}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// A tractor-semitrailer's comparison groups its columns by position, each with the axle
/// group's own tyre, RRC, life and wear cost from the report's `axles[]`; the energy figure
/// has the service brakes, engine drag and retarder as separate terms.
#[test]
fn compare_html_groups_columns_by_position() {
    let d = tmp("compare-html-positions");
    let json = ok(&[
        "compare",
        "--vehicle",
        "tractor-semitrailer-40t",
        "--format",
        "json",
    ]);
    ok(&[
        "compare",
        "--vehicle",
        "tractor-semitrailer-40t",
        "--html",
        &d.display().to_string(),
    ]);
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    for g in [
        "steer (tractor)",
        "drive (tractor)",
        "trailer (semitrailer)",
    ] {
        assert!(html.contains(&format!("<th colspan=\"4\">{g}</th>")), "{g}");
    }
    for t in ["service brakes", "engine drag (motored)", "retarder drag"] {
        assert!(html.contains(t), "{t}");
    }
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let reports = v.as_array().unwrap();
    assert!(!reports.is_empty());
    for r in reports {
        for a in r["axles"].as_array().unwrap() {
            let rrc = format!("{:.2}", a["rrc_mean"].as_f64().unwrap() * 1000.0);
            let cost = format!("{:.2}", a["tyre_cost_per_100km"].as_f64().unwrap());
            assert!(
                html.contains(&format!("<td class=\"n\">{rrc}</td>")),
                "{rrc}"
            );
            assert!(
                html.contains(&format!("<td class=\"n\">{cost}</td>")),
                "{cost}"
            );
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// The subcommands, from the binary's own `help` listing is not independent; this is the list
/// of `cmd_*.rs` modules the CLI dispatches to.
const COMMANDS: [&str; 15] = [
    "compare",
    "evaluate",
    "bench",
    "rrc",
    "wear",
    "sweep",
    "select",
    "optimize",
    "fleet",
    "validate",
    "report",
    "init",
    "schema",
    "vehicles",
    "vecto-check",
];

#[test]
fn top_level_help_lists_every_command_with_one_line() {
    let h = ok(&["--help"]);
    let listing: Vec<&str> = h
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .collect();
    for c in COMMANDS {
        let line = listing
            .iter()
            .find(|l| l.split_whitespace().next() == Some(c))
            .unwrap_or_else(|| panic!("{c} not listed:\n{h}"));
        assert!(
            line.split_whitespace().count() >= 3,
            "{c}: no description: {line}"
        );
    }
    // Every listed line fits the default width and no option text leaks into it.
    for l in &listing {
        assert!(l.chars().count() <= 100, "{l}");
    }
    // Per-command help: options of that command only (no "compare:" notes in other commands).
    for c in ["evaluate", "sweep", "select", "optimize", "report"] {
        let h = ok(&[c, "--help"]);
        assert!(!h.contains("compare:"), "{c} --help mentions compare: {h}");
    }
}
