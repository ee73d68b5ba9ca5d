//! Ride comfort (thesis 3.4.3, docs/MODEL.md §7): r.m.s. of the ISO 2631-1 Wk-weighted vertical seat
//! acceleration on a random road, by frequency-domain integration of a linear vertical model.
//!
//! ```text
//! a_w² = ∫ |H_seat(f)|² · Wk(f)² · G(f) df,     G(f) = 2π·Φ(2πf/v)/v   (docs/PHYSICS-NOTES.md §1.3, §2.3)
//! ```
//!
//! Two models (parameters in [`RideModel`]):
//! - **quarter** (the thesis's 4-DOF chain): seat(+driver) – seat suspension – cab – cab mounts –
//!   frame share – front suspension – front axle – front tyres – road. The frame share is the
//!   sprung mass on the front axle other than cab and seat ([`frame_share_mass_kg`]), so it
//!   grows with payload on the front axle.
//! - **half** (6 DOF: seat, cab, body bounce, body pitch, front axle, rear axle): the frame/body
//!   as a rigid beam on the front and rear suspensions, the cab (bounce only) on the beam at
//!   `cab_x_from_front_m`, the seat on the cab; both axles excited by the same road track, the
//!   rear delayed by wheelbase/speed, so the rear tyres matter too.
//!
//! Band and grid: by default 0.5–80 Hz (the ISO 2631-1 range for comfort), 80 equal steps in
//! ln f with composite Simpson; within 3e-5 of a 20 000-step grid for the default parameters
//! (tested to 0.1 %). When the lightest mode is too lightly damped for the grid (step in ln f >
//! ζ_min/2) a finer grid is built for that call ([`RideGrid::refined_for`]).
//!
//! Speed: one speed (e.g. the mission's mean moving speed) via [`ride_comfort`], or a histogram
//! via [`ride_comfort_histogram`], where `a_w² = Σ wᵢ·a_w²(vᵢ) / Σ wᵢ` (the time-weighted mean of
//! the mean-square, i.e. an energy-equivalent exposure). For the quarter model (no delays) and a
//! fixed time-frequency band, `a_w²(v) = a_w²(1 m/s)·v^(w−1)` exactly (docs/PHYSICS-NOTES.md §2.3), so the
//! histogram costs one integral.
//!
//! Comfort label: ISO 2631-1 Annex C bands overlap (docs/PHYSICS-NOTES.md §1.3); we switch to the worse
//! label as soon as a_w enters the next band, i.e. cut points 0.315 / 0.5 / 0.8 / 1.25 / 2.0 m/s²
//! (the simplified cut points of an independent code copy, \[V1\]). Limit default 0.5 m/s² (EU
//! 2002/44/EC daily exposure action value), `ok = a_w <= limit`.

pub mod chain;
pub mod road;
pub mod wk;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_non_negative, check_positive};
use crate::units::G;

pub use chain::{LinearModel, Modes, RideGrid};
pub use road::RoadRoughness;
pub use wk::wk_weight;

/// Seat and cab parameters (shared by both models). The truck's defaults are in
/// `truck::ride::CabSeat` (plausibility values \[U\]); `model::ride_params` converts them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CabSeatParams {
    /// Seat frame + effective driver mass \[kg\] (default 100; range 80–120 \[U\]).
    pub seat_mass_kg: f64,
    /// Air-seat suspension stiffness [N/m] (default 7 000; 4–10 kN/m \[U\]).
    pub seat_k_n_per_m: f64,
    /// Air-seat damping [N·s/m] (default 800; 0.3–1.5 kN·s/m \[U\]).
    pub seat_c_ns_per_m: f64,
    /// Cab mass \[kg\] (default 1 100; day to sleeper cab 800–1 500 \[U\]).
    pub cab_mass_kg: f64,
    /// Cab suspension, 4-point total vertical stiffness [N/m] (default 120 000; 60–200 kN/m \[U\]).
    pub cab_mount_k_n_per_m: f64,
    /// Cab suspension total damping [N·s/m] (default 6 000; 3–10 kN·s/m \[U\]).
    pub cab_mount_c_ns_per_m: f64,
}

