//! The driver model: from a road profile to a feasible speed trace on a uniform distance grid.
//!
//! The thesis differentiated the raw speed-limit profile, so its accelerations had "very high
//! values" (3.1.2). We build the trace a driver could actually drive (docs/MODEL.md §4):
//! 1. resample the road on a uniform grid of `step_m` (the altitude profile h(s) is built from
//!    the rows' grades, h += grade/100 · Δs, so total climb is Σ Δs·grade/100 exactly; a
//!    cell's grade is its rise over run g = Δh/ds, a tangent, and the forces use
//!    sin α = sin(atan g) and cos α = cos(atan g); the lowest target speed within a cell);
//! 2. stops (VECTO `<stop>`) pin the speed to 0 at their grid node, with idling for their time;
//! 3. a backward pass brakes early for every lower limit ahead at the deceleration limit of the
//!    `.vacc` table (VECTO `Truck.vacc`: −1 m/s² at low speed, −0.5 m/s² above 60 km/h);
//! 4. a forward pass accelerates at the `.vacc` limit but never beyond what the engine can do:
//!    the full-load traction of the best gear, less a safety margin, minus the resistances at a
//!    reference RRC — so on a climb the truck slows down instead of demanding torque it lacks.
//!
//! That is the `simple` driver ([`DriverModel::Simple`], the default). The `vecto` driver
//! ([`DriverModel::Vecto`], [`super::lookahead`]) replaces steps 3–4 by VECTO's: look-ahead
//! coasting before each lower target (its deceleration decision factor), braking at the
//! `.vacc` limit only from where the braking curve is reached, and overspeed on descents.
//!
//! **Grade convention.** VECTO's `<grad>` [%] is a tangent, 100·Δh/Δx: its cycle reader builds
//! the altitude as h += Δs·grad/100 and its vehicle model takes α = atan(grad/100),
//! F_grade = m·g·sin α, F_roll = m·g·RRC·cos α (`VectoMath.InclinationToAngle`,
//! `DrivingCycleDataReader`, `Vehicle.cs`), with s the distance travelled; the grade work in
//! its `.vsum` is m·g·Σ sin α·Δs. FASTSim does the same: grade is rise over run, the ascent and
//! rolling powers use `grade.atan().sin()` and `grade.atan().cos()` (NREL/fastsim,
//! `rust/fastsim-core/src/simdrive/simdrive_impl.rs`, `set_power_calcs`) and the elevation is
//! Σ dist·grade (`rust/fastsim-core/src/cycle.rs`, `delta_elev_m`). tyreopt follows both: the
//! altitude from the tangent, the forces from sin(atan g) and cos(atan g) per cell. (Before, a
//! cell's Δh/ds was read as a sine, which overstated the grade force by 1/cos α: +0.18 % at
//! 6 %.)
//!
//! The trace depends on the truck and mission only (a reference tyre sets the wheel radius and
//! RRC for step 4), so every tyre is evaluated on exactly the same drive — fair comparisons,
//! and compile-once-evaluate-many. Steps 1–2 depend on the road, the step and the height scale
//! alone ([`resample`] → [`RoadGrid`], computed once per loaded road and shared by its
//! missions); steps 3–4 on the truck ([`compile_on`]).
//!
//! Finally runs of constant-speed cruise cells are merged, up to
//! `DriverSettings::max_merged_step_m` (500 m) and while the grade stays within
//! `DriverSettings::merge_grade_band_pct` (±0.3 %) of the run's first cell, keeping its
//! altitude change (Σ sin α·ds), Σ cos α·ds and mean square curvature exactly; cells where the
//! speed changes stay fine. On the default roads that takes LongHaul from 10 019 fine cells to
//! 1 075 and moves fuel by −0.03 % against 1 m cells without merging (RegionalDelivery: 2 040
//! cells, −0.12 %; tested < 0.3 %).
//!
//! Kinematics are exact for uniform acceleration within a cell: `v1² = v0² + 2·a·ds`,
//! `dt = 2·ds/(v0 + v1)`, and the mean of v² over distance is `(v0² + v1²)/2` (v² is linear in
//! distance), which makes the aerodynamic work per cell exact.

use crate::error::{Error, Result, check_range};
use crate::truck::Curve;
use crate::units::{G, kmh_to_mps};
use serde::{Deserialize, Serialize};

/// Which driver turns the road into a speed trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DriverModel {
    /// Brake early at the `.vacc` limit before every lower limit, accelerate at the `.vacc`
    /// limit within the traction (module docs, steps 3–4).
    #[default]
    Simple,
    /// VECTO's driver: look-ahead coasting with its decision factor, then braking at the
    /// `.vacc` limit; overspeed on descents ([`super::lookahead`]).
    Vecto,
}

/// Driver-model settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriverSettings {
    /// Distance step of the simulation grid \[m\].
    pub step_m: f64,
    /// Acceleration limits: `embedded:vecto-truck` or a `.vacc` path.
    pub acceleration_limits: String,
    /// Share of the full-load traction the driver leaves unused [%] (covers tyre-to-tyre
    /// differences in RRC and radius from the reference, and the gearbox's torque reserve).
    pub traction_margin_pct: f64,
    /// Reference RRC [-] used to plan accelerations on climbs.
    pub reference_rrc: f64,
    /// Longest cell \[m\] a run of constant-speed cruise cells is merged into (altitude change and
    /// mean square curvature kept exactly); `step_m` or less disables merging.
    pub max_merged_step_m: f64,
    /// Grade band [%] a merged cruise run stays within: a run ends where the grade differs
    /// from its first cell's by more (so a merged cell never averages a climb with a descent,
    /// where fuel is far from linear in the force).
    pub merge_grade_band_pct: f64,
    /// The driver: `simple` (default) or `vecto`.
    pub model: DriverModel,
    /// Overspeed on descents \[km/h\] the `vecto` driver allows above targets over 50 km/h
    /// (VECTO's declaration value: 5 in early 3.x builds, 2.5 from about 3.2 on); must be 0
    /// for the `simple` driver.
    pub overspeed_kmh: f64,
}

