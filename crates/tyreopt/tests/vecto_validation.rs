//! The constant-efficiency option (`VectoLossModel::Efficiencies`, fuel-optimal gears, the
//! engine's inertia as a constant mass share): VECTO's own generic Class 5 tractor (VECTO 3.x
//! declaration files, `data/vecto/
//! class5-tractor-4x2_vecto3.x/`) run through tyreopt on the LongHaul cycle, compared with
//! VECTO's published results in `Class5_Tractor_DECL.vsum` (rows 3-0, 3-1, 3-2: payload 0,
//! 19 300 kg reference, 24 271 kg full; + 7 500 kg semitrailer).
//!
//! ## Setup (no tuning to the answer)
//! - Truck and tyres from [`load_vecto_vehicle`] with the group 5 LongHaul declaration inputs;
//!   declared-RRC model (VECTO's β = 0.9 load law); the substitute VECTO 3.0.1 `Indirect/Direct
//!   Gear.vtlm` (the current AMT's per-gear maps are not available) and the tractor's axle map,
//!   turned into constant efficiencies at 80 km/h cruise.
//! - CdA: VECTO's declaration cross-wind correction (tested against VECTO's own unit-test
//!   values below), averaged over our drive with air-work weights. Without it tyreopt's E_air is
//!   16 % below VECTO's; with it, within 1 %.
//! - Fuel density for l/100 km: 0.8320 kg/L, the value the vsum implies (291.7726 g/km ÷
//!   35.0688 l/100 km); g/km is compared as well, which does not depend on it.
//!
//! ## The differences we see and why (reference load, numbers printed by the test)
//! - **E_roll**: the semitrailer's three axles run on VECTO's generic trailer tyre (5.55 kg/t at
//!   37.5 kN), the tractor's on its own; with VECTO's axle shares the sum of `roll_*` agrees
//!   with the vsum's E_roll within 1 % in all three rows. (The 2-axle model that put the
//!   trailer's 55 % on the drive tyre was +8 % here, and its fuel agreement came partly from
//!   that error cancelling the driveline's.)
//! - **Driveline losses −10 … −45 %** (tyreopt's driveline loss vs VECTO's E_gbx_axl_loss +
//!   E_ret_loss): VECTO's loss maps have a torque-independent drag part, paid also while coasting
//!   and at part load, plus a secondary retarder's idle losses (1.9 kWh); constant efficiencies
//!   lose nothing at zero torque. The gap is largest empty (low torque).
//! - **E_brake**: tyreopt's brake term includes engine motoring drag; compared with VECTO's
//!   E_brake + |E_clutch_neg| it agrees within a few %. The rest: VECTO's look-ahead coasting
//!   and overspeed (+5 km/h downhill) vs our driver, 0.5 s steps vs a 10 m grid.
//! - **E_grad, E_inertia**: both ≈ 0 on this cycle (net Δh −2.55 m), compared in absolute kWh.
//! - **Fuel**: low by the driveline's missing drag losses (above). Remaining modelling
//!   differences: scattered-map interpolation (VECTO Delaunay, ours its own), no PT1 transient
//!   full load, fuel-optimal gear choice vs VECTO's shift polygons, no engine inertia power in
//!   the map torque. The vsum's WHTC correction is 1.0 (FC-WHTCc = FC-Map), so it adds nothing.

use std::path::{Path, PathBuf};

use tyreopt::formats::vecto_vehicle::*;
use tyreopt::tyre::RrcChoice;
use tyreopt::units::G;
use tyreopt::{Compiled, Error, Inputs, MissionSpec, Options, Report, Scenario};

fn c5(f: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vecto/class5-tractor-4x2_vecto3.x")
        .join(f)
}
fn g40(f: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vecto/generic-40t-longhaul-truck_vecto3.0.1")
        .join(f)
}

/// VECTO's fuel density implied by the vsum [kg/L]: 291.7726 g/km / 350.688 ml/km.
const VSUM_DENSITY_KG_PER_L: f64 = 0.8320;
/// LongHaul distance [km] (vsum `distance [km]`).
const LH_KM: f64 = 100.185;