/// One axle: unsprung mass, suspension (both sides together) and tyres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleRideParams {
    /// Unsprung mass of the axle with wheels and tyres \[kg\], > 0 (steer axle ≈ 700 [V1 Chrono
    /// Kraz ≈ 756 kg without wheels; range 500–800 U]).
    pub axle_mass_kg: f64,
    /// Suspension stiffness, both sides [N/m], > 0 (front leaf default 400 000 \[U\]: between the
    /// HVE ride rate 2×197 kN/m \[V1\] and Chrono Kraz 2×592 kN/m \[V1\]).
    pub suspension_k_n_per_m: f64,
    /// Suspension damping, both sides [N·s/m], >= 0 (front default 25 000 \[U\]).
    pub suspension_c_ns_per_m: f64,
    /// Vertical stiffness of one tyre [N/m], > 0 (from
    /// [`crate::tyre::stiffness::vertical_stiffness_n_per_m`]).
    pub tyre_k_n_per_m: f64,
    /// Damping of one tyre [N·s/m], >= 0 (default 500: TMeasy ratio 0.05·sqrt(c_z·m) ≈ 0.46
    /// kN·s/m for a truck tyre [V1 method]).
    #[serde(default = "default_tyre_c")]
    pub tyre_c_ns_per_m: f64,
    /// Number of tyres on the axle [-], >= 1.
    pub tyre_count: u32,
}

fn default_tyre_c() -> f64 {
    DEFAULT_TYRE_C_NS_PER_M
}

/// Default damping of one tyre [N·s/m] (see [`AxleRideParams::tyre_c_ns_per_m`]).
pub const DEFAULT_TYRE_C_NS_PER_M: f64 = 500.0;
/// Lowest frame share accepted by [`frame_share_mass_kg`] \[kg\] (engine and frame over the front
/// axle weigh more than this on any rigid truck; a floor against unphysical inputs) \[U\].
pub const MIN_FRAME_SHARE_KG: f64 = 500.0;

impl AxleRideParams {
    fn tyre_count_f64(&self, field: &str) -> Result<f64> {
        if self.tyre_count == 0 {
            return Err(Error::invalid(
                format!("{field}.tyre_count"),
                "must be at least 1",
            ));
        }
        Ok(f64::from(self.tyre_count))
    }
}

/// The thesis's 4-DOF chain over the front axle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuarterTruckParams {
    /// Seat and cab.
    pub cab_seat: CabSeatParams,
    /// Frame/body share on the front suspension \[kg\], > 0 (see [`frame_share_mass_kg`]).
    pub frame_share_mass_kg: f64,
    /// Front axle, suspension and tyres.
    pub front: AxleRideParams,
}

/// Half-truck (bounce + pitch) model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalfTruckParams {
    /// Seat and cab.
    pub cab_seat: CabSeatParams,
    /// Sprung body mass without cab and seat \[kg\], > 0.
    pub body_mass_kg: f64,
    /// Body CoG distance behind the front axle \[m\], in [0, wheelbase].
    pub body_cog_x_from_front_m: f64,
    /// Body pitch inertia about its CoG [kg·m²], > 0 (e.g. m·r² with r ≈ 0.3–0.4 × wheelbase
    /// \[U\]).
    pub body_pitch_inertia_kg_m2: f64,
    /// Cab mount (cab CoG) position behind the front axle \[m\] (negative = ahead of it).
    pub cab_x_from_front_m: f64,
    /// Wheelbase \[m\], > 0.
    pub wheelbase_m: f64,
    /// Front axle.
    pub front: AxleRideParams,
    /// Rear axle (input delayed by wheelbase / speed).
    pub rear: AxleRideParams,
}

/// Which ride model, with its parameters (`model = "quarter" | "half"` in files).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "lowercase")]
pub enum RideModel {
    /// 4-DOF chain over the front axle (thesis).
    Quarter(QuarterTruckParams),
    /// 6-DOF half truck.
    Half(HalfTruckParams),
}

