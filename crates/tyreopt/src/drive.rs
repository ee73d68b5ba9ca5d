//! The quasi-static backward simulation over a compiled drive (thesis 3.2, eqs 7–24).
//!
//! Per cell of the [`Cycle`]: vehicle block (rolling resistance per axle, air, grade, inertia;
//! eqs 7–12), drive-axle slip and wheel speed (eqs 13, 18), gear (eqs 20–23 or fuel-optimal),
//! engine operating point, fuel from the map (eq 24 for mg/stroke maps), energy bookkeeping.
//!
//! Slip and wear use each axle's *ground shear force*. The thesis's eq 12 (restated in docs/MODEL.md
//! §4) writes the rear force as m·a + F_aero + F_grade + F_roll,r — the rear axle's torque / R.
//! The shear in the rear contact patch, which is what slips and wears, is that minus the rear
//! tyres' own rolling resistance (hysteresis inside the tyre) plus the front's (which the rear
//! must push): m·a + F_aero + F_grade + F_roll,f; the front's is its rolling resistance, as in
//! eq 11. A semitrailer's tyres roll free like the front's: their shear is their rolling
//! resistance, and the drive tyres push it (it is in m·a + F_aero + F_grade + ΣF_roll). When the truck brakes, the braking force is shared by static axle load (brakes act on
//! both axles), so steer-tyre wear depends on how much a route brakes. Energies are unaffected.
//!
//! Energy bookkeeping (kWh in the report), per cell and so over the run:
//!
//! ```text
//! engine_positive = roll_steer + roll_drive + roll_trailer + air + grade + inertia + brake
//!                   + engine_drag + driveline_loss + retarder + aux
//! ```
//!
//! * `roll_*`, `air`: work against those forces (>= 0).
//! * `grade`, `inertia`: net, signed — over a run they equal m·g·Σ sin α·Δs and the change of
//!   kinetic energy (translational plus rotating parts, the engine's own when its inertia is
//!   reflected per gear).
//! * `driveline_loss`: gearbox and final-drive losses (constant efficiencies or VECTO loss
//!   maps), clutch slip at drive-off, and the drive tyres' longitudinal slip (the wheel turns
//!   faster than the road by 1/(1 − s), eq 18).
//! * `brake`: the service brake: braking demand beyond what the engine's drag, the driveline
//!   losses and a retarder's drag absorb (VECTO's `E_brake`); never charged a driveline loss.
//! * `engine_drag`: work absorbed by the motored engine (fuel cut), on its drag curve or above.
//! * `retarder`: a retarder's idling drag (VECTO's `E_ret_loss`), 0 without one.
//! * `aux`: auxiliary power × time, at standstill too.
//!
//! With VECTO's AMT (`shift = "vecto-amt"`) every gear change while moving opens the clutch for
//! the gearbox's traction interruption (`TracInt`, 1 s AMT, 2 s MT), as VECTO's gearbox does
//! (disengaged until the engage time): for that time the engine only carries the auxiliaries
//! (fuel at the new gear's engine speed with the auxiliaries' torque, at least idle speed) and
//! the vehicle rolls free. Traction the trace needed then is not delivered: the vehicle falls
//! behind by that kinetic energy (the *deficit*), braking the trace needed is first taken from
//! the deficit (the slower vehicle brakes less) and the rest goes to the service brake. While
//! a deficit remains, the driver catches up with extra traction, within its `.vacc`
//! acceleration limit and 95 % of the gear's full-load force. The speed deficit
//! Δv = deficit / (m_eff·v) makes each cell take ds·Δv / (v·(v − Δv)) longer; that time costs
//! the auxiliaries and the engine's no-load fuel. `inertia` then is the vehicle's actual change
//! of kinetic energy (the trace's, less the deficit at the end), so the identity still closes
//! per cell. Tyre slip and wear stay those of the trace (the interruption moves traction a few
//! metres along the road).
//!
//! The loop is a tight pass over plain arrays: no allocation, no trait objects (the trace
//! [`Recorder`] is a generic parameter, a no-op unless a trace is asked for). Its fast path
//! (fuel-optimal through the table, the default) computes per cell only what depends on the
//! cell's forces — traction or braking, the longitudinal slip and wear, the engine — and takes
//! everything linear in the cells from sums over the cycle: air, grade and inertia work and the
//! time from [`CycleSums`], the rolling work, mean RRC and temperature and the toe and lateral
//! wear as dot products of each axle's speed-node table with the cycle's per-node weights. It
//! equals the general loop to ~1e-15 relative (the sums run in another order; tested to
//! 1e-12), and a recorded run returns the fast path's result, so a report does not depend on
//! whether a trace was written.

use crate::mission::Cycle;
use crate::mission::driver::CycleSums;
use crate::truck::Powertrain;
pub use crate::truck::driveline::{Driveline, EnginePoint, OptimalTable, TABLE_NP, TABLE_NW};
use crate::truck::gearbox::{ShiftSpeeds, ShiftStrategy};
use crate::truck::shift_polygon::{AmtShifter, GearOp};
use crate::tyre::SpeedTable;
use crate::tyre::wear::WearModel;
use crate::units::{G, radps_to_rpm};

/// The vehicle as the loop sees it: validated truck and static axle loads (the engine and
/// gearbox logic are in [`Driveline`]).
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Gearbox and final drive.
    pub powertrain: Powertrain,
    /// Total mass \[kg\].
    pub mass_kg: f64,
    /// Static front axle load \[N\].
    pub front_load_n: f64,
    /// Static rear axle load \[N\].
    pub rear_load_n: f64,
    /// Static load of a semitrailer's axle group \[N\] (0 without one).
    pub trailer_load_n: f64,
    /// Drag area \[m²\] × ½ρ: aerodynamic force = `k_air · v²` [N·s²/m²].
    pub k_air: f64,
    /// Driveline rotating inertia as a fraction of mass [-].
    pub driveline_rotating_mass_fraction: f64,
}

/// One axle's tyres as the loop sees them.
#[derive(Debug, Clone)]
pub struct AxleTyres {
    /// RRC over speed for this tyre at this axle's per-tyre load.
    pub rrc: SpeedTable,
    /// Number of tyres on the axle.
    pub n_tyres: u32,
    /// Rolling radius \[m\].
    pub radius_m: f64,
    /// Axle longitudinal slip stiffness [N per unit slip] (sum over the axle's tyres).
    pub slip_stiffness_n: f64,
    /// Tyre + wheel inertia per tyre [kg·m²].
    pub inertia_kg_m2: f64,
    /// Wear model of one tyre on this axle (thesis eqs 13–16, 25–28).
    pub wear: WearModel,
    /// Per speed node: (RRC, K·wear factor [mm/J], surface-temperature rise \[K\]) — the RRC
    /// table and [`WearModel::speed_terms`] on one grid, so a step does one lookup per axle.
    pub speed_terms: AxleSpeedTable,
}

/// RRC and the wear model's speed terms on one uniform speed grid [m/s] (see [`SpeedTable`]).
#[derive(Debug, Clone)]
pub struct AxleSpeedTable {
    dv_inv: f64,
    nodes: Vec<[f64; 3]>,
}

impl AxleSpeedTable {
    /// Sample the RRC table and the wear model's speed terms at the RRC table's nodes.
    pub fn new(rrc: &SpeedTable, wear: &WearModel, v_max_mps: f64) -> Self {
        let (n, dv) = SpeedTable::grid(v_max_mps);
        let nodes = (0..n)
            .map(|i| {
                let v = i as f64 * dv;
                let (k, rise) = wear.speed_terms(v);
                [rrc.at(v), k, rise]
            })
            .collect();
        AxleSpeedTable {
            dv_inv: 1.0 / dv,
            nodes,
        }
    }

    /// (RRC, K·factor, rise) at speed [m/s], linear interpolation, clamped.
    #[inline]
    pub fn at(&self, v_mps: f64) -> [f64; 3] {
        let (i, t) =
            crate::mission::driver::speed_grid_position(v_mps, self.nodes.len(), self.dv_inv);
        self.at_node(i, t)
    }

