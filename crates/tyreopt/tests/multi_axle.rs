//! The tractor-semitrailer against independent values: statics by hand, the energy identity
//! with a third axle group, the trailer tyre's rolling work by its RRC alone, the fast loop
//! against the general one, and the constraints that read the kingpin.

use tyreopt::drive::{EngineMode, simulate};
use tyreopt::truck::LoadType;
use tyreopt::tyre::RrcChoice;
use tyreopt::units::G;
use tyreopt::{Options, Report, Scenario, TyreSpec};

fn tractor() -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    s.truck = tyreopt::scenario::embedded_vehicle("tractor-semitrailer-40t").unwrap();
    s.mission.payload_kg = 19_300.0;
    s
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn eval(s: &Scenario) -> Report {
    let i = s.load().unwrap();
    i.compile().unwrap().evaluate(&i.fitment).unwrap()
}

#[test]
fn statics_balance_forces_and_moments() {
    let t = tyreopt::scenario::embedded_vehicle("tractor-semitrailer-40t").unwrap();
    let st = t.semitrailer.clone().unwrap();
    for (p, load) in [
        (0.0, LoadType::Liquid),
        (19_300.0, LoadType::Liquid),
        (24_271.0, LoadType::Solid),
    ] {
        let l = t.axle_loads(p, load);
        let tl = l.trailer.unwrap();
        let m2 = st.curb_mass_kg + p;
        assert!(rel(tl.mass_kg, m2) < 1e-12);
        // vertical balance of the whole combination and of the semitrailer
        assert!(rel(l.front_n + l.rear_n + l.trailer_n, l.mass_kg * G) < 1e-12);
        assert!(rel(tl.kingpin_n + tl.axles_n, m2 * G) < 1e-12);
        // semitrailer moments about the kingpin: N3·l2 = m2·g·d, d from its masses by hand
        let xp = st.payload_cog_x_m(p, load);
        let d = (st.curb_mass_kg * st.curb_cog_x_m + p * xp) / m2;
        assert!(rel(tl.axles_n * st.axle_group_x_m, m2 * G * d) < 1e-12);
        // tractor moments about its front axle: N2·L = m1·g·a1 + Fk·x_k
        let m1 = t.curb_mass_kg;
        assert!(
            rel(
                l.rear_n * t.wheelbase_m,
                m1 * G * t.curb_cog_x_m + tl.kingpin_n * st.fifth_wheel_x_m
            ) < 1e-12
        );
    }
    // Fully loaded the combination is at its 40 t and every group within its permitted load.
    let l = t.axle_loads(t.payload_capacity(), LoadType::Liquid);
    assert!((l.mass_kg - 40_000.0).abs() < 1e-6);
    assert!(l.front_n / G < t.limits.front_axle_kg && l.rear_n / G < t.limits.rear_axle_kg);
    assert!(l.trailer_n / G < st.permitted_group_kg);
}

#[test]
fn energy_identity_and_axle_table_with_a_semitrailer() {
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut s = tractor();
        s.mission.road = road.into();
        let r = eval(&s);
        let e = &r.energy_kwh;
        assert!(
            rel(e.engine_positive, e.demand_sum()) < 1e-6,
            "{road}: {} vs {}",
            e.engine_positive,
            e.demand_sum()
        );
        assert!(e.roll_trailer > 0.0 && e.roll_steer > 0.0 && e.roll_drive > 0.0);
        // axles[]: three groups whose loads add up to the gross mass
        let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
        assert_eq!(pos, ["steer", "drive", "trailer"]);
        let sum: f64 = r.axles.iter().map(|a| a.load_kg).sum();
        assert!(
            rel(sum, r.subject.mass_kg) < 1e-9,
            "{sum} vs {}",
            r.subject.mass_kg
        );
        assert_eq!(r.axles[2].tyres, 6);
        assert_eq!(r.axles[2].axles, 3);
        // eq 32 over every tyre: the trailer's tyres are in the total
        let c = &r.cost;
        assert!(c.tyre_trailer_per_100km > 0.0);
        assert!(
            rel(
                c.tyre_per_100km,
                c.tyre_front_per_100km + c.tyre_rear_per_100km + c.tyre_trailer_per_100km
            ) < 1e-12
        );
        assert!(rel(c.total_per_100km, c.fuel_per_100km + c.tyre_per_100km) < 1e-12);
        assert!(r.constraints.limits.trailer.is_some());
    }
}