impl Default for DriverSettings {
    fn default() -> Self {
        DriverSettings {
            step_m: 10.0,
            acceleration_limits: "embedded:vecto-truck".into(),
            traction_margin_pct: 10.0,
            reference_rrc: 0.0065,
            max_merged_step_m: 500.0,
            merge_grade_band_pct: 0.3,
            model: DriverModel::Simple,
            overspeed_kmh: 0.0,
        }
    }
}

impl DriverSettings {
    /// Validate the settings.
    pub fn validate(&self) -> Result<()> {
        check_range("mission.driver.step_m", self.step_m, 0.5, 200.0)?;
        check_range(
            "mission.driver.max_merged_step_m",
            self.max_merged_step_m,
            0.0,
            5000.0,
        )?;
        check_range(
            "mission.driver.merge_grade_band_pct",
            self.merge_grade_band_pct,
            0.0,
            100.0,
        )?;
        check_range(
            "mission.driver.traction_margin_pct",
            self.traction_margin_pct,
            0.0,
            80.0,
        )?;
        check_range(
            "mission.driver.reference_rrc",
            self.reference_rrc,
            0.0,
            0.05,
        )?;
        check_range(
            "mission.driver.overspeed_kmh",
            self.overspeed_kmh,
            0.0,
            20.0,
        )?;
        if self.model == DriverModel::Simple && self.overspeed_kmh != 0.0 {
            return Err(Error::invalid(
                "mission.driver.overspeed_kmh",
                "only the vecto driver (model = \"vecto\") allows overspeed; set it to 0",
            ));
        }
        Ok(())
    }
}

/// Speed-dependent acceleration and deceleration limits (VECTO `.vacc`), speeds in m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelLimits {
    /// Maximum acceleration [m/s², > 0] vs speed [m/s].
    pub acc: Curve,
    /// Maximum deceleration [m/s², < 0] vs speed [m/s].
    pub dec: Curve,
}

/// What the driver needs to know about the vehicle (from the truck and a reference tyre).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleForDriver {
    /// Total mass \[kg\].
    pub mass_kg: f64,
    /// Mass plus rotating inertia reflected to the wheels \[kg\].
    pub effective_mass_kg: f64,
    /// Drag coefficient × frontal area \[m²\].
    pub cd_a_m2: f64,
    /// Air density [kg/m³].
    pub air_density_kg_m3: f64,
    /// Maximum tractive force at the wheels \[N\] vs speed [m/s] (best gear at full load).
    pub max_traction_n: Curve,
    /// Resisting force at the wheels \[N\] (≥ 0) vs speed [m/s] when coasting in gear with the
    /// engine motored: engine drag, auxiliaries and driveline losses
    /// ([`super::lookahead::coast_drag_curve`]; an approximation of what the drive loop will
    /// compute). Used by the `vecto` driver only.
    pub coast_drag_n: Curve,
}

/// A compiled drive: the feasible speed trace on a uniform distance grid.
///
/// Cell `i` runs from node `i` to node `i+1` and is `ds_m[i]` long.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// Road name.
    pub name: String,
    /// The fine grid's step \[m\] (`DriverSettings::step_m`, adjusted to span the road exactly).
    pub base_step_m: f64,
    /// Per cell: length \[m\] — the fine step where the speed changes, cruise runs merged up to
    /// `DriverSettings::max_merged_step_m`.
    pub ds_m: Vec<f64>,
    /// Speed at each node [m/s] (n_cells + 1 values).
    pub v_node_mps: Vec<f64>,
    /// Per cell: mean speed (v0 + v1)/2 [m/s].
    pub v_mean_mps: Vec<f64>,
    /// Per cell: mean of v² over distance, (v0² + v1²)/2 [m²/s²].
    pub v2_mean: Vec<f64>,
    /// Per cell: acceleration [m/s²].
    pub accel_mps2: Vec<f64>,
    /// Per cell: duration \[s\].
    pub dt_s: Vec<f64>,
    /// Per cell: sin of the road angle [-], sin(atan g) with g the rise over run (merged
    /// cells: the mean over their fine cells, so Σ sin α·ds is kept).
    pub sin_a: Vec<f64>,
    /// Per cell: cos of the road angle [-], cos(atan g) (merged cells: the mean, so
    /// Σ cos α·ds is kept).
    pub cos_a: Vec<f64>,
    /// Per cell: the `vecto` driver coasts here — the speed follows the coasting dynamics
    /// exactly (engine at drag, see [`super::lookahead`]); always false for `simple`.
    pub coast: Vec<bool>,
    /// Per cell: road curvature [1/m] as the tyres see it: the road's own where it has one,
    /// otherwise the curvature that gives the mission's r.m.s. lateral acceleration at the
    /// cell's speed, a_y/v² (bounded by a 15 m turning radius at low speed).
    pub curvature_per_m: Vec<f64>,
    /// Per cell: target speed [m/s] (after stops and limits, before the driver).
    pub v_target_mps: Vec<f64>,
    /// Per cell: the driver's acceleration limit at the cell's mean speed [m/s²] (the `.vacc`
    /// maximum): how hard the driver may accelerate to catch up with the trace after a
    /// traction interruption (see [`crate::drive`]).
    pub accel_limit_mps2: Vec<f64>,
    /// Per node: standstill time \[s\] (stops).
    pub stop_s: Vec<f64>,
    /// Total altitude change \[m\] (end − start), from the resampled grades: Σ Δs·grade/100.
    /// (The grade work is m·g·Σ sin α·ds, slightly less in magnitude, as in VECTO.)
    pub altitude_change_m: f64,
    /// Total distance \[m\].
    pub distance_m: f64,
    /// Total time including stops \[s\].
    pub duration_s: f64,
    /// Time at standstill \[s\].
    pub standstill_s: f64,
    /// The per-fitment speed tables' grid over this drive's speeds
    /// ([`crate::tyre::SpeedTable::grid`] of the highest node speed, the range the evaluation
    /// tabulates): (number of nodes, 1 / spacing [s/m]).
    pub speed_grid: (usize, f64),
    /// Per cell: the speed-table interval of the mean speed on [`Cycle::speed_grid`]
    /// (left node index), computed once so the drive loop's table lookups need no arithmetic.
    pub speed_node: Vec<u32>,
    /// Per cell: the position of the mean speed within its speed-table interval [0, 1].
    pub speed_frac: Vec<f64>,
    /// Sums over the cells that do not depend on the tyres (see [`CycleSums`]).
    pub sums: CycleSums,
}