    /// As [`AxleSpeedTable::at`] from the interval `i` and the fraction `t` within it (see
    /// [`Cycle::speed_node`]); `i + 1` must be a node.
    #[inline]
    pub fn at_node(&self, i: usize, t: f64) -> [f64; 3] {
        let pair = &self.nodes[i..i + 2];
        let (a, b) = (&pair[0], &pair[1]);
        [
            a[0] + t * (b[0] - a[0]),
            a[1] + t * (b[1] - a[1]),
            a[2] + t * (b[2] - a[2]),
        ]
    }

    /// The nodes: (RRC [-], K·wear factor [mm/J], surface-temperature rise \[K\]) per speed node.
    pub fn nodes(&self) -> &[[f64; 3]] {
        &self.nodes
    }

    /// Whether this table lies on the grid (nodes, 1 / spacing) `grid`, e.g. [`Cycle::speed_grid`].
    #[inline]
    pub fn on_grid(&self, grid: (usize, f64)) -> bool {
        self.nodes.len() == grid.0 && self.dv_inv == grid.1
    }
}

/// A fitment prepared for one vehicle (tables and constants the loop needs).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Steer axle.
    pub front: AxleTyres,
    /// Drive axle.
    pub rear: AxleTyres,
    /// A semitrailer's axle group (all its tyres as one group of equal loads), if any.
    pub trailer: Option<AxleTyres>,
    /// Mass plus rotating inertia reflected to the road \[kg\].
    pub effective_mass_kg: f64,
    /// Shift speeds for the drive tyres' radius (eqs 20–21).
    pub shift: ShiftSpeeds,
}

impl Prepared {
    /// Prepare the constants for one vehicle and its axles' tyres.
    pub fn new(
        veh: &Vehicle,
        front: AxleTyres,
        rear: AxleTyres,
        trailer: Option<AxleTyres>,
    ) -> Self {
        let p = &veh.powertrain;
        let mut rot = f64::from(front.n_tyres) * front.inertia_kg_m2
            / (front.radius_m * front.radius_m)
            + f64::from(rear.n_tyres) * rear.inertia_kg_m2 / (rear.radius_m * rear.radius_m);
        if let Some(t) = &trailer {
            rot += f64::from(t.n_tyres) * t.inertia_kg_m2 / (t.radius_m * t.radius_m);
        }
        let m_eff = veh.mass_kg * (1.0 + veh.driveline_rotating_mass_fraction) + rot;
        let shift = crate::truck::gearbox::shift_speeds(
            &p.shift,
            &p.gear_ratios,
            p.final_drive_ratio,
            rear.radius_m,
        );
        Prepared {
            front,
            rear,
            trailer,
            effective_mass_kg: m_eff,
            shift,
        }
    }
}

/// Energies \[J\], fuel and counters of one run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DriveResult {
    /// Work against front rolling resistance \[J\].
    pub roll_front_j: f64,
    /// Work against rear rolling resistance \[J\].
    pub roll_rear_j: f64,
    /// Work against the semitrailer tyres' rolling resistance \[J\].
    pub roll_trailer_j: f64,
    /// Aerodynamic work \[J\].
    pub air_j: f64,
    /// Net grade work (m·g·Δh) \[J\].
    pub grade_j: f64,
    /// Net inertia work (ΔKE incl. rotating parts) \[J\].
    pub inertia_j: f64,
    /// Service brake \[J\] (what engine drag, losses and retarder drag do not absorb).
    pub brake_j: f64,
    /// Absorbed by the motored engine \[J\].
    pub engine_drag_j: f64,
    /// Of `aux_j`, the part while the engine is motored \[J\] (the wheels drive the
    /// auxiliaries then; VECTO's `E_clutch_neg` includes it).
    pub aux_motored_j: f64,
    /// Retarder idling drag \[J\].
    pub retarder_j: f64,
    /// Gearbox, final drive, clutch slip and drive-tyre slip losses \[J\].
    pub driveline_loss_j: f64,
    /// Of `driveline_loss_j`, the drive tyres' longitudinal slip loss \[J\].
    pub tyre_slip_j: f64,
    /// Auxiliary energy \[J\].
    pub aux_j: f64,
    /// Positive engine work \[J\].
    pub engine_positive_j: f64,
    /// Fuel \[g\].
    pub fuel_g: f64,
    /// Driving time (without stops) \[s\].
    pub drive_time_s: f64,
    /// Standstill time \[s\].
    pub standstill_s: f64,
    /// Distance \[m\].
    pub distance_m: f64,
    /// Distance-weighted sum of front RRC \[m\] (divide by distance for the mean).
    pub rrc_front_x_m: f64,
    /// Distance-weighted sum of rear RRC \[m\].
    pub rrc_rear_x_m: f64,
    /// Distance-weighted sum of the semitrailer tyres' RRC \[m\].
    pub rrc_trailer_x_m: f64,
    /// Cells where the engine torque exceeded full load (should be 0: the driver plans for it).
    pub full_load_exceeded_steps: u32,
    /// Highest engine torque / full-load torque over the run [-].
    pub max_torque_fraction: f64,
    /// Gear changes.
    pub gear_shifts: u32,
    /// Whether shifts interrupt traction (VECTO's AMT with a traction interruption > 0).
    pub interrupts_traction: bool,
    /// Gear changes while moving that opened the clutch (VECTO's AMT).
    pub clutch_openings: u32,
    /// Time the clutch was open for the AMT's traction interruptions \[s\] (0 for the other
    /// strategies).
    pub clutch_open_s: f64,
    /// Time the traction interruptions added (the driver behind the trace, then catching up)
    /// \[s\]; included in `drive_time_s`.
    pub interruption_delay_s: f64,
    /// Front tyre wear over the run \[mm\].
    pub wear_front_mm: f64,
    /// Rear tyre wear over the run \[mm\].
    pub wear_rear_mm: f64,
    /// Semitrailer tyre wear over the run \[mm\].
    pub wear_trailer_mm: f64,
    /// Front tyre wear by slip source \[mm\].
    pub wear_front_sources: WearSources,
    /// Rear tyre wear by slip source \[mm\].
    pub wear_rear_sources: WearSources,
    /// Semitrailer tyre wear by slip source \[mm\].
    pub wear_trailer_sources: WearSources,
    /// Distance-weighted sum of the front surface temperature [°C·m].
    pub temp_front_x_m: f64,
    /// Distance-weighted sum of the rear surface temperature [°C·m].
    pub temp_rear_x_m: f64,
    /// Distance-weighted sum of the semitrailer tyres' surface temperature [°C·m].
    pub temp_trailer_x_m: f64,
}

/// Tyre wear by the slip that causes it \[mm\]; the four parts add up to the axle's wear.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WearSources {
    /// Longitudinal slip while driving (traction) \[mm\].
    pub traction_mm: f64,
    /// Longitudinal slip while braking \[mm\].
    pub braking_mm: f64,
    /// Toe \[mm\].
    pub toe_mm: f64,
    /// Lateral slip in curves: the road's curvature, or the mission's lateral-acceleration
    /// allowance on roads without curvature \[mm\].
    pub lateral_mm: f64,
}

impl WearSources {
    /// The axle's wear: the four parts' sum \[mm\].
    pub fn total_mm(&self) -> f64 {
        self.traction_mm + self.braking_mm + self.toe_mm + self.lateral_mm
    }

    /// Add one cell: total wear `w` \[mm/m\] of which `toe`, `lateral` \[mm/m\], over `ds` \[m\].
    #[inline(always)]
    fn add(&mut self, traction: bool, w: f64, toe: f64, lateral: f64, ds: f64) {
        let long = (w - toe - lateral) * ds;
        if traction {
            self.traction_mm += long;
        } else {
            self.braking_mm += long;
        }
        self.toe_mm += toe * ds;
        self.lateral_mm += lateral * ds;
    }
}