/// Under the declared model the RRC is constant over speed, so the trailer's rolling work is
/// RRC × its load × Σ cos α·ds: halving the trailer tyre's label RRC halves `roll_trailer` exactly
/// and leaves the steer and drive terms untouched (same masses, same trace).
#[test]
fn trailer_rolling_work_scales_with_the_trailer_tyre_alone() {
    let mut s = tractor();
    s.options = Options {
        rrc_model: RrcChoice::Declared,
        ..Options::default()
    };
    let base: TyreSpec = s.fitment.rear.clone();
    let mut low = base.clone();
    low.name = "low-RRC trailer tyre".into();
    low.declared_rrc_kg_per_t = Some(base.declared_rrc_kg_per_t.unwrap_or(6.0) / 2.0);
    let mut lo_rrc = base.clone();
    lo_rrc.declared_rrc_kg_per_t = Some(base.declared_rrc_kg_per_t.unwrap_or(6.0));
    s.fitment.trailer = Some(lo_rrc);
    let a = eval(&s);
    s.fitment.trailer = Some(low);
    let b = eval(&s);
    let (ea, eb) = (&a.energy_kwh, &b.energy_kwh);
    assert!(rel(eb.roll_trailer, 0.5 * ea.roll_trailer) < 1e-9);
    assert!(rel(eb.roll_steer, ea.roll_steer) < 1e-12);
    assert!(rel(eb.roll_drive, ea.roll_drive) < 1e-12);
    assert!(b.fuel.l_per_100km < a.fuel.l_per_100km);
    assert_eq!(b.axles[2].tyre, "low-RRC trailer tyre");
    assert!(b.subject.tyre.contains("low-RRC trailer tyre"));
}

#[test]
fn fast_loop_equals_general_loop_with_a_semitrailer() {
    let s = tractor();
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    let p = c.prepare(&i.fitment).unwrap();
    let dl = &c.tables().driveline;
    let table = c.tables().optimal.as_ref();
    let fast = simulate(c.cycle(), c.vehicle(), dl, table, None, p.drive(), &mut ());
    // the general loop sums cell by cell, the fast path per speed node: equal to rounding
    let mut steps = Vec::new();
    let general = tyreopt::drive::simulate_general(
        c.cycle(),
        c.vehicle(),
        dl,
        table,
        None,
        p.drive(),
        &mut steps,
    );
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-6;
    for (a, b) in [
        (fast.fuel_g, general.fuel_g),
        (fast.roll_trailer_j, general.roll_trailer_j),
        (fast.roll_rear_j, general.roll_rear_j),
        (fast.brake_j, general.brake_j),
        (fast.driveline_loss_j, general.driveline_loss_j),
        (fast.engine_positive_j, general.engine_positive_j),
        (fast.inertia_j, general.inertia_j),
        (fast.rrc_trailer_x_m, general.rrc_trailer_x_m),
        (fast.temp_trailer_x_m, general.temp_trailer_x_m),
    ] {
        assert!(close(a, b), "{a} vs {b}");
    }
    for (a, b) in [
        (fast.wear_trailer_mm, general.wear_trailer_mm),
        (fast.wear_front_mm, general.wear_front_mm),
        (fast.wear_rear_mm, general.wear_rear_mm),
    ] {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(b.abs()), "{a} vs {b}");
    }
    assert_eq!(fast.gear_shifts, general.gear_shifts);
    // and a recorded run gives the unrecorded result to the last bit
    let mut steps2 = Vec::new();
    let recorded = simulate(
        c.cycle(),
        c.vehicle(),
        dl,
        table,
        None,
        p.drive(),
        &mut steps2,
    );
    assert_eq!(recorded, fast);
    assert_eq!(steps2, steps);
    // and the direct gear choice agrees within the table's interpolation
    let d = c.clone().with_engine_mode(EngineMode::Direct);
    let rd = d.evaluate(&i.fitment).unwrap();
    let rt = c.evaluate(&i.fitment).unwrap();
    assert!(rel(rd.fuel.l_per_100km, rt.fuel.l_per_100km) < 0.01);
}

