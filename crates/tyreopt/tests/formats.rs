//! Integration tests of the file readers: every shipped VECTO file parses, spot checks against
//! values read from the files by eye and against VECTO's own results (SOURCE.md), bad-input
//! fixtures give the right error variant and line, and road CSV round-trips.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use tyreopt::Error;
use tyreopt::formats;
use tyreopt::mission::road::RoadProfile;

fn vecto_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/vecto")
}

fn vecto_file(rel: &str) -> PathBuf {
    vecto_dir().join(rel)
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/formats")
        .join(name)
}

/// Data rows of a VECTO-CSV file counted independently of the readers: non-blank lines that do
/// not start with `#`, minus the header.
fn count_rows(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let n = bytes
        .split(|&b| b == b'\n')
        .filter(|l| {
            let t = l.trim_ascii();
            !t.is_empty() && !t.starts_with(b"#")
        })
        .count();
    n - 1
}

fn files_with_ext(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files_with_ext(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn expect_parse<T: std::fmt::Debug>(r: tyreopt::Result<T>) -> (String, usize, String) {
    match r {
        Err(Error::Parse {
            source_name,
            line,
            message,
        }) => (source_name, line, message),
        other => panic!("expected Error::Parse, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Every shipped file
// ---------------------------------------------------------------------------------------------

#[test]
fn every_shipped_vecto_file_parses() {
    let mut files = Vec::new();
    files_with_ext(&vecto_dir(), &mut files);
    let mut counts = std::collections::BTreeMap::new();
    for p in &files {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        let name = p.display().to_string();
        let rows = match ext {
            "vdri" => Some(formats::read_vdri_file(p).map(|r| r.distance_m.len())),
            "vmap" => Some(formats::read_vmap_file(p).map(|m| m.speed_rpm.len())),
            "vfld" => Some(formats::read_vfld_file(p).map(|c| c.speed_rpm.len())),
            "vtlm" => Some(formats::read_vtlm_file(p).map(|m| m.input_speed_rpm.len())),
            "vacc" => Some(formats::read_vacc_file(p).map(|a| a.speed_kmh.len())),
            "vgbx" => Some(formats::read_vgbx_file(p).map(|g| g.loss_map_files.len())),
            "vveh" => Some(formats::read_vveh_file(p).map(|v| v.axles.len())),
            "veng" => Some(formats::read_veng_file(p).map(|_| 1)),
            "vrlm" => Some(
                tyreopt::formats::load::read_bytes(p)
                    .and_then(|b| formats::vecto::parse_vrlm(&b, &name))
                    .map(|m| m.speed_rpm.len()),
            ),
            // VECTO 3.0.1's summary (the 12 t truck) has other column names: not read
            "vsum" if name.contains("vecto3.0.1") => None,
            "vsum" => Some(
                tyreopt::formats::load::read_bytes(p)
                    .and_then(|b| formats::vsum::parse_vsum(&b, &name))
                    .map(|r| r.len()),
            ),
            _ => None,
        };
        let Some(rows) = rows else { continue };
        let rows = rows.unwrap_or_else(|e| panic!("{name}: {e}"));
        // The CSV readers keep every data row.
        if !matches!(ext, "vgbx" | "vveh" | "veng" | "vsum") {
            assert_eq!(rows, count_rows(p), "{name}");
        }
        *counts.entry(ext.to_string()).or_insert(0usize) += 1;
    }
    // The shipped set (SOURCE.md): 3 cycles, 4 maps, 4 curves, 8 loss maps + 19 recovered ones
    // (13 Class 5, 6 Class 2), 1 retarder map, 2 VECTO 3.x summaries, 1 vacc, 4 of each JSON.
    let expected: Vec<(String, usize)> = [
        ("vacc", 1),
        ("vdri", 3),
        ("veng", 4),
        ("vfld", 4),
        ("vgbx", 4),
        ("vmap", 4),
        ("vrlm", 1),
        ("vsum", 2),
        ("vtlm", 27),
        ("vveh", 4),
    ]
    .iter()
    .map(|(e, n)| (e.to_string(), *n))
    .collect();
    assert_eq!(counts.into_iter().collect::<Vec<_>>(), expected);
}

// ---------------------------------------------------------------------------------------------
// Spot checks
// ---------------------------------------------------------------------------------------------

/// Net altitude change [m] of a cycle: Σ grade_i/100 · (s_{i+1} − s_i) (the grade of row i holds
/// from s_i on).
fn net_altitude_m(p: &RoadProfile) -> f64 {
    (0..p.distance_m.len() - 1)
        .map(|i| p.grade_pct[i] / 100.0 * (p.distance_m[i + 1] - p.distance_m[i]))
        .sum()
}

#[test]
fn longhaul_cycle_matches_source_md_and_vecto_altitude() {
    let p = formats::read_vdri_file(&vecto_file("mission-cycles/LongHaul.vdri")).unwrap();
    assert_eq!(p.name, "LongHaul");
    // SOURCE.md: 92,937 rows, 100.185 km, 5 stops of 67 s in total.
    assert_eq!(p.distance_m.len(), 92_937);
    assert_eq!(*p.distance_m.last().unwrap(), 100_185.0);
    assert_eq!(p.stop_s.iter().filter(|&&s| s > 0.0).count(), 5);
    assert_eq!(p.stop_s.iter().sum::<f64>(), 67.0);
    // First and last rows, read by eye: `0,0,-0.8925,1` and `100185,0,-0.888125,1`.
    assert_eq!(
        (
            p.distance_m[0],
            p.target_speed_kmh[0],
            p.grade_pct[0],
            p.stop_s[0]
        ),
        (0.0, 0.0, -0.8925, 1.0)
    );
    assert_eq!(*p.grade_pct.last().unwrap(), -0.888125);
    assert!(p.target_speed_kmh.iter().all(|&v| v <= 85.0));
    assert!(p.curvature_per_m.iter().all(|&c| c == 0.0));
    // VECTO's own result (Class5_Tractor_DECL.vsum): net altitude change −2.5494 m.
    assert!(
        (net_altitude_m(&p) + 2.5494).abs() < 1e-3,
        "{}",
        net_altitude_m(&p)
    );
}

#[test]
fn regional_and_urban_cycles_match_source_md() {
    let rd = formats::read_vdri_file(&vecto_file("mission-cycles/RegionalDelivery.vdri")).unwrap();
    assert_eq!(rd.distance_m.len(), 10_614);
    assert_eq!(*rd.distance_m.last().unwrap(), 100_000.0);
    assert_eq!(rd.stop_s.iter().filter(|&&s| s > 0.0).count(), 12);
    assert_eq!(rd.stop_s.iter().sum::<f64>(), 746.0);
    // VECTO 3.2.0.1005 vsum: +7.2888 m.
    assert!((net_altitude_m(&rd) - 7.2888).abs() < 1e-3);
    let ud = formats::read_vdri_file(&vecto_file("mission-cycles/UrbanDelivery.vdri")).unwrap();
    assert_eq!(ud.distance_m.len(), 4_804);
    assert_eq!(ud.stop_s.iter().filter(|&&s| s > 0.0).count(), 105);
    assert_eq!(ud.stop_s.iter().sum::<f64>(), 3_349.0);
}

#[test]
fn gearbox_40t_has_12_gears_and_axle_2_59() {
    let g = formats::read_vgbx_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vgbx",
    ))
    .unwrap();
    assert_eq!(g.model_name, "Generic 40t Long Haul Truck");
    assert_eq!(g.axle_ratio, 2.59);
    assert_eq!(
        g.gear_ratios,
        vec![
            14.93, 11.64, 9.02, 7.04, 5.64, 4.4, 3.39, 2.65, 2.05, 1.6, 1.28, 1.0
        ]
    );
    assert_eq!(g.gearbox_type, "AMT");
    assert_eq!(
        (
            g.traction_interruption_s,
            g.torque_reserve_pct,
            g.start_speed_mps,
            g.start_acc_mps2
        ),
        (1.0, 20.0, 2.0, 0.6)
    );
    assert_eq!(g.loss_map_files.len(), 13);
    assert_eq!(g.loss_map_files[0], "Axle.vtlm");
    assert_eq!(g.loss_map_files[1], "Indirect Gear.vtlm");
    assert_eq!(g.loss_map_files[12], "Direct Gear.vtlm");

    let mt = formats::read_vgbx_file(&vecto_file("class2-rigid-4x2_vecto3.x/MT_6.vgbx")).unwrap();
    assert_eq!(mt.axle_ratio, 4.18);
    assert_eq!(mt.gear_ratios, vec![6.7, 3.8, 2.29, 1.48, 1.0, 0.73]);
    assert_eq!(
        (mt.gearbox_type.as_str(), mt.traction_interruption_s),
        ("MT", 2.0)
    );
}

#[test]
fn vehicle_40t_and_class5_match_source_md() {
    let v = formats::read_vveh_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vveh",
    ))
    .unwrap();
    assert_eq!(v.vehicle_category, "Tractor");
    assert_eq!(
        (v.curb_mass_kg, v.max_mass_kg, v.cda_m2),
        (7_100.0, 40_000.0, 6.2985)
    );
    assert_eq!(v.rdyn_mm, Some(488.2675));
    assert_eq!(v.axles.len(), 2);
    let (f, r) = (&v.axles[0], &v.axles[1]);
    assert_eq!(
        (f.wheels.as_str(), f.twin_tyres, f.rrc_iso),
        ("315/70 R22.5", false, 0.00555)
    );
    assert_eq!(
        (r.twin_tyres, r.rrc_iso, r.fz_iso_n, r.inertia_kg_m2),
        (true, 0.00628, 31_300.0, 14.9)
    );
    // The wheel string feeds the tyre-size parser: 315/70 R22.5 → 1012.5 mm.
    assert_eq!(
        tyreopt::tyre::parse_tyre_size(&f.wheels)
            .unwrap()
            .diameter_mm,
        1012.5
    );

    let c5 = formats::read_vveh_file(&vecto_file(
        "class5-tractor-4x2_vecto3.x/Class5_Tractor.vveh",
    ))
    .unwrap();
    assert_eq!(
        (c5.curb_mass_kg, c5.cda_m2, c5.rdyn_mm),
        (8_229.0, 5.3, None)
    );
    assert_eq!(c5.axles[1].axle_type, "VehicleDriven");
    assert_eq!((c5.axles[0].rrc_iso, c5.axles[1].rrc_iso), (0.0055, 0.0065));
}

#[test]
fn engines_match_files() {
    let e = formats::read_veng_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.veng",
    ))
    .unwrap();
    assert_eq!(
        (e.displacement_ccm, e.idle_speed_rpm, e.inertia_kg_m2),
        (12_730.0, 560.0, 5.1471)
    );
    assert_eq!(e.full_load_curve_file, "40t_Long_Haul_Truck.vfld");
    assert_eq!(e.fuel_map_file, "40t_Long_Haul_Truck.vmap");
    // Displacement as a string ("6871") in the newer file.
    let e2 = formats::read_veng_file(&vecto_file(
        "class2-rigid-4x2_vecto3.x/Engine_175kW_6.8l.veng",
    ))
    .unwrap();
    assert_eq!(e2.displacement_ccm, 6_871.0);
}