/// One simulated cell, as written to a trace.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Step {
    /// Time at the end of the cell, stops before it included \[s\].
    pub time_s: f64,
    /// Distance at the end of the cell \[m\].
    pub distance_m: f64,
    /// Mean speed [km/h].
    pub speed_kmh: f64,
    /// Acceleration [m/s²].
    pub accel_mps2: f64,
    /// Road grade [%].
    pub grade_pct: f64,
    /// Gear (1-based); 0 while the clutch is open for a whole cell (a shift's traction
    /// interruption), as in VECTO's `.vmod`.
    pub gear: usize,
    /// Engine speed \[rpm\].
    pub engine_rpm: f64,
    /// Engine torque incl. auxiliaries \[Nm\].
    pub engine_torque_nm: f64,
    /// Full-load torque at that speed \[Nm\].
    pub full_load_nm: f64,
    /// Fuel rate [g/s].
    pub fuel_g_per_s: f64,
    /// Front RRC [-].
    pub rrc_front: f64,
    /// Rear RRC [-].
    pub rrc_rear: f64,
    /// Drive-axle longitudinal slip [-].
    pub slip_rear: f64,
    /// Front tyre wear rate [mm/100 km].
    pub wear_front_mm_per_100km: f64,
    /// Rear tyre wear rate [mm/100 km].
    pub wear_rear_mm_per_100km: f64,
    /// Front surface temperature [°C].
    pub surface_temp_front_c: f64,
    /// Rear surface temperature [°C].
    pub surface_temp_rear_c: f64,
    /// Tractive force at the wheels \[N\].
    pub wheel_force_n: f64,
    /// Work at the wheels over the cell (F·ds, signed) \[J\].
    pub wheel_work_j: f64,
    /// Positive engine work over the cell (incl. auxiliaries) \[J\].
    pub engine_positive_j: f64,
    /// Driveline loss over the cell \[J\].
    pub driveline_loss_j: f64,
    /// Service brake over the cell \[J\].
    pub brake_j: f64,
    /// Absorbed by the motored engine over the cell \[J\].
    pub engine_drag_j: f64,
    /// Retarder drag over the cell \[J\].
    pub retarder_j: f64,
    /// The engine's own inertia work over the cell (in `inertia`) \[J\].
    pub engine_inertia_j: f64,
    /// Auxiliary energy over the cell \[J\].
    pub aux_j: f64,
}

impl Step {
    /// Where the cell's engine work went \[J\]: wheels, driveline loss, auxiliaries, service
    /// brake, engine drag, retarder and the engine's own inertia — equal to
    /// `engine_positive_j` (the per-cell energy identity, see the module docs).
    pub fn energy_uses_j(&self) -> f64 {
        self.wheel_work_j
            + self.driveline_loss_j
            + self.aux_j
            + self.brake_j
            + self.engine_drag_j
            + self.retarder_j
            + self.engine_inertia_j
    }
}

/// Receives each simulated cell (for traces); the no-op `()` costs nothing.
pub trait Recorder {
    /// Whether steps are recorded at all (trace-only quantities are skipped when not).
    const ACTIVE: bool = true;
    /// Called once per cell.
    fn record(&mut self, step: &Step);
}

impl Recorder for () {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn record(&mut self, _step: &Step) {}
}

impl Recorder for Vec<Step> {
    fn record(&mut self, step: &Step) {
        self.push(*step);
    }
}

/// How the loop chooses the engine's operating point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EngineMode {
    /// Use the truck's strategy; fuel-optimal through the [`OptimalTable`] (fast, default).
    #[default]
    Tabulated,
    /// Use the truck's strategy, choosing the gear directly at every step (reference).
    Direct,
}

/// Run the backward simulation of `cyc` for `veh` on fitment `fit`.
///
/// Where it can (fuel-optimal through the table, speed tables on the cycle's grid) it takes
/// the fast path, whose sums are taken in another order than the general loop's (equal to
/// rounding, ~1e-15 relative). The result does not depend on whether a trace is recorded:
/// with an active recorder on the fast path's cases the general loop writes the trace and the
/// fast path gives the result, so a report is the same to the last bit with and without one.
pub fn simulate<R: Recorder>(
    cyc: &Cycle,
    veh: &Vehicle,
    dl: &Driveline,
    table: Option<&OptimalTable>,
    amt: Option<&AmtShifter>,
    fit: &Prepared,
    rec: &mut R,
) -> DriveResult {
    let strategy = veh.powertrain.shift.strategy;
    let table = match strategy {
        ShiftStrategy::FuelOptimal => table,
        ShiftStrategy::Thesis | ShiftStrategy::VectoAmt => None,
    };
    if let Some(tab) = table
        && fit.front.speed_terms.on_grid(cyc.speed_grid)
        && fit.rear.speed_terms.on_grid(cyc.speed_grid)
        && fit
            .trailer
            .as_ref()
            .is_none_or(|t| t.speed_terms.on_grid(cyc.speed_grid))
    {
        if R::ACTIVE {
            simulate_general(cyc, veh, dl, table, amt, fit, rec);
        }
        return simulate_quiet(cyc, veh, dl, tab, fit);
    }
    simulate_general(cyc, veh, dl, table, amt, fit, rec)
}

/// Standstill at the cycle's stops: the engine idles with the auxiliaries (standstill time,
/// idle fuel, auxiliary and positive engine work set; everything else zero).
fn standstill(cyc: &Cycle, dl: &Driveline) -> DriveResult {
    let eng = &dl.engine;
    let idle = eng.idle_speed_rpm;
    let w_idle = crate::units::rpm_to_radps(idle);
    let idle_fuel = eng.fuel_g_per_s(idle, dl.aux_w / w_idle);
    let standstill_s = cyc.standstill_s;
    DriveResult {
        standstill_s,
        fuel_g: idle_fuel * standstill_s,
        aux_j: dl.aux_w * standstill_s,
        engine_positive_j: dl.aux_w * standstill_s,
        ..DriveResult::default()
    }
}

/// The fast path of [`simulate`]: tabulated fuel-optimal choice, no trace, speed tables on the
/// cycle's grid (so each cell's table position is precomputed). The same result as
/// [`simulate_general`] to rounding (tested to 1e-12): the work terms linear in the cycle
/// (air, grade, inertia, time, auxiliaries) come from the cycle's [`CycleSums`], and the
/// tyres' speed-dependent sums (rolling work, mean RRC and temperature, toe and lateral wear)
/// from dot products of their node tables with its per-node weights; per cell remain the
/// forces, the longitudinal slip and wear, and the engine.
fn simulate_quiet(
    cyc: &Cycle,
    veh: &Vehicle,
    dl: &Driveline,
    tab: &OptimalTable,
    fit: &Prepared,
) -> DriveResult {
    if fit.trailer.is_some() {
        quiet_loop::<true>(cyc, veh, dl, tab, fit)
    } else {
        quiet_loop::<false>(cyc, veh, dl, tab, fit)
    }
}