/// Startability reads the drive axle's load through the fifth wheel: more payload on the
/// semitrailer, more drive-axle load, a steeper friction-limited start on a wet road; the
/// semitrailer's mass is in the resistance, so the engine-limited start falls with payload.
#[test]
fn startability_follows_the_kingpin_load() {
    let mut s = tractor();
    let mut prev_drive = 0.0;
    let mut prev_wet = 0.0;
    for p in [0.0, 12_000.0, 24_271.0] {
        s.mission.payload_kg = p;
        let r = eval(&s);
        let st = &r.constraints.startability_wet;
        assert!(st.rear_axle_load_n > prev_drive);
        if st.limited_by == tyreopt::constraints::StartLimit::Friction {
            assert!(st.max_grade_pct > 0.0);
        }
        prev_drive = st.rear_axle_load_n;
        prev_wet = st.max_grade_pct.max(prev_wet);
    }
    assert!(prev_wet > 3.0, "wet start {prev_wet} %");
}

/// The default rigid has no semitrailer: no trailer terms anywhere.
#[test]
fn the_rigid_has_no_trailer_terms() {
    let r = eval(&Scenario::default_scenario().unwrap());
    assert_eq!(r.energy_kwh.roll_trailer, 0.0);
    assert_eq!(r.cost.tyre_trailer_per_100km, 0.0);
    assert_eq!(r.axles.len(), 2);
    assert!(r.constraints.limits.trailer.is_none());
}

/// `rank_fitment` (coordinate descent + the cross product of the best per position) finds the
/// cost-optimal feasible fitment the full cross product finds, on a catalogue small enough to
/// enumerate (8 of its 22.5" tyres, small to large: 512 fitments).
#[test]
fn fitment_search_matches_the_full_cross_product() {
    use tyreopt::study::select;
    let s = tractor();
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    let cat: Vec<TyreSpec> = select::default_catalogue()
        .unwrap()
        .into_iter()
        .filter(|t| {
            [
                "EcoLine 275/80 R22.5",
                "ValueLine 295/80 R22.5",
                "EcoLine 315/60 R22.5",
                "EcoLine 315/70 R22.5",
                "ValueLine 315/80 R22.5",
                "EcoLine 355/50 R22.5",
                "RegionLine 385/55 R22.5",
                "ValueLine 385/65 R22.5",
            ]
            .contains(&t.name.as_str())
        })
        .collect();
    assert_eq!(cat.len(), 8);
    let found = select::rank_fitment(&c, &i.rrc, &cat, 3).unwrap();
    let mut all = Vec::new();
    for f in 0..8 {
        for r in 0..8 {
            for t in 0..8 {
                all.push([f, r, t]);
            }
        }
    }
    // the brute force: every fitment through the same per-position ranking machinery
    let mut best: Option<(f64, [usize; 3])> = None;
    for chunk in all.chunks(64) {
        for &[f, r, t] in chunk {
            let fit = tyreopt::FitmentSpec {
                front: cat[f].clone(),
                rear: cat[r].clone(),
                trailer: Some(cat[t].clone()),
            };
            let Ok(fit) = tyreopt::Fitment::new(&fit, &i.rrc) else {
                continue;
            };
            let Ok(rep) = c.evaluate(&fit) else { continue };
            if rep.feasible && best.is_none_or(|(b, _)| rep.cost.total_per_100km < b) {
                best = Some((rep.cost.total_per_100km, [f, r, t]));
            }
        }
    }
    let (cost, idx) = best.expect("a feasible fitment exists");
    let top = &found[0];
    assert!(
        top.feasible(),
        "{:?}",
        top.report.as_ref().map(|r| &r.violations)
    );
    assert_eq!(
        [top.front_index, top.rear_index, top.trailer_index.unwrap()],
        idx,
        "search {} vs cross product {cost}",
        top.total_per_100km().unwrap()
    );
    assert!(found.len() < all.len() / 4);
}

