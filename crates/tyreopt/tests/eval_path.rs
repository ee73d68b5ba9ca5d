//! The evaluation path, step by step: specs → validated types → compile → prepare → evaluate.
//! Each step is checked against an independent way of getting the same answer: a sweep against
//! one-by-one evaluations, prepared stiffnesses against the stiffness functions, the tabulated
//! engine against the direct gear choice, and the truck-only tables' sharing rules.

use std::sync::Arc;
use tyreopt::drive::EngineMode;
use tyreopt::formats::load::Loader;
use tyreopt::study::sweep::{self, SweepParam};
use tyreopt::tyre::stiffness::axle_cornering_stiffness_n_per_rad;
use tyreopt::tyre::{RrcSetup, parse_tyre_size};
use tyreopt::{Compiled, Error, Fitment, FitmentSpec, Inputs, Scenario, Tyre, TyreSpec, evaluate};

/// The default scenario on a coarse grid (100 m steps) so that debug runs stay fast.
fn coarse() -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    s.mission.driver.step_m = 100.0;
    s
}

fn load(s: &Scenario) -> (Inputs, Compiled) {
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    (i, c)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

// (a) A non-tyre sweep (compiled per value, one loader for the sweep) gives exactly the reports
// of the one-call `evaluate` on hand-modified scenarios.
#[test]
fn payload_sweep_equals_one_by_one_evaluations() {
    let base = coarse();
    let values = sweep::linspace(0.0, 11_000.0, 5).unwrap();
    assert_eq!(values, [0.0, 2750.0, 5500.0, 8250.0, 11_000.0]);
    let pts = sweep::run(&base, &SweepParam::Payload, &values).unwrap();
    assert_eq!(pts.len(), 5);
    let mut last_mass = 0.0;
    for (p, &v) in pts.iter().zip(&values) {
        let mut s = base.clone();
        s.mission.payload_kg = v;
        let r = evaluate(&s).unwrap();
        assert_eq!(p.value, v);
        assert_eq!(p.report, r, "payload {v} kg");
        // the swept value really reached the model: total mass = curb + payload
        assert!((r.subject.mass_kg - (s.truck.curb_mass_kg + v)).abs() < 1e-9);
        assert!(r.subject.mass_kg > last_mass);
        last_mass = r.subject.mass_kg;
    }
    // distinct points are distinct reports (more payload, more fuel)
    for w in pts.windows(2) {
        assert!(w[0].report.fuel.l_per_100km < w[1].report.fuel.l_per_100km);
    }
}

// (b) Validated types: a bad spec cannot become a `Tyre`/`Fitment`, and the error names the
// field, relative for a tyre, prefixed with the axle for a fitment.
#[test]
fn validated_types_reject_bad_specs_and_name_the_field() {
    let good = TyreSpec::default();
    let bad = TyreSpec {
        pressure_kpa: -1.0,
        ..good.clone()
    };
    let e = Tyre::try_from(bad.clone()).unwrap_err();
    assert!(e.is_input_error());
    assert!(
        matches!(&e, Error::Invalid { field, .. } if field == "pressure_kpa"),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("pressure_kpa:"), "{e}");
    assert!(e.to_string().contains("-1"), "{e}");
    // the stiffness laws' constants are checked when the tyre is loaded (preparing a fitment
    // computes with them unchecked)
    let mut slip = good.clone();
    slip.slip_stiffness.coefficient_per_unit_slip = -1.0;
    let e = Tyre::try_from(slip).unwrap_err().to_string();
    assert!(
        e.starts_with("slip_stiffness.coefficient_per_unit_slip:"),
        "{e}"
    );
    let mut vert = good.clone();
    vert.vertical_stiffness.calibration_factor = 0.0;
    let e = Tyre::try_from(vert).unwrap_err().to_string();
    assert!(
        e.starts_with("vertical_stiffness.calibration_factor:"),
        "{e}"
    );

    let rrc = RrcSetup::default();
    let e = Fitment::new(
        &FitmentSpec {
            front: bad.clone(),
            rear: good.clone(),
            trailer: None,
        },
        &rrc,
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::Invalid { field, .. } if field == "tyre.front.pressure_kpa"),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("tyre.front.pressure_kpa:"), "{e}");
    let e = Fitment::new(
        &FitmentSpec {
            front: good.clone(),
            rear: bad.clone(),
            trailer: None,
        },
        &rrc,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("tyre.rear.pressure_kpa:"), "{e}");
    // the scenario path reports the same field
    let mut s = coarse();
    s.fitment.front.pressure_kpa = -1.0;
    let e = evaluate(&s).unwrap_err().to_string();
    assert!(e.starts_with("tyre.front.pressure_kpa:"), "{e}");

    // a good spec validates, reads its inputs through Deref, and `with_spec` re-validates
    let t = Tyre::try_from(good.clone()).unwrap();
    assert_eq!(t.pressure_kpa, 800.0);
    assert_eq!(t.spec(), &good);
    let e = t.with_spec(bad).unwrap_err().to_string();
    assert!(e.starts_with("pressure_kpa:"), "{e}");
    let t2 = t
        .with_spec(TyreSpec {
            pressure_kpa: 700.0,
            ..good
        })
        .unwrap();
    assert_eq!(t2.pressure_kpa, 700.0);
    assert_eq!(t2.geometry(), t.geometry());
}