/// [`simulate_quiet`] with or without the third axle slot (a semitrailer's group, or a tag
/// axle's), so a two-axle truck's cells skip it.
fn quiet_loop<const TRAILER: bool>(
    cyc: &Cycle,
    veh: &Vehicle,
    dl: &Driveline,
    tab: &OptimalTable,
    fit: &Prepared,
) -> DriveResult {
    let sums = &cyc.sums;
    let m = veh.mass_kg;
    let mg = m * G;
    let m_eff = fit.effective_mass_kg;
    let k_air = veh.k_air;
    let (fzf, fzr, fzt) = (veh.front_load_n, veh.rear_load_n, veh.trailer_load_n);
    let r_drive = fit.rear.radius_m;
    let inv_cx_r = 1.0 / fit.rear.slip_stiffness_n;
    let share_f = fzf / (fzf + fzr + fzt);
    let share_t = fzt / (fzf + fzr + fzt);
    let share_r = 1.0 - share_f - share_t;
    let trailer = fit.trailer.as_ref();
    let (st_f, st_r) = (&fit.front.speed_terms, &fit.rear.speed_terms);
    // without a trailer its slot reads the front's table (never used)
    let st_t = trailer.map_or(st_f, |t| &t.speed_terms);
    // longitudinal wear per cell = K·factor · c·F_axle²·ds with c = 1/(n²·C_x): a tyre's
    // slip energy (F_axle/n)²/C_x
    let c_long = |a: &AxleTyres| {
        let inv_n = 1.0 / f64::from(a.n_tyres);
        inv_n * inv_n * a.wear.longitudinal_energy_per_force_sq()
    };
    let (cl_f, cl_r) = (c_long(&fit.front), c_long(&fit.rear));
    let cl_t = trailer.map_or(0.0, c_long);
    let inv_r_drive = 1.0 / r_drive;
    let aux_w = dl.aux_w;

    let n = cyc.len();
    let (v_mean, dt_s, ds_m) = (&cyc.v_mean_mps[..n], &cyc.dt_s[..n], &cyc.ds_m[..n]);
    let (sin_a, cos_a, v2) = (&cyc.sin_a[..n], &cyc.cos_a[..n], &cyc.v2_mean[..n]);
    let acc = &cyc.accel_mps2[..n];
    let (node, frac) = (&cyc.speed_node[..n], &cyc.speed_frac[..n]);
    // longitudinal wear [mm] by axle (front, rear, trailer): traction, braking
    let mut long_trac = [0.0f64; 3];
    let mut long_brake = [0.0f64; 3];
    let mut tyre_slip_j = 0.0;
    let (mut e_eng_j, mut e_wheel_j, mut brake_j) = (0.0, 0.0, 0.0);
    let (mut engine_positive_j, mut engine_drag_j, mut retarder_j, mut aux_motored_j) =
        (0.0, 0.0, 0.0, 0.0);
    let mut fuel_g = 0.0;
    let mut gear = 0usize;
    let mut gear_shifts = 0u32;
    let mut max_frac = 0.0f64;
    let mut exceeded = 0u32;
    // Two passes per block of cells: the vehicle and tyre side, then the engine side. Each
    // cell's chain (forces → slip → wheel speed → engine table) is long, and a block of
    // independent short iterations lets the processor overlap cells; every accumulator still
    // adds its cells in order.
    const BLOCK: usize = 64;
    let mut w_buf = [0.0f64; BLOCK];
    let mut t_buf = [0.0f64; BLOCK];
    let (mut f_buf, mut p_buf, mut fr_buf) = ([0.0f64; BLOCK], [0.0f64; BLOCK], [0.0f64; BLOCK]);
    let mut b_buf = [0.0f64; BLOCK];
    let mut g_buf = [0usize; BLOCK];
    let has_retarder = dl.has_retarder();
    let mut start = 0;
    while start < n {
        let len = BLOCK.min(n - start);
        let cells = start..start + len;
        // the block's cells as slices of its length: one bounds check per array and block
        let (v_b, ds_b, ca_b) = (
            &v_mean[cells.clone()],
            &ds_m[cells.clone()],
            &cos_a[cells.clone()],
        );
        let (sa_b, v2_b, acc_b) = (
            &sin_a[cells.clone()],
            &v2[cells.clone()],
            &acc[cells.clone()],
        );
        let (dt_b, node_b, frac_b) = (&dt_s[cells.clone()], &node[cells.clone()], &frac[cells]);
        let (w_buf, t_buf) = (&mut w_buf[..len], &mut t_buf[..len]);
        for j in 0..len {
            let v = v_b[j];
            let ds = ds_b[j];
            let ca = ca_b[j];
            let (k, t) = (node_b[j] as usize, frac_b[j]);
            let [rrc_f, kf_f, _] = st_f.at_node(k, t);
            let [rrc_r, kf_r, _] = st_r.at_node(k, t);
            let f_roll_f = rrc_f * fzf * ca;
            let f_roll_r = rrc_r * fzr * ca;
            let (rrc_t, kf_t) = if TRAILER {
                let [r, kf, _] = st_t.at_node(k, t);
                (r, kf)
            } else {
                (0.0, 0.0)
            };
            let f_roll_t = rrc_t * fzt * ca;
            let f_wheel =
                f_roll_f + f_roll_r + f_roll_t + m_eff * acc_b[j] + k_air * v2_b[j] + mg * sa_b[j];
            // Ground shear per axle (see `simulate_general`); `-x + f·1` is exactly `f − x`
            // and `-x + f·0` is `-x`, so one expression serves traction and braking.
            let traction = f_wheel >= 0.0;
            let sf = if traction { 0.0 } else { share_f };
            let sr = if traction { 1.0 } else { share_r };
            let g_f = -f_roll_f + f_wheel * sf;
            let g_r = -f_roll_r + f_wheel * sr;
            let on = if traction { 1.0 } else { 0.0 };
            let l_f = kf_f * cl_f * g_f * g_f * ds;
            let l_r = kf_r * cl_r * g_r * g_r * ds;
            long_trac[0] += l_f * on;
            long_brake[0] += l_f - l_f * on;
            long_trac[1] += l_r * on;
            long_brake[1] += l_r - l_r * on;
            if TRAILER {
                let st = if traction { 0.0 } else { share_t };
                let g_t = -f_roll_t + f_wheel * st;
                let l_t = kf_t * cl_t * g_t * g_t * ds;
                long_trac[2] += l_t * on;
                long_brake[2] += l_t - l_t * on;
            }
            let s_x = (g_r * inv_cx_r).clamp(-0.5, 0.5);
            let inv_oms = 1.0 / (1.0 - s_x);
            tyre_slip_j += g_r * v * dt_b[j] * s_x * inv_oms;
            w_buf[j] = v * inv_oms * inv_r_drive;
            t_buf[j] = f_wheel * r_drive;
            e_wheel_j += f_wheel * ds;
        }
        // Engine table: independent lookups, kept apart from the accumulators so that many
        // are in flight at once.
        for j in 0..len {
            let (w_wheel, t_wheel) = (w_buf[j], t_buf[j]);
            let (f, p, fr, b, g) = match tab.lookup(w_wheel, t_wheel * w_wheel) {
                Some(([f, p, fr, b], g)) => (f, p, fr, b, g),
                None => {
                    let e = dl.fuel_optimal(w_wheel, t_wheel);
                    (
                        e.fuel_g_per_s,
                        e.power_w,
                        e.load_fraction,
                        e.brake_w,
                        e.gear,
                    )
                }
            };
            (f_buf[j], p_buf[j], fr_buf[j], b_buf[j], g_buf[j]) = (f, p, fr, b, g);
        }
        for j in 0..len {
            let g_prev = gear;
            let (fuel_rate, p_eng, fr) = (f_buf[j], p_buf[j], fr_buf[j]);
            gear = g_buf[j];
            gear_shifts += u32::from(gear != g_prev && start + j > 0);
            max_frac = if fr > max_frac { fr } else { max_frac };
            exceeded += u32::from(fr > 1.0 + 1e-9);
            let dt = dt_b[j];
            let e_eng = p_eng * dt;
            brake_j += b_buf[j] * dt;
            if has_retarder {
                retarder_j += dl.retarder_w(gear, w_buf[j]) * dt;
            }
            e_eng_j += e_eng;
            let pos = e_eng > 0.0;
            engine_positive_j += if pos { e_eng } else { 0.0 };
            engine_drag_j += if pos { 0.0 } else { -e_eng };
            aux_motored_j += if pos { 0.0 } else { aux_w * dt };
            fuel_g += fuel_rate * dt;
        }
        start += len;
    }
    let mut out = standstill(cyc, dl);
    let aux_moving_j = aux_w * sums.dt_s;
    let fr = axle_node_sums(&fit.front, fzf, sums);
    let rr = axle_node_sums(&fit.rear, fzr, sums);
    out.roll_front_j = fr.roll_j;
    out.roll_rear_j = rr.roll_j;
    out.rrc_front_x_m = fr.rrc_x_m;
    out.rrc_rear_x_m = rr.rrc_x_m;
    out.temp_front_x_m = fr.temp_x_m;
    out.temp_rear_x_m = rr.temp_x_m;
    out.wear_front_sources = fr.sources(long_trac[0], long_brake[0]);
    out.wear_rear_sources = rr.sources(long_trac[1], long_brake[1]);
    out.wear_front_mm = out.wear_front_sources.total_mm();
    out.wear_rear_mm = out.wear_rear_sources.total_mm();
    if let Some(t) = trailer {
        let tr = axle_node_sums(t, fzt, sums);
        out.roll_trailer_j = tr.roll_j;
        out.rrc_trailer_x_m = tr.rrc_x_m;
        out.temp_trailer_x_m = tr.temp_x_m;
        out.wear_trailer_sources = tr.sources(long_trac[2], long_brake[2]);
        out.wear_trailer_mm = out.wear_trailer_sources.total_mm();
    }
    out.air_j = k_air * sums.v2_ds;
    out.grade_j = mg * sums.sin_ds;
    out.inertia_j = m_eff * sums.acc_ds;
    out.brake_j = brake_j;
    out.engine_drag_j = engine_drag_j;
    out.aux_motored_j = aux_motored_j;
    out.retarder_j = retarder_j;
    out.driveline_loss_j = e_eng_j - aux_moving_j - e_wheel_j - brake_j - retarder_j;
    out.tyre_slip_j = tyre_slip_j;
    out.aux_j += aux_moving_j;
    out.engine_positive_j += engine_positive_j;
    out.fuel_g += fuel_g;
    out.drive_time_s = sums.dt_s;
    out.distance_m = cyc.distance_m;
    out.full_load_exceeded_steps = exceeded;
    out.max_torque_fraction = max_frac;
    out.gear_shifts = gear_shifts;
    out
}