/// Frequency band, grid and limit of the ride check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RideSettings {
    /// Lower band edge \[Hz\] (default 0.5, ISO 2631-1).
    pub f_min_hz: f64,
    /// Upper band edge \[Hz\] (default 80, ISO 2631-1).
    pub f_max_hz: f64,
    /// Equal steps in ln f (even; default 80).
    pub intervals: usize,
    /// Comfort limit on a_w [m/s²] (default 0.5, EU 2002/44/EC action value).
    pub limit_m_s2: f64,
}

impl Default for RideSettings {
    fn default() -> Self {
        Self {
            f_min_hz: 0.5,
            f_max_hz: 80.0,
            intervals: 80,
            limit_m_s2: 0.5,
        }
    }
}

impl RideSettings {
    /// Build the quadrature grid for these settings (do it once per study).
    pub fn grid(&self) -> Result<RideGrid> {
        RideGrid::new(self.f_min_hz, self.f_max_hz, self.intervals)
    }
}

/// ISO 2631-1 Annex C comfort reaction (labels of docs/PHYSICS-NOTES.md §1.3; cut rule in the module
/// docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default, Serialize, Deserialize)]
pub enum ComfortLabel {
    /// a_w < 0.315 m/s².
    #[default]
    #[serde(rename = "not uncomfortable")]
    NotUncomfortable,
    /// 0.315 <= a_w < 0.5.
    #[serde(rename = "a little uncomfortable")]
    ALittleUncomfortable,
    /// 0.5 <= a_w < 0.8.
    #[serde(rename = "fairly uncomfortable")]
    FairlyUncomfortable,
    /// 0.8 <= a_w < 1.25.
    #[serde(rename = "uncomfortable")]
    Uncomfortable,
    /// 1.25 <= a_w < 2.0.
    #[serde(rename = "very uncomfortable")]
    VeryUncomfortable,
    /// a_w >= 2.0.
    #[serde(rename = "extremely uncomfortable")]
    ExtremelyUncomfortable,
}

impl ComfortLabel {
    /// Label for a weighted r.m.s. acceleration `aw_m_s2` [m/s²].
    pub fn from_aw(aw_m_s2: f64) -> Self {
        match aw_m_s2 {
            x if x < 0.315 => Self::NotUncomfortable,
            x if x < 0.5 => Self::ALittleUncomfortable,
            x if x < 0.8 => Self::FairlyUncomfortable,
            x if x < 1.25 => Self::Uncomfortable,
            x if x < 2.0 => Self::VeryUncomfortable,
            _ => Self::ExtremelyUncomfortable,
        }
    }
}

/// One speed class of a speed histogram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedBin {
    /// Speed [m/s], > 0.
    pub speed_mps: f64,
    /// Weight [-] (e.g. time share), >= 0; weights need not sum to 1.
    pub weight: f64,
}

/// Result of the ride check.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RideResult {
    /// Wk-weighted r.m.s. seat acceleration [m/s²].
    pub aw_rms_m_s2: f64,
    /// Undamped natural frequencies \[Hz\], ascending.
    pub natural_frequencies_hz: Vec<f64>,
    /// Modal damping ratios [-] in the same order.
    pub modal_damping_ratios: Vec<f64>,
    /// ISO 2631-1 Annex C label (JSON key `comfort_label`).
    #[serde(rename = "comfort_label")]
    pub comfort: ComfortLabel,
    /// Limit applied [m/s²].
    pub limit_m_s2: f64,
    /// `aw_rms_m_s2 <= limit_m_s2`.
    pub ok: bool,
}

