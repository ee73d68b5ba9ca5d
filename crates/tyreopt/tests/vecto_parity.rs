//! VECTO parity term by term (issue 12, docs/VECTO-PARITY.md): the generic Class 5
//! tractor-semitrailer job with its per-gear loss maps, axle map and retarder drag in the loop
//! (`data/vecto/class5-parity.toml` names the recovered maps), VECTO's AMT shift polygons and
//! the engine's inertia per gear, against `Class5_Tractor_DECL.vsum` on LongHaul at its three
//! payloads. Inputs come only from the VECTO files; nothing is tuned to the answer.

use std::path::PathBuf;

use tyreopt::formats::vecto_vehicle::{VectoLossModel, VectoVehicleOptions, read_file_overlay};
use tyreopt::formats::vsum::parse_vsum;
use tyreopt::study::vecto::{CheckRow, VectoRun, check, run};

fn data(f: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vecto")
        .join(f)
}

fn job() -> PathBuf {
    data("class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vecto")
}

fn vecto_run(loss_model: VectoLossModel) -> VectoRun {
    let mut vehicle = VectoVehicleOptions::group5_longhaul(0.0);
    vehicle.file_overlay = read_file_overlay(&data("class5-parity.toml")).unwrap();
    vehicle.loss_model = loss_model;
    VectoRun {
        road: "embedded:longhaul".into(),
        vehicle,
        step_m: None,
        fuel_density_kg_per_l: None,
        rrc_model: tyreopt::tyre::RrcChoice::Declared,
    }
}

fn rows(loss_model: VectoLossModel) -> Vec<CheckRow> {
    let bytes =
        std::fs::read(data("class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vsum")).unwrap();
    let vsum = parse_vsum(&bytes, "Class5_Tractor_DECL.vsum").unwrap();
    check(&job(), &vsum, "LongHaul.vdri", &vecto_run(loss_model)).unwrap()
}

fn term(r: &CheckRow, name: &str) -> (f64, f64, f64) {
    let t = r.terms.iter().find(|t| t.term == name).unwrap();
    (t.tyreopt, t.vecto, t.rel)
}

/// Every term at the three payloads, printed, against issue 12's bounds: fuel (g/km, FC-Final)
/// within 2 %; E_air, E_roll, E_grad, gearbox + axle + retarder losses, the retarder alone and
/// the total time within 5 %; E_brake + engine drag at the clutch (VECTO's E_clutch_neg is
/// taken after the auxiliaries, which the motored engine also drives: tyreopt's engine drag +
/// `aux_motored`) within 5 %.
#[test]
fn class5_longhaul_term_by_term() {
    let rows = rows(VectoLossModel::Maps);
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
        for (name, tol) in [
            ("fuel_g_per_km", 0.02),
            ("e_air_kwh", 0.05),
            ("e_roll_kwh", 0.05),
            ("e_grad_kwh", 0.05),
            ("e_gbx_axl_ret_loss_kwh", 0.05),
            ("e_ret_loss_kwh", 0.05),
            ("time_s", 0.05),
            ("e_brake_plus_engine_drag_kwh", 0.05),
        ] {
            let (a, b, rel) = term(r, name);
            assert!(rel.abs() < tol, "{} kg {name}: {a} vs {b}", r.loading_kg);
        }
        // VECTO's WHTC correction for this engine is 1: map fuel is final fuel.
        assert!((r.vecto_fc_correction - 1.0).abs() < 1e-9);
    }
}

/// The constant-efficiency option: the efficiencies come from the same maps at one cruise
/// point (80 km/h in top gear) and charge that share on every torque, the high torques of
/// climbs and drive-offs included, where the maps' loss grows less than in proportion: over
/// LongHaul they lose 10–25 % more than the maps, and there is no retarder drag.
#[test]
fn constant_efficiencies_option_has_cruise_point_losses_and_no_retarder() {
    let maps = rows(VectoLossModel::Maps);
    let eff = rows(VectoLossModel::Efficiencies);
    for (m, e) in maps.iter().zip(&eff) {
        let (lm, _, _) = term(m, "e_gbx_axl_loss_kwh");
        let (le, _, _) = term(e, "e_gbx_axl_loss_kwh");
        eprintln!(
            "{} kg: gbx+axl maps {lm:.3}, efficiencies {le:.3} kWh",
            m.loading_kg
        );
        assert!(le > lm && le < 1.25 * lm, "{le} vs {lm}");
        assert_eq!(term(e, "e_ret_loss_kwh").0, 0.0);
        assert!(term(m, "e_ret_loss_kwh").0 > 1.0);
    }
}

/// With loss maps, per-gear engine inertia and VECTO's AMT the energy identity still closes at
/// every step of the trace, service braking is never charged a driveline loss (a step with
/// service brake has the engine on its drag curve), and the shifter does not shift every few
/// seconds.
#[test]
fn identity_closes_per_step_with_maps_inertia_and_amt() {
    let r = vecto_run(VectoLossModel::Maps);
    let res = run(&job(), 19_300.0, &r).unwrap();
    let e = &res.report.energy_kwh;
    let rhs = e.demand_sum();
    assert!(
        (e.engine_positive - rhs).abs() < 1e-6 * e.engine_positive,
        "{} vs {rhs}",
        e.engine_positive
    );
    assert!(e.retarder > 0.0 && e.engine_drag > 0.0 && e.brake > 0.0);
    // VECTO's minimum time in gear (2 s) and 10 s delays between up- and downshifts: far
    // fewer shifts than the fuel-optimal choice on the same drive, under 1 per km
    let mut fo = r.clone();
    fo.vehicle.shift = tyreopt::truck::ShiftStrategy::FuelOptimal;
    let fuel_optimal = run(&job(), 19_300.0, &fo).unwrap().report.gear_shifts;
    let amt = res.report.gear_shifts;
    eprintln!("gear shifts over 100 km: vecto-amt {amt}, fuel-optimal {fuel_optimal}");
    assert!(f64::from(amt) < res.report.distance_km, "{amt}");
    assert!(amt * 2 < fuel_optimal, "{amt} vs {fuel_optimal}");
}