/// One axle's sums over a drive from its speed-node table and the cycle's per-node weights
/// (see [`CycleSums`]).
struct AxleNodeSums {
    /// Rolling work \[J\].
    roll_j: f64,
    /// Distance-weighted RRC \[m\].
    rrc_x_m: f64,
    /// Distance-weighted surface temperature [°C·m].
    temp_x_m: f64,
    /// Toe wear \[mm\].
    toe_mm: f64,
    /// Lateral (curve and scrub) wear \[mm\].
    lateral_mm: f64,
}

impl AxleNodeSums {
    /// The wear sources with the loop's longitudinal wear \[mm\].
    fn sources(&self, traction_mm: f64, braking_mm: f64) -> WearSources {
        WearSources {
            traction_mm,
            braking_mm,
            toe_mm: self.toe_mm,
            lateral_mm: self.lateral_mm,
        }
    }
}

/// [`AxleNodeSums`] of an axle with static load `fz_n` \[N\].
fn axle_node_sums(a: &AxleTyres, fz_n: f64, s: &CycleSums) -> AxleNodeSums {
    let (mut r_cos, mut r_ds, mut rise_ds, mut kf_ds, mut kf_v4k2, mut kf_k2) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &[rrc, kf, rise]) in a.speed_terms.nodes().iter().enumerate() {
        let ds = s.node_ds_m[k];
        r_cos += rrc * s.node_ds_cos_m[k];
        r_ds += rrc * ds;
        rise_ds += rise * ds;
        kf_ds += kf * ds;
        kf_v4k2 += kf * s.node_v4k2_ds[k];
        kf_k2 += kf * s.node_k2_ds[k];
    }
    let (toe, a_curve, b_scrub) = a.wear.lateral_energy_coefficients();
    AxleNodeSums {
        roll_j: fz_n * r_cos,
        rrc_x_m: r_ds,
        temp_x_m: a.wear.ambient_c() * s.ds_m + rise_ds,
        toe_mm: toe * kf_ds,
        lateral_mm: a_curve * kf_v4k2 + b_scrub * kf_k2,
    }
}