/// Frame/body share over the front suspension \[kg\] for the quarter model: the static front axle
/// load \[N\] / g minus the front unsprung mass, the cab and the seat, floored at
/// [`MIN_FRAME_SHARE_KG`]. Grows with payload carried by the front axle.
pub fn frame_share_mass_kg(
    front_axle_load_n: f64,
    front_axle_mass_kg: f64,
    cab_mass_kg: f64,
    seat_mass_kg: f64,
) -> Result<f64> {
    check_positive("truck.front_axle_load_n", front_axle_load_n)?;
    check_non_negative("ride.front.axle_mass_kg", front_axle_mass_kg)?;
    check_non_negative("ride.cab_seat.cab_mass_kg", cab_mass_kg)?;
    check_non_negative("ride.cab_seat.seat_mass_kg", seat_mass_kg)?;
    Ok(
        (front_axle_load_n / G - front_axle_mass_kg - cab_mass_kg - seat_mass_kg)
            .max(MIN_FRAME_SHARE_KG),
    )
}

/// Body mass \[kg\] and body CoG position behind the front axle \[m\] for the half model, from the
/// static axle loads \[N\]: sprung mass at each axle = load/g − unsprung mass; the body is the
/// sprung total minus cab and seat (placed at `cab_x_from_front_m`). Errors if the body mass
/// would be < [`MIN_FRAME_SHARE_KG`] or its CoG falls outside the wheelbase.
pub fn half_truck_body(
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    wheelbase_m: f64,
    front_axle_mass_kg: f64,
    rear_axle_mass_kg: f64,
    cab_seat: &CabSeatParams,
    cab_x_from_front_m: f64,
) -> Result<(f64, f64)> {
    check_positive("truck.front_axle_load_n", front_axle_load_n)?;
    check_positive("truck.rear_axle_load_n", rear_axle_load_n)?;
    check_positive("truck.wheelbase_m", wheelbase_m)?;
    let sf = front_axle_load_n / G - front_axle_mass_kg;
    let sr = rear_axle_load_n / G - rear_axle_mass_kg;
    let cab = cab_seat.cab_mass_kg + cab_seat.seat_mass_kg;
    let body = sf + sr - cab;
    if !(body.is_finite() && body >= MIN_FRAME_SHARE_KG) {
        return Err(Error::invalid(
            "ride.body_mass_kg",
            format!(
                "axle loads leave {body:.0} kg for the body after axles, cab and seat; need >= \
                 {MIN_FRAME_SHARE_KG}"
            ),
        ));
    }
    let x = (sr * wheelbase_m - cab * cab_x_from_front_m) / body;
    if !(0.0..=wheelbase_m).contains(&x) {
        return Err(Error::invalid(
            "ride.body_cog_x_from_front_m",
            format!("derived body CoG {x:.2} m is outside the wheelbase"),
        ));
    }
    Ok((body, x))
}

impl RideModel {
    /// Build the linear model (validates every parameter; fields named `ride.*`).
    pub fn linear_model(&self) -> Result<LinearModel> {
        match self {
            RideModel::Quarter(q) => quarter_model(q),
            RideModel::Half(h) => half_model(h),
        }
    }
}

fn add_cab_seat(m: &mut LinearModel, cs: &CabSeatParams, seat: usize, cab: usize) -> Result<()> {
    m.connect(
        seat,
        cab,
        cs.seat_k_n_per_m,
        cs.seat_c_ns_per_m,
        "ride.cab_seat.seat_k_n_per_m",
        "ride.cab_seat.seat_c_ns_per_m",
    )?;
    m.set_output(seat)
}

