//! The truck: masses and geometry, axle loads for liquid and solid payload (thesis 3.1.1),
//! the powertrain (gearbox, final drive, engine) and auxiliaries.

pub mod chassis;
pub mod driveline;
pub mod engine;
pub mod gearbox;
pub mod losses;
pub mod rear_group;
pub mod ride;
pub mod semitrailer;
pub mod shift_polygon;

use crate::error::{Result, check_non_negative, check_positive, check_range};
use crate::units::G;
use serde::{Deserialize, Serialize};

pub use chassis::{Envelope, Packaging, SteeringCompliance, TruckLimits};
pub use engine::{Curve, Engine, EngineData};
pub use gearbox::{ShiftSettings, ShiftStrategy};
pub use rear_group::{RearAxle, RearAxleSpec};
pub use ride::{CabSeat, RideModelKind, TruckRide};
pub use semitrailer::{AxleShares, Coupling, SemitrailerSpec, TrailerLoads};

/// How the payload sits on the load platform (thesis 3.1.1, Figure 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum LoadType {
    /// Liquid (tank) load: its centre of gravity stays at `liquid_cog_x_m` whatever the amount.
    #[default]
    Liquid,
    /// Solid load stacked from the front of the platform backwards: its length grows with the
    /// amount, so its centre of gravity moves rearwards as load grows.
    Solid,
}

impl std::fmt::Display for LoadType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LoadType::Liquid => "liquid",
            LoadType::Solid => "solid",
        })
    }
}

impl std::str::FromStr for LoadType {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "liquid" => Ok(LoadType::Liquid),
            "solid" => Ok(LoadType::Solid),
            _ => Err(format!("load type must be liquid or solid, got {s:?}")),
        }
    }
}

/// Where the engine data come from: `embedded:NAME` or a file path (`.vmap` in g/h, or a CSV
/// `speed_rpm,torque_nm,fuel_mg_per_stroke` in mg/stroke per cylinder, thesis eq 24).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    /// Engine name for reports.
    pub name: String,
    /// Fuel map: `embedded:vecto-12.7l` or a path (`.vmap` g/h or `.csv` mg/stroke).
    pub fuel_map: String,
    /// Full-load and motoring curve: `embedded:vecto-12.7l` or a `.vfld` path.
    pub full_load_curve: String,
    /// Number of cylinders (for mg/stroke maps).
    pub cylinders: u32,
    /// Displacement \[L\] (information only).
    pub displacement_l: f64,
    /// Idle speed \[rpm\].
    pub idle_speed_rpm: f64,
    /// Rotating inertia of engine and clutch [kg·m²]. When given, the drive loop reflects it
    /// through the gear actually engaged, I·(i_gear·i_axle/r)² (VECTO's engine inertia; VECTO
    /// declaration: 1.3 + 0.41 + 0.27·V \[L\]); when absent the truck's
    /// `driveline_rotating_mass_fraction` covers it (the thesis's constant share).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<f64>,
}

/// Gearbox, final drive and driveline efficiencies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Powertrain {
    /// Gearbox ratios, first gear first [-].
    pub gear_ratios: Vec<f64>,
    /// Final-drive (axle) ratio [-].
    pub final_drive_ratio: f64,
    /// Efficiency of an indirect gear [-] (torque ratio, constant).
    pub gearbox_efficiency: f64,
    /// Efficiency of the direct gear (ratio 1.0) [-].
    pub direct_gear_efficiency: f64,
    /// Final-drive efficiency [-].
    pub final_drive_efficiency: f64,
    /// Shift schedule settings.
    #[serde(default)]
    pub shift: ShiftSettings,
    /// Gearbox torque-loss maps (VECTO `.vtlm` paths), one per gear, first gear first. Empty
    /// (the default): the constant efficiencies above. Given: the maps are evaluated at every
    /// step ([`losses`]) and `axle_loss_map` is required too.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gear_loss_maps: Vec<String>,
    /// Axle (final-drive) torque-loss map (`.vtlm` path); with `gear_loss_maps` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axle_loss_map: Option<String>,
    /// A retarder's idling drag, if one is fitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarder: Option<RetarderSpec>,
}

