//! `tyreopt vehicles` and `--vehicle`: the embedded tractor-semitrailer end to end.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tyreopt"))
        .args(args)
        .output()
        .expect("runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = run(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

#[test]
fn vehicles_lists_axle_groups_whose_loads_add_up() {
    let v = json(&["vehicles", "--format", "json"]);
    let a = v.as_array().unwrap();
    assert_eq!(a[0]["vehicle"], "rigid-18t");
    let t = a
        .iter()
        .find(|r| r["vehicle"] == "tractor-semitrailer-40t")
        .unwrap();
    let groups = t["axle_groups"].as_array().unwrap();
    assert_eq!(groups.len(), 3);
    assert_eq!(groups[2]["position"], "trailer");
    assert_eq!(groups[2]["tyres"], 6);
    let sum: f64 = groups
        .iter()
        .map(|g| g["load_full_kg"].as_f64().unwrap())
        .sum();
    assert!((sum - t["gross_full_kg"].as_f64().unwrap()).abs() < 1e-6);
    assert!((t["gross_full_kg"].as_f64().unwrap() - 40_000.0).abs() < 1e-6);
    // every embedded vehicle is within its own limits fully loaded
    assert_eq!(a.len(), 5);
    for v in a {
        assert!(v["gross_full_kg"].as_f64().unwrap() <= v["gross_permitted_kg"].as_f64().unwrap());
        for g in v["axle_groups"].as_array().unwrap() {
            assert!(
                g["load_full_kg"].as_f64().unwrap() <= g["permitted_kg"].as_f64().unwrap(),
                "{} {}",
                v["vehicle"],
                g["position"]
            );
        }
    }
}

/// The 12 t rigid takes 19.5" wheels: on the shipped catalogue only a 19.5" tyre is feasible,
/// and the 22.5" ones fail on the rim.
#[test]
fn the_12t_rigid_ranks_a_19_5_inch_tyre_first() {
    let r = json(&[
        "select",
        "--vehicle",
        "rigid-12t",
        "--step-m",
        "100",
        "--format",
        "json",
    ]);
    let a = r.as_array().unwrap();
    assert_eq!(a[0]["feasible"], true, "{}", a[0]);
    assert!(a[0]["name"].as_str().unwrap().ends_with("R19.5"));
    assert!(
        a.iter()
            .filter(|x| x["name"].as_str().unwrap().ends_with("R22.5"))
            .all(|x| x["violations"].as_str().unwrap().contains("rim"))
    );
}

#[test]
fn evaluate_a_tractor_semitrailer_with_a_trailer_tyre() {
    let r = json(&[
        "evaluate",
        "--vehicle",
        "tractor-semitrailer-40t",
        "--step-m",
        "100",
        "--json",
    ]);
    // fully loaded by default: 40 t
    assert!((r["subject"]["mass_kg"].as_f64().unwrap() - 40_000.0).abs() < 50.0);
    let e = &r["energy_kwh"];
    assert!(e["roll_trailer"].as_f64().unwrap() > e["roll_drive"].as_f64().unwrap());
    assert_eq!(r["axles"].as_array().unwrap().len(), 3);
    // the thesis's 315/70 R22.5 at 800 kPa cannot carry 3.6 t per trailer tyre
    let v = r["violations"].to_string();
    assert!(v.contains("trailer tyre load"), "{v}");
}

/// The 6x2 tractor lists its tag axle as its own group: the rear group's two axles share
/// its load 11.5 : 7.5 (their permitted loads), and every group's load adds up to 40 t.
#[test]
fn vehicles_lists_the_6x2_tractor_with_its_tag_axle() {
    let v = json(&["vehicles", "--format", "json"]);
    let t = v
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["vehicle"] == "tractor-6x2-tag-semitrailer")
        .unwrap()
        .clone();
    let g = t["axle_groups"].as_array().unwrap();
    let pos: Vec<&str> = g.iter().map(|x| x["position"].as_str().unwrap()).collect();
    assert_eq!(pos, ["steer", "drive", "tag", "trailer"]);
    let load = |i: usize| g[i]["load_full_kg"].as_f64().unwrap();
    assert!((load(1) / load(2) - 11.5 / 7.5).abs() < 1e-9);
    assert_eq!(g[2]["tyres"], 2);
    assert!((g[2]["x_m"].as_f64().unwrap() - 5.05).abs() < 1e-12);
    let sum: f64 = (0..4).map(load).sum();
    assert!((sum - 40_000.0).abs() < 1e-6);
    let text = String::from_utf8(run(&["vehicles"]).stdout).unwrap();
    assert!(text.contains("tractor-6x2-tag-semitrailer"), "{text}");
    assert!(text.contains("tag     tractor"), "{text}");
}

/// `evaluate --vehicle` runs the 6x2: four position rows, the tag's tyres costed.
#[test]
fn evaluate_the_6x2_tractor() {
    let r = json(&[
        "evaluate",
        "--vehicle",
        "tractor-6x2-tag-semitrailer",
        "--step-m",
        "100",
        "--json",
    ]);
    let a = r["axles"].as_array().unwrap();
    let pos: Vec<&str> = a.iter().map(|x| x["position"].as_str().unwrap()).collect();
    assert_eq!(pos, ["steer", "drive", "tag", "trailer"]);
    assert!(a[2]["tyre_cost_per_100km"].as_f64().unwrap() > 0.0);
    let h = &r["constraints"]["handling"];
    assert!(h["equivalent_wheelbase_m"].as_f64().unwrap() > h["rear_centroid_m"].as_f64().unwrap());
    assert!(
        r["constraints"]["startability_tag_lifted"]["max_grade_pct"]
            .as_f64()
            .is_some()
    );
}