/// The general loop, for every case (traces, direct choice, the thesis schedule, VECTO's
/// AMT): each cell's terms summed cell by cell. [`simulate`] calls it where its fast path does
/// not apply; public as the fast path's reference.
pub fn simulate_general<R: Recorder>(
    cyc: &Cycle,
    veh: &Vehicle,
    dl: &Driveline,
    table: Option<&OptimalTable>,
    amt: Option<&AmtShifter>,
    fit: &Prepared,
    rec: &mut R,
) -> DriveResult {
    let eng = &dl.engine;
    let strategy = veh.powertrain.shift.strategy;
    let m = veh.mass_kg;
    let m_eff = fit.effective_mass_kg;
    let (fzf, fzr, fzt) = (veh.front_load_n, veh.rear_load_n, veh.trailer_load_n);
    let r_drive = fit.rear.radius_m;
    let inv_cx_r = 1.0 / fit.rear.slip_stiffness_n;
    let share_f = fzf / (fzf + fzr + fzt);
    let share_t = fzt / (fzf + fzr + fzt);
    let share_r = 1.0 - share_f - share_t;
    let inv_nf = 1.0 / f64::from(fit.front.n_tyres);
    let inv_nr = 1.0 / f64::from(fit.rear.n_tyres);
    let trailer = fit.trailer.as_ref();
    let inv_nt = trailer.map_or(0.0, |t| 1.0 / f64::from(t.n_tyres));
    let direct = table.is_none();
    let mut amt = amt.cloned();
    // VECTO's AMT opens the clutch at each shift while moving (see the module docs)
    let t_int = match (strategy, amt.as_ref()) {
        (ShiftStrategy::VectoAmt, Some(s)) => s.settings().traction_interruption_s,
        _ => 0.0,
    };
    let mut gap = Interruption::default();
    let mut out = standstill(cyc, dl);
    out.interrupts_traction = strategy == ShiftStrategy::VectoAmt && amt.is_some();
    let mut gear = 0usize;
    let mut t = 0.0;
    let mut dist = 0.0;
    let idle = eng.idle_speed_rpm;

    for i in 0..cyc.len() {
        t += cyc.stop_s[i]; // the trace's clock includes standstill at the cell's start node
        let v = cyc.v_mean_mps[i];
        let dt = cyc.dt_s[i];
        let ds = cyc.ds_m[i];
        let (sa, ca) = (cyc.sin_a[i], cyc.cos_a[i]);
        let [rrc_f, kf_f, rise_f] = fit.front.speed_terms.at(v);
        let [rrc_r, kf_r, rise_r] = fit.rear.speed_terms.at(v);
        let (rrc_f, rrc_r) = if direct {
            (fit.front.rrc.at(v), fit.rear.rrc.at(v))
        } else {
            (rrc_f, rrc_r)
        };
        // Vehicle block, eqs 7–12.
        let f_roll_f = rrc_f * fzf * ca;
        let f_roll_r = rrc_r * fzr * ca;
        let [rrc_t, kf_t, rise_t] = match trailer {
            Some(tr) if direct => {
                let (k, rise) = tr.wear.speed_terms(v);
                [tr.rrc.at(v), k, rise]
            }
            Some(tr) => tr.speed_terms.at(v),
            None => [0.0; 3],
        };
        let f_roll_t = rrc_t * fzt * ca;
        let f_air = veh.k_air * cyc.v2_mean[i];
        let f_grade = m * G * sa;
        let f_inert = m_eff * cyc.accel_mps2[i];
        let f_wheel = f_roll_f + f_roll_r + f_roll_t + f_inert + f_air + f_grade;
        // Ground shear per axle (what slips and wears): in traction the rear contact patch pushes
        // the truck and the front tyres' rolling resistance, while each tyre's own rolling
        // resistance is hysteresis inside it; in braking the deceleration force is shared by
        // static axle load (see the module docs on eq 12).
        let (g_f, g_r) = if f_wheel >= 0.0 {
            (-f_roll_f, f_wheel - f_roll_r)
        } else {
            (-f_roll_f + f_wheel * share_f, -f_roll_r + f_wheel * share_r)
        };
        if let Some(tr) = trailer {
            let traction = f_wheel >= 0.0;
            let g_t = -f_roll_t + f_wheel * if traction { 0.0 } else { share_t };
            let kappa = cyc.curvature_per_m[i];
            let wt = tr
                .wear
                .rate_from_terms(v, g_t * inv_nt, kappa, kf_t, rise_t);
            let (toe_t, lat_t) = tr.wear.lateral_energy_n(v, kappa);
            out.wear_trailer_sources.add(
                traction,
                wt.wear_mm_per_m,
                kf_t * toe_t,
                kf_t * lat_t,
                ds,
            );
            out.roll_trailer_j += f_roll_t * ds;
            out.rrc_trailer_x_m += rrc_t * ds;
            out.wear_trailer_mm += wt.wear_mm_per_m * ds;
            out.temp_trailer_x_m += wt.surface_temp_c * ds;
        }
        out.roll_front_j += f_roll_f * ds;
        out.roll_rear_j += f_roll_r * ds;
        out.air_j += f_air * ds;
        out.grade_j += f_grade * ds;
        out.inertia_j += f_inert * ds;
        out.rrc_front_x_m += rrc_f * ds;
        out.rrc_rear_x_m += rrc_r * ds;
        let e_wheel = f_wheel * ds;
        // Wear per tyre: front carries its rolling resistance (eq 11), rear the traction (eq 12).
        let kappa = cyc.curvature_per_m[i];
        let (wf, wr) = if direct {
            (
                fit.front.wear.rate(v, g_f * inv_nf, kappa),
                fit.rear.wear.rate(v, g_r * inv_nr, kappa),
            )
        } else {
            (
                fit.front
                    .wear
                    .rate_from_terms(v, g_f * inv_nf, kappa, kf_f, rise_f),
                fit.rear
                    .wear
                    .rate_from_terms(v, g_r * inv_nr, kappa, kf_r, rise_r),
            )
        };
        out.wear_front_mm += wf.wear_mm_per_m * ds;
        out.wear_rear_mm += wr.wear_mm_per_m * ds;
        let (kf_fw, kf_rw) = if direct {
            (
                fit.front.wear.speed_terms(v).0,
                fit.rear.wear.speed_terms(v).0,
            )
        } else {
            (kf_f, kf_r)
        };
        let (toe_f, lat_f) = fit.front.wear.lateral_energy_n(v, kappa);
        let (toe_r, lat_r) = fit.rear.wear.lateral_energy_n(v, kappa);
        let traction = f_wheel >= 0.0;
        out.wear_front_sources
            .add(traction, wf.wear_mm_per_m, kf_fw * toe_f, kf_fw * lat_f, ds);
        out.wear_rear_sources
            .add(traction, wr.wear_mm_per_m, kf_rw * toe_r, kf_rw * lat_r, ds);
        out.temp_front_x_m += wf.surface_temp_c * ds;
        out.temp_rear_x_m += wr.surface_temp_c * ds;
        // Drive-axle slip (eq 13) and wheel speed (eq 18); slip bounded to keep ω finite.
        let s_x = (g_r * inv_cx_r).clamp(-0.5, 0.5);
        let w_wheel = v / (r_drive * (1.0 - s_x));
        let t_wheel = f_wheel * r_drive;
        let g_prev = gear;
        // The gear written to a trace; shifts are counted on `gear`, so a traced run reports
        // exactly what an untraced one does.
        let mut gear_shown = usize::MAX;
        let alpha_wheel = cyc.accel_mps2[i] / r_drive;
        // this cell's share of a traction interruption (VECTO's AMT only)
        let mut cell = GapCell::default();
        let (fuel_rate, p_eng, frac, n_eng, t_eng, fl, p_brake) = match table {
            Some(tab) if tab.covers(w_wheel, t_wheel * w_wheel) => {
                let ([f, p, fr, b], g) = tab.at(w_wheel, t_wheel * w_wheel);
                gear = g;
                if R::ACTIVE {
                    // the nearest node's gear, kept within this wheel speed's range
                    let (lo, hi) = dl.gear_range(w_wheel);
                    gear_shown = g.clamp(lo, hi);
                    let n = radps_to_rpm(w_wheel * dl.total_ratio[gear_shown]).max(idle);
                    let w = crate::units::rpm_to_radps(n);
                    (f, p, fr, n, p / w, eng.full_load_nm(n), b)
                } else {
                    (f, p, fr, 0.0, 0.0, 0.0, b)
                }
            }
            _ => {
                let e = match strategy {
                    ShiftStrategy::Thesis => {
                        dl.thesis(&fit.shift, gear, v, w_wheel, t_wheel, alpha_wheel)
                    }
                    ShiftStrategy::FuelOptimal => {
                        dl.fuel_optimal_accel(w_wheel, t_wheel, alpha_wheel)
                    }
                    ShiftStrategy::VectoAmt => match amt.as_mut() {
                        Some(s) => {
                            let a = cyc.accel_mps2[i];
                            // the force the driver may add to catch up: its .vacc limit
                            let room_n = (cyc.accel_limit_mps2[i] - a).max(0.0) * m_eff;
                            let from_stop = cyc.v_node_mps[i] <= 0.0;
                            if from_stop {
                                gap.open_left_s = 0.0; // at rest the clutch is open anyway
                            }
                            let g = if gap.open_left_s <= 0.0 {
                                let f_want = f_wheel + (gap.deficit_j / ds).min(room_n);
                                let g = vecto_amt_gear(
                                    s,
                                    dl,
                                    t,
                                    from_stop,
                                    (w_wheel, f_want * r_drive, alpha_wheel),
                                    (f_wheel - m_eff * a, m_eff, r_drive),
                                );
                                if g != gear && i > 0 && !from_stop && t_int > 0.0 {
                                    gap.open_left_s = t_int;
                                    out.clutch_openings += 1;
                                }
                                g
                            } else {
                                gear // no shift decision while the clutch is open
                            };
                            // the full-load cap and the no-load fuel only matter in or after
                            // an interruption (most cells have neither)
                            let gapped = gap.open_left_s > 0.0 || gap.deficit_j > 0.0;
                            let room = if gapped {
                                let f_full = 0.95 * full_load_wheel_force(dl, g, w_wheel, r_drive);
                                room_n.min((f_full - f_wheel).max(0.0))
                            } else {
                                0.0
                            };
                            cell = gap.cell((dt, ds, v, m_eff), f_wheel, room);
                            let n_open = radps_to_rpm(w_wheel * dl.total_ratio[g]).max(idle);
                            if gapped {
                                cell.open_fuel_g_per_s = eng.fuel_g_per_s(
                                    n_open,
                                    dl.aux_w / crate::units::rpm_to_radps(n_open),
                                );
                            }
                            if cell.open < 1.0 {
                                dl.point_accel(g, w_wheel, cell.f_closed_n * r_drive, alpha_wheel)
                            } else {
                                EnginePoint {
                                    gear: g,
                                    n_rpm: n_open,
                                    torque_nm: 0.0,
                                    power_w: 0.0,
                                    fuel_g_per_s: 0.0,
                                    load_fraction: 0.0,
                                    brake_w: 0.0,
                                }
                            }
                        }
                        None => dl.fuel_optimal_accel(w_wheel, t_wheel, alpha_wheel),
                    },
                };
                gear = e.gear;
                let fln = if R::ACTIVE {
                    eng.full_load_nm(e.n_rpm)
                } else {
                    0.0
                };
                (
                    e.fuel_g_per_s,
                    e.power_w,
                    e.load_fraction,
                    e.n_rpm,
                    e.torque_nm,
                    fln,
                    e.brake_w,
                )
            }
        };
        if gear != g_prev && i > 0 {
            out.gear_shifts += 1;
        }
        if frac > out.max_torque_fraction {
            out.max_torque_fraction = frac;
        }
        if frac > 1.0 + 1e-9 {
            out.full_load_exceeded_steps += 1;
        }
        // Engine side of the balance: e_eng = e_wheel + brake + loss + retarder + aux + the
        // engine's own inertia work (clutch closed only).
        // With a traction interruption the engine drives the wheels for dt_c only; it carries
        // the auxiliaries for the rest of the cell and for the delay (see the module docs).
        let dt_c = dt * (1.0 - cell.open);
        let dt_free = dt - dt_c + cell.delay_s;
        let e_aux = dl.aux_w * (dt + cell.delay_s);
        let e_eng = p_eng * dt_c + dl.aux_w * dt_free; // incl. aux
        let e_brk = p_brake * dt_c;
        let e_ret = dl.retarder_w(gear, w_wheel) * dt_c;
        let e_inert_eng = {
            let i_tot = dl.total_ratio[gear];
            let w_eng = w_wheel * i_tot;
            if radps_to_rpm(w_eng) >= idle {
                dl.engine_inertia_kg_m2() * alpha_wheel * i_tot * w_eng * dt_c
            } else {
                0.0
            }
        };
        // what the driveline delivered to the wheels: the trace's work while the clutch was
        // closed, plus any catching up
        let e_drive = e_wheel * (1.0 - cell.open) + cell.caught_up_j;
        let loss = e_eng - e_aux - e_drive - e_brk - e_ret - e_inert_eng;
        out.driveline_loss_j += loss;
        out.inertia_j += e_inert_eng + cell.inertia_j;
        out.tyre_slip_j += g_r * v * dt * (s_x / (1.0 - s_x));
        out.aux_j += e_aux;
        out.brake_j += e_brk + cell.brake_j;
        out.clutch_open_s += dt - dt_c;
        out.interruption_delay_s += cell.delay_s;
        out.retarder_j += e_ret;
        let (e_pos, e_drag) = if e_eng > 0.0 {
            (e_eng, 0.0)
        } else {
            (0.0, -e_eng)
        };
        out.engine_positive_j += e_pos;
        out.engine_drag_j += e_drag;
        if e_eng <= 0.0 {
            out.aux_motored_j += e_aux;
        }
        out.fuel_g += fuel_rate * dt_c + cell.open_fuel_g_per_s * dt_free;
        t += dt + cell.delay_s;
        out.drive_time_s += dt + cell.delay_s;
        if !R::ACTIVE {
            continue;
        }
        rec.record(&Step {
            time_s: t,
            distance_m: {
                dist += ds;
                dist
            },
            speed_kmh: v * 3.6,
            accel_mps2: cyc.accel_mps2[i],
            grade_pct: sa / ca * 100.0,
            gear: if cell.open >= 1.0 {
                0
            } else if gear_shown == usize::MAX {
                gear + 1
            } else {
                gear_shown + 1
            },
            engine_rpm: n_eng,
            engine_torque_nm: t_eng,
            full_load_nm: fl,
            fuel_g_per_s: fuel_rate,
            rrc_front: rrc_f,
            rrc_rear: rrc_r,
            slip_rear: s_x,
            wear_front_mm_per_100km: wf.wear_mm_per_m * 1e5,
            wear_rear_mm_per_100km: wr.wear_mm_per_m * 1e5,
            surface_temp_front_c: wf.surface_temp_c,
            surface_temp_rear_c: wr.surface_temp_c,
            wheel_force_n: f_wheel,
            wheel_work_j: e_drive - cell.brake_j,
            engine_positive_j: e_pos,
            driveline_loss_j: loss,
            brake_j: e_brk + cell.brake_j,
            engine_drag_j: e_drag,
            retarder_j: e_ret,
            engine_inertia_j: e_inert_eng,
            aux_j: e_aux,
        });
    }
    out.distance_m = cyc.distance_m;
    out
}