/// One row of `Class5_Tractor_DECL.vsum` (the columns we compare), read from the file.
#[derive(Debug, Clone, Copy)]
struct VsumRow {
    mass_kg: f64,
    loading_kg: f64,
    time_s: f64,
    fc_g_per_km: f64,
    fc_l_per_100km: f64,
    e_air: f64,
    e_roll: f64,
    e_grad: f64,
    e_inertia: f64,
    e_brake: f64,
    e_gbx_axl: f64,
    e_ret: f64,
    e_clutch_neg: f64,
    e_aux: f64,
    e_fcmap_pos: f64,
}

fn vsum_rows() -> Vec<VsumRow> {
    let text = std::fs::read_to_string(c5("Class5_Tractor_DECL.vsum")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| h.trim() == name).unwrap();
    let mut rows = Vec::new();
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        if c.len() < header.len() / 2 || c[col("Cycle [-]")] != "LongHaul.vdri" {
            continue;
        }
        let f = |name: &str| c[col(name)].trim().parse::<f64>().unwrap();
        rows.push(VsumRow {
            mass_kg: f("Mass [kg]"),
            loading_kg: f("Loading [kg]"),
            time_s: f("time [s]"),
            fc_g_per_km: f("FC-Final [g/km]"),
            fc_l_per_100km: f("FC-Final [l/100km]"),
            e_air: f("E_air [kWh]"),
            e_roll: f("E_roll [kWh]"),
            e_grad: f("E_grad [kWh]"),
            e_inertia: f("E_inertia [kWh]"),
            e_brake: f("E_brake [kWh]"),
            e_gbx_axl: f("E_gbx_axl_loss [kWh]"),
            e_ret: f("E_ret_loss [kWh]"),
            e_clutch_neg: f("E_clutch_neg [kWh]"),
            e_aux: f("E_aux_sum [kWh]"),
            e_fcmap_pos: f("E_fcmap_pos [kWh]"),
        });
    }
    rows
}

fn options(payload_kg: f64, crosswind: CrossWind) -> VectoVehicleOptions {
    VectoVehicleOptions {
        substitute_gear_loss_maps: Some(GearLossMaps {
            indirect: g40("Indirect Gear.vtlm"),
            direct: g40("Direct Gear.vtlm"),
        }),
        crosswind,
        // this file checks the constant-efficiency option (tests/vecto_parity.rs the maps)
        loss_model: VectoLossModel::Efficiencies,
        per_gear_inertia: false,
        shift: tyreopt::truck::ShiftStrategy::FuelOptimal,
        ..VectoVehicleOptions::group5_longhaul(payload_kg)
    }
}

fn load(payload_kg: f64, crosswind: CrossWind) -> VectoVehicle {
    // the engine's own files, 0 N·m cut-off row at 2 200 rpm included
    load_vecto_vehicle(
        &c5("Class5_Tractor.vveh"),
        &c5("AMT_12.vgbx"),
        &c5("Engine_325kW_12.7l.veng"),
        &options(payload_kg, crosswind),
    )
    .unwrap()
}

fn mission(payload_kg: f64, step_m: f64) -> MissionSpec {
    let mut m = vecto_mission("LongHaul (VECTO)", "embedded:longhaul", payload_kg).unwrap();
    m.economics.fuel_density_kg_per_l = VSUM_DENSITY_KG_PER_L;
    m.driver.step_m = step_m;
    m
}

fn declared() -> Options {
    Options {
        rrc_model: RrcChoice::Declared,
        ..Options::default()
    }
}

/// Load the VECTO vehicle on mission `m` under the declared-RRC model and compile it (the
/// driver plans with the truck's wheel, which `load_vecto_vehicle` sets to the drive tyre's).
fn compiled(v: &VectoVehicle, m: &MissionSpec) -> (Inputs, Compiled) {
    let s = Scenario {
        truck: v.truck.clone(),
        fitment: v.fitment.clone(),
        mission: m.clone(),
        options: declared(),
    };
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    (i, c)
}