/// A retarder as written in the truck file: its idling-drag map and where it sits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RetarderSpec {
    /// Drag-torque map (VECTO `.vrlm` path: retarder speed \[rpm\], loss torque [N·m]).
    pub loss_map: String,
    /// Retarder speed / shaft speed [-], > 0.
    pub ratio: f64,
    /// `secondary` (gearbox output) or `primary` (gearbox input).
    pub position: losses::RetarderPosition,
}

impl Powertrain {
    /// Efficiency [-] of gearbox × final drive in gear `g` (0-based).
    #[inline]
    pub fn efficiency(&self, g: usize) -> f64 {
        let eg = if (self.gear_ratios[g] - 1.0).abs() < 1e-9 {
            self.direct_gear_efficiency
        } else {
            self.gearbox_efficiency
        };
        eg * self.final_drive_efficiency
    }
}

/// A truck as written in its TOML file (thesis 3.1.1): a 4x2 rigid with driven rear axle.
/// Positions `x` are measured from the front axle rearwards \[m\]; heights from the ground \[m\].
/// Checked once into a [`Truck`] by [`Truck::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruckSpec {
    /// Name for reports.
    pub name: String,
    /// Curb mass (truck with body, driver, fuel, no payload) \[kg\].
    pub curb_mass_kg: f64,
    /// Curb centre of gravity behind the front axle \[m\].
    pub curb_cog_x_m: f64,
    /// Curb centre-of-gravity height \[m\].
    pub curb_cog_height_m: f64,
    /// Wheelbase \[m\].
    pub wheelbase_m: f64,
    /// Front end of the load platform behind the front axle \[m\].
    #[serde(default)]
    pub platform_start_x_m: f64,
    /// Rear end of the load platform behind the front axle \[m\].
    #[serde(default)]
    pub platform_end_x_m: f64,
    /// Payload capacity \[kg\]; solid load of this mass fills the platform.
    #[serde(default)]
    pub payload_capacity_kg: f64,
    /// Centre of gravity of a liquid load behind the front axle \[m\]; default: platform middle.
    #[serde(default)]
    pub liquid_cog_x_m: Option<f64>,
    /// Payload centre-of-gravity height \[m\].
    #[serde(default)]
    pub payload_cog_height_m: f64,
    /// Number of tyres on the front (steer) axle.
    pub tyres_front: u32,
    /// Number of tyres on the rear (drive) axle (4 = twin tyres).
    pub tyres_rear: u32,
    /// Front toe angle \[deg\] (thesis eq 14).
    pub toe_front_deg: f64,
    /// Rear toe angle \[deg\]; default front toe / 4 (thesis 3.2.1).
    #[serde(default)]
    pub toe_rear_deg: Option<f64>,
    /// Drag coefficient × frontal area \[m²\].
    pub cd_a_m2: f64,
    /// Extra rotating inertia of the driveline reflected to the wheels, as a fraction of the
    /// vehicle mass [-] (the tyres' own inertia is added from the tyres).
    pub driveline_rotating_mass_fraction: f64,
    /// Constant auxiliary power on the engine \[kW\].
    pub aux_power_kw: f64,
    /// Powertrain.
    pub powertrain: Powertrain,
    /// Engine data source.
    pub engine: EngineSpec,
    /// Vertical-dynamics parameters for the ride-comfort constraint.
    #[serde(default)]
    pub ride: TruckRide,
    /// Rolling radius of the drive wheels the driver model plans with \[mm\] (its traction limit
    /// and effective mass; every fitment then drives the same trace). Default: VECTO's dynamic
    /// radius of a 315/70 R22.5, D·3.03/(2π) = 488.27 mm.
    #[serde(default)]
    pub wheel_rolling_radius_mm: Option<f64>,
    /// Tyre + wheel inertia per wheel the driver model plans with [kg·m²]; default 14.9
    /// (VECTO `Wheels.csv`, 315/70 R22.5).
    #[serde(default)]
    pub wheel_inertia_kg_m2: Option<f64>,
    /// Mass of each tyre that `curb_mass_kg` includes \[kg\] (default 62: a 315/70 R22.5);
    /// a fitment's heavier or lighter tyres change the vehicle's mass, axle loads and inertia
    /// by the difference.
    #[serde(default)]
    pub curb_tyre_mass_kg: Option<f64>,
    /// Engine speed during a standing start \[rpm\] (startability takes the full-load torque
    /// there); default VECTO's clutch-closing speed, idle + 0.065·(rated − idle).
    #[serde(default)]
    pub launch_engine_speed_rpm: Option<f64>,
    /// Technically permitted axle loads and gross mass.
    #[serde(default)]
    pub limits: TruckLimits,
    /// The tyre envelope at each axle position.
    #[serde(default)]
    pub packaging: Packaging,
    /// Steering compliance, aligning moments and roll steer (understeer beyond eq 31).
    #[serde(default)]
    pub compliance: SteeringCompliance,
    /// A semitrailer on the fifth wheel: the truck is a tractor, the payload rides on the
    /// semitrailer (its own load space and capacity; the truck's platform keys are unused).
    /// A drawbar trailer (`coupling = "drawbar"`) keeps the truck a rigid with its own platform.
    #[serde(default, alias = "trailer")]
    pub semitrailer: Option<SemitrailerSpec>,
    /// Further axles of the rear group beside the drive axle at `wheelbase_m` (a tag axle, a
    /// second drive axle); empty for a 4x2. The group shares its load in proportion to the
    /// permitted loads ([`rear_group`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rear_axles: Vec<RearAxleSpec>,
}