#[test]
fn unknown_vehicle_is_a_one_line_usage_error() {
    let o = run(&["evaluate", "--vehicle", "bus"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("tractor-semitrailer-40t"), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
}

#[test]
fn rear_tyre_is_an_alias_of_drive_tyre() {
    let t = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tyres.toml");
    let a = json(&["evaluate", "--rear-tyre", t, "--step-m", "100", "--json"]);
    let b = json(&["evaluate", "--drive-tyre", t, "--step-m", "100", "--json"]);
    assert_eq!(a["fuel"], b["fuel"]);
}

fn c5(f: &str) -> String {
    format!(
        "{}/../../data/vecto/class5-tractor-4x2_vecto3.x/{f}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// `evaluate --vecto-job` on VECTO's shipped Class 5 job, at the vsum's three LongHaul payloads:
/// the sum of `roll_*` within 1 % of the vsum's E_roll and E_air within 1 %, from VECTO's own
/// axle data only (declared RRC model, no fitted RRC). (E_air is +0.3 … +0.5 % with VECTO's
/// driver, whose overspeed of 5 km/h on descents adds air work; +0.2 % with the simple driver.)
#[test]
fn vecto_job_matches_the_vsum_rolling_and_air_energy() {
    let text = std::fs::read_to_string(c5("Class5_Tractor_DECL.vsum")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| h.trim() == n).unwrap();
    let mut rows = 0;
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        if c.len() < header.len() / 2 || c[col("Cycle [-]")] != "LongHaul.vdri" {
            continue;
        }
        let f = |n: &str| c[col(n)].trim().parse::<f64>().unwrap();
        let payload = f("Loading [kg]");
        let r = json(&[
            "evaluate",
            "--vecto-job",
            &c5("Class5_Tractor_DECL.vecto"),
            "--payload-kg",
            &payload.to_string(),
            "--json",
        ]);
        let e = &r["energy_kwh"];
        let g = |k: &str| e[k].as_f64().unwrap();
        let roll = g("roll_steer") + g("roll_drive") + g("roll_trailer");
        assert!(
            (roll / f("E_roll [kWh]") - 1.0).abs() < 0.01,
            "{payload} kg: E_roll {roll} vs {}",
            f("E_roll [kWh]")
        );
        assert!(
            (g("air") / f("E_air [kWh]") - 1.0).abs() < 0.01,
            "{payload} kg: E_air {} vs {}",
            g("air"),
            f("E_air [kWh]")
        );
        assert_eq!(r["axles"].as_array().unwrap().len(), 3);
        rows += 1;
    }
    assert_eq!(rows, 3);
}

/// Without --payload-kg a VECTO job runs at its group's reference payload: 9 866 kg for the
/// generic Class 2 rigid + T1 (the vsum's reference row), within its 22 490 kg maximum.
#[test]
fn a_vecto_job_defaults_to_its_groups_reference_payload() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/vecto");
    let r = json(&[
        "evaluate",
        "--vecto-job",
        &format!("{dir}/class2-parity/Class2_RigidTruck_DECL.vecto"),
        "--vecto-files",
        &format!("{dir}/class2-parity.toml"),
        "--step-m",
        "50",
        "--json",
    ]);
    let p = r["subject"]["payload_kg"].as_f64().unwrap();
    assert!((p - 9_866.176_5).abs() < 1e-3, "{p}");
    assert!(r["subject"]["mass_kg"].as_f64().unwrap() < 22_490.0);
}

#[test]
fn an_engineering_mode_job_is_refused_naming_the_key() {
    let dir = std::env::temp_dir().join(format!("tyreopt-vjob-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for f in [
        "Class5_Tractor.vveh",
        "AMT_12.vgbx",
        "Engine_325kW_12.7l.veng",
        "325kW.vmap",
        "325kW.vfld",
        "Axle_4x2_Tractor.vtlm",
    ] {
        std::fs::copy(c5(f), dir.join(f)).unwrap();
    }
    let job = std::fs::read_to_string(c5("Class5_Tractor_DECL.vecto"))
        .unwrap()
        .replace("\"SavedInDeclMode\": true", "\"SavedInDeclMode\": false");
    let p = dir.join("eng.vecto");
    std::fs::write(&p, job).unwrap();
    let o = run(&["evaluate", "--vecto-job", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("Body.SavedInDeclMode"), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn select_fitment_per_position_for_the_tractor_semitrailer() {
    let r = json(&[
        "select",
        "--vehicle",
        "tractor-semitrailer-40t",
        "--fitment",
        "--top",
        "3",
        "--step-m",
        "100",
        "--format",
        "json",
    ]);
    let a = r.as_array().unwrap();
    assert!(!a.is_empty());
    assert_eq!(a[0]["feasible"], true, "{}", a[0]);
    assert!(a[0]["trailer"].is_string());
    let t = |x: &serde_json::Value| x["total_per_100km"].as_f64().unwrap();
    assert!(a.windows(2).all(|w| t(&w[0]) <= t(&w[1])));
    // one position: every row differs only at the trailer
    let p = json(&[
        "select",
        "--vehicle",
        "tractor-semitrailer-40t",
        "--position",
        "trailer",
        "--step-m",
        "100",
        "--format",
        "json",
    ]);
    let p = p.as_array().unwrap();
    assert!(
        p.iter()
            .all(|x| x["front"] == p[0]["front"] && x["rear"] == p[0]["rear"])
    );
    // the rigid has no trailer position
    let o = run(&["select", "--position", "trailer"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("semitrailer"));
}
