//! A rigid with a drawbar (full) trailer (`coupling = "drawbar"`, docs/MULTI-AXLE.md §10)
//! against independent values: the trailer puts no vertical load on the truck, so the truck's
//! axles carry exactly what the solo rigid carries with the truck's share of the payload; the
//! payload is shared in proportion to the capacities; the trailer's axles by the lever rule;
//! the truck's understeer is the solo rigid's (the drawbar carries no lateral force); the
//! start pulls the trailer's weight and rolling resistance through the hitch.

use tyreopt::truck::{Coupling, LoadType};
use tyreopt::units::G;
use tyreopt::{Report, Scenario};

const DRAWBAR: &str = "rigid-drawbar-36t";

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn scenario(vehicle: &str, payload_kg: f64) -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    s.truck = tyreopt::scenario::embedded_vehicle(vehicle).unwrap();
    s.mission.payload_kg = payload_kg;
    s
}

fn eval(s: &Scenario) -> Report {
    let i = s.load().unwrap();
    i.compile().unwrap().evaluate(&i.fitment).unwrap()
}

#[test]
fn statics_truck_share_and_lever_rule() {
    let t = tyreopt::scenario::embedded_vehicle(DRAWBAR).unwrap();
    let solo = tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap();
    let tr = t.semitrailer.clone().unwrap();
    assert_eq!(tr.coupling, Coupling::Drawbar);
    assert!(!t.is_tractor());
    let (c1, c2) = (t.payload_capacity_kg, tr.payload_capacity_kg);
    assert_eq!(t.payload_capacity(), c1 + c2);
    for (p, load) in [
        (0.0, LoadType::Liquid),
        (10_000.0, LoadType::Solid),
        (c1 + c2, LoadType::Liquid),
    ] {
        let l = t.axle_loads(p, load);
        let p1 = p * c1 / (c1 + c2);
        // the truck's axles: the solo rigid with its share of the payload, nothing from the hitch
        let s = solo.axle_loads(p1, load);
        assert!((l.front_n - s.front_n).abs() < 1e-9 * s.front_n, "{p}");
        assert!((l.rear_n - s.rear_n).abs() < 1e-9 * s.rear_n, "{p}");
        // the trailer stands on its own axles with the rest of the payload
        let m2 = tr.curb_mass_kg + (p - p1);
        let tl = l.trailer.unwrap();
        assert_eq!(tl.kingpin_n, 0.0);
        assert!(rel(l.trailer_n, m2 * G) < 1e-12);
        assert!(rel(l.mass_kg, t.curb_mass_kg + tr.curb_mass_kg + p) < 1e-12);
        // lever rule about the front axle: W·d = N_rear·l, and the two add up to W
        let (front, rear) = tr.drawbar_axle_loads_n(&tl);
        assert!(rel(front + rear, m2 * G) < 1e-12);
        assert!(rel(rear * tr.axle_group_x_m, m2 * G * tl.cog_x_m) < 1e-12);
    }
    // a liquid load centred over the axles loads them equally (the shipped T2's layout)
    let tl = t.axle_loads(c1 + c2, LoadType::Liquid).trailer.unwrap();
    let (f, r) = tr.drawbar_axle_loads_n(&tl);
    assert!(rel(f, r) < 1e-12);
}

#[test]
fn energy_identity_trailer_rolling_work_and_solo_handling() {
    let full = 23_600.0;
    let d = eval(&scenario(DRAWBAR, full));
    let e = &d.energy_kwh;
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
    assert!(e.roll_trailer > 0.0);
    let trailer = d.axles.iter().find(|a| a.position == "trailer").unwrap();
    assert_eq!(trailer.unit, "drawbar-trailer");
    assert!(rel(trailer.load_kg, 18_000.0) < 1e-9, "{}", trailer.load_kg);
    // rolling work of the trailer: its mean RRC × its load × the distance (flat-road cos ≈ 1)
    let w = trailer.rrc_mean * trailer.load_kg * G * d.distance_km * 1000.0 / 3.6e6;
    assert!(rel(e.roll_trailer, w) < 2e-3, "{} vs {w}", e.roll_trailer);
    // the truck's understeer is the solo rigid's at the same truck loads
    let solo = eval(&scenario("rigid-18t", 11_000.0));
    let (kd, ks) = (
        d.constraints.handling.k_us_deg_per_g,
        solo.constraints.handling.k_us_deg_per_g,
    );
    assert!((kd - ks).abs() < 1e-9 * ks.abs(), "{kd} vs {ks}");
    // pulling 18 t more: more fuel, and a lower start grade than solo
    assert!(d.fuel.l_per_100km > 1.3 * solo.fuel.l_per_100km);
    assert!(d.constraints.startability.max_grade_pct < solo.constraints.startability.max_grade_pct);
}

#[test]
fn drawbar_start_by_hand() {
    use tyreopt::constraints::startability::SemitrailerStart;
    let t = SemitrailerStart {
        mass_kg: 18_000.0,
        cog_x_m: 3.0,
        cog_height_m: 1.6,
        axle_group_x_m: 6.0,
        kingpin_x_m: 8.0,
        kingpin_height_m: 0.9,
        rrc: 0.008,
        drawbar: true,
    };
    let a = 0.1f64; // rad
    let (fz, fx, n3) = t.kingpin_n(a, true);
    let w2 = 18_000.0 * G;
    assert_eq!(fz, 0.0); // no vertical load on the truck
    assert!(rel(n3, w2 * a.cos()) < 1e-15);
    assert!(rel(fx, w2 * (a.sin() + 0.008 * a.cos())) < 1e-15); // grade + rolling pull
}

#[test]
fn a_drawbar_trailer_refuses_vecto_shares_and_one_axle() {
    let mut t = tyreopt::scenario::embedded_vehicle(DRAWBAR).unwrap();
    t.semitrailer.as_mut().unwrap().axles = 1;
    let e = t.validate().unwrap_err().to_string();
    assert!(e.contains("truck.semitrailer.axles"), "{e}");
    let mut t = tyreopt::scenario::embedded_vehicle(DRAWBAR).unwrap();
    t.semitrailer.as_mut().unwrap().axle_shares = Some(tyreopt::truck::AxleShares {
        steer: 0.2,
        drive: 0.3,
        trailer: 0.5,
    });
    let e = t.validate().unwrap_err().to_string();
    assert!(e.contains("truck.semitrailer.axle_shares"), "{e}");
}

/// `wear.by_position` gives each position's worst-wearing axle group, recomputed here from
/// `axles[]`; the two-axle rigid has none (its `front_*`/`rear_*` say it all).
#[test]
fn wear_by_position_is_the_worst_group_of_each_position() {
    assert!(
        eval(&scenario("rigid-18t", 11_000.0))
            .wear
            .by_position
            .is_none()
    );
    for (v, p) in [
        (DRAWBAR, 23_600.0),
        ("tractor-semitrailer-40t", 19_300.0),
        ("tractor-6x2-tag-semitrailer", 19_300.0),
    ] {
        let r = eval(&scenario(v, p));
        let by = r.wear.by_position.clone().unwrap();
        let mut positions: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
        positions.dedup();
        assert_eq!(
            by.iter().map(|w| w.position.as_str()).collect::<Vec<_>>(),
            positions,
            "{v}"
        );
        for w in &by {
            let worst = r
                .axles
                .iter()
                .filter(|a| a.position == w.position)
                .map(|a| a.wear_mm_per_100km)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(w.wear_mm_per_100km, worst, "{v} {}", w.position);
        }
        assert_eq!(by[0].wear_mm_per_100km, r.wear.front_mm_per_100km);
    }
}