/// The fleet per position: its fitment is feasible on every mission, costs each mission at least
/// that mission's own best, and (on this catalogue) no more than the best single tyre for the
/// whole fleet, which is one point of its search space.
#[test]
fn fleet_per_position_is_feasible_everywhere_and_between_the_bounds() {
    use tyreopt::study::{fleet, select};
    let s = tractor();
    let i = s.load().unwrap();
    let cat: Vec<TyreSpec> = select::default_catalogue()
        .unwrap()
        .into_iter()
        .filter(|t| {
            [
                "EcoLine 275/80 R22.5",
                "EcoLine 315/60 R22.5",
                "EcoLine 315/70 R22.5",
                "ValueLine 315/80 R22.5",
                "EcoLine 355/50 R22.5",
                "ValueLine 385/65 R22.5",
            ]
            .contains(&t.name.as_str())
        })
        .collect();
    let missions: Vec<_> = [0.0, 12_000.0, 24_271.0]
        .iter()
        .map(|&p| {
            let mut t = s.clone();
            t.mission.payload_kg = p;
            t.mission.driver.step_m = 50.0;
            t.load().unwrap().mission
        })
        .collect();
    let per = fleet::run_per_position(&i.truck, &missions, None, &cat, &i.rrc).unwrap();
    let one = fleet::run(&i.truck, &missions, None, &cat, &i.rrc).unwrap();
    let f = per.fleet_tyre_total_per_100km.expect("a fleet fitment");
    for m in &per.missions {
        assert!(m.best_feasible);
        let fc = m.fleet_tyre_total_per_100km.unwrap();
        assert!(
            fc >= m.best_total_per_100km.unwrap() - 1e-9,
            "{}",
            m.mission
        );
    }
    assert!(f >= per.per_mission_total_per_100km.unwrap() - 1e-9);
    if let Some(o) = one.fleet_tyre_total_per_100km {
        assert!(f <= o + 1e-9, "per position {f} vs one tyre {o}");
    }
}

/// Tridem scrub against the research notes' linear table (docs/MULTI-AXLE.md §2–3: EU tridem,
/// 3 × 398 kN/rad, spacing 1.31 m, kingpin to centre 7.7 m): E_group = C_r·σ²(1 + σ²/L_c²)/R²
/// = 2 230 / 557 / 139 J/m at R = 25 / 50 / 100 m.
#[test]
fn tridem_scrub_energy_matches_the_linear_table() {
    use tyreopt::tyre::wear::group_scrub_m2;
    let scrub = group_scrub_m2(3, 1.31, 7.7);
    let cr = 3.0 * 398_000.0;
    for (r, e) in [(25.0, 2230.0), (50.0, 557.0), (100.0, 139.0)] {
        let k: f64 = 1.0 / r;
        let got = cr * scrub * k * k;
        assert!((got / e - 1.0).abs() < 0.005, "R {r} m: {got} J/m vs {e}");
    }
    // a single axle does not scrub; a tandem's variance is s²/4
    assert_eq!(group_scrub_m2(1, 1.31, 7.7), 0.0);
    let t = group_scrub_m2(2, 1.36, 3.7);
    let var: f64 = 1.36 * 1.36 / 4.0;
    assert!((t - var * (1.0 + var / (3.7 * 3.7))).abs() < 1e-15);
}

/// On a curvy road the tridem's scrub wears the trailer tyres: with the axles 1.31 m apart the
/// trailer wear is higher than with them at one point (no scrub), and only its lateral part
/// grows; steer and drive wear do not change.
#[test]
fn scrub_adds_lateral_wear_to_the_trailer_tyres_only() {
    let mut s = tractor();
    s.mission.road = "embedded:urban".into();
    let a = eval(&s);
    s.truck.semitrailer.as_mut().unwrap().axle_spacing_m = 0.0;
    let b = eval(&s);
    let (ta, tb) = (&a.axles[2], &b.axles[2]);
    assert!(ta.wear_mm_per_100km > tb.wear_mm_per_100km);
    assert!(rel(a.axles[0].wear_mm_per_100km, b.axles[0].wear_mm_per_100km) < 1e-12);
    assert!(rel(a.axles[1].wear_mm_per_100km, b.axles[1].wear_mm_per_100km) < 1e-12);
    assert!(rel(a.fuel.l_per_100km, b.fuel.l_per_100km) < 1e-12);
}
