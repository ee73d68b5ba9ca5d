//! Compile a (truck, mission) once: the feasible speed trace and everything else that does not
//! depend on the tyres.

use crate::constraints::SpeedBin;
use crate::constraints::ride::RideGrid;
use crate::drive::{EngineMode, Vehicle};
use crate::error::Result;
use crate::mission::driver::VehicleForDriver;
use crate::mission::{Cycle, Mission};
use crate::truck::{AxleLoads, Truck, TruckTables};
use std::sync::{Arc, OnceLock};

/// Everything that depends on (truck, mission) only, computed once and shared by every fitment.
/// Built by [`compile`]; read-only.
#[derive(Debug, Clone)]
pub struct Compiled {
    pub(super) truck: Truck,
    pub(super) mission: Mission,
    pub(super) tables: Arc<TruckTables>,
    pub(super) loads: AxleLoads,
    pub(super) vehicle: Vehicle,
    pub(super) engine_mode: EngineMode,
    pub(super) cycle: Cycle,
    pub(super) ride_grid: Arc<RideGrid>,
    pub(super) speed_bins: Vec<SpeedBin>,
    pub(super) mean_moving_speed_mps: f64,
    pub(super) v_table_max_mps: f64,
    pub(super) launch_speed_rpm: f64,
    pub(super) launch_torque_nm: f64,
    pub(super) lateral_source: String,
    pub(super) rrc_memo: super::rrc_memo::RrcMemo,
}

/// The frequency grid of the ride-comfort integral: the same for every mission, built once.
fn ride_grid() -> Result<Arc<RideGrid>> {
    static GRID: OnceLock<std::result::Result<Arc<RideGrid>, String>> = OnceLock::new();
    GRID.get_or_init(|| {
        crate::constraints::RideSettings::default()
            .grid()
            .map(Arc::new)
            .map_err(|e| e.to_string())
    })
    .clone()
    .map_err(crate::Error::Numerical)
}

/// Compile (truck, mission): the driver's feasible speed trace (planned with the truck's own
/// wheel, [`crate::truck::TruckSpec::planning_wheel`], so every fitment drives the same trace),
/// static axle loads, the ride-comfort speed histogram. No file I/O; the truck-only tables
/// come from the truck (built once per truck).
pub fn compile(truck: &Truck, mission: &Mission) -> Result<Compiled> {
    let tables = truck.tables()?;
    let loads = truck.axle_loads(mission.payload_kg, mission.load_type);
    let (radius_m, inertia) = truck.planning_wheel();
    let rot = f64::from(truck.tyres_front + truck.tyres_rear_group() + truck.tyres_trailer())
        * inertia
        / (radius_m * radius_m);
    let drv = VehicleForDriver {
        mass_kg: loads.mass_kg,
        effective_mass_kg: loads.mass_kg * (1.0 + truck.driveline_rotating_mass_fraction) + rot,
        cd_a_m2: truck.cd_a_m2,
        air_density_kg_m3: mission.air_density_kg_m3,
        max_traction_n: tables.max_traction.clone(),
        coast_drag_n: crate::mission::lookahead::coast_drag_curve(
            &tables.driveline.engine,
            &tables.driveline.total_ratio,
            &tables.driveline.efficiency,
            tables.driveline.aux_w,
            radius_m,
        )?,
    };
    let cycle = crate::mission::driver::compile_on(
        &*mission.road_grid()?,
        &mission.driver,
        mission.limits(),
        &drv,
        mission.constant_speed_kmh,
        mission.lateral_accel_rms_m_s2,
    )?;
    let vehicle = Vehicle {
        powertrain: truck.powertrain.clone(),
        mass_kg: loads.mass_kg,
        front_load_n: loads.front_n,
        rear_load_n: loads.rear_n,
        trailer_load_n: loads.trailer_n,
        k_air: 0.5 * mission.air_density_kg_m3 * truck.cd_a_m2,
        driveline_rotating_mass_fraction: truck.driveline_rotating_mass_fraction,
    };
    super::feasibility::check_top_speed(truck, radius_m, &cycle.v_node_mps)?;
    super::feasibility::check_axle_loads(loads.front_n, loads.rear_n)?;
    if let Some(tl) = loads.trailer {
        super::feasibility::check_trailer_loads(tl.kingpin_n, loads.trailer_n)?;
    }
    let speed_bins = speed_histogram(&cycle);
    let mean_moving_speed_mps = cycle.distance_m / cycle.dt_s.iter().sum::<f64>();
    let v_table_max_mps = cycle.v_node_mps.iter().cloned().fold(0.0f64, f64::max);
    let engine = &tables.driveline.engine;
    let launch_speed_rpm = truck
        .launch_engine_speed_rpm
        .unwrap_or_else(|| vecto_clutch_closing_rpm(engine));
    let launch_torque_nm = engine.full_load_nm(launch_speed_rpm);
    Ok(Compiled {
        truck: truck.clone(),
        mission: mission.clone(),
        tables,
        loads,
        vehicle,
        engine_mode: EngineMode::Tabulated,
        cycle,
        ride_grid: ride_grid()?,
        speed_bins,
        mean_moving_speed_mps,
        v_table_max_mps,
        launch_speed_rpm,
        launch_torque_nm,
        lateral_source: super::report::lateral_source(mission),
        rrc_memo: Default::default(),
    })
}