/// The planning wheel's size when the truck names none: VECTO's 315/70 R22.5.
pub const DEFAULT_WHEEL_SIZE: &str = "315/70 R22.5";

impl TruckSpec {
    /// Validate every field once; the computing code trusts a validated [`Truck`].
    pub fn validate(&self) -> Result<()> {
        check_positive("truck.curb_mass_kg", self.curb_mass_kg)?;
        check_positive("truck.wheelbase_m", self.wheelbase_m)?;
        self.limits.validate()?;
        if self.rear_axles.len() > rear_group::MAX_REAR_AXLES {
            return Err(crate::Error::invalid(
                "truck.rear_axles",
                format!(
                    "at most {} further rear axles, got {}",
                    rear_group::MAX_REAR_AXLES,
                    self.rear_axles.len()
                ),
            ));
        }
        let mut xs = vec![self.wheelbase_m];
        for (i, a) in self.rear_axles.iter().enumerate() {
            a.validate(i, &xs)?;
            xs.push(a.x_m);
        }
        check_range(
            "truck.curb_cog_x_m",
            self.curb_cog_x_m,
            0.0,
            self.rear_load_x_m(),
        )?;
        check_positive("truck.curb_cog_height_m", self.curb_cog_height_m)?;
        // a tractor's payload rides on its semitrailer: the platform keys are a rigid's (and a
        // rigid's with a drawbar trailer)
        if !self.is_tractor() {
            check_non_negative("truck.platform_start_x_m", self.platform_start_x_m)?;
            if self.platform_end_x_m.partial_cmp(&self.platform_start_x_m)
                != Some(std::cmp::Ordering::Greater)
            {
                return Err(crate::Error::invalid(
                    "truck.platform_end_x_m",
                    format!(
                        "must be greater than platform_start_x_m ({}), got {}",
                        self.platform_start_x_m, self.platform_end_x_m
                    ),
                ));
            }
            check_positive("truck.payload_capacity_kg", self.payload_capacity_kg)?;
            if let Some(x) = self.liquid_cog_x_m {
                check_range(
                    "truck.liquid_cog_x_m",
                    x,
                    self.platform_start_x_m,
                    self.platform_end_x_m,
                )?;
            }
            check_positive("truck.payload_cog_height_m", self.payload_cog_height_m)?;
        }
        if self.tyres_front == 0 || self.tyres_rear == 0 {
            return Err(crate::Error::invalid(
                "truck.tyres_front/tyres_rear",
                "each axle needs at least one tyre",
            ));
        }
        check_range("truck.toe_front_deg", self.toe_front_deg, -2.0, 2.0)?;
        if let Some(t) = self.toe_rear_deg {
            check_range("truck.toe_rear_deg", t, -2.0, 2.0)?;
        }
        check_positive("truck.cd_a_m2", self.cd_a_m2)?;
        check_range(
            "truck.driveline_rotating_mass_fraction",
            self.driveline_rotating_mass_fraction,
            0.0,
            0.5,
        )?;
        check_non_negative("truck.aux_power_kw", self.aux_power_kw)?;
        let p = &self.powertrain;
        if p.gear_ratios.is_empty() {
            return Err(crate::Error::invalid(
                "truck.powertrain.gear_ratios",
                "needs at least one gear",
            ));
        }
        for (i, r) in p.gear_ratios.iter().enumerate() {
            check_positive(&format!("truck.powertrain.gear_ratios[{i}]"), *r)?;
            if i > 0 && *r >= p.gear_ratios[i - 1] {
                return Err(crate::Error::invalid(
                    "truck.powertrain.gear_ratios",
                    "ratios must fall strictly from first to top gear",
                ));
            }
        }
        check_positive("truck.powertrain.final_drive_ratio", p.final_drive_ratio)?;
        check_range(
            "truck.powertrain.gearbox_efficiency",
            p.gearbox_efficiency,
            0.5,
            1.0,
        )?;
        check_range(
            "truck.powertrain.direct_gear_efficiency",
            p.direct_gear_efficiency,
            0.5,
            1.0,
        )?;
        check_range(
            "truck.powertrain.final_drive_efficiency",
            p.final_drive_efficiency,
            0.5,
            1.0,
        )?;
        p.shift.validate()?;
        if !p.gear_loss_maps.is_empty() {
            if p.gear_loss_maps.len() != p.gear_ratios.len() {
                return Err(crate::Error::invalid(
                    "truck.powertrain.gear_loss_maps",
                    format!(
                        "needs one map per gear ({} gears), got {}",
                        p.gear_ratios.len(),
                        p.gear_loss_maps.len()
                    ),
                ));
            }
            if p.axle_loss_map.is_none() {
                return Err(crate::Error::invalid(
                    "truck.powertrain.axle_loss_map",
                    "is required with gear_loss_maps",
                ));
            }
        } else if p.axle_loss_map.is_some() {
            return Err(crate::Error::invalid(
                "truck.powertrain.gear_loss_maps",
                "is required with axle_loss_map (one map per gear)",
            ));
        }
        if let Some(r) = &p.retarder {
            check_range("truck.powertrain.retarder.ratio", r.ratio, 0.1, 20.0)?;
            if p.gear_loss_maps.is_empty() {
                return Err(crate::Error::invalid(
                    "truck.powertrain.retarder",
                    "needs gear_loss_maps and axle_loss_map (retarder drag is modelled with loss maps)",
                ));
            }
        }
        if let Some(j) = self.engine.inertia_kg_m2 {
            check_range("truck.engine.inertia_kg_m2", j, 0.0, 50.0)?;
        }
        if self.engine.cylinders == 0 {
            return Err(crate::Error::invalid(
                "truck.engine.cylinders",
                "must be at least 1",
            ));
        }
        check_positive("truck.engine.idle_speed_rpm", self.engine.idle_speed_rpm)?;
        check_positive("truck.engine.displacement_l", self.engine.displacement_l)?;
        if let Some(r) = self.wheel_rolling_radius_mm {
            check_range("truck.wheel_rolling_radius_mm", r, 200.0, 750.0)?;
        }
        if let Some(j) = self.wheel_inertia_kg_m2 {
            check_range("truck.wheel_inertia_kg_m2", j, 0.0, 200.0)?;
        }
        if let Some(m) = self.curb_tyre_mass_kg {
            check_range("truck.curb_tyre_mass_kg", m, 0.0, 300.0)?;
        }
        if let Some(n) = self.launch_engine_speed_rpm {
            check_range(
                "truck.launch_engine_speed_rpm",
                n,
                self.engine.idle_speed_rpm,
                4_000.0,
            )?;
        }
        self.packaging.front.validate_at("truck.packaging.front")?;
        self.packaging.rear.validate_at("truck.packaging.rear")?;
        self.compliance.validate()?;
        self.ride.validate()?;
        if let Some(st) = &self.semitrailer {
            st.validate(self.wheelbase_m)?;
        }
        Ok(())
    }