/// Run the Class 5 at `payload_kg` with the cycle-weighted cross-wind CdA; returns the report
/// and the CdA used.
fn run(payload_kg: f64, step_m: f64) -> (Report, f64) {
    let m = mission(payload_kg, step_m);
    let v0 = load(payload_kg, CrossWind::None);
    let (_, c0) = compiled(&v0, &m);
    let cda = cycle_weighted_crosswind_cda_m2(
        c0.cycle(),
        v0.declared_cd_a_m2,
        &CROSSWIND_TRACTOR_SEMITRAILER,
    )
    .unwrap();
    let v = load(payload_kg, CrossWind::Effective { cd_a_m2: cda });
    let (i, c) = compiled(&v, &m);
    (c.evaluate(&i.fitment).unwrap(), cda)
}

fn rel(ours: f64, theirs: f64) -> f64 {
    ours / theirs - 1.0
}

// ---------------------------------------------------------------------------------------------
// Building blocks against independent values
// ---------------------------------------------------------------------------------------------

/// VECTO's unit test `CrossWindCorrectionTest` (VectoCoreTest, DeclarationDataAdapter tests):
/// Tractor, CdA 6.46 m² → effective CdA at the given speeds (grid points and interpolated).
#[test]
fn crosswind_correction_reproduces_vecto_unit_test_values() {
    let cases = [
        (0.0, 8.12204),
        (60.0, 8.12204),
        (75.0, 7.67058),
        (100.0, 7.23735),
        (52.1234, 8.12196),
        (73.5432, 7.70815),
        (92.8765, 7.33443),
        (100.449, 7.2321466),
        (103.0, 7.2025564),
        (105.0, 7.17936),
        (115.0, 7.08174),
        (130.0, 6.96979),
    ];
    for (kmh, expected) in cases {
        let got = vecto_crosswind_cda_m2(6.46, kmh, &CROSSWIND_TRACTOR_SEMITRAILER).unwrap();
        assert!(
            (got - expected).abs() < 2e-4,
            "{kmh} km/h: {got} vs VECTO {expected}"
        );
    }
    assert!(vecto_crosswind_cda_m2(6.46, 130.1, &CROSSWIND_TRACTOR_SEMITRAILER).is_err());
    assert!(vecto_crosswind_cda_m2(-1.0, 80.0, &CROSSWIND_TRACTOR_SEMITRAILER).is_err());
}

/// VECTO's RRC formula with its 3.x generic trailer tyre reproduces the vsum's E_roll:
/// E_roll = RRC·m·g·distance (LongHaul is nearly flat: cos α = 1 to 1e-5).
#[test]
fn vecto_total_rrc_reproduces_vsum_rolling_energy() {
    let rows = vsum_rows();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let s = GROUP5_LONGHAUL_AXLE_SHARES;
        let rrc = vecto_total_rrc(
            &[
                (s.steer, 0.0055, 33_350.0, 2),
                (s.drive, 0.0065, 33_350.0, 4),
                (s.trailer, VECTO_TRAILER_RRC_ISO, VECTO_TRAILER_FZ_ISO_N, 6),
            ],
            r.mass_kg + r.loading_kg,
        )
        .unwrap();
        let e = rrc * (r.mass_kg + r.loading_kg) * G * LH_KM * 1000.0 / 3.6e6;
        assert!(
            rel(e, r.e_roll).abs() < 1e-3,
            "{} kg: {e} kWh vs vsum {}",
            r.loading_kg,
            r.e_roll
        );
    }
    assert!(vecto_total_rrc(&[(0.5, 0.006, 0.0, 2)], 1e4).is_err());
    assert!(vecto_total_rrc(&[(0.5, 0.006, 3e4, 0)], 1e4).is_err());
}

