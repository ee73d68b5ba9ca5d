//! VECTO's AMT opens the clutch at every gear change while moving (issue 12, `crate::drive`'s
//! module docs): checked on the default rigid with `shift = "vecto-amt"` against identities
//! that do not come from the loop — the clutch is open for the interruption time per opening,
//! the run takes the trace's time plus the reported delay, the cycle starts and ends at rest so
//! the kinetic energy over the run is zero however far the truck fell behind, and in a cell
//! with the clutch open the driveline delivers nothing.

use tyreopt::drive::Step;
use tyreopt::truck::ShiftStrategy;
use tyreopt::{Report, Scenario};

/// The default scenario on `road` with VECTO's AMT and `tracint` \[s\] of interruption: the
/// report, the trace, the trace's own duration \[s\] and its number of stops on the way.
fn run(road: &str, tracint: f64) -> (Report, Vec<Step>, f64, f64) {
    let mut s = Scenario::default_scenario().unwrap();
    s.mission.road = road.into();
    s.truck.powertrain.shift.strategy = ShiftStrategy::VectoAmt;
    s.truck.powertrain.shift.traction_interruption_s = Some(tracint);
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    let mut steps = Vec::new();
    let r = c.evaluate_with(&i.fitment, &mut steps).unwrap();
    let v = &c.cycle().v_node_mps;
    let stops = v[1..v.len() - 1].iter().filter(|x| **x <= 0.0).count() as f64;
    (r, steps, c.cycle().duration_s, stops)
}

#[test]
fn no_interruption_adds_no_time() {
    let (r, _, trace_s, _) = run("embedded:regional", 0.0);
    let ti = r.traction_interruption.unwrap();
    assert_eq!((ti.shifts, ti.clutch_open_s, ti.delay_s), (0, 0.0, 0.0));
    assert!((r.duration_s - trace_s).abs() < 1e-9 * trace_s);
    assert!(r.gear_shifts > 0);
}

#[test]
fn clutch_time_delay_and_energy_identities() {
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut delays = Vec::new();
        for tracint in [1.0, 2.0] {
            let (r, steps, trace_s, stops) = run(road, tracint);
            let ti = r.traction_interruption.unwrap();
            // every opening lasts the interruption unless the truck comes to rest first (a
            // downshift while braking to a stop): at most one cut short per stop
            assert!(
                ti.shifts > 10 && ti.shifts <= r.gear_shifts,
                "{road}: {ti:?}"
            );
            let want = f64::from(ti.shifts) * tracint;
            assert!(
                ti.clutch_open_s <= want * (1.0 + 1e-12)
                    && ti.clutch_open_s >= want - stops * tracint,
                "{road} {tracint} s: open {} vs {want} ({stops} stops)",
                ti.clutch_open_s
            );
            // the run takes the trace's time plus the delay the interruptions cost
            assert!(ti.delay_s > 0.0);
            assert!((r.duration_s - (trace_s + ti.delay_s)).abs() < 1e-9 * trace_s);
            delays.push(ti.delay_s);
            let e = &r.energy_kwh;
            assert!((e.engine_positive - e.demand_sum()).abs() < 1e-6 * e.engine_positive);
            // start and end at rest, no reflected engine inertia: no net kinetic energy, so
            // every deficit was made up (or spared from the brakes) before the end
            assert!(
                e.inertia.abs() < 1e-6 * e.engine_positive,
                "{road}: inertia {} kWh",
                e.inertia
            );
            // auxiliaries run over the whole, longer, run
            let aux = r.duration_s / 3600.0 * 4.0; // data/truck.toml: aux_power_kw = 4
            assert!((e.aux - aux).abs() < 1e-9 * aux, "{} vs {aux}", e.aux);
            let mut open_cells = 0;
            for (k, st) in steps.iter().enumerate() {
                let rhs = st.energy_uses_j();
                assert!(
                    (st.engine_positive_j - rhs).abs() <= 1e-6 * rhs.abs().max(1.0),
                    "{road} step {k}: {} vs {rhs}",
                    st.engine_positive_j
                );
                if st.gear == 0 {
                    open_cells += 1;
                    // clutch open: the engine carries the auxiliaries only, and the wheels get
                    // nothing from it (braking the trace needs goes to the service brake)
                    assert!((st.engine_positive_j - st.aux_j).abs() < 1e-9 * st.aux_j);
                    assert!(st.driveline_loss_j.abs() < 1e-9 * st.aux_j);
                    if st.wheel_force_n > 0.0 {
                        assert_eq!(st.wheel_work_j, 0.0, "{road} step {k}");
                    } else {
                        assert!(st.brake_j >= 0.0);
                        assert!(st.wheel_work_j <= 0.0 && st.wheel_work_j >= -st.brake_j);
                    }
                }
            }
            assert!(open_cells > 0, "{road}");
        }
        // a longer interruption loses more time
        assert!(delays[1] > delays[0], "{road}: {delays:?}");
    }
}

#[test]
fn other_strategies_report_no_interruption() {
    let s = Scenario::default_scenario().unwrap();
    let r = s.load().unwrap().compile().unwrap();
    let i = s.load().unwrap();
    let rep = r.evaluate(&i.fitment).unwrap();
    assert!(rep.traction_interruption.is_none());
    // and the key is absent from the JSON (the default rigid's report is unchanged)
    let j = serde_json::to_value(&rep).unwrap();
    assert!(j.get("traction_interruption").is_none());
}

#[test]
fn an_interruption_beyond_five_seconds_is_refused() {
    let mut s = Scenario::default_scenario().unwrap();
    s.truck.powertrain.shift.strategy = ShiftStrategy::VectoAmt;
    s.truck.powertrain.shift.traction_interruption_s = Some(7.0);
    let e = s.load().and_then(|i| i.compile()).unwrap_err().to_string();
    assert!(
        e.contains("truck.powertrain.shift.traction_interruption_s"),
        "{e}"
    );
}