    /// Whether the truck is a tractor (a semitrailer on its fifth wheel carries the payload).
    pub fn is_tractor(&self) -> bool {
        self.semitrailer
            .as_ref()
            .is_some_and(|s| s.coupling == Coupling::FifthWheel)
    }

    /// Payload capacity \[kg\]: a tractor's semitrailer's, a rigid's platform's, plus a drawbar
    /// trailer's load space.
    pub fn payload_capacity(&self) -> f64 {
        match &self.semitrailer {
            Some(s) if s.coupling == Coupling::FifthWheel => s.payload_capacity_kg,
            Some(s) => self.payload_capacity_kg + s.payload_capacity_kg,
            None => self.payload_capacity_kg,
        }
    }

    /// The rear group, drive axle first (at `wheelbase_m`, `tyres_rear`, permitted
    /// `limits.rear_axle_kg`), with each axle's share of the group's load.
    pub fn rear_group(&self) -> Vec<RearAxle> {
        self.rear_group_lifted(false)
    }

    /// [`TruckSpec::rear_group`] with every liftable axle lifted (`lift = true`; without it only
    /// the axles the file lifts): the lifted axles' shares go to the others.
    pub fn rear_group_lifted(&self, lift: bool) -> Vec<RearAxle> {
        let mut v = vec![RearAxle {
            x_m: self.wheelbase_m,
            tyres: self.tyres_rear,
            driven: true,
            liftable: false,
            lifted: false,
            permitted_kg: self.limits.rear_axle_kg,
            share: 1.0,
        }];
        if self.rear_axles.is_empty() {
            return v;
        }
        v.extend(self.rear_axles.iter().map(|a| RearAxle {
            x_m: a.x_m,
            tyres: a.tyres,
            driven: a.driven,
            liftable: a.liftable,
            lifted: a.lifted || (lift && a.liftable),
            permitted_kg: a.permitted_kg,
            share: 0.0,
        }));
        let permitted: Vec<f64> = v.iter().map(|a| a.permitted_kg).collect();
        let lifted: Vec<bool> = v.iter().map(|a| a.lifted).collect();
        for (a, s) in v
            .iter_mut()
            .zip(rear_group::load_shares(&permitted, &lifted))
        {
            a.share = s;
        }
        v
    }