/// Sums over a drive's cells that do not depend on the tyres, taken once per compiled drive.
/// The drive loop's fast path takes the work terms that are linear in them from these sums, and
/// the tyres' speed-dependent terms (RRC, wear factor, temperature rise: linear interpolation
/// on [`Cycle::speed_grid`]) as dot products of their node tables with the per-node weights:
/// a cell at interval `k` and fraction `t` puts weight `1 − t` on node `k` and `t` on `k + 1`,
/// so Σᵢ q(vᵢ)·wᵢ = Σₖ qₖ·Wₖ exactly.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleSums {
    /// Σ ds \[m\]: the cells' length.
    pub ds_m: f64,
    /// Σ v̄²·ds [m³/s²] (air work = k_air · this).
    pub v2_ds: f64,
    /// Σ sin α·ds \[m\] (grade work = m·g · this).
    pub sin_ds: f64,
    /// Σ a·ds [m²/s²] (inertia work = m_eff · this).
    pub acc_ds: f64,
    /// Σ dt \[s\]: the moving time.
    pub dt_s: f64,
    /// Per speed node: Σ φ·ds \[m\] (φ the cell's interpolation weight on the node).
    pub node_ds_m: Vec<f64>,
    /// Per speed node: Σ φ·cos α·ds \[m\] (rolling work = F_z · Σₖ RRCₖ · this).
    pub node_ds_cos_m: Vec<f64>,
    /// Per speed node: Σ φ·v̄⁴·κ²·ds [m³/s⁴] (the curve-slip energy's sum).
    pub node_v4k2_ds: Vec<f64>,
    /// Per speed node: Σ φ·κ²·ds [1/m] (the scrub energy's sum).
    pub node_k2_ds: Vec<f64>,
}

/// Interval index and fraction of `v_mps` on a uniform grid from 0 with `n` >= 2 nodes and
/// inverse spacing `dv_inv`, clamped to the grid (the lookup of
/// [`crate::drive::AxleSpeedTable::at`] and [`crate::tyre::SpeedTable::at`]).
#[inline]
pub fn speed_grid_position(v_mps: f64, n: usize, dv_inv: f64) -> (usize, f64) {
    let f = (v_mps * dv_inv).max(0.0).min((n - 1) as f64);
    let i = (f as usize).min(n - 2);
    (i, f - i as f64)
}

impl Cycle {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dt_s.len()
    }
    /// Whether the cycle has no cells.
    pub fn is_empty(&self) -> bool {
        self.dt_s.is_empty()
    }
}

/// Compile a road into a feasible speed trace (see the module docs): [`resample`] then
/// [`compile_on`].
///
/// `constant_speed_kmh` replaces the whole profile (stops and start included) by that speed, as in
/// thesis Figure 17; `height_scale` multiplies every grade (thesis Table 6).
pub fn compile(
    road: &super::RoadProfile,
    settings: &DriverSettings,
    limits: &AccelLimits,
    veh: &VehicleForDriver,
    constant_speed_kmh: Option<f64>,
    height_scale: f64,
    lateral_accel_rms_m_s2: f64,
) -> Result<Cycle> {
    let grid = resample(road, settings.step_m, height_scale)?;
    compile_on(
        &grid,
        settings,
        limits,
        veh,
        constant_speed_kmh,
        lateral_accel_rms_m_s2,
    )
}

/// Roads resampled so far in this process ([`resample`] calls), a diagnostic: the missions on
/// one loaded road share its fine grid (tested).
pub fn resamples_performed() -> usize {
    RESAMPLES.load(std::sync::atomic::Ordering::Relaxed)
}

static RESAMPLES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A road resampled on the drive's fine grid: what depends on the road, the step and the
/// height scale only (not on the truck or its load), so it is computed once per loaded road
/// and shared by every compile on it ([`crate::mission::Mission::road_grid`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RoadGrid {
    /// Road name.
    pub name: String,
    /// Distance of the first node \[m\].
    pub s0_m: f64,
    /// Cell length \[m\] (the step, adjusted to span the road exactly).
    pub ds_m: f64,
    /// Per cell: sin of the road angle [-].
    pub sin_a: Vec<f64>,
    /// Per cell: cos of the road angle [-].
    pub cos_a: Vec<f64>,
    /// Per cell: the lowest target speed of the rows it overlaps \[m/s\].
    pub v_target_mps: Vec<f64>,
    /// Per cell: the largest road curvature of the rows it overlaps \[1/m\].
    pub curvature_per_m: Vec<f64>,
    /// Per node: altitude \[m\].
    pub h_node_m: Vec<f64>,
    /// Per node: standstill time \[s\].
    pub stop_s: Vec<f64>,
    /// Per node: speed limit \[m/s\]: 0 at stops, else the neighbouring cells' lower target.
    pub vlim_node_mps: Vec<f64>,
}