/// VECTO's clutch-closing speed of a standing start \[rpm\]: idle + 0.065·(rated − idle)
/// (VECTO's `ClutchClosingSpeedNorm` = 0.065), with the rated speed that of the full-load
/// curve's highest power.
pub fn vecto_clutch_closing_rpm(engine: &crate::truck::Engine) -> f64 {
    let c = &engine.full_load;
    let rated =
        c.x.iter()
            .zip(&c.y)
            .fold((0.0f64, engine.idle_speed_rpm), |(p, n), (&x, &y)| {
                if x * y > p { (x * y, x) } else { (p, n) }
            })
            .1;
    engine.idle_speed_rpm + VECTO_CLUTCH_CLOSING_SPEED_NORM * (rated - engine.idle_speed_rpm)
}

/// VECTO's normalised clutch-closing speed [-] (`Constants.SimulationSettings`).
pub const VECTO_CLUTCH_CLOSING_SPEED_NORM: f64 = 0.065;

/// Time-weighted speed histogram of the drive (5 km/h bins, standstill excluded).
fn speed_histogram(cycle: &Cycle) -> Vec<SpeedBin> {
    let bin = 5.0 / 3.6;
    let mut w: Vec<f64> = Vec::new();
    for (v, dt) in cycle.v_mean_mps.iter().zip(&cycle.dt_s) {
        if *v < 0.5 {
            continue;
        }
        let k = (v / bin) as usize;
        if w.len() <= k {
            w.resize(k + 1, 0.0);
        }
        w[k] += dt;
    }
    w.iter()
        .enumerate()
        .filter(|(_, x)| **x > 0.0)
        .map(|(k, x)| SpeedBin {
            speed_mps: (k as f64 + 0.5) * bin,
            weight: *x,
        })
        .collect()
}

impl Compiled {
    /// The truck.
    pub fn truck(&self) -> &Truck {
        &self.truck
    }

    /// The mission.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// Static axle loads for the mission's payload.
    pub fn loads(&self) -> &AxleLoads {
        &self.loads
    }

    /// The vehicle as the drive loop sees it.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The feasible speed trace.
    pub fn cycle(&self) -> &Cycle {
        &self.cycle
    }

    /// The truck-only tables (driveline, fuel-optimal table, traction limit).
    pub fn tables(&self) -> &TruckTables {
        &self.tables
    }

    /// How the loop chooses the engine's operating point.
    pub fn engine_mode(&self) -> EngineMode {
        self.engine_mode
    }

    /// The same compiled mission with another engine mode (the direct per-step gear choice is
    /// the reference the tabulated one is tested against).
    pub fn with_engine_mode(mut self, mode: EngineMode) -> Self {
        self.engine_mode = mode;
        self
    }

    /// Time-weighted speed histogram of the drive (ride comfort).
    pub fn speed_bins(&self) -> &[SpeedBin] {
        &self.speed_bins
    }

    /// The highest speed the drive visits [m/s] (range of the speed tables).
    pub fn v_table_max_mps(&self) -> f64 {
        self.v_table_max_mps
    }

    /// Engine speed \[rpm\] and full-load torque \[N·m\] of a standing start.
    pub fn launch(&self) -> (f64, f64) {
        (self.launch_speed_rpm, self.launch_torque_nm)
    }
}