#[test]
fn full_load_curves_match_files_and_rated_power() {
    // 40t: BOM, `n [U/min],Mfull [Nm],Mdrag [Nm],<PT1> [s]`, first row 560,1180,-149.
    let c = formats::read_vfld_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vfld",
    ))
    .unwrap();
    assert_eq!(
        (c.speed_rpm[0], c.full_load_nm[0], c.drag_nm[0]),
        (560.0, 1180.0, -149.0)
    );
    assert_eq!(*c.speed_rpm.last().unwrap(), 2100.0);
    // Class 5: max of T·n·π/30 over the points = 325.03 kW ("rated power 325.0320" in the vsum).
    let c5 =
        formats::read_vfld_file(&vecto_file("class5-tractor-4x2_vecto3.x/325kW.vfld")).unwrap();
    let pmax_kw = c5
        .speed_rpm
        .iter()
        .zip(&c5.full_load_nm)
        .map(|(n, t)| t * tyreopt::units::rpm_to_radps(*n) / 1000.0)
        .fold(0.0, f64::max);
    assert!((pmax_kw - 325.032).abs() < 0.01, "{pmax_kw}");
}

#[test]
fn fuel_map_and_loss_maps_match_files() {
    let m = formats::read_vmap_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vmap",
    ))
    .unwrap();
    assert_eq!(
        (m.speed_rpm[0], m.torque_nm[0], m.fuel_g_per_h[0]),
        (560.0, -149.0, 0.0)
    );
    assert_eq!(*m.fuel_g_per_h.last().unwrap(), 50_653.0);
    // 4-column loss map with efficiency: first row `0,-5000,115,0.977...`.
    let a = formats::read_vtlm_file(&vecto_file(
        "generic-40t-longhaul-truck_vecto3.0.1/Axle.vtlm",
    ))
    .unwrap();
    assert_eq!(
        (
            a.input_speed_rpm[0],
            a.input_torque_nm[0],
            a.torque_loss_nm[0]
        ),
        (0.0, -5000.0, 115.0)
    );
    // Header says `Eff [-]` but rows have 3 cells, or an empty 4th cell.
    let ax12 = formats::read_vtlm_file(&vecto_file(
        "generic-12t-delivery-truck_vecto3.0.1/Axle.vtlm",
    ))
    .unwrap();
    assert_eq!(*ax12.torque_loss_nm.last().unwrap(), 137.5);
    let ind = formats::read_vtlm_file(&vecto_file(
        "generic-12t-delivery-truck_vecto3.0.1/Indirect Gear.vtlm",
    ))
    .unwrap();
    assert_eq!(ind.torque_loss_nm[0], 8.98);
}