impl RoadGrid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.sin_a.len()
    }
    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.sin_a.is_empty()
    }
}

/// Resample `road` on cells of about `step_m` \[m\] with every grade times `height_scale`
/// (see the module docs: altitudes, stops, targets, curvature).
pub fn resample(road: &super::RoadProfile, step_m: f64, height_scale: f64) -> Result<RoadGrid> {
    RESAMPLES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let nrow = road.distance_m.len();
    if nrow < 2 {
        return Err(Error::invalid(
            format!("road {}", road.name),
            "needs at least two rows",
        ));
    }
    let ds = step_m;
    let s0 = road.distance_m[0];
    let s_end = road.distance_m[nrow - 1];
    let length = s_end - s0;
    if length < 2.0 * ds {
        return Err(Error::invalid(
            format!("road {}", road.name),
            format!("is {length} m long; needs at least two steps of {ds} m"),
        ));
    }
    let n = (length / ds).round() as usize;
    let ds = length / n as f64; // uniform cells spanning the road exactly

    // A row with target 0 is a point stop (VECTO semantics): the stretch after it is driven at
    // the next positive target (or the last one before it, at the end of the road).
    let mut v_eff = road.target_speed_kmh.clone();
    let mut next_pos = f64::NAN;
    for r in (0..nrow).rev() {
        if road.target_speed_kmh[r] > 0.0 {
            next_pos = road.target_speed_kmh[r];
        } else {
            v_eff[r] = next_pos;
        }
    }
    if next_pos.is_nan() {
        // no row has a positive target, so every effective target would be undefined
        return Err(Error::invalid(
            format!("road {}", road.name),
            "every row has target speed 0; at least one must be > 0 km/h",
        ));
    }
    // One forward pass over the rows for three things (each row is read once):
    // - the altitude at each road row (piecewise-linear, grade of row i holds until row i+1);
    // - the targets of rows after the last positive one;
    // - stops: rows with a stop time, or a zero target speed, pin their nearest node to 0. Two
    //   stops on neighbouring nodes (closer than a step) become one stop at the first, with
    //   both idle times, so the truck never has to cover a cell at zero speed.
    let mut h = vec![0.0; nrow];
    let mut stop_s = vec![0.0; n + 1];
    let mut vlim_node = vec![f64::INFINITY; n + 1];
    let mut prev_pos = f64::NAN;
    for r in 0..nrow {
        if r > 0 {
            h[r] = h[r - 1]
                + road.grade_pct[r - 1] / 100.0
                    * (road.distance_m[r] - road.distance_m[r - 1])
                    * height_scale;
        }
        let x = &mut v_eff[r];
        if x.is_nan() {
            *x = prev_pos;
        } else {
            prev_pos = *x;
        }
        if road.stop_s[r] > 0.0 || road.target_speed_kmh[r] <= 0.0 {
            let mut node = (((road.distance_m[r] - s0) / ds).round() as usize).min(n);
            if node > 0 && vlim_node[node - 1] == 0.0 {
                node -= 1;
            }
            vlim_node[node] = 0.0;
            stop_s[node] += road.stop_s[r];
        }
    }
    let alt_at = |s: f64, hint: &mut usize| -> f64 {
        while *hint + 1 < nrow && road.distance_m[*hint + 1] <= s {
            *hint += 1;
        }
        let i = *hint;
        let g = road.grade_pct[i] / 100.0 * height_scale;
        h[i] + g * (s - road.distance_m[i])
    };
    let mut sin_a = Vec::with_capacity(n);
    let mut cos_a = Vec::with_capacity(n);
    let mut vt = Vec::with_capacity(n);
    let mut curv = Vec::with_capacity(n);
    let mut h_node = Vec::with_capacity(n + 1);
    let mut hint = 0usize;
    let mut row = 0usize;
    let mut h_prev = alt_at(s0, &mut hint);
    h_node.push(h_prev);
    for c in 0..n {
        let a = s0 + c as f64 * ds;
        let b = a + ds;
        let h_b = alt_at(b.min(s_end), &mut hint);
        let (sa, ca) = grade_sin_cos((h_b - h_prev) / ds);
        h_prev = h_b;
        h_node.push(h_b);
        sin_a.push(sa);
        cos_a.push(ca);
        // rows overlapping [a, b): lowest target speed and largest curvature
        while row + 1 < nrow && road.distance_m[row + 1] <= a {
            row += 1;
        }
        let mut v = f64::INFINITY;
        let mut k = 0.0f64;
        let mut r = row;
        while r < nrow && road.distance_m[r] < b {
            v = v.min(v_eff[r]);
            k = k.max(road.curvature_per_m[r].abs());
            r += 1;
        }
        if !v.is_finite() {
            v = v_eff[row];
        }
        vt.push(kmh_to_mps(v));
        curv.push(k);
    }
    // Node limits from cell targets: a node may not exceed either neighbouring cell's target.
    for i in 0..=n {
        let left = if i > 0 { vt[i - 1] } else { f64::INFINITY };
        let right = if i < n { vt[i] } else { f64::INFINITY };
        vlim_node[i] = vlim_node[i].min(left).min(right);
    }
    Ok(RoadGrid {
        name: road.name.clone(),
        s0_m: s0,
        ds_m: ds,
        sin_a,
        cos_a,
        v_target_mps: vt,
        curvature_per_m: curv,
        h_node_m: h_node,
        stop_s,
        vlim_node_mps: vlim_node,
    })
}