// (c) + (d) Preparing a fitment and evaluating it is the convenience `evaluate`, and the prepared
// axles' cornering stiffness is the stiffness function's at the axle's static load, which is what
// the report's handling section carries.
#[test]
fn prepared_fitment_evaluates_like_evaluate_and_carries_the_stiffnesses() {
    let s = coarse();
    let (i, c) = load(&s);
    for spec in tyreopt::scenario::default_tyres().unwrap() {
        let fit = i.same(spec.clone()).unwrap();
        let p = c.prepare(&fit).unwrap();
        let r = c.evaluate(&fit).unwrap();
        assert_eq!(p.evaluate().unwrap(), r, "{}", spec.name);
        let mut steps = Vec::new();
        assert_eq!(p.evaluate_with(&mut steps).unwrap(), r);
        assert_eq!(steps.len(), c.cycle().len());

        // independent: width from the size string, loads from the truck's spec with the
        // tyres' mass difference to the 62 kg the curb mass includes at each axle
        let z = parse_tyre_size(spec.size.as_deref().unwrap()).unwrap();
        let width = z.width_mm;
        let mut loads = s
            .truck
            .axle_loads(s.mission.payload_kg, s.mission.load_type);
        let dm = fit.front.geometry().mass_kg - 62.0;
        loads.front_n += f64::from(s.truck.tyres_front) * dm * tyreopt::units::G;
        loads.rear_n += f64::from(s.truck.tyres_rear) * dm * tyreopt::units::G;
        let cf = axle_cornering_stiffness_n_per_rad(
            loads.front_n,
            s.truck.tyres_front,
            spec.pressure_kpa,
            width,
            &spec.cornering,
        )
        .unwrap();
        let cr = axle_cornering_stiffness_n_per_rad(
            loads.rear_n,
            s.truck.tyres_rear,
            spec.pressure_kpa,
            width,
            &spec.cornering,
        )
        .unwrap();
        assert!(
            rel(p.front().cornering_stiffness_n_per_rad, cf) < 1e-12,
            "{}: front {} vs {cf}",
            spec.name,
            p.front().cornering_stiffness_n_per_rad
        );
        assert!(rel(p.rear().cornering_stiffness_n_per_rad, cr) < 1e-12);
        assert_eq!(
            r.constraints.handling.c_front_n_per_rad,
            p.front().cornering_stiffness_n_per_rad
        );
        assert_eq!(
            r.constraints.handling.c_rear_n_per_rad,
            p.rear().cornering_stiffness_n_per_rad
        );
        assert_eq!(p.front().n_tyres, s.truck.tyres_front);
        assert_eq!(p.rear().n_tyres, s.truck.tyres_rear);
        assert!(
            rel(
                p.front().load_per_tyre_n,
                loads.front_n / f64::from(s.truck.tyres_front)
            ) < 1e-12
        );
    }
}

// (e) The tabulated fuel-optimal engine choice against the direct per-step choice.
#[test]
fn engine_mode_switch_keeps_fuel_within_0_3_percent() {
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut s = coarse();
        s.mission.road = road.into();
        let (i, c) = load(&s);
        assert_eq!(c.engine_mode(), EngineMode::Tabulated);
        let tab = c.evaluate(&i.fitment).unwrap();
        let d = c.with_engine_mode(EngineMode::Direct);
        assert_eq!(d.engine_mode(), EngineMode::Direct);
        let dir = d.evaluate(&i.fitment).unwrap();
        assert!(
            rel(tab.fuel.l_per_100km, dir.fuel.l_per_100km) < 0.003,
            "{road}: tabulated {} vs direct {}",
            tab.fuel.l_per_100km,
            dir.fuel.l_per_100km
        );
        // the same trace: only the engine's operating point differs
        assert_eq!(tab.distance_km, dir.distance_km);
        assert_eq!(tab.duration_s, dir.duration_s);
        // (the fast path takes it from the cycle's sums, the direct loop cell by cell)
        assert!(rel(tab.energy_kwh.air, dir.energy_kwh.air) < 1e-12);
        let e = &dir.energy_kwh;
        assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
    }
}