/// A traction interruption in progress: when the clutch engages again, and how far (in kinetic
/// energy) the vehicle is behind the trace.
/// The open time runs on the trace's clock (a cell's `dt`), so each opening lasts the
/// interruption exactly unless the vehicle comes to rest first.
#[derive(Debug, Clone, Copy, Default)]
struct Interruption {
    /// The clutch stays open for this much longer \[s\] (0: closed).
    open_left_s: f64,
    /// Kinetic energy the vehicle lacks against the trace \[J\] (>= 0).
    deficit_j: f64,
}

/// One cell's share of a traction interruption (all zero without one).
#[derive(Debug, Clone, Copy, Default)]
struct GapCell {
    /// Share of the cell's time with the clutch open [0, 1].
    open: f64,
    /// Mean force the driveline delivers while the clutch is closed \[N\] (the trace's plus
    /// the catching up).
    f_closed_n: f64,
    /// Extra wheel work delivered to catch up \[J\].
    caught_up_j: f64,
    /// Service-brake work while the clutch is open \[J\].
    brake_j: f64,
    /// Change of the vehicle's kinetic energy beyond the trace's \[J\]: caught up (+) less
    /// fallen behind (−), plus the braking the deficit spared.
    inertia_j: f64,
    /// Extra time the speed deficit costs in this cell \[s\].
    delay_s: f64,
    /// Fuel rate while the engine carries only the auxiliaries [g/s].
    open_fuel_g_per_s: f64,
}

impl Interruption {
    /// Advance over a cell of duration, length, mean speed and effective mass
    /// `(dt, ds, v, m_eff)` [s, m, m/s, kg] whose trace needs the wheel force `f_wheel` \[N\];
    /// the driver may add up to `room_n` \[N\] to catch up.
    fn cell(
        &mut self,
        (dt, ds, v, m_eff): (f64, f64, f64, f64),
        f_wheel: f64,
        room_n: f64,
    ) -> GapCell {
        let d0 = self.deficit_j;
        let open = (self.open_left_s / dt).clamp(0.0, 1.0);
        self.open_left_s = (self.open_left_s - dt).max(0.0);
        let mut c = GapCell {
            open,
            f_closed_n: f_wheel,
            ..GapCell::default()
        };
        if open > 0.0 {
            let w_open = f_wheel * ds * open;
            if w_open > 0.0 {
                self.deficit_j += w_open; // traction not delivered: the vehicle falls behind
                c.inertia_j -= w_open;
            } else {
                let spared = self.deficit_j.min(-w_open);
                self.deficit_j -= spared;
                c.inertia_j += spared;
                c.brake_j = -w_open - spared;
            }
        }
        if open < 1.0 && self.deficit_j > 0.0 {
            let ds_c = ds * (1.0 - open);
            let up = self.deficit_j.min(room_n * ds_c);
            self.deficit_j -= up;
            c.caught_up_j = up;
            c.inertia_j += up;
            c.f_closed_n = f_wheel + up / ds_c;
        }
        let d_mean = 0.5 * (d0 + self.deficit_j);
        if d_mean > 0.0 && v > 0.1 {
            let dv = (d_mean / (m_eff * v)).min(0.5 * v);
            c.delay_s = ds * dv / (v * (v - dv));
        }
        c
    }
}

/// Full-load force at the wheels of radius `r` \[m\] in gear `g` at wheel speed `w_wheel`
/// [rad/s], the auxiliaries' torque deducted, through the constant efficiency \[N\].
fn full_load_wheel_force(dl: &Driveline, g: usize, w_wheel: f64, r: f64) -> f64 {
    let n = radps_to_rpm(w_wheel * dl.total_ratio[g]).max(dl.engine.idle_speed_rpm);
    let w_e = crate::units::rpm_to_radps(n);
    (dl.engine.full_load_nm(n) - dl.aux_w / w_e) * dl.total_ratio[g] * dl.efficiency[g] / r
}