/// Plan the speed trace on a resampled road for one truck and driver (see the module docs).
pub fn compile_on(
    grid: &RoadGrid,
    settings: &DriverSettings,
    limits: &AccelLimits,
    veh: &VehicleForDriver,
    constant_speed_kmh: Option<f64>,
    lateral_accel_rms_m_s2: f64,
) -> Result<Cycle> {
    let (n, ds, s0) = (grid.len(), grid.ds_m, grid.s0_m);
    let (sin_a, cos_a, vt) = (&grid.sin_a, &grid.cos_a, &grid.v_target_mps);
    let altitude_change_m = grid.h_node_m[n] - grid.h_node_m[0];
    if let Some(vc) = constant_speed_kmh {
        let v = kmh_to_mps(vc);
        let cells = n;
        let v_node = vec![v; cells + 1];
        return Ok(assemble(
            FineGrid {
                name: grid.name.clone(),
                ds,
                v_node,
                v_target: vec![v; cells],
                sin_a: sin_a.clone(),
                cos_a: cos_a.clone(),
                coast: vec![false; cells],
                curv: grid.curvature_per_m.clone(),
                stop_s: vec![0.0; cells + 1],
                altitude_change_m,
            },
            limits,
            lateral_accel_rms_m_s2,
            settings.max_merged_step_m,
            settings.merge_grade_band_pct,
        ));
    }
    let mut accel = AccelLimit {
        margin: 1.0 - settings.traction_margin_pct / 100.0,
        k_air: 0.5 * veh.air_density_kg_m3 * veh.cd_a_m2,
        ds,
        rrc: settings.reference_rrc,
        veh,
        traction_at: CurveCursor::new(&veh.max_traction_n),
        acc_at: CurveCursor::new(&limits.acc),
    };
    let at = |i: usize| (grid.name.as_str(), s0 + i as f64 * ds);
    let (v, coast) = match settings.model {
        DriverModel::Simple => {
            // Backward pass: brake early at the deceleration limit.
            let mut v = grid.vlim_node_mps.clone();
            let mut dec_at = CurveCursor::new(&limits.dec);
            for i in (0..n).rev() {
                let vn = v[i + 1];
                let dec = -dec_at.at(vn).min(-1e-3); // > 0
                let reach = (vn * vn + 2.0 * dec * ds).sqrt();
                if v[i] > reach {
                    v[i] = reach;
                }
            }
            // Forward pass: accelerate within the .vacc limit and the engine's traction.
            for i in 0..n {
                let v1 = accel.v1(v[i], sin_a[i], cos_a[i], || at(i))?;
                if v[i + 1] > v1 {
                    v[i + 1] = v1;
                }
                if v[i] == 0.0 && v[i + 1] == 0.0 {
                    // two consecutive stop nodes: let the truck creep through the cell
                    v[i + 1] = (2.0 * limits.acc.at(0.0) * ds)
                        .sqrt()
                        .min(grid.vlim_node_mps[i + 1].max(CRAWL_MPS));
                }
            }
            (v, vec![false; n])
        }
        DriverModel::Vecto => super::lookahead::vecto_trace(
            &super::lookahead::Grid {
                ds,
                sin_a,
                cos_a,
                h: &grid.h_node_m,
                vt,
                vlim: &grid.vlim_node_mps,
            },
            limits,
            veh,
            settings.reference_rrc,
            settings.overspeed_kmh,
            |i, v0| accel.v1(v0, sin_a[i], cos_a[i], || at(i)),
        )?,
    };
    Ok(assemble(
        FineGrid {
            name: grid.name.clone(),
            ds,
            v_node: v,
            v_target: vt.clone(),
            sin_a: sin_a.clone(),
            cos_a: cos_a.clone(),
            coast,
            curv: grid.curvature_per_m.clone(),
            stop_s: grid.stop_s.clone(),
            altitude_change_m,
        },
        limits,
        lateral_accel_rms_m_s2,
        settings.max_merged_step_m,
        settings.merge_grade_band_pct,
    ))
}

/// sin α and cos α [-] of a road whose grade is `g` = rise over run [-] (a tangent, as VECTO's
/// and FASTSim's grades are): sin(atan g) = g/√(1 + g²), cos(atan g) = 1/√(1 + g²) — the
/// same values (to rounding) without the three transcendental calls per fine cell.
#[inline]
pub fn grade_sin_cos(g: f64) -> (f64, f64) {
    let c = 1.0 / (1.0 + g * g).sqrt();
    (g * c, c)
}

/// Below this speed \[m/s\] starting traction (first gear, clutch slip) applies.
const CRAWL_MPS: f64 = 1.0;

/// The forward pass's acceleration limit: the `.vacc` acceleration, and the full-load traction
/// less the margin minus the resistances at the reference RRC.
struct AccelLimit<'a> {
    /// 1 − traction margin [-].
    margin: f64,
    /// ½·ρ·CdA [kg/m].
    k_air: f64,
    /// Cell length \[m\].
    ds: f64,
    /// Reference RRC [-].
    rrc: f64,
    veh: &'a VehicleForDriver,
    traction_at: CurveCursor<'a>,
    acc_at: CurveCursor<'a>,
}

