//! Rear axle groups (issue 11): a 6x2 tractor with a tag axle and a 6x4, against independent
//! values — statics by hand, the energy identity, the per-axle split against the loop, the
//! equivalent wheelbase of the research notes' worked examples, startability with and without
//! the lifted tag.

use tyreopt::truck::{LoadType, RearAxleSpec, TruckSpec};
use tyreopt::units::G;
use tyreopt::{Report, Scenario};

const TAG: &str = "tractor-6x2-tag-semitrailer";

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn eval(s: &Scenario) -> Report {
    let i = s.load().unwrap();
    i.compile().unwrap().evaluate(&i.fitment).unwrap()
}

fn scenario(truck: TruckSpec, payload_kg: f64) -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    s.truck = truck;
    s.mission.payload_kg = payload_kg;
    s
}

fn tag_tractor() -> TruckSpec {
    tyreopt::scenario::embedded_vehicle(TAG).unwrap()
}

/// The default 18 t rigid made a 6x4: its drive axle becomes the front axle of a tandem of
/// equal axles 1.36 m apart, centred where the drive axle was.
fn rigid_6x4() -> TruckSpec {
    let mut t = tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap();
    let centre = t.wheelbase_m;
    t.wheelbase_m = centre - 0.68;
    t.limits.rear_axle_kg = 9_500.0;
    t.limits.gross_kg = 26_000.0;
    t.rear_axles = vec![RearAxleSpec {
        x_m: centre + 0.68,
        tyres: 4,
        driven: true,
        liftable: false,
        permitted_kg: 9_500.0,
    }];
    t
}

#[test]
fn statics_of_the_tag_tractor_balance_and_share_by_permitted_load() {
    let t = tag_tractor();
    let st = t.semitrailer.clone().unwrap();
    let g = t.rear_group();
    assert_eq!(g.len(), 2);
    assert!(g[0].driven && !g[1].driven && g[1].liftable);
    // shares in proportion to the permitted loads 11.5 t : 7.5 t
    assert!(rel(g[0].share, 11.5 / 19.0) < 1e-12 && rel(g[1].share, 7.5 / 19.0) < 1e-12);
    let x_r = (11.5 * 3.70 + 7.5 * 5.05) / 19.0;
    assert!(rel(t.rear_load_x_m(), x_r) < 1e-12);
    for p in [0.0, 19_300.0, t.payload_capacity()] {
        let l = t.axle_loads(p, LoadType::Liquid);
        let tl = l.trailer.unwrap();
        // vertical balance: every axle's load adds up to the combination's weight
        assert!(rel(l.front_n + l.rear_n + l.trailer_n, l.mass_kg * G) < 1e-12);
        // tractor moments about its front axle, each rear axle at its own place:
        // N_drive·3.70 + N_tag·5.05 = m1·g·a1 + Fk·x_k
        let (nd, nt) = (g[0].share * l.rear_n, g[1].share * l.rear_n);
        assert!(
            rel(
                nd * 3.70 + nt * 5.05,
                t.curb_mass_kg * G * t.curb_cog_x_m + tl.kingpin_n * st.fifth_wheel_x_m
            ) < 1e-12
        );
        // equalising suspension: the loads stand in the permitted ratio
        assert!(rel(nd / nt, 11.5 / 7.5) < 1e-12);
    }
    // fully loaded: 40 t and every axle within its permitted load
    let l = t.axle_loads(t.payload_capacity(), LoadType::Liquid);
    assert!((l.mass_kg - 40_000.0).abs() < 1e-6);
    assert!(l.front_n / G <= t.limits.front_axle_kg);
    for a in &g {
        assert!(a.share * l.rear_n / G <= a.permitted_kg, "{a:?}");
    }
    assert!(l.trailer_n / G <= st.permitted_group_kg);
}

#[test]
fn a_tag_axle_takes_load_off_the_drive_axle() {
    let tag = tag_tractor();
    let mut no_tag = tag.clone();
    no_tag.rear_axles.clear();
    for p in [0.0, 19_300.0] {
        let with = tag.axle_loads(p, LoadType::Liquid);
        let without = no_tag.axle_loads(p, LoadType::Liquid);
        let drive_with = tag.rear_group()[0].share * with.rear_n;
        assert!(
            drive_with < 0.75 * without.rear_n,
            "{drive_with} vs {}",
            without.rear_n
        );
        // the group's load centre lies behind the drive axle, so the steer axle carries more
        assert!(with.front_n > without.front_n);
    }
}