fn quarter_model(q: &QuarterTruckParams) -> Result<LinearModel> {
    let cs = &q.cab_seat;
    let n_t = q.front.tyre_count_f64("ride.front")?;
    // DOFs: 0 seat, 1 cab, 2 frame share, 3 front axle.
    let mut m = LinearModel::new(
        &[
            cs.seat_mass_kg,
            cs.cab_mass_kg,
            q.frame_share_mass_kg,
            q.front.axle_mass_kg,
        ],
        &[
            "ride.cab_seat.seat_mass_kg",
            "ride.cab_seat.cab_mass_kg",
            "ride.frame_share_mass_kg",
            "ride.front.axle_mass_kg",
        ],
    )?;
    add_cab_seat(&mut m, cs, 0, 1)?;
    m.connect(
        1,
        2,
        cs.cab_mount_k_n_per_m,
        cs.cab_mount_c_ns_per_m,
        "ride.cab_seat.cab_mount_k_n_per_m",
        "ride.cab_seat.cab_mount_c_ns_per_m",
    )?;
    m.connect(
        2,
        3,
        q.front.suspension_k_n_per_m,
        q.front.suspension_c_ns_per_m,
        "ride.front.suspension_k_n_per_m",
        "ride.front.suspension_c_ns_per_m",
    )?;
    check_positive("ride.front.tyre_k_n_per_m", q.front.tyre_k_n_per_m)?;
    check_non_negative("ride.front.tyre_c_ns_per_m", q.front.tyre_c_ns_per_m)?;
    m.road_input(
        3,
        n_t * q.front.tyre_k_n_per_m,
        n_t * q.front.tyre_c_ns_per_m,
        0.0,
        "ride.front.tyre_k_n_per_m",
        "ride.front.tyre_c_ns_per_m",
    )?;
    Ok(m)
}

fn half_model(h: &HalfTruckParams) -> Result<LinearModel> {
    let cs = &h.cab_seat;
    check_positive("ride.wheelbase_m", h.wheelbase_m)?;
    let l = h.wheelbase_m;
    let xg = h.body_cog_x_from_front_m;
    if !(xg.is_finite() && (0.0..=l).contains(&xg)) {
        return Err(Error::invalid(
            "ride.body_cog_x_from_front_m",
            format!("must be within the wheelbase [0, {l}] m, got {xg}"),
        ));
    }
    if !h.cab_x_from_front_m.is_finite() {
        return Err(Error::invalid(
            "ride.cab_x_from_front_m",
            "must be a finite number",
        ));
    }
    let nf = h.front.tyre_count_f64("ride.front")?;
    let nr = h.rear.tyre_count_f64("ride.rear")?;
    // DOFs: 0 seat, 1 cab, 2 body bounce (at CoG), 3 body pitch θ (nose up), 4 front axle,
    // 5 rear axle. Body height at x behind the front axle: z_b − (x − x_g)·θ.
    let mut m = LinearModel::new(
        &[
            cs.seat_mass_kg,
            cs.cab_mass_kg,
            h.body_mass_kg,
            h.body_pitch_inertia_kg_m2,
            h.front.axle_mass_kg,
            h.rear.axle_mass_kg,
        ],
        &[
            "ride.cab_seat.seat_mass_kg",
            "ride.cab_seat.cab_mass_kg",
            "ride.body_mass_kg",
            "ride.body_pitch_inertia_kg_m2",
            "ride.front.axle_mass_kg",
            "ride.rear.axle_mass_kg",
        ],
    )?;
    add_cab_seat(&mut m, cs, 0, 1)?;
    // Cab mount deflection: z_cab − (z_b − (x_cab − x_g)θ).
    m.add_element(
        &[(1, 1.0), (2, -1.0), (3, h.cab_x_from_front_m - xg)],
        cs.cab_mount_k_n_per_m,
        cs.cab_mount_c_ns_per_m,
        "ride.cab_seat.cab_mount_k_n_per_m",
        "ride.cab_seat.cab_mount_c_ns_per_m",
    )?;
    // Front suspension: (z_b + x_g θ) − z_af ; rear: (z_b − (L − x_g)θ) − z_ar.
    m.add_element(
        &[(2, 1.0), (3, xg), (4, -1.0)],
        h.front.suspension_k_n_per_m,
        h.front.suspension_c_ns_per_m,
        "ride.front.suspension_k_n_per_m",
        "ride.front.suspension_c_ns_per_m",
    )?;
    m.add_element(
        &[(2, 1.0), (3, -(l - xg)), (5, -1.0)],
        h.rear.suspension_k_n_per_m,
        h.rear.suspension_c_ns_per_m,
        "ride.rear.suspension_k_n_per_m",
        "ride.rear.suspension_c_ns_per_m",
    )?;
    m.road_input(
        4,
        nf * h.front.tyre_k_n_per_m,
        nf * h.front.tyre_c_ns_per_m,
        0.0,
        "ride.front.tyre_k_n_per_m",
        "ride.front.tyre_c_ns_per_m",
    )?;
    m.road_input(
        5,
        nr * h.rear.tyre_k_n_per_m,
        nr * h.rear.tyre_c_ns_per_m,
        l,
        "ride.rear.tyre_k_n_per_m",
        "ride.rear.tyre_c_ns_per_m",
    )?;
    Ok(m)
}