/// VECTO's AMT choice for one cell: the start gear when the cell starts from standstill, else
/// the shifter's next gear. `(w_wheel, t_wheel, alpha_wheel)` [rad/s, N·m, rad/s²] is the
/// demand; `(f_res, m_eff, r)` [N, kg, m] the resistances without inertia, the effective mass
/// and the wheel radius (for the acceleration a gear can give at full load). A gear's demand is
/// capped at full load (the driver backs off, as the shifter expects).
fn vecto_amt_gear(
    s: &mut AmtShifter,
    dl: &Driveline,
    t_s: f64,
    from_stop: bool,
    (w_wheel, t_wheel, alpha_wheel): (f64, f64, f64),
    (f_res, m_eff, r): (f64, f64, f64),
) -> usize {
    let op = |w: f64, t: f64, alpha: f64| {
        move |g: usize| -> GearOp {
            let e = dl.point_accel(g, w, t, alpha);
            let fl = dl.engine.full_load_nm(e.n_rpm);
            let w_e = crate::units::rpm_to_radps(e.n_rpm);
            let tq = e.torque_nm.min(fl);
            let f_full = (fl - dl.aux_w / w_e) * dl.total_ratio[g] * dl.efficiency[g] / r;
            GearOp {
                n_rpm: radps_to_rpm(w * dl.total_ratio[g]),
                t_in_nm: tq,
                p_eng_w: tq * w_e,
                p_full_load_w: fl * w_e,
                accel_possible_mps2: (f_full - f_res) / m_eff,
            }
        }
    };
    if from_stop {
        let st = *s.settings();
        let (v0, a0) = (st.start_speed_mps, st.start_acceleration_mps2);
        let t0 = (f_res + m_eff * a0) * r;
        s.start_gear(t_s, op(v0 / r, t0, a0 / r))
    } else {
        let driving = t_wheel > 0.0;
        s.next_gear(t_s, driving, op(w_wheel, t_wheel, alpha_wheel))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Scenario, default_missions, default_tyres};

    /// Every number of two runs equal to 1e-12 relative, counters exactly. Near zero the energies
    /// (the first 14 numbers; the inertia work of a closed cycle is a sum of ±1e8 J cancelling
    /// to ~1e-8 J) may differ by 1e-6 J, the rest by 1e-15.
    fn assert_close(a: &DriveResult, b: &DriveResult, what: &str) {
        let close = |k: usize, x: f64, y: f64| {
            let floor = if k < 14 { 1e-6 } else { 1e-15 };
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs()) + floor
        };
        let src = |s: &WearSources| [s.traction_mm, s.braking_mm, s.toe_mm, s.lateral_mm];
        let nums = |d: &DriveResult| {
            let mut v = vec![
                d.roll_front_j,
                d.roll_rear_j,
                d.roll_trailer_j,
                d.air_j,
                d.grade_j,
                d.inertia_j,
                d.brake_j,
                d.engine_drag_j,
                d.aux_motored_j,
                d.retarder_j,
                d.driveline_loss_j,
                d.tyre_slip_j,
                d.aux_j,
                d.engine_positive_j,
                d.fuel_g,
                d.drive_time_s,
                d.standstill_s,
                d.distance_m,
                d.rrc_front_x_m,
                d.rrc_rear_x_m,
                d.rrc_trailer_x_m,
                d.max_torque_fraction,
                d.clutch_open_s,
                d.interruption_delay_s,
                d.wear_front_mm,
                d.wear_rear_mm,
                d.wear_trailer_mm,
                d.temp_front_x_m,
                d.temp_rear_x_m,
                d.temp_trailer_x_m,
            ];
            for s in [
                &d.wear_front_sources,
                &d.wear_rear_sources,
                &d.wear_trailer_sources,
            ] {
                v.extend(src(s));
            }
            v
        };
        for (k, (x, y)) in nums(a).into_iter().zip(nums(b)).enumerate() {
            assert!(close(k, x, y), "{what}: number {k}: {x} vs {y}");
        }
        let counts = |d: &DriveResult| {
            (
                d.full_load_exceeded_steps,
                d.gear_shifts,
                d.interrupts_traction,
                d.clutch_openings,
            )
        };
        assert_eq!(counts(a), counts(b), "{what}");
    }

    /// The fast path must reproduce the general loop (to rounding: it sums in another order),
    /// on every default mission, for each default tyre, a mixed fitment, a constant speed, a
    /// doubled road height and two tractor-semitrailers.
    #[test]
    fn quiet_fast_path_equals_the_general_loop() {
        let base = Scenario::default_scenario().unwrap();
        let tyres = default_tyres().unwrap();
        let mut cases = Vec::new();
        for m in default_missions().unwrap() {
            for t in &tyres {
                let mut s = base.clone();
                s.mission = m.clone();
                s.fitment = crate::FitmentSpec::same(t.clone());
                cases.push(s);
            }
        }
        let mut mixed = base.clone();
        mixed.fitment.rear = tyres[tyres.len() - 1].clone();
        cases.push(mixed);
        let mut constant = base.clone();
        constant.mission.constant_speed_kmh = Some(70.0);
        cases.push(constant);
        let mut hilly = base.clone();
        hilly.mission.road_height_scale = 2.0;
        cases.push(hilly);
        // a semitrailer's axle group in the loop's third slot, and a tag axle sharing it
        for v in ["tractor-semitrailer-40t", "tractor-6x2-tag-semitrailer"] {
            let mut t = base.clone();
            t.truck = crate::scenario::embedded_vehicle(v).unwrap();
            t.mission.payload_kg = 19_300.0;
            cases.push(t);
        }
        for s in &cases {
            let i = s.load().unwrap();
            let c = i.compile().unwrap();
            let p = c.prepare(&i.fitment).unwrap();
            let prep = p.drive();
            let dl = &c.tables().driveline;
            let table = c.tables().optimal.as_ref();
            assert!(table.is_some());
            let grid = c.cycle().speed_grid;
            assert!(prep.front.speed_terms.on_grid(grid));
            assert!(prep.rear.speed_terms.on_grid(grid));
            assert!(
                prep.trailer
                    .as_ref()
                    .is_none_or(|t| t.speed_terms.on_grid(grid))
            );
            let fast = simulate(c.cycle(), c.vehicle(), dl, table, None, prep, &mut ());
            let general = simulate_general(c.cycle(), c.vehicle(), dl, table, None, prep, &mut ());
            assert_close(&fast, &general, &s.mission.name);
        }
    }
}

#[cfg(test)]
mod interruption_tests {
    use super::*;

    /// A cell wholly inside an interruption, then catching up, by hand: 10 kN over 10 m at
    /// 10 m/s (1 s) with 20 t effective mass.
    #[test]
    fn fall_behind_then_catch_up_by_hand() {
        let mut g = Interruption {
            open_left_s: 1.5,
            deficit_j: 0.0,
        };
        let c = g.cell((1.0, 10.0, 10.0, 20_000.0), 10_000.0, 5_000.0);
        assert_eq!(c.open, 1.0);
        assert_eq!(g.deficit_j, 100_000.0); // F·ds not delivered
        assert_eq!(c.inertia_j, -100_000.0);
        assert_eq!((c.caught_up_j, c.brake_j), (0.0, 0.0));
        // mean deficit 50 kJ → Δv = 50e3 / (20e3 · 10) = 0.25 m/s; ds·Δv / (v·(v − Δv))
        assert!((c.delay_s - 10.0 * 0.25 / (10.0 * 9.75)).abs() < 1e-15);
        assert!((g.open_left_s - 0.5).abs() < 1e-15);
        // half open, then 5 kN of room over the closed 5 m: 25 kJ made up
        let c = g.cell((1.0, 10.0, 10.0, 20_000.0), 10_000.0, 5_000.0);
        assert_eq!(c.open, 0.5);
        assert_eq!(g.deficit_j, 100_000.0 + 50_000.0 - 25_000.0);
        assert_eq!(c.caught_up_j, 25_000.0);
        assert_eq!(c.inertia_j, -50_000.0 + 25_000.0);
        assert_eq!(c.f_closed_n, 10_000.0 + 25_000.0 / 5.0);
        assert_eq!(g.open_left_s, 0.0);
        // closed and braking 20 kN with 50 kN of room: the rest of the deficit is made up by
        // braking less (the driveline's force rises from −20 to −7.5 kN)
        let c = g.cell((1.0, 10.0, 10.0, 20_000.0), -20_000.0, 50_000.0);
        assert_eq!(c.open, 0.0);
        assert_eq!(g.deficit_j, 0.0);
        assert_eq!(c.caught_up_j, 125_000.0);
        assert_eq!(c.f_closed_n, -20_000.0 + 12_500.0);
    }

    /// Braking while the clutch is open: the deficit is taken first, the service brake the
    /// rest; the vehicle's extra kinetic-energy change is what the deficit spared.
    #[test]
    fn braking_with_the_clutch_open_spares_the_deficit_first() {
        let mut g = Interruption {
            open_left_s: 2.0,
            deficit_j: 30_000.0,
        };
        let c = g.cell((1.0, 10.0, 10.0, 20_000.0), -5_000.0, 1e9);
        assert_eq!(g.deficit_j, 0.0);
        assert_eq!(c.inertia_j, 30_000.0);
        assert_eq!(c.brake_j, 50_000.0 - 30_000.0);
        // wheel work as the trace records it: driveline 0, less the service brake
        assert_eq!(c.caught_up_j, 0.0);
    }
}