impl AccelLimit<'_> {
    /// The highest speed [m/s] at the end of a cell of sin α `sa`, cos α `ca` [-] entered at
    /// `v0` [m/s]; an error naming the road and the position \[m\] `at()` gives if the truck
    /// cannot climb it even at crawl speed in the lowest gear.
    fn v1<'r>(
        &mut self,
        v0: f64,
        sa: f64,
        ca: f64,
        at: impl FnOnce() -> (&'r str, f64),
    ) -> Result<f64> {
        let veh = self.veh;
        let crawl = CRAWL_MPS;
        let vq = v0.max(crawl);
        let f_res = veh.mass_kg * G * (self.rrc * ca + sa) + self.k_air * vq * vq;
        let a_trac = (self.margin * self.traction_at.at(vq) - f_res) / veh.effective_mass_kg;
        let a_lim = self.acc_at.at(v0).min(a_trac);
        let mut v1sq = v0 * v0 + 2.0 * a_lim * self.ds;
        if v1sq < crawl * crawl && a_lim < 0.0 {
            // Too steep even at crawl speed in the lowest gear.
            let f0 = self.margin * veh.max_traction_n.at(crawl);
            let need = veh.mass_kg * G * (self.rrc * ca + sa);
            if f0 < need {
                let (road, s) = at();
                return Err(Error::invalid(
                    format!("road {road}"),
                    format!(
                        "the truck cannot climb the grade at {:.0} m ({:.1} %): needs {:.0} N, the engine gives {:.0} N in first gear",
                        s,
                        sa / ca * 100.0,
                        need,
                        f0
                    ),
                ));
            }
            v1sq = crawl * crawl;
        }
        Ok(v1sq.max(0.0).sqrt())
    }
}

/// [`Curve::at`] for a run of nearby queries: the segment search starts from the previous
/// query's segment (speeds change little from cell to cell), so a lookup is a step or two
/// instead of a binary search. The same segment and arithmetic as `Curve::at`, so the same
/// values.
struct CurveCursor<'a> {
    c: &'a Curve,
    /// Index of the last segment's right end (1 ..= n − 1).
    j: usize,
}

impl<'a> CurveCursor<'a> {
    fn new(c: &'a Curve) -> Self {
        CurveCursor { c, j: 1 }
    }

    #[inline]
    fn at(&mut self, x: f64) -> f64 {
        let (xs, ys) = (&self.c.x, &self.c.y);
        let n = xs.len();
        if x <= xs[0] {
            return ys[0];
        }
        if x >= xs[n - 1] {
            return ys[n - 1];
        }
        // Now n >= 2 and xs[0] < x < xs[n-1]: find j with xs[j-1] <= x < xs[j] (the first index
        // with xs[j] > x, as `partition_point` in `Curve::at`).
        let mut j = self.j.clamp(1, n - 1);
        while xs[j] <= x {
            j += 1;
        }
        while xs[j - 1] > x {
            j -= 1;
        }
        self.j = j;
        let (x0, x1) = (xs[j - 1], xs[j]);
        let t = (x - x0) / (x1 - x0);
        ys[j - 1] + t * (ys[j] - ys[j - 1])
    }
}

/// The fine (uniform-step) grid the driver passes produced, before cruise cells are merged.
struct FineGrid {
    name: String,
    /// Step [m].
    ds: f64,
    /// Node speeds [m/s].
    v_node: Vec<f64>,
    /// Cell target speeds [m/s].
    v_target: Vec<f64>,
    /// Cell sin(grade angle) [-].
    sin_a: Vec<f64>,
    /// Cell cos(grade angle) [-].
    cos_a: Vec<f64>,
    /// Cell driven by the coasting dynamics.
    coast: Vec<bool>,
    /// Cell curvature [1/m].
    curv: Vec<f64>,
    /// Stop duration at each node [s].
    stop_s: Vec<f64>,
    /// Altitude change over the road [m].
    altitude_change_m: f64,
}