#[test]
fn loss_map_interpolation_is_exact_for_bilinear_maps() {
    // loss = 2 + 0.01 n + 0.02 T + 1e-5 n T on a 3 × 4 grid.
    let f = |n: f64, t: f64| 2.0 + 0.01 * n + 0.02 * t + 1e-5 * n * t;
    let mut m = tyreopt::formats::LossMap {
        input_speed_rpm: vec![],
        input_torque_nm: vec![],
        torque_loss_nm: vec![],
    };
    for n in [0.0, 1000.0, 2500.0] {
        for t in [-500.0, 0.0, 800.0, 3000.0] {
            m.input_speed_rpm.push(n);
            m.input_torque_nm.push(t);
            m.torque_loss_nm.push(f(n, t));
        }
    }
    for (n, t) in [
        (500.0, 400.0),
        (1234.5, 2999.0),
        (2500.0, -500.0),
        (10.0, 1.0),
    ] {
        let l = loss_map_torque_loss_nm(&m, n, t).unwrap();
        assert!((l - f(n, t)).abs() < 1e-9, "{n} {t}: {l} vs {}", f(n, t));
    }
    // Clamped outside: the edge value.
    let l = loss_map_torque_loss_nm(&m, 4000.0, 5000.0).unwrap();
    assert!((l - f(2500.0, 3000.0)).abs() < 1e-9);
    // Efficiency: T_in − loss(T_in) = T_out / ratio, solved in closed form for the linear map.
    let (n, t_out, ratio) = (1200.0, 2000.0, 2.5);
    let (eta, t_in) = loss_map_efficiency(&m, n, t_out, ratio).unwrap();
    let closed = (t_out / ratio + 2.0 + 0.01 * n) / (1.0 - 0.02 - 1e-5 * n);
    assert!((t_in - closed).abs() < 1e-6, "{t_in} vs {closed}");
    assert!((eta - t_out / ratio / closed).abs() < 1e-9);
    assert!(loss_map_efficiency(&m, n, -1.0, ratio).is_err());
}

// ---------------------------------------------------------------------------------------------
// The loader
// ---------------------------------------------------------------------------------------------

#[test]
fn loader_maps_the_class5_tractor() {
    let v = load(GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG, CrossWind::None);
    let t = &v.truck;
    assert_eq!(t.curb_mass_kg, 8229.0);
    let st = t.semitrailer.as_ref().expect("a semitrailer");
    assert_eq!(st.curb_mass_kg, 7500.0);
    assert_eq!(t.payload_capacity(), 40_000.0 - 15_729.0);
    assert_eq!((t.tyres_front, t.tyres_rear, t.tyres_trailer()), (2, 4, 6));
    assert_eq!(t.cd_a_m2, 5.3);
    assert_eq!(t.aux_power_kw, CLASS5_LONGHAUL_AUX_KW);
    assert_eq!(
        t.powertrain.gear_ratios,
        vec![
            14.93, 11.64, 9.02, 7.04, 5.64, 4.4, 3.39, 2.65, 2.05, 1.6, 1.28, 1.0
        ]
    );
    assert_eq!(t.powertrain.final_drive_ratio, 2.64);
    assert_eq!(t.engine.idle_speed_rpm, 600.0);
    assert!((t.engine.displacement_l - 12.74).abs() < 1e-12);
    assert!(t.engine.fuel_map.ends_with("325kW.vmap"));
    // VECTO's fixed shares 20/25/55 at every payload.
    for p in [0.0, 19_300.0, 24_271.0] {
        let l = t.axle_loads(p, tyreopt::truck::LoadType::Liquid);
        let w = l.mass_kg * G;
        assert!((l.front_n / w - 0.20).abs() < 1e-12);
        assert!((l.rear_n / w - 0.25).abs() < 1e-12);
        assert!((l.trailer_n / w - 0.55).abs() < 1e-12);
        assert!((l.mass_kg - (15_729.0 + p)).abs() < 1e-9);
    }
    let tt = v.fitment.trailer.as_ref().expect("a trailer tyre");
    assert_eq!(tt.declared_rrc_kg_per_t, Some(5.55));
    assert_eq!(tt.fz_iso_n, Some(37_500.0));
    assert_eq!(tt.size.as_deref(), Some("385/65 R22.5"));
    let (f, r) = (&v.fitment.front, &v.fitment.rear);
    assert_eq!(f.declared_rrc_kg_per_t, Some(5.5));
    assert_eq!(r.declared_rrc_kg_per_t, Some(6.5));
    assert_eq!((f.fz_iso_n, r.fz_iso_n), (Some(33_350.0), Some(33_350.0)));
    assert_eq!(f.wheel_inertia_kg_m2, Some(14.9));
    assert_eq!(f.size.as_deref(), Some("315/70 R22.5"));
    // Efficiencies from maps, in the plausible range of VECTO generic maps.
    let e = &v.efficiencies;
    assert!(
        e.sources.iter().all(|s| !s.contains("fallback")),
        "{:?}",
        e.sources
    );
    assert!((0.93..0.98).contains(&e.axle), "{e:?}");
    assert!((0.96..0.995).contains(&e.direct_gear), "{e:?}");
    assert!(e.indirect_gear < e.direct_gear);
    // Top gear at 80 km/h: n = v / r_dyn · i_axle, r_dyn = 1012.5 mm · 3.03 / 2π.
    let r_dyn = 1.0125 * 3.03 / (2.0 * std::f64::consts::PI);
    let n = 80.0 / 3.6 / r_dyn * 2.64 * 30.0 / std::f64::consts::PI;
    assert!((e.engine_speed_rpm - n).abs() < 1e-9);
    // Without substitute maps: the documented fallback constants.
    let o = VectoVehicleOptions::group5_longhaul(0.0);
    let v2 = load_vecto_vehicle(
        &c5("Class5_Tractor.vveh"),
        &c5("AMT_12.vgbx"),
        &c5("Engine_325kW_12.7l.veng"),
        &o,
    )
    .unwrap();
    assert_eq!(
        v2.truck.powertrain.direct_gear_efficiency,
        FALLBACK_DIRECT_GEAR_EFFICIENCY
    );
    assert_eq!(
        v2.truck.powertrain.gearbox_efficiency,
        FALLBACK_INDIRECT_GEAR_EFFICIENCY
    );
}