fn check_limit(settings: &RideSettings) -> Result<()> {
    check_positive("ride.limit_m_s2", settings.limit_m_s2)
}

fn finish(aw2: f64, modes: Modes, settings: &RideSettings) -> RideResult {
    let aw = aw2.sqrt();
    RideResult {
        aw_rms_m_s2: aw,
        natural_frequencies_hz: modes.natural_frequencies_hz,
        modal_damping_ratios: modes.damping_ratios,
        comfort: ComfortLabel::from_aw(aw),
        limit_m_s2: settings.limit_m_s2,
        ok: aw <= settings.limit_m_s2,
    }
}

/// Ride comfort at one speed `speed_mps` [m/s] > 0 on `road`, integrating on `grid` (build it
/// once with [`RideSettings::grid`]; its band and step are the settings'). Errors: invalid
/// parameters → [`Error::Invalid`]; unstable, undamped or unresolvable configuration →
/// [`Error::Numerical`].
pub fn ride_comfort(
    model: &RideModel,
    road: &RoadRoughness,
    speed_mps: f64,
    grid: &RideGrid,
    settings: &RideSettings,
) -> Result<RideResult> {
    ride_comfort_histogram(
        model,
        road,
        &[SpeedBin {
            speed_mps,
            weight: 1.0,
        }],
        grid,
        settings,
    )
}

/// Ride comfort over a speed histogram: `a_w² = Σ wᵢ·a_w²(vᵢ) / Σ wᵢ` (see the module docs).
/// Needs at least one bin with positive weight; speeds > 0, weights >= 0.
pub fn ride_comfort_histogram(
    model: &RideModel,
    road: &RoadRoughness,
    speeds: &[SpeedBin],
    grid: &RideGrid,
    settings: &RideSettings,
) -> Result<RideResult> {
    road.validate()?;
    check_limit(settings)?;
    let mut wsum = 0.0;
    for b in speeds {
        check_positive("ride.speed_mps", b.speed_mps)?;
        check_non_negative("ride.speed_weight", b.weight)?;
        wsum += b.weight;
    }
    if !(wsum > 0.0 && wsum.is_finite()) {
        return Err(Error::invalid(
            "ride.speeds",
            "needs at least one speed with a positive weight",
        ));
    }
    ride_comfort_histogram_unchecked(model, road, speeds, grid, settings)
}