fn assemble(
    fine: FineGrid,
    limits: &AccelLimits,
    lateral_accel_rms_m_s2: f64,
    max_merged_step_m: f64,
    merge_grade_band_pct: f64,
) -> Cycle {
    let FineGrid {
        name,
        ds,
        v_node,
        v_target,
        sin_a,
        cos_a,
        coast,
        curv,
        stop_s,
        altitude_change_m,
    } = fine;
    let n_fine = v_target.len();
    // Merge runs of cruise cells (same speed at both ends, no stop inside, same coasting flag)
    // up to `max_merged_step_m`: the grade and rolling work (Σ sin α·ds, Σ cos α·ds) and the
    // mean square curvature are kept exactly; fine cells stay wherever the speed changes.
    let max_cells = ((max_merged_step_m / ds).round() as usize).max(1);
    // the band on sin α (the grades are small: sin α ≈ grade/100 to 1e-4 relative at 2 %)
    let band = merge_grade_band_pct / 100.0;
    let mut nodes = vec![v_node[0]];
    let mut stops = vec![stop_s[0]];
    let (mut ds_c, mut sin_c, mut cos_c, mut curv_c, mut vt_c, mut coast_c) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    let mut i = 0;
    while i < n_fine {
        let cruise =
            |k: usize| v_node[k] > 0.0 && v_node[k] == v_node[k + 1] && stop_s[k + 1] == 0.0;
        let mut j = i + 1;
        if cruise(i) {
            while j < n_fine
                && j - i < max_cells
                && cruise(j)
                && v_node[j] == v_node[i]
                && coast[j] == coast[i]
                && (sin_a[j] - sin_a[i]).abs() <= band
            {
                j += 1;
            }
        }
        let len = (j - i) as f64 * ds;
        let (sa, ca) = if j == i + 1 {
            (sin_a[i], cos_a[i])
        } else {
            let cells = (j - i) as f64;
            (
                sin_a[i..j].iter().sum::<f64>() / cells,
                cos_a[i..j].iter().sum::<f64>() / cells,
            )
        };
        let k2: f64 = curv[i..j].iter().map(|k| k * k).sum::<f64>() * ds / len;
        ds_c.push(len);
        sin_c.push(sa);
        cos_c.push(ca);
        coast_c.push(coast[i]);
        curv_c.push(k2.sqrt());
        vt_c.push(v_target[i..j].iter().cloned().fold(f64::INFINITY, f64::min));
        nodes.push(v_node[j]);
        stops.push(stop_s[j]);
        i = j;
    }
    let n = ds_c.len();
    let mut v_mean = Vec::with_capacity(n);
    let mut v2 = Vec::with_capacity(n);
    let mut acc = Vec::with_capacity(n);
    let mut dt = Vec::with_capacity(n);
    let mut t = 0.0;
    for i in 0..n {
        let (a, b) = (nodes[i], nodes[i + 1]);
        v_mean.push(0.5 * (a + b));
        v2.push(0.5 * (a * a + b * b));
        acc.push((b * b - a * a) / (2.0 * ds_c[i]));
        let d = 2.0 * ds_c[i] / (a + b);
        dt.push(d);
        t += d;
    }
    let standstill: f64 = stops.iter().sum();
    for i in 0..n {
        if curv_c[i] == 0.0 && lateral_accel_rms_m_s2 > 0.0 {
            let v2 = v2[i].max(1e-9);
            curv_c[i] = (lateral_accel_rms_m_s2 / v2).min(1.0 / 15.0);
        }
    }
    // The speed tables' grid is set by the highest node speed (as the evaluation builds them).
    let v_top = nodes.iter().cloned().fold(0.0f64, f64::max);
    let (n_grid, dv) = crate::tyre::SpeedTable::grid(v_top);
    let dv_inv = 1.0 / dv;
    let (speed_node, speed_frac): (Vec<u32>, Vec<f64>) = v_mean
        .iter()
        .map(|&v| {
            let (i, t) = speed_grid_position(v, n_grid, dv_inv);
            (i as u32, t)
        })
        .unzip();
    let accel_limit_mps2 = v_mean.iter().map(|&v| limits.acc.at(v)).collect();
    let sums = CycleSums::new(
        n_grid,
        &ds_c,
        &v_mean,
        &v2,
        &acc,
        &dt,
        &sin_c,
        &cos_c,
        &curv_c,
        &speed_node,
        &speed_frac,
    );
    Cycle {
        name,
        base_step_m: ds,
        ds_m: ds_c,
        v_node_mps: nodes,
        v_mean_mps: v_mean,
        v2_mean: v2,
        accel_mps2: acc,
        dt_s: dt,
        sin_a: sin_c,
        cos_a: cos_c,
        coast: coast_c,
        curvature_per_m: curv_c,
        v_target_mps: vt_c,
        accel_limit_mps2,
        stop_s: stops,
        altitude_change_m,
        distance_m: ds * n_fine as f64,
        duration_s: t + standstill,
        standstill_s: standstill,
        speed_grid: (n_grid, dv_inv),
        speed_node,
        speed_frac,
        sums,
    }
}