#[test]
fn truck_vacc_limits_at_25_and_60_kmh() {
    // Latin-1 `²` in the header.
    let a = formats::read_vacc_file(&vecto_file("declaration-tables_vecto3.0.1/VACC/Truck.vacc"))
        .unwrap();
    assert_eq!(a.speed_kmh, vec![0.0, 25.0, 50.0, 60.0, 120.0]);
    assert_eq!(a.limits_at(25.0), (1.0, -1.0));
    assert_eq!(a.limits_at(60.0), (0.5, -0.5));
    assert_eq!(a.limits_at(200.0), (0.5, -0.5));
    // Halfway between 50 (0.642857143, −1) and 60 (0.5, −0.5).
    let (acc, dec) = a.limits_at(55.0);
    assert!((acc - (0.642857143 + 0.5) / 2.0).abs() < 1e-12);
    assert!((dec + 0.75).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

#[test]
fn non_increasing_distance_names_line_and_values() {
    let p = fixture("non_increasing_distance.vdri");
    let (src, line, msg) = expect_parse(formats::read_vdri_file(&p));
    assert_eq!(src, p.display().to_string());
    assert_eq!(line, 5);
    assert!(msg.contains("<s>") && msg.contains("20 after 20"), "{msg}");
}

#[test]
fn non_numeric_cell_names_the_column() {
    let (_, line, msg) = expect_parse(formats::read_vdri_file(&fixture("non_numeric.vdri")));
    assert_eq!(line, 4);
    assert!(msg.contains("<v>") && msg.contains("fast"), "{msg}");
}

#[test]
fn missing_column_is_reported_on_the_header_line() {
    let (_, line, msg) = expect_parse(formats::read_vdri_file(&fixture(
        "missing_speed_column.vdri",
    )));
    assert_eq!(line, 1);
    assert!(msg.contains("missing column `<v>`"), "{msg}");
}

#[test]
fn negative_stop_counts_comment_and_blank_lines() {
    let (_, line, msg) = expect_parse(formats::read_road_csv_file(&fixture("negative_stop.csv")));
    assert_eq!(line, 6);
    assert!(msg.contains("stop_s") && msg.contains("-3"), "{msg}");
}

#[test]
fn nan_cell_is_rejected() {
    let (_, line, msg) = expect_parse(formats::read_vmap_file(&fixture("nan_fuel.vmap")));
    assert_eq!(line, 4);
    assert!(msg.contains("finite"), "{msg}");
}

#[test]
fn empty_file_is_a_parse_error_at_line_1() {
    let (_, line, msg) = expect_parse(formats::read_vdri_file(&fixture("empty.vdri")));
    assert_eq!(line, 1);
    assert!(msg.contains("empty"), "{msg}");
    let (_, line, _) = expect_parse(formats::parse_vgbx(b"", "g.vgbx"));
    assert_eq!(line, 1);
}

#[test]
fn truncated_json_gives_serde_line() {
    // 10 lines, the last `        "Ratio": 2.59,`; serde_json reports the EOF on that last line.
    let (_, line, msg) = expect_parse(formats::read_vgbx_file(&fixture("truncated.vgbx")));
    assert_eq!(line, 10, "{msg}");
    assert!(msg.contains("EOF"), "{msg}");
    // A type error points at its line: "Ratio" as a string on line 3.
    let (_, line, _) = expect_parse(formats::parse_vgbx(
        b"{\"Body\": {\"Gears\": [\n{\"Ratio\": 2.5},\n{\"Ratio\": \"x\"}]}}",
        "g.vgbx",
    ));
    assert_eq!(line, 3);
}

#[test]
fn positive_drag_is_rejected_with_a_hint() {
    let (_, line, msg) = expect_parse(formats::read_vfld_file(&fixture("positive_drag.vfld")));
    assert_eq!(line, 2);
    assert!(msg.contains("negative"), "{msg}");
}

#[test]
fn missing_file_is_an_io_error_with_the_path() {
    let p = fixture("does_not_exist.vdri");
    match formats::read_vdri_file(&p) {
        Err(Error::Io { path, .. }) => assert_eq!(path, p.display().to_string()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn json_values_out_of_range_are_invalid() {
    let body = |axle: &str| {
        format!(
            r#"{{"Header": {{}}, "Body": {{"CurbWeight": 7100, "MassMax": 40, "CdA": 6.3,
               "AxleConfig": {{"Axles": [{axle}]}}}}}}"#
        )
    };
    let ok = body(r#"{"RRCISO": 0.006, "FzISO": 31300}"#);
    assert!(formats::parse_vveh(ok.as_bytes(), "v").is_ok());
    let bad = body(r#"{"RRCISO": 0.006, "FzISO": -1}"#);
    match formats::parse_vveh(bad.as_bytes(), "v.vveh") {
        Err(Error::Invalid { field, .. }) => {
            assert_eq!(field, "v.vveh: Body.AxleConfig.Axles[0].FzISO")
        }
        other => panic!("{other:?}"),
    }
    let no_rrc = body(r#"{"FzISO": 31300}"#);
    let (_, _, msg) = expect_parse(formats::parse_vveh(no_rrc.as_bytes(), "v"));
    assert!(msg.contains("RRCISO"), "{msg}");
}

// ---------------------------------------------------------------------------------------------
// Road CSV
// ---------------------------------------------------------------------------------------------

#[test]
fn good_road_csv_from_altitudes() {
    let p = formats::read_road_csv_file(&fixture("good_road.csv")).unwrap();
    assert_eq!(p.name, "good_road");
    assert_eq!(p.distance_m, vec![0.0, 200.0, 400.0, 700.0, 1000.0]);
    assert_eq!(p.target_speed_kmh, vec![0.0, 80.0, 80.0, 60.0, 0.0]);
    // (102−100)/200, (102−102)/200, (99−102)/300, (99−99)/300 ×100; the last row repeats.
    assert_eq!(p.grade_pct, vec![1.0, 0.0, -1.0, 0.0, 0.0]);
    assert_eq!(p.stop_s, vec![10.0, 0.0, 0.0, 0.0, 5.0]);
    assert_eq!(p.curvature_per_m, vec![0.0, 0.0, 1.0 / 500.0, 0.0, 0.0]);
}

#[test]
fn longhaul_round_trips_through_road_csv() {
    let p = formats::read_vdri_file(&vecto_file("mission-cycles/LongHaul.vdri")).unwrap();
    let text = formats::write_road_csv(&p);
    let q = formats::parse_road_csv(text.as_bytes(), "LongHaul.csv").unwrap();
    assert_eq!(p, q);
}

fn arb_profile() -> impl Strategy<Value = RoadProfile> {
    prop::collection::vec(
        (
            1e-3f64..1e4,
            // 0 (a stop) or a moving speed (tyreopt::limits: >= 1 km/h).
            prop_oneof![Just(0.0), 1.0f64..130.0],
            -MAX..MAX,
            prop_oneof![Just(0.0), 0.0f64..600.0],
            // Curves drivable at 130 km/h (v² κ <= 4 m/s², tyreopt::limits).
            prop_oneof![Just(0.0), 1e-5f64..0.003],
        ),
        2..40,
    )
    .prop_map(|rows| {
        let mut p = RoadProfile {
            name: "prop".into(),
            ..RoadProfile::default()
        };
        let mut s = -17.25;
        for (ds, v, g, stop, c) in rows {
            s += ds;
            p.distance_m.push(s);
            p.target_speed_kmh.push(v);
            p.grade_pct.push(g);
            p.stop_s.push(stop);
            p.curvature_per_m.push(c);
        }
        p
    })
}
const MAX: f64 = formats::MAX_GRADE_PCT;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// write → parse gives back every value exactly (shortest round-trip float formatting).
    #[test]
    fn road_csv_round_trip_is_exact(p in arb_profile()) {
        let q = formats::parse_road_csv(formats::write_road_csv(&p).as_bytes(), "prop.csv").unwrap();
        prop_assert_eq!(p, q);
    }

    /// The VECTO limits are non-increasing in speed, so the interpolated limits are too, and
    /// stay inside the table's range.
    #[test]
    fn vacc_interpolation_is_monotone_and_bounded(v1 in -10.0f64..150.0, dv in 0.0f64..50.0) {
        let a = formats::parse_vacc(
            b"v [km/h],acc [m/s2],dec [m/s2]\n0,1,-1\n25,1,-1\n50,0.642857143,-1\n60,0.5,-0.5\n120,0.5,-0.5\n",
            "Truck.vacc",
        ).unwrap();
        let (acc1, dec1) = a.limits_at(v1);
        let (acc2, _) = a.limits_at(v1 + dv);
        prop_assert!(acc2 <= acc1 + 1e-15);
        prop_assert!((0.5..=1.0).contains(&acc1));
        prop_assert!((-1.0..=-0.5).contains(&dec1));
    }

    /// The mg/stroke conversion is linear in A and n and in the cylinder count (eq 24).
    #[test]
    fn mg_per_stroke_scales_linearly(a in 0.0f64..300.0, n in 0.0f64..3000.0, z in 1u32..16) {
        let one = formats::engine_csv::mg_per_stroke_to_g_per_h(a, n, 1);
        let many = formats::engine_csv::mg_per_stroke_to_g_per_h(a, n, z);
        prop_assert!((many - f64::from(z) * one).abs() <= 1e-9 * many.abs().max(1.0));
        // Six cylinders: eq 24, 3·A·n/60 mg/s, ×3.6 for g/h.
        let six = formats::engine_csv::mg_per_stroke_to_g_per_h(a, n, 6);
        prop_assert!((six - 3.0 * a * n / 60.0 * 3.6).abs() <= 1e-9 * six.abs().max(1.0));
    }
}

#[test]
fn mg_per_stroke_csv_converts_with_eq_24() {
    let csv = b"# thesis-style map\nspeed_rpm,torque_nm,fuel_mg_per_stroke\n1000,0,20\n1000,1000,120\n1500,1000,125\n";
    let m = formats::parse_fuel_mg_per_stroke_csv(csv, "map.csv", 6).unwrap();
    // 3 · 120 mg · 1000/60 1/s = 6000 mg/s = 21.6 kg/h.
    assert!((m.fuel_g_per_h[1] - 21_600.0).abs() < 1e-9);
    // 3 · 125 · 1500/60 = 9375 mg/s = 33 750 g/h.
    assert!((m.fuel_g_per_h[2] - 33_750.0).abs() < 1e-9);
    assert_eq!(m.speed_rpm, vec![1000.0, 1000.0, 1500.0]);
}

/// VECTO 2.x job files write an auxiliary's `Technology` as one string (3.x: a list). The
/// shipped 2015 12 t job parses, and is then refused by name: its technologies are not the
/// generic ones whose declaration powers tyreopt has.
#[test]
fn vecto_2x_job_technology_string_parses_and_is_refused_by_key() {
    let job = vecto_dir().join("generic-12t-delivery-truck_vecto3.0.1/12t Delivery Truck.vecto");
    let spec = formats::vecto::read_vecto_job_file(&job).unwrap();
    assert_eq!(
        spec.aux[0],
        (
            "FAN".to_string(),
            vec!["Belt driven or driven via transm. - Discrete step clutch".to_string()]
        )
    );
    let opts = formats::vecto_vehicle::VectoVehicleOptions::group5_longhaul(0.0);
    let e = formats::vecto_vehicle::load_vecto_job_with(&job, &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Body.Aux[0].Technology"), "{e}");
}