/// [`ride_comfort_histogram`] for a road, a histogram and settings built from validated specs
/// (the evaluation path): those are not checked again; the model's parameters still are, as
/// it is built.
pub(crate) fn ride_comfort_histogram_unchecked(
    model: &RideModel,
    road: &RoadRoughness,
    speeds: &[SpeedBin],
    grid: &RideGrid,
    settings: &RideSettings,
) -> Result<RideResult> {
    let wsum: f64 = speeds.iter().map(|b| b.weight).sum();
    let lin = model.linear_model()?;
    let modes = lin.checked_modes()?;
    let refined;
    let grid = if grid.resolves(&modes) {
        grid
    } else {
        refined = grid.refined_for(&modes)?;
        &refined
    };
    let mut aw2 = 0.0;
    if lin.has_delays() {
        for b in speeds.iter().filter(|b| b.weight > 0.0) {
            aw2 += b.weight * lin.mean_square(grid, road, b.speed_mps, true)?;
        }
    } else {
        // a_w²(v) = a_w²(1 m/s)·v^(w−1) for a fixed time band (docs/PHYSICS-NOTES.md §2.3).
        let unit = lin.mean_square(grid, road, 1.0, true)?;
        for b in speeds {
            // v^(w−1); w = 2 (the default road) is v itself, without powf
            let scale = if road.waviness == 2.0 {
                b.speed_mps
            } else {
                b.speed_mps.powf(road.waviness - 1.0)
            };
            aw2 += b.weight * unit * scale;
        }
    }
    Ok(finish(aw2 / wsum, modes, settings))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use approx::assert_relative_eq;

    pub(crate) fn quarter(frame_kg: f64, tyre_k: f64) -> RideModel {
        RideModel::Quarter(QuarterTruckParams {
            cab_seat: crate::model::ride_params::cab_seat(&Default::default()),
            frame_share_mass_kg: frame_kg,
            front: crate::model::ride_params::front_axle(&Default::default(), tyre_k, 2),
        })
    }

    #[test]
    fn default_quarter_frequencies_are_plausible() {
        // docs/PHYSICS-NOTES.md §3: seat/cab/body modes 0.9–2.5 Hz, axle hop 8–12 Hz.
        let m = quarter(3_600.0, 1.4e6).linear_model().unwrap();
        let modes = m.checked_modes().unwrap();
        let f = &modes.natural_frequencies_hz;
        assert!(f[..3].iter().all(|&x| (0.9..2.5).contains(&x)), "{f:?}");
        assert!((8.0..12.0).contains(&f[3]), "{f:?}");
    }

    #[test]
    fn comfort_labels_follow_cut_points() {
        assert_eq!(ComfortLabel::from_aw(0.2), ComfortLabel::NotUncomfortable);
        assert_eq!(
            ComfortLabel::from_aw(0.315),
            ComfortLabel::ALittleUncomfortable
        );
        assert_eq!(
            ComfortLabel::from_aw(0.6),
            ComfortLabel::FairlyUncomfortable
        );
        assert_eq!(ComfortLabel::from_aw(1.0), ComfortLabel::Uncomfortable);
        assert_eq!(ComfortLabel::from_aw(1.5), ComfortLabel::VeryUncomfortable);
        assert_eq!(
            ComfortLabel::from_aw(3.0),
            ComfortLabel::ExtremelyUncomfortable
        );
    }

    #[test]
    fn frame_share_helper() {
        let f = frame_share_mass_kg(5_500.0 * G, 700.0, 1_100.0, 100.0).unwrap();
        assert_relative_eq!(f, 3_600.0, max_relative = 1e-12);
        assert_eq!(
            frame_share_mass_kg(1_000.0 * G, 700.0, 1_100.0, 100.0).unwrap(),
            MIN_FRAME_SHARE_KG
        );
        assert!(frame_share_mass_kg(0.0, 700.0, 1_100.0, 100.0).is_err());
    }

    #[test]
    fn histogram_equals_weighted_mean_square() {
        let model = quarter(3_600.0, 1.4e6);
        let road = RoadRoughness::from_phi0(crate::mission::road::RoadClass::Normal.phi0_m3());
        let s = RideSettings::default();
        let g = s.grid().unwrap();
        let a = |v| ride_comfort(&model, &road, v, &g, &s).unwrap().aw_rms_m_s2;
        let (a1, a2) = (a(15.0), a(25.0));
        let h = ride_comfort_histogram(
            &model,
            &road,
            &[
                SpeedBin {
                    speed_mps: 15.0,
                    weight: 1.0,
                },
                SpeedBin {
                    speed_mps: 25.0,
                    weight: 3.0,
                },
            ],
            &g,
            &s,
        )
        .unwrap();
        assert_relative_eq!(
            h.aw_rms_m_s2,
            ((a1 * a1 + 3.0 * a2 * a2) / 4.0).sqrt(),
            max_relative = 1e-12
        );
        // The shortcut for the quarter model must equal direct integration at that speed.
        let lin = model.linear_model().unwrap();
        let direct = lin.mean_square(&g, &road, 25.0, true).unwrap().sqrt();
        assert_relative_eq!(a2, direct, max_relative = 1e-12);
    }
}