    /// Whether the rear group has a liftable axle that the file does not already lift.
    pub fn has_liftable_axle(&self) -> bool {
        self.rear_axles.iter().any(|a| a.liftable && !a.lifted)
    }

    /// Load centre of the rear group behind the front axle \[m\] (the rigid's statics use it
    /// for the wheelbase): `wheelbase_m` for a 4x2.
    pub fn rear_load_x_m(&self) -> f64 {
        if self.rear_axles.is_empty() {
            return self.wheelbase_m;
        }
        let g = self.rear_group();
        let x: Vec<f64> = g.iter().map(|a| a.x_m).collect();
        let s: Vec<f64> = g.iter().map(|a| a.share).collect();
        rear_group::load_centre_m(&x, &s)
    }

    /// Number of tyres on the rear group's axles that run on the road (`tyres_rear` for a
    /// 4x2; a lifted axle's tyres do not count).
    pub fn tyres_rear_group(&self) -> u32 {
        self.tyres_rear
            + self
                .rear_axles
                .iter()
                .filter(|a| !a.lifted)
                .map(|a| a.tyres)
                .sum::<u32>()
    }

    /// Number of tyres on the semitrailer (0 without one).
    pub fn tyres_trailer(&self) -> u32 {
        self.semitrailer.as_ref().map_or(0, |s| s.tyres())
    }

    /// The driver model's wheel: (rolling radius \[m\], inertia per wheel [kg·m²]).
    pub fn planning_wheel(&self) -> (f64, f64) {
        let r = match self.wheel_rolling_radius_mm {
            Some(r) => r / 1000.0,
            None => {
                // the fallback size is a constant that parses
                let d = crate::tyre::parse_tyre_size(DEFAULT_WHEEL_SIZE)
                    .map(|z| z.diameter_mm)
                    .unwrap_or(1012.5);
                crate::tyre::vecto_rolling_radius_m(d)
            }
        };
        (
            r,
            self.wheel_inertia_kg_m2
                .unwrap_or(crate::tyre::DEFAULT_WHEEL_INERTIA_KG_M2),
        )
    }

    /// Rear toe \[deg\]: the given value or front toe / 4 (thesis).
    pub fn toe_rear(&self) -> f64 {
        self.toe_rear_deg.unwrap_or(self.toe_front_deg / 4.0)
    }