// (f) A truck re-specified with only a non-powertrain field changed shares its truck-only tables;
// a changed powertrain gets its own.
#[test]
fn truck_with_spec_shares_tables_only_when_the_powertrain_is_unchanged() {
    let s = coarse();
    let loader = Loader::new();
    let truck = loader.truck(&s.truck).unwrap();
    let t0 = truck.tables().unwrap();
    // built once: asking again is the same table
    assert!(Arc::ptr_eq(&t0, &truck.tables().unwrap()));

    let mut drag = s.truck.clone();
    drag.cd_a_m2 *= 1.1;
    let t_drag = truck.with_spec(drag.clone()).unwrap();
    assert_eq!(t_drag.cd_a_m2, drag.cd_a_m2);
    assert!(Arc::ptr_eq(t_drag.engine(), truck.engine()));
    assert!(Arc::ptr_eq(&t0, &t_drag.tables().unwrap()));

    let mut gear = s.truck.clone();
    gear.powertrain.final_drive_ratio *= 1.05;
    let t_gear = truck.with_spec(gear.clone()).unwrap();
    assert!(Arc::ptr_eq(t_gear.engine(), truck.engine()));
    let tg = t_gear.tables().unwrap();
    assert!(!Arc::ptr_eq(&t0, &tg));
    // and the new table is the new powertrain's: more traction at drive-off with a lower gear
    assert!(tg.max_traction.at(1.0) > t0.max_traction.at(1.0));

    // a re-specified truck evaluates like one loaded afresh from its spec
    let mission = loader.mission(&s.mission).unwrap();
    let fit = Fitment::new(&s.fitment, &loader.rrc_setup(&s.options).unwrap()).unwrap();
    for (t, spec) in [(&t_drag, &drag), (&t_gear, &gear)] {
        let via_with_spec = tyreopt::compile(t, &mission)
            .unwrap()
            .evaluate(&fit)
            .unwrap();
        let mut fresh = s.clone();
        fresh.truck = spec.clone();
        assert_eq!(via_with_spec, evaluate(&fresh).unwrap());
    }
    // an invalid spec is rejected by with_spec too
    let mut bad = s.truck.clone();
    bad.cd_a_m2 = -1.0;
    let e = truck.with_spec(bad).unwrap_err().to_string();
    assert!(e.starts_with("truck.cd_a_m2:"), "{e}");
}

#[test]
fn mission_with_spec_shares_the_road_grid_only_for_the_same_step_and_height() {
    let s = coarse();
    let loader = Loader::new();
    let truck = loader.truck(&s.truck).unwrap();
    let mission = loader.mission(&s.mission).unwrap();
    let g0 = mission.road_grid().unwrap();
    assert!(Arc::ptr_eq(&g0, &mission.road_grid().unwrap()));
    // the grid is the road's own resample
    let direct = tyreopt::mission::driver::resample(
        mission.road(),
        s.mission.driver.step_m,
        s.mission.road_height_scale,
    )
    .unwrap();
    assert_eq!(*g0, direct);
    assert!(!mission.road_is_curved());

    // a payload change keeps the grid; a step or height change makes a new one
    let mut heavy = s.mission.clone();
    heavy.payload_kg *= 0.8;
    let m_heavy = mission.with_spec(heavy.clone()).unwrap();
    assert!(Arc::ptr_eq(&g0, &m_heavy.road_grid().unwrap()));
    let mut fine = s.mission.clone();
    fine.driver.step_m = 50.0;
    let g_fine = mission.with_spec(fine).unwrap().road_grid().unwrap();
    assert!(!Arc::ptr_eq(&g0, &g_fine));
    assert_eq!(g_fine.len(), 2 * g0.len());
    let mut hilly = s.mission.clone();
    hilly.road_height_scale = 2.0;
    let g_hilly = mission.with_spec(hilly).unwrap().road_grid().unwrap();
    assert_eq!(g_hilly.len(), g0.len());
    let rise = |g: &tyreopt::mission::driver::RoadGrid| g.h_node_m[g.len()] - g.h_node_m[0];
    assert!((rise(&g_hilly) - 2.0 * rise(&g0)).abs() < 1e-9);

    // and a mission made with with_spec evaluates like one loaded afresh from its spec
    let fit = Fitment::new(&s.fitment, &loader.rrc_setup(&s.options).unwrap()).unwrap();
    let via_with_spec = tyreopt::compile(&truck, &m_heavy)
        .unwrap()
        .evaluate(&fit)
        .unwrap();
    let mut fresh = s.clone();
    fresh.mission = heavy;
    assert_eq!(via_with_spec, evaluate(&fresh).unwrap());
}
