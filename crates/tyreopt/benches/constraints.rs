//! The three constraints for one fitment (stiffness from the tyre, startability, handling, ride),
//! as the optimiser calls them. The ride grid is built once per study, outside the loop.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use tyreopt::constraints::ride::{
    HalfTruckParams, QuarterTruckParams, RideGrid, RideModel, RideSettings, RoadRoughness,
    frame_share_mass_kg, half_truck_body, ride_comfort,
};
use tyreopt::constraints::{
    HandlingBand, HandlingParams, StartabilityParams, handling, startability,
};
use tyreopt::mission::road::RoadClass;
use tyreopt::tyre::stiffness::{
    CorneringParams, FrictionParams, Surface, VerticalStiffnessParams,
    axle_cornering_stiffness_n_per_rad, vertical_stiffness_n_per_m,
};
use tyreopt::units::G;

const L_M: f64 = 4.2;

/// One fitment: pressure [kPa], width [mm], diameter [mm]; truck with axle loads [t].
fn all_three(
    p_kpa: f64,
    w_mm: f64,
    d_mm: f64,
    loads_t: (f64, f64),
    half: bool,
    grid: &RideGrid,
    settings: &RideSettings,
) -> f64 {
    let (wf, wr) = (loads_t.0 * 1000.0 * G, loads_t.1 * 1000.0 * G);
    let m = (loads_t.0 + loads_t.1) * 1000.0;
    let a = L_M * loads_t.1 * 1000.0 / m;
    let kt =
        vertical_stiffness_n_per_m(p_kpa, w_mm, d_mm, &VerticalStiffnessParams::default()).unwrap();
    let c = CorneringParams::default();
    let cf = axle_cornering_stiffness_n_per_rad(wf, 2, p_kpa, w_mm, &c).unwrap();
    let cr = axle_cornering_stiffness_n_per_rad(wr, 4, p_kpa, w_mm, &c).unwrap();
    let s = startability(&StartabilityParams {
        mass_kg: m,
        cog_x_from_front_m: a,
        cog_height_m: 1.4,
        wheelbase_m: L_M,
        engine_launch_torque_nm: 2_400.0,
        first_gear_ratio: 14.94,
        final_drive_ratio: 3.08,
        driveline_efficiency: 0.95,
        wheel_radius_m: d_mm / 2000.0 * 0.95,
        rrc_front: 0.006,
        rrc_rear: 0.007,
        rear_tyre_count: 4,
        rear_groove_mm: 14.0,
        surface: Surface::Dry,
        friction: FrictionParams::default(),
        load_transfer: true,
        required_grade_pct: 18.0,
        semitrailer: None,
        driven_share: 1.0,
    })
    .unwrap();
    let h = handling(&HandlingParams {
        mass_kg: m,
        cog_x_from_front_m: a,
        wheelbase_m: L_M,
        front_axle_cornering_stiffness_n_per_rad: cf,
        rear_axle_cornering_stiffness_n_per_rad: cr,
        compliance: Default::default(),
        band: HandlingBand::default(),
    })
    .unwrap();
    let cs = tyreopt::model::ride_params::cab_seat(&Default::default());
    let front = tyreopt::model::ride_params::front_axle(&Default::default(), kt, 2);
    let model = if half {
        let rear = tyreopt::model::ride_params::rear_axle(&Default::default(), kt, 4);
        let (body, xg) =
            half_truck_body(wf, wr, L_M, front.axle_mass_kg, rear.axle_mass_kg, &cs, 0.0).unwrap();
        RideModel::Half(HalfTruckParams {
            cab_seat: cs,
            body_mass_kg: body,
            body_cog_x_from_front_m: xg,
            body_pitch_inertia_kg_m2: body * (0.35 * L_M) * (0.35 * L_M),
            cab_x_from_front_m: 0.0,
            wheelbase_m: L_M,
            front,
            rear,
        })
    } else {
        let fs =
            frame_share_mass_kg(wf, front.axle_mass_kg, cs.cab_mass_kg, cs.seat_mass_kg).unwrap();
        RideModel::Quarter(QuarterTruckParams {
            cab_seat: cs,
            frame_share_mass_kg: fs,
            front,
        })
    };
    let road = RoadRoughness::from_phi0(RoadClass::Normal.phi0_m3());
    let r = ride_comfort(&model, &road, 80.0 / 3.6, grid, settings).unwrap();
    s.max_grade_pct + h.k_us_deg_per_g + r.aw_rms_m_s2
}

fn bench(c: &mut Criterion) {
    let settings = RideSettings::default();
    let grid = settings.grid().unwrap();
    c.bench_function("constraints/all_three_quarter", |b| {
        b.iter(|| {
            all_three(
                black_box(850.0),
                black_box(315.0),
                black_box(1012.5),
                (7.0, 11.0),
                false,
                &grid,
                &settings,
            )
        })
    });
    c.bench_function("constraints/all_three_half", |b| {
        b.iter(|| {
            all_three(
                black_box(850.0),
                black_box(315.0),
                black_box(1012.5),
                (7.0, 11.0),
                true,
                &grid,
                &settings,
            )
        })
    });
    c.bench_function("constraints/ride_grid_build", |b| {
        b.iter(|| black_box(&settings).grid().unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