    /// Centre of gravity of `payload_kg` behind the front axle \[m\] for the load type.
    pub fn payload_cog_x_m(&self, payload_kg: f64, load: LoadType) -> f64 {
        payload_cog_x_m(
            self.platform_start_x_m,
            self.platform_end_x_m,
            self.payload_capacity_kg,
            self.liquid_cog_x_m,
            payload_kg,
            load,
        )
    }

    /// Static axle loads and the combined centre of gravity for a payload (thesis 3.1.1); with
    /// a semitrailer, the payload rides on it and the kingpin load sits on the fifth wheel
    /// ([`semitrailer`] module docs), or VECTO's fixed shares split the total when the
    /// semitrailer asks for them.
    pub fn axle_loads(&self, payload_kg: f64, load: LoadType) -> AxleLoads {
        match &self.semitrailer {
            None => self.rigid_axle_loads(payload_kg, load),
            Some(st) if st.coupling == Coupling::Drawbar => {
                // both filled to the same fraction of their capacities (module docs)
                let c1 = self.payload_capacity_kg;
                let p1 = payload_kg * c1 / (c1 + st.payload_capacity_kg);
                let truck = self.rigid_axle_loads(p1, load);
                let tr = st.loads(payload_kg - p1, load);
                AxleLoads {
                    mass_kg: truck.mass_kg + tr.mass_kg,
                    trailer_n: tr.axles_n,
                    trailer: Some(tr),
                    ..truck
                }
            }
            Some(st) => {
                let tr = st.loads(payload_kg, load);
                let m1 = self.curb_mass_kg;
                let xk = st.fifth_wheel_x_m;
                let (front, rear, trailer) = match st.axle_shares {
                    Some(s) => {
                        let w = (m1 + tr.mass_kg) * G;
                        (s.steer * w, s.drive * w, s.trailer * w)
                    }
                    None => {
                        let rear =
                            (m1 * G * self.curb_cog_x_m + tr.kingpin_n * xk) / self.rear_load_x_m();
                        (m1 * G + tr.kingpin_n - rear, rear, tr.axles_n)
                    }
                };
                AxleLoads {
                    mass_kg: m1 + tr.mass_kg,
                    cog_x_m: self.curb_cog_x_m,
                    cog_height_m: self.curb_cog_height_m,
                    front_n: front,
                    rear_n: rear,
                    trailer_n: trailer,
                    trailer: Some(tr),
                }
            }
        }
    }

    fn rigid_axle_loads(&self, payload_kg: f64, load: LoadType) -> AxleLoads {
        let m = self.curb_mass_kg + payload_kg;
        let xp = self.payload_cog_x_m(payload_kg, load);
        let x = (self.curb_mass_kg * self.curb_cog_x_m + payload_kg * xp) / m;
        let h = (self.curb_mass_kg * self.curb_cog_height_m
            + payload_kg * self.payload_cog_height_m)
            / m;
        let rear = m * G * x / self.rear_load_x_m();
        AxleLoads {
            mass_kg: m,
            cog_x_m: x,
            cog_height_m: h,
            front_n: m * G - rear,
            rear_n: rear,
            trailer_n: 0.0,
            trailer: None,
        }
    }
}

/// Centre of gravity \[m\] of `payload_kg` \[kg\] on a load space from `start_x_m` to `end_x_m`
/// that takes `capacity_kg` \[kg\] (thesis 3.1.1, Figure 10): a liquid load at `liquid_x_m`
/// (default the middle), a solid load stacked from the front, its length growing with the amount.
pub fn payload_cog_x_m(
    start_x_m: f64,
    end_x_m: f64,
    capacity_kg: f64,
    liquid_x_m: Option<f64>,
    payload_kg: f64,
    load: LoadType,
) -> f64 {
    match load {
        LoadType::Liquid => liquid_x_m.unwrap_or(0.5 * (start_x_m + end_x_m)),
        LoadType::Solid => {
            let frac = (payload_kg / capacity_kg).clamp(0.0, 1.0);
            let len = frac * (end_x_m - start_x_m);
            start_x_m + 0.5 * len
        }
    }
}