impl CycleSums {
    /// Take the sums over the cells (all slices per cell; `speed_node`/`speed_frac` on a grid of
    /// `n_grid` nodes).
    #[allow(clippy::too_many_arguments)]
    fn new(
        n_grid: usize,
        ds: &[f64],
        v_mean: &[f64],
        v2: &[f64],
        acc: &[f64],
        dt: &[f64],
        sin_a: &[f64],
        cos_a: &[f64],
        curv: &[f64],
        speed_node: &[u32],
        speed_frac: &[f64],
    ) -> Self {
        let mut s = CycleSums {
            node_ds_m: vec![0.0; n_grid],
            node_ds_cos_m: vec![0.0; n_grid],
            node_v4k2_ds: vec![0.0; n_grid],
            node_k2_ds: vec![0.0; n_grid],
            ..CycleSums::default()
        };
        for i in 0..ds.len() {
            let d = ds[i];
            s.ds_m += d;
            s.v2_ds += v2[i] * d;
            s.sin_ds += sin_a[i] * d;
            s.acc_ds += acc[i] * d;
            s.dt_s += dt[i];
            let (k, t) = (speed_node[i] as usize, speed_frac[i]);
            let (v, kappa) = (v_mean[i], curv[i]);
            let k2 = kappa * kappa;
            let v4k2 = v * v * v * v * k2;
            for (node, w) in [(k, 1.0 - t), (k + 1, t)] {
                s.node_ds_m[node] += w * d;
                s.node_ds_cos_m[node] += w * d * cos_a[i];
                s.node_v4k2_ds[node] += w * d * v4k2;
                s.node_k2_ds[node] += w * d * k2;
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::RoadProfile;

    fn limits() -> AccelLimits {
        AccelLimits {
            acc: Curve::new(
                "acc",
                vec![0.0, 6.944, 13.889, 16.667],
                vec![1.0, 1.0, 0.643, 0.5],
            )
            .unwrap(),
            dec: Curve::new("dec", vec![0.0, 13.889, 16.667], vec![-1.0, -1.0, -0.5]).unwrap(),
        }
    }
    fn veh() -> VehicleForDriver {
        VehicleForDriver {
            mass_kg: 18000.0,
            effective_mass_kg: 18700.0,
            cd_a_m2: 5.5,
            air_density_kg_m3: 1.188,
            max_traction_n: Curve::new("t", vec![0.0, 5.0, 25.0], vec![80e3, 60e3, 12e3]).unwrap(),
            coast_drag_n: Curve::new("c", vec![0.0], vec![900.0]).unwrap(),
        }
    }
    fn run(r: &RoadProfile, height_scale: f64) -> Result<Cycle> {
        compile(
            r,
            &DriverSettings::default(),
            &limits(),
            &veh(),
            None,
            height_scale,
            0.0,
        )
    }

    fn road(grade: f64) -> RoadProfile {
        RoadProfile {
            name: "test".into(),
            distance_m: vec![0.0, 1.0, 5000.0, 10000.0],
            target_speed_kmh: vec![0.0, 80.0, 50.0, 50.0],
            grade_pct: vec![grade; 4],
            stop_s: vec![10.0, 0.0, 0.0, 0.0],
            curvature_per_m: vec![0.0; 4],
        }
    }

    #[test]
    fn trace_is_feasible_and_consistent() {
        let c = run(&road(0.0), 1.0).unwrap();
        assert_eq!(c.v_node_mps[0], 0.0);
        let mut dist = 0.0;
        for i in 0..c.len() {
            // never above target, accelerations within the limits
            assert!(c.v_mean_mps[i] <= c.v_target_mps[i] + 1e-9);
            assert!(c.accel_mps2[i] <= 1.0 + 1e-9 && c.accel_mps2[i] >= -1.0 - 1e-9);
            // distance = mean speed × time for uniform acceleration
            dist += c.v_mean_mps[i] * c.dt_s[i];
        }
        assert!((dist - c.distance_m).abs() < 1e-6 * c.distance_m);
        assert!((c.distance_m - 10000.0).abs() < 1e-9);
        assert_eq!(c.standstill_s, 10.0);
        // braking early: the speed at 5000 m is already at the lower limit
        // node at 5000 m (cells are merged in cruise: walk the distances)
        let mut x = 0.0;
        let mut node = 0;
        while x < 5000.0 - 1e-6 {
            x += c.ds_m[node];
            node += 1;
        }
        assert!((x - 5000.0).abs() < 1e-6, "5000 m is a node");
        assert!(c.v_node_mps[node] <= 50.0 / 3.6 + 1e-9);
        assert!(c.v_node_mps[node - 30] > 50.0 / 3.6 + 0.5);
    }

    #[test]
    fn climbs_slow_the_truck_and_height_scale_scales_altitude() {
        let flat = run(&road(0.0), 1.0).unwrap();
        let hill = run(&road(6.0), 1.0).unwrap();
        assert!(hill.duration_s > flat.duration_s);
        let h2 = run(&road(3.0), 2.0).unwrap();
        assert!((h2.altitude_change_m - hill.altitude_change_m).abs() < 1e-6);
        assert!((hill.altitude_change_m - 0.06 * 10000.0).abs() < 1e-6);
    }

    #[test]
    fn curve_cursor_equals_curve_at() {
        let c = Curve::new(
            "t",
            vec![0.0, 5.0, 6.0, 25.0, 30.0],
            vec![80e3, 60e3, 61e3, 12e3, 9e3],
        )
        .unwrap();
        let mut cur = CurveCursor::new(&c);
        let mut x = 0.37f64;
        for k in 0..2000 {
            // wander up and down, jump now and then, and visit the nodes exactly
            x = if k % 97 == 0 {
                (k % 7) as f64 * 6.0 - 3.0
            } else {
                x + ((k * 37) % 11) as f64 * 0.05 - 0.24
            };
            for q in [x, 5.0, 6.0, 0.0, 30.0] {
                assert_eq!(cur.at(q).to_bits(), c.at(q).to_bits(), "{q}");
            }
        }
        let one = Curve::new("one", vec![3.0], vec![7.0]).unwrap();
        assert_eq!(CurveCursor::new(&one).at(5.0), 7.0);
        assert_eq!(CurveCursor::new(&one).at(1.0), 7.0);
    }

    #[test]
    fn impossible_grade_is_an_error() {
        let e = run(&road(45.0), 1.0);
        assert!(e.is_err());
    }

    #[test]
    fn a_zero_speed_row_is_a_point_stop_not_a_crawl() {
        // `0,0,0,5` then `100,80`: stop 5 s at 0 m, then drive at 80 km/h (not 1 m/s for 100 m);
        // and a zero-speed row mid-road with a stop time.
        let r = RoadProfile {
            name: "zero".into(),
            distance_m: vec![0.0, 100.0, 2000.0, 3000.0, 5000.0],
            target_speed_kmh: vec![0.0, 80.0, 0.0, 80.0, 80.0],
            grade_pct: vec![0.0; 5],
            stop_s: vec![5.0, 0.0, 30.0, 0.0, 0.0],
            curvature_per_m: vec![0.0; 5],
        };
        let c = run(&r, 1.0).unwrap();
        assert_eq!(c.standstill_s, 35.0);
        // at most two drive-offs and two brakings: far faster than a crawl
        assert!(
            c.duration_s - c.standstill_s < 5000.0 / (60.0 / 3.6),
            "{}",
            c.duration_s
        );
        let crawl_cells = c.v_mean_mps.iter().filter(|v| **v < 1.5).count();
        assert!(crawl_cells <= 4, "{crawl_cells} cells below 1.5 m/s");
    }

    #[test]
    fn stops_closer_than_a_step_merge_into_one() {
        let r = RoadProfile {
            name: "two stops".into(),
            distance_m: vec![0.0, 1.0, 1000.0, 1004.0, 3000.0],
            target_speed_kmh: vec![0.0, 50.0, 50.0, 50.0, 50.0],
            grade_pct: vec![0.0; 5],
            stop_s: vec![1.0, 0.0, 10.0, 20.0, 0.0],
            curvature_per_m: vec![0.0; 5],
        };
        let c = run(&r, 1.0).unwrap();
        assert_eq!(c.standstill_s, 31.0);
        // every node with idle time is at standstill
        for (i, st) in c.stop_s.iter().enumerate() {
            if *st > 0.0 {
                assert_eq!(c.v_node_mps[i], 0.0, "node {i} idles while moving");
            }
        }
        assert!(c.dt_s.iter().all(|d| d.is_finite() && *d > 0.0));
    }
}