fn invalid_field(r: Result<VectoVehicle, Error>) -> (String, String) {
    match r {
        Err(Error::Invalid { field, message }) => (field, message),
        other => panic!("expected Error::Invalid, got {other:?}"),
    }
}

#[test]
fn loader_errors_name_the_file_and_field() {
    let (vveh, vgbx, veng) = (
        c5("Class5_Tractor.vveh"),
        c5("AMT_12.vgbx"),
        c5("Engine_325kW_12.7l.veng"),
    );
    let ok = VectoVehicleOptions::group5_longhaul(1000.0);
    // Options.
    let mut o = ok.clone();
    o.axle_shares.trailer = 0.6;
    let (f, m) = invalid_field(load_vecto_vehicle(&vveh, &vgbx, &veng, &o));
    assert_eq!(f, "vecto_options.axle_shares");
    assert!(m.contains("must be 1"), "{m}");
    let mut o = ok.clone();
    o.payload_kg = f64::NAN;
    let (f, _) = invalid_field(load_vecto_vehicle(&vveh, &vgbx, &veng, &o));
    assert_eq!(f, "vecto_options.payload_kg");
    let mut o = ok.clone();
    o.max_total_mass_kg = 10_000.0;
    let (f, _) = invalid_field(load_vecto_vehicle(&vveh, &vgbx, &veng, &o));
    assert_eq!(f, "vecto_options.max_total_mass_kg");
    // Missing files.
    match load_vecto_vehicle(&c5("nope.vveh"), &vgbx, &veng, &ok) {
        Err(Error::Io { path, .. }) => assert!(path.ends_with("nope.vveh")),
        other => panic!("{other:?}"),
    }
    let dir = std::env::temp_dir().join(format!("tyreopt-vecto-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A .veng whose fuel map does not exist: the error names the file and the referencing field.
    let text = std::fs::read_to_string(&veng)
        .unwrap()
        .replace("325kW.vmap", "missing.vmap");
    let bad_veng = dir.join("bad.veng");
    std::fs::write(&bad_veng, text).unwrap();
    match load_vecto_vehicle(&vveh, &vgbx, &bad_veng, &ok) {
        Err(Error::Io { path, message }) => {
            assert!(path.ends_with("missing.vmap"), "{path}");
            assert!(
                message.contains("bad.veng") && message.contains("Body.FuelMap"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A three-axle vehicle.
    let text = std::fs::read_to_string(&vveh).unwrap();
    let body: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut body3 = body.clone();
    let axles = body3["Body"]["AxleConfig"]["Axles"].as_array_mut().unwrap();
    axles.push(axles[1].clone());
    let p3 = dir.join("three.vveh");
    std::fs::write(&p3, serde_json::to_string(&body3).unwrap()).unwrap();
    let (f, m) = invalid_field(load_vecto_vehicle(&p3, &vgbx, &veng, &ok));
    assert!(f.ends_with("three.vveh: Body.AxleConfig.Axles"), "{f}");
    assert!(m.contains("3 axles"), "{m}");
    // A bad tyre size.
    let mut bodyw = body.clone();
    bodyw["Body"]["AxleConfig"]["Axles"][1]["Wheels"] = "R22.5".into();
    let pw = dir.join("wheels.vveh");
    std::fs::write(&pw, serde_json::to_string(&bodyw).unwrap()).unwrap();
    let (f, _) = invalid_field(load_vecto_vehicle(&pw, &vgbx, &veng, &ok));
    assert!(
        f.ends_with("wheels.vveh: Body.AxleConfig.Axles[1].Wheels"),
        "{f}"
    );
}

// ---------------------------------------------------------------------------------------------
// The validation
// ---------------------------------------------------------------------------------------------

/// Energy terms and fuel vs the vsum for the three LongHaul rows. Bounds (see the module docs
/// for each reason): fuel g/km and l/100 km within 6 % (reference and full) / 10 % (empty, where
/// the missing drag losses weigh most); E_air within 0.5 %; E_roll (the sum over steer, drive and
/// semitrailer axles, each on its own tyre) within 1 %; E_aux
/// within 2 %; E_grad and E_inertia within 0.05 kWh; E_brake (with engine drag) within 20 %;
/// driveline losses below VECTO's (no drag part) but above half of them; positive engine work
/// within 10 %. fuel(ref) > fuel(empty), and fuel(full) > fuel(ref), as in the vsum.
#[test]
fn class5_longhaul_vs_vecto_vsum() {
    let rows = vsum_rows();
    let mut fuel = Vec::new();
    eprintln!(
        "{:>7} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "payload",
        "g/km",
        "l/100km",
        "E_air",
        "E_roll",
        "E_grad",
        "E_brake+drag",
        "driveline",
        "E_aux",
        "E_eng_pos"
    );
    for r in &rows {
        let (rep, cda) = run(r.loading_kg, 10.0);
        let e = &rep.energy_kwh;
        let g_km = rep.fuel.kg * 1000.0 / rep.distance_km;
        let brake_vecto = r.e_brake - r.e_clutch_neg;
        let loss_vecto = r.e_gbx_axl + r.e_ret;
        let roll = e.roll_steer + e.roll_drive + e.roll_trailer;
        eprintln!(
            "{:>7} {:>5.1}/{:>5.1} {:>5.2}/{:>5.2} {:>5.1}/{:>5.1} {:>5.1}/{:>5.1} {:>5.2}/{:>5.2} {:>5.1}/{:>5.1} {:>5.1}/{:>5.1} {:>5.2}/{:>5.2} {:>5.1}/{:>5.1}  (ours/VECTO; CdA {cda:.3} m², {:.0}/{:.0} s)",
            r.loading_kg,
            g_km,
            r.fc_g_per_km,
            rep.fuel.l_per_100km,
            r.fc_l_per_100km,
            e.air,
            r.e_air,
            roll,
            r.e_roll,
            e.grade,
            r.e_grad,
            e.brake + e.engine_drag,
            brake_vecto,
            e.driveline_loss,
            loss_vecto,
            e.aux,
            r.e_aux,
            e.engine_positive,
            r.e_fcmap_pos,
            rep.duration_s,
            r.time_s
        );
        assert!((rep.distance_km - LH_KM).abs() < 0.01);
        assert!((rep.subject.mass_kg - r.mass_kg - r.loading_kg).abs() < 1e-6);
        let fuel_tol = if r.loading_kg == 0.0 { 0.10 } else { 0.06 };
        assert!(
            rel(g_km, r.fc_g_per_km).abs() < fuel_tol,
            "g/km {g_km} vs {}",
            r.fc_g_per_km
        );
        assert!(
            rel(rep.fuel.l_per_100km, r.fc_l_per_100km).abs() < fuel_tol,
            "l/100km {} vs {}",
            rep.fuel.l_per_100km,
            r.fc_l_per_100km
        );
        assert!(
            rel(e.air, r.e_air).abs() < 0.005,
            "E_air {} vs {}",
            e.air,
            r.e_air
        );
        // E_roll: each axle group on its own tyre (the semitrailer on VECTO's generic trailer
        // tyre), VECTO's axle data only: within 1 % of the vsum.
        assert!(
            rel(roll, r.e_roll).abs() < 0.01,
            "E_roll {roll} vs {}",
            r.e_roll
        );
        assert!(e.roll_trailer > e.roll_drive && e.roll_drive > e.roll_steer);
        assert!(
            rel(e.aux, r.e_aux).abs() < 0.02,
            "E_aux {} vs {}",
            e.aux,
            r.e_aux
        );
        assert!(
            (e.grade - r.e_grad).abs() < 0.05,
            "E_grad {} vs {}",
            e.grade,
            r.e_grad
        );
        assert!((e.inertia - r.e_inertia).abs() < 0.05);
        assert!(
            rel(e.brake + e.engine_drag, brake_vecto).abs() < 0.20,
            "E_brake + engine drag {} vs {brake_vecto}",
            e.brake + e.engine_drag
        );
        assert!(
            e.driveline_loss < loss_vecto && e.driveline_loss > 0.5 * loss_vecto,
            "driveline {} vs {loss_vecto}",
            e.driveline_loss
        );
        assert!(rel(e.engine_positive, r.e_fcmap_pos).abs() < 0.10);
        fuel.push(g_km);
    }
    // Rows: empty, reference, full.
    assert!(fuel[1] > fuel[0] && fuel[2] > fuel[1], "{fuel:?}");
}

/// Without the cross-wind correction E_air is ~16 % low, and scaling it by the effective / declared
/// CdA ratio recovers VECTO's value: the whole E_air gap is the declaration cross-wind correction.
#[test]
fn e_air_gap_is_the_crosswind_correction() {
    let r = vsum_rows()[1];
    let m = mission(r.loading_kg, 10.0);
    let v = load(r.loading_kg, CrossWind::None);
    let (i, c) = compiled(&v, &m);
    let rep = c.evaluate(&i.fitment).unwrap();
    let cda =
        cycle_weighted_crosswind_cda_m2(c.cycle(), 5.3, &CROSSWIND_TRACTOR_SEMITRAILER).unwrap();
    eprintln!(
        "E_air declared CdA {:.2} kWh, VECTO {:.2}; effective CdA {cda:.3}",
        rep.energy_kwh.air, r.e_air
    );
    assert!(rel(rep.energy_kwh.air, r.e_air) < -0.12);
    assert!(rel(rep.energy_kwh.air * cda / 5.3, r.e_air).abs() < 0.02);
}

/// The 10 m grid is fine enough: 20 m changes fuel by < 0.2 %.
#[test]
fn step_20m_changes_fuel_by_less_than_0_2_pct() {
    let (a, _) = run(GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG, 10.0);
    let (b, _) = run(GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG, 20.0);
    let d = rel(b.fuel.kg, a.fuel.kg);
    eprintln!("step 20 m vs 10 m: {:+.3} % fuel", d * 100.0);
    assert!(d.abs() < 0.002, "{d}");
}