/// Static axle loads of a loaded truck on level ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxleLoads {
    /// Total mass (with a semitrailer: the combination's) \[kg\].
    pub mass_kg: f64,
    /// Centre of gravity behind the front axle \[m\] (with a semitrailer: the tractor's own).
    pub cog_x_m: f64,
    /// Centre-of-gravity height \[m\] (with a semitrailer: the tractor's own).
    pub cog_height_m: f64,
    /// Front (steer) axle load \[N\].
    pub front_n: f64,
    /// Rear (drive) axle load \[N\] (with a semitrailer: including the kingpin's share); with
    /// further rear axles the whole rear group's load (split by [`TruckSpec::rear_group`]'s
    /// shares).
    pub rear_n: f64,
    /// Semitrailer axle-group load \[N\] (0 without one).
    pub trailer_n: f64,
    /// The semitrailer's own statics (mass, CoG, kingpin load), if there is one.
    pub trailer: Option<TrailerLoads>,
}

impl AxleLoads {
    /// The tractor's (or rigid's) own mass \[kg\]: the total less the semitrailer's.
    pub fn tractor_mass_kg(&self) -> f64 {
        self.mass_kg - self.trailer.map_or(0.0, |t| t.mass_kg)
    }
}

/// A validated truck: a [`TruckSpec`] checked once, with its engine loaded into memory. Tables
/// that depend only on the truck (the driveline, the tabulated fuel-optimal gear choice and the
/// traction limit) are built on first use and shared by every compile, clone and thread.
/// Read its inputs through `Deref` (`truck.wheelbase_m`).
#[derive(Debug, Clone)]
pub struct Truck {
    spec: TruckSpec,
    engine: std::sync::Arc<Engine>,
    losses: Option<std::sync::Arc<losses::DrivelineLosses>>,
    tables: std::sync::Arc<std::sync::OnceLock<std::sync::Arc<TruckTables>>>,
}

/// What depends only on the truck, built once per truck (see [`Truck::tables`]).
#[derive(Debug)]
pub struct TruckTables {
    /// Gearbox and engine operating-point logic.
    pub driveline: driveline::Driveline,
    /// The tabulated fuel-optimal choice (fuel-optimal strategy only).
    pub optimal: Option<driveline::OptimalTable>,
    /// Maximum tractive force at the planning wheel \[N\] vs speed [m/s]: best gear at full load.
    pub max_traction: Curve,
    /// The VECTO AMT shifter in its initial state (the `vecto-amt` strategy only; each run
    /// starts from a clone).
    pub amt: Option<shift_polygon::AmtShifter>,
}

impl std::ops::Deref for Truck {
    type Target = TruckSpec;
    fn deref(&self) -> &TruckSpec {
        &self.spec
    }
}

impl PartialEq for Truck {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec && std::sync::Arc::ptr_eq(&self.engine, &other.engine)
    }
}

impl Serialize for Truck {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.spec.serialize(s)
    }
}

impl Truck {
    /// Check `spec` once and join it with its loaded engine (see `formats::load`).
    pub fn new(spec: TruckSpec, engine: std::sync::Arc<Engine>) -> Result<Self> {
        Self::with_losses(spec, engine, None)
    }

    /// Check `spec` once and join it with its loaded engine and the loss maps its powertrain
    /// names (`None` for a truck without them; see `formats::load`).
    pub fn with_losses(
        spec: TruckSpec,
        engine: std::sync::Arc<Engine>,
        losses: Option<std::sync::Arc<losses::DrivelineLosses>>,
    ) -> Result<Self> {
        spec.validate()?;
        let wanted = !spec.powertrain.gear_loss_maps.is_empty();
        match &losses {
            Some(l) if l.gears.len() != spec.powertrain.gear_ratios.len() => {
                return Err(crate::Error::invalid(
                    "truck.powertrain.gear_loss_maps",
                    format!(
                        "needs one map per gear ({} gears), got {}",
                        spec.powertrain.gear_ratios.len(),
                        l.gears.len()
                    ),
                ));
            }
            Some(_) if !wanted => {
                return Err(crate::Error::invalid(
                    "truck.powertrain.gear_loss_maps",
                    "loss maps given for a truck that names none",
                ));
            }
            None if wanted => {
                return Err(crate::Error::invalid(
                    "truck.powertrain.gear_loss_maps",
                    "the loss maps were not loaded (load the truck through formats::Loader)",
                ));
            }
            _ => {}
        }
        Ok(Truck {
            spec,
            engine,
            losses,
            tables: Default::default(),
        })
    }