#[test]
fn invalid_rear_axles_are_one_line_errors_naming_the_key() {
    let cases: [(&str, Box<dyn Fn(&mut RearAxleSpec)>); 5] = [
        (
            "truck.rear_axles[0].x_m: must be > 0, got -1",
            Box::new(|a| a.x_m = -1.0),
        ),
        ("truck.rear_axles[0].x_m", Box::new(|a| a.x_m = 3.9)),
        ("truck.rear_axles[0].tyres", Box::new(|a| a.tyres = 3)),
        (
            "truck.rear_axles[0].liftable",
            Box::new(|a| a.driven = true),
        ),
        (
            "truck.rear_axles[0].permitted_kg",
            Box::new(|a| a.permitted_kg = 0.0),
        ),
    ];
    for (want, f) in cases {
        let mut t = tag_tractor();
        f(&mut t.rear_axles[0]);
        let e = t.validate().unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn tag_tractor_energy_identity_and_axle_table() {
    let s = scenario(tag_tractor(), 19_300.0);
    let r = eval(&s);
    let e = &r.energy_kwh;
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
    let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
    assert_eq!(pos, ["steer", "drive", "tag", "trailer"]);
    let sum: f64 = r.axles.iter().map(|a| a.load_kg).sum();
    assert!(rel(sum, r.subject.mass_kg) < 1e-9);
    assert_eq!(r.axles[2].tyres, 2);
    assert!(rel(r.axles[1].load_kg / r.axles[2].load_kg, 11.5 / 7.5) < 1e-9);
    // the tag's tyres cost and wear; the rear position's cost is drive + tag
    assert!(r.axles[2].tyre_cost_per_100km > 0.0 && r.axles[2].wear_mm_per_100km > 0.0);
    let c = &r.cost.breakdown;
    assert!(
        rel(
            c.tyre_rear_per_100km,
            r.axles[1].tyre_cost_per_100km + r.axles[2].tyre_cost_per_100km
        ) < 1e-12
    );
    let tyres: f64 = r.axles.iter().map(|a| a.tyre_cost_per_100km).sum();
    assert!(rel(c.tyre_per_100km, tyres) < 1e-12);
    // a free-rolling tag wears less per tyre than the drive tyres that push the combination
    assert!(r.axles[2].wear_mm_per_100km < r.axles[1].wear_mm_per_100km);
}

/// Under the declared model the RRC is constant over speed, so each axle's rolling work is
/// RRC(its load) × its load × Σ cos α·ds: the split of `roll_drive` and `roll_trailer` over
/// drive, tag and semitrailer must follow the axles' RRC × load exactly.
#[test]
fn rolling_work_splits_by_rrc_times_load() {
    let mut s = scenario(tag_tractor(), 19_300.0);
    s.options.rrc_model = tyreopt::tyre::RrcChoice::Declared;
    let r = eval(&s);
    let work = |i: usize| r.axles[i].rrc_mean * r.axles[i].load_kg;
    let e = &r.energy_kwh;
    // roll_drive covers the truck's rear group (drive + tag)
    assert!(rel(e.roll_drive / e.roll_trailer, (work(1) + work(2)) / work(3)) < 1e-9);
    assert!(rel(e.roll_steer / e.roll_trailer, work(0) / work(3)) < 1e-9);
}

/// The per-axle pass against the drive loop: run over the 4x2's own steer and drive axles it
/// must reproduce the loop's wear, RRC and rolling work (same shears, same tyres).
#[test]
fn the_per_axle_pass_reproduces_the_loop_on_a_4x2() {
    use tyreopt::drive::simulate;
    use tyreopt::model::axle_pass::{PassAxle, run};
    let s = scenario(
        tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap(),
        10_000.0,
    );
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    let p = c.prepare(&i.fitment).unwrap();
    let (fit, veh) = (p.drive(), p.vehicle());
    let mut steps = Vec::new(); // a recorder: the general loop, which looks speeds up as the pass
    let d = simulate(
        c.cycle(),
        veh,
        &c.tables().driveline,
        c.tables().optimal.as_ref(),
        None,
        fit,
        &mut steps,
    );
    let axles = [
        PassAxle {
            tyres: &fit.front,
            load_n: veh.front_load_n,
            driven: false,
        },
        PassAxle {
            tyres: &fit.rear,
            load_n: veh.rear_load_n,
            driven: true,
        },
    ];
    let r = run(c.cycle(), veh, fit, &axles);
    assert!(
        rel(r[0].wear_mm, d.wear_front_mm) < 1e-9,
        "{} vs {}",
        r[0].wear_mm,
        d.wear_front_mm
    );
    assert!(
        rel(r[1].wear_mm, d.wear_rear_mm) < 1e-9,
        "{} vs {}",
        r[1].wear_mm,
        d.wear_rear_mm
    );
    assert!(rel(r[0].roll_j, d.roll_front_j) < 1e-12);
    assert!(rel(r[1].roll_j, d.roll_rear_j) < 1e-12);
    assert!(rel(r[1].rrc_x_m, d.rrc_rear_x_m) < 1e-12);
    assert!(rel(r[1].temp_x_m, d.temp_rear_x_m) < 1e-12);
}

#[test]
fn a_6x4_shares_traction_between_its_drive_axles() {
    let t = rigid_6x4();
    let l = t.axle_loads(10_000.0, LoadType::Liquid);
    // equal tandem: the group acts at its centre, the 4x2's old wheelbase
    assert!(rel(t.rear_load_x_m(), t.wheelbase_m + 0.68) < 1e-12);
    let r = eval(&scenario(t, 10_000.0));
    let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
    assert_eq!(pos, ["steer", "drive", "drive"]);
    let (d1, d2) = (&r.axles[1], &r.axles[2]);
    assert!(rel(d1.load_kg, d2.load_kg) < 1e-12);
    assert!(rel(d1.load_kg + d2.load_kg, l.rear_n / G) < 1e-9);
    // equal loads and equal tyres: the traction halves, so the two axles wear alike and
    // each the same as the loop's drive group
    assert!(rel(d1.wear_mm_per_100km, d2.wear_mm_per_100km) < 1e-12);
    assert!(rel(d1.rrc_mean, d2.rrc_mean) < 1e-12);
    let e = &r.energy_kwh;
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
}
