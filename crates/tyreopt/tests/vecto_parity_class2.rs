//! VECTO parity on a second vehicle (issue 12, docs/VECTO-PARITY.md §3b): the generic Class 2
//! rigid 4x2 (11.99 t, MT 6-speed) with the standard trailer T1 on LongHaul, against the
//! Class 2 rows `1-0`, `1-1`, `1-2` of `Class2_RigidTruck_DECL.vsum` (the file also holds rows
//! `2-*` of the Class 5 job, and RegionalDelivery rows made on an older cycle: both unused).
//! The job file `data/vecto/class2-parity/Class2_RigidTruck_DECL.vecto` is tyreopt's (VECTO's own
//! Class 2 job is not public); `data/vecto/class2-parity.toml` names the gear maps (Gear_3 is
//! VECTO's, the others reconstructions). Inputs come only from the VECTO files and the
//! declaration tables; nothing is tuned to the answer.

use std::path::PathBuf;

use tyreopt::formats::vecto_vehicle::{
    CLASS2_LONGHAUL_AUX_KW, VectoVehicleOptions, read_file_overlay, vecto_job_declaration,
};
use tyreopt::formats::vsum::parse_vsum;
use tyreopt::study::vecto::{CheckRow, VectoRun, check};

fn data(f: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vecto")
        .join(f)
}

fn job() -> PathBuf {
    data("class2-parity/Class2_RigidTruck_DECL.vecto")
}

fn rows() -> Vec<CheckRow> {
    let bytes = std::fs::read(data(
        "class2-rigid-4x2_vecto3.x/Class2_RigidTruck_DECL.vsum",
    ))
    .unwrap();
    let vsum = parse_vsum(&bytes, "Class2_RigidTruck_DECL.vsum").unwrap();
    // the Class 2 job's rows only
    let mine: Vec<_> = vsum
        .into_iter()
        .filter(|r| r.job.starts_with("1-"))
        .collect();
    // the group-2 declaration values are the job's (`vecto_job_declaration`); these options
    // give the loss model, overlay and shift strategy
    let mut vehicle = VectoVehicleOptions::group5_longhaul(0.0);
    vehicle.file_overlay = read_file_overlay(&data("class2-parity.toml")).unwrap();
    let r = VectoRun {
        road: "embedded:longhaul".into(),
        vehicle,
        step_m: None,
        fuel_density_kg_per_l: None,
        rrc_model: tyreopt::tyre::RrcChoice::Declared,
    };
    check(&job(), &mine, "LongHaul.vdri", &r).unwrap()
}

fn term(r: &CheckRow, name: &str) -> (f64, f64, f64) {
    let t = r.terms.iter().find(|t| t.term == name).unwrap();
    (t.tyreopt, t.vecto, t.rel)
}

/// The job is read as group 2: T1 trailer (ΔCdA 1.3 m²), RigidSolo cross-wind set (VECTO 3.x
/// picks it by vehicle category), the vsum's masses: vehicle 4 670 + 1 900 + 3 400 = 9 970 kg,
/// maximum 11 990 + 10 500 = 22 490 kg (= 9 970 + the vsum's full load 12 520 kg).
#[test]
fn class2_job_is_group2_with_trailer_t1() {
    let d = vecto_job_declaration(&job()).unwrap();
    assert_eq!(d.group, 2);
    assert_eq!(d.delta_cd_a_m2, 1.3);
    assert_eq!(d.crosswind.a2, 0.017746);
    let o = d.options(&VectoVehicleOptions::group5_longhaul(0.0));
    assert_eq!(4_670.0 + o.extra_mass_kg, 9_970.0);
    assert_eq!(o.max_total_mass_kg, 9_970.0 + 12_520.0);
    assert_eq!(o.trailer_tyres, 2);
    // the vsum's E_aux_sum / time of the empty row: 4.6424 kWh over 4533.9235 s
    assert!((CLASS2_LONGHAUL_AUX_KW / (4.6424 * 3600.0 / 4533.9235) - 1.0).abs() < 1e-3);
}

/// Every term at the three LongHaul payloads, printed, against the bounds that hold: E_roll
/// within 2 % (1 % at the two loaded rows; the empty row is −1.5 %), fuel within 3 % (2 % at
/// the loaded rows), E_air within 4 %, E_grad within 2 %, gearbox + axle losses within 4 %
/// (five of six gear maps are reconstructions), E_brake within 3 %, E_brake + engine drag at
/// the clutch within 7 % and time within 2.5 % (the MT's 2 s traction interruption per shift,
/// `TracInt`, adds 31–79 s; without it the time was within 0.4 %, docs/VECTO-PARITY.md §3b).
#[test]
fn class2_longhaul_term_by_term() {
    let rows = rows();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert!(r.loss_maps_missing.is_empty(), "{:?}", r.loss_maps_missing);
        for t in &r.terms {
            eprintln!(
                "{:>6} kg {:<30} {:>10.3} {:>10.3} {:>+7.2} %",
                r.loading_kg,
                t.term,
                t.tyreopt,
                t.vecto,
                t.rel * 100.0
            );
        }
        let loaded = r.loading_kg > 0.0;
        for (name, tol) in [
            ("e_roll_kwh", if loaded { 0.01 } else { 0.02 }),
            ("fuel_g_per_km", if loaded { 0.02 } else { 0.03 }),
            ("e_air_kwh", 0.04),
            ("e_grad_kwh", 0.02),
            ("e_gbx_axl_loss_kwh", 0.04),
            ("e_brake_kwh", 0.03),
            ("e_brake_plus_engine_drag_kwh", 0.07),
            ("time_s", 0.025),
        ] {
            let (a, b, rel) = term(r, name);
            assert!(rel.abs() < tol, "{} kg {name}: {a} vs {b}", r.loading_kg);
        }
        // no retarder on this truck, in either
        assert_eq!(term(r, "e_ret_loss_kwh").0, 0.0);
        assert!((r.vecto_fc_correction - 1.0).abs() < 1e-9);
    }
}

/// The group-2 reference payload from VECTO's declaration rules (truck `Payloads.csv` +
/// 75 % of T1's) is the vsum's reference row's loading, and group 5's is the segment table's.
#[test]
fn reference_payloads_are_the_vsums() {
    let d2 = vecto_job_declaration(&job()).unwrap();
    assert!((d2.reference_payload_kg() - 9_866.176_5).abs() < 1e-3);
    let d5 = vecto_job_declaration(&data(
        "class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vecto",
    ))
    .unwrap();
    assert_eq!(d5.reference_payload_kg(), 19_300.0);
}