    /// The same engine and truck-only tables with another spec (for sweeps over truck inputs);
    /// the tables are rebuilt only when the powertrain, auxiliaries or planning wheel change.
    pub fn with_spec(&self, spec: TruckSpec) -> Result<Self> {
        spec.validate()?;
        let same_tables = spec.powertrain == self.spec.powertrain
            && spec.aux_power_kw == self.spec.aux_power_kw
            && spec.engine == self.spec.engine
            && spec.planning_wheel() == self.spec.planning_wheel();
        Ok(Truck {
            spec,
            engine: self.engine.clone(),
            losses: self.losses.clone(),
            tables: if same_tables {
                self.tables.clone()
            } else {
                Default::default()
            },
        })
    }

    /// The inputs as given.
    pub fn spec(&self) -> &TruckSpec {
        &self.spec
    }

    /// The engine.
    pub fn engine(&self) -> &std::sync::Arc<Engine> {
        &self.engine
    }

    /// The truck-only tables, built on first use (a few ms) and then shared.
    pub fn tables(&self) -> Result<std::sync::Arc<TruckTables>> {
        if let Some(t) = self.tables.get() {
            return Ok(t.clone());
        }
        let mut driveline = driveline::Driveline::new(
            (*self.engine).clone(),
            &self.spec.powertrain,
            self.spec.aux_power_kw * 1000.0,
        )
        .with_engine_inertia(self.spec.engine.inertia_kg_m2.unwrap_or(0.0));
        if let Some(l) = &self.losses {
            driveline = driveline.with_losses(l.clone());
        }
        // The table holds steady-state points; an engine inertia reflected per gear depends on
        // the acceleration too, so then the loop chooses the gear directly at every step.
        let optimal = match self.spec.powertrain.shift.strategy {
            ShiftStrategy::FuelOptimal if driveline.engine_inertia_kg_m2() == 0.0 => {
                Some(driveline::OptimalTable::new(&driveline))
            }
            _ => None,
        };
        let max_traction =
            max_traction_curve(&self.spec, &self.engine, self.spec.planning_wheel().0)?;
        let amt = match self.spec.powertrain.shift.strategy {
            ShiftStrategy::VectoAmt => {
                let p = &self.spec.powertrain;
                let polygons = shift_polygon::ShiftPolygons::declaration(
                    &self.engine,
                    &p.gear_ratios,
                    p.final_drive_ratio,
                    self.spec.planning_wheel().0,
                    &[],
                )?;
                Some(shift_polygon::AmtShifter::new(
                    polygons,
                    {
                        let d = shift_polygon::AmtSettings::default();
                        shift_polygon::AmtSettings {
                            traction_interruption_s: p
                                .shift
                                .traction_interruption_s
                                .unwrap_or(d.traction_interruption_s),
                            ..d
                        }
                    },
                    shift_polygon::EngineSpeeds::of(&self.engine)?,
                )?)
            }
            _ => None,
        };
        let t = std::sync::Arc::new(TruckTables {
            driveline,
            optimal,
            max_traction,
            amt,
        });
        Ok(self.tables.get_or_init(|| t).clone())
    }
}

/// Maximum tractive force at the wheels \[N\] vs speed [m/s] (0–40 m/s every 0.2 m/s): the best
/// gear at full load, with the driveline's efficiency.
pub fn max_traction_curve(truck: &TruckSpec, engine: &Engine, radius_m: f64) -> Result<Curve> {
    let p = &truck.powertrain;
    let mut v = Vec::with_capacity(201);
    let mut f = Vec::with_capacity(201);
    for k in 0..=200 {
        let vk = k as f64 * 0.2;
        let mut best = 0.0f64;
        for g in 0..p.gear_ratios.len() {
            let i = p.gear_ratios[g] * p.final_drive_ratio;
            let n_shaft = crate::units::radps_to_rpm(vk / radius_m * i);
            if n_shaft > engine.max_speed_rpm {
                continue;
            }
            let n = n_shaft.max(engine.idle_speed_rpm);
            best = best.max(engine.full_load_nm(n) * i * p.efficiency(g) / radius_m);
        }
        v.push(vk);
        f.push(best);
    }
    Curve::new("max traction", v, f)
}
