//! Missions: the road profile, the driver (a feasible speed trace), roughness, climate, economics
//! and requirements — the operating environment `p` of docs/MODEL.md §1.

pub mod driver;
pub mod economics;
pub mod lookahead;
pub mod road;

use crate::error::{Error, Result, check_positive, check_range};
use crate::truck::LoadType;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

pub use driver::{AccelLimits, Cycle, DriverModel, DriverSettings};
pub use economics::Economics;
pub use road::RoadProfile;

/// Which speed(s) the ride-comfort constraint is evaluated at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RideSpeed {
    /// The drive's time-weighted speed histogram.
    #[default]
    Histogram,
    /// The mean moving speed.
    Mean,
}

/// What the truck must still do (docs/MODEL.md §1, constraints 2–4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Requirements {
    /// Grade the loaded truck must be able to start on [%].
    pub startability_grade_pct: f64,
    /// Lowest acceptable understeer gradient [deg/g].
    pub handling_min_deg_per_g: f64,
    /// Highest acceptable understeer gradient [deg/g].
    pub handling_max_deg_per_g: f64,
    /// Highest acceptable Wk-weighted seat r.m.s. acceleration [m/s²] (EU 2002/44/EC action value).
    pub comfort_limit_m_s2: f64,
}

impl Default for Requirements {
    fn default() -> Self {
        Requirements {
            startability_grade_pct: 12.0,
            handling_min_deg_per_g: 0.0,
            handling_max_deg_per_g: 15.0,
            comfort_limit_m_s2: 0.5,
        }
    }
}

/// A mission as written in its TOML file: road, load, environment, economics, requirements and
/// driver settings. Checked once into a [`Mission`] by [`Mission::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Name for reports.
    pub name: String,
    /// Road: `embedded:longhaul`, `embedded:regional`, `embedded:urban`, or a path to a `.vdri`
    /// or road `.csv` (resolved relative to the mission file).
    pub road: String,
    /// Payload \[kg\].
    pub payload_kg: f64,
    /// How the payload sits (`liquid` or `solid`).
    #[serde(default)]
    pub load_type: LoadType,
    /// Drive the whole road at this constant speed [km/h] instead of the profile (thesis Fig 17).
    #[serde(default)]
    pub constant_speed_kmh: Option<f64>,
    /// Factor on road height, i.e. on every grade (thesis Table 6).
    #[serde(default = "one")]
    pub road_height_scale: f64,
    /// Road roughness: `good`, `normal`, `bad`, `very-bad` or Φ0 in m³ as a number string.
    #[serde(default = "default_roughness")]
    pub roughness: String,
    /// Lateral acceleration r.m.s. [m/s²] from curves and manoeuvres, used for the tyres'
    /// lateral slip (wear) where the road profile has no curvature (VECTO cycles have none).
    /// Real steer-tyre wear is dominated by cornering, which a straight road cannot show; the
    /// default 0.3 m/s² is an assumption (a 1000 m highway curve at 85 km/h is 0.56 m/s²,
    /// most of a route is straight). 0 gives the thesis's straight road.
    #[serde(default = "default_lateral")]
    pub lateral_accel_rms_m_s2: f64,
    /// Road PSD waviness w [-] (Φ(Ω) = Φ0·Ω^−w, Ω0 = 1 rad/m).
    #[serde(default = "two")]
    pub waviness: f64,
    /// Road surface for the startability friction: `dry` or `wet`.
    #[serde(default)]
    pub surface: crate::tyre::stiffness::Surface,
    /// Speed for the ride-comfort constraint: `histogram` (the drive's time-weighted speed
    /// histogram, 5 km/h bins, standstill excluded; a_w² is the time-weighted mean) or `mean`
    /// (the mean moving speed).
    #[serde(default)]
    pub ride_speed: RideSpeed,
    /// Ambient temperature [°C].
    #[serde(default = "default_ambient")]
    pub ambient_temp_c: f64,
    /// Air density [kg/m³] (VECTO uses 1.188).
    #[serde(default = "default_air")]
    pub air_density_kg_m3: f64,
    /// Money and fuel.
    #[serde(default)]
    pub economics: Economics,
    /// Requirements for the constraints.
    #[serde(default)]
    pub requirements: Requirements,
    /// Driver model settings.
    #[serde(default)]
    pub driver: DriverSettings,
}

fn one() -> f64 {
    1.0
}
fn two() -> f64 {
    2.0
}
fn default_roughness() -> String {
    "good".into()
}
fn default_lateral() -> f64 {
    0.3
}
fn default_ambient() -> f64 {
    20.0
}
fn default_air() -> f64 {
    1.188
}

impl MissionSpec {
    /// A mission on `road` (`embedded:NAME` or a path) at `payload_kg` \[kg\] with every other
    /// key at its default (as a TOML file with only these three keys).
    pub fn new(name: &str, road: &str, payload_kg: f64) -> Self {
        MissionSpec {
            name: name.to_string(),
            road: road.to_string(),
            payload_kg,
            load_type: LoadType::default(),
            constant_speed_kmh: None,
            road_height_scale: one(),
            roughness: default_roughness(),
            lateral_accel_rms_m_s2: default_lateral(),
            waviness: two(),
            surface: Default::default(),
            ride_speed: RideSpeed::default(),
            ambient_temp_c: default_ambient(),
            air_density_kg_m3: default_air(),
            economics: Economics::default(),
            requirements: Requirements::default(),
            driver: DriverSettings::default(),
        }
    }

    /// Validate every field once (the road itself is validated when it is read).
    pub fn validate(&self) -> Result<()> {
        check_range("mission.payload_kg", self.payload_kg, 0.0, 1.0e5)?;
        if let Some(v) = self.constant_speed_kmh {
            check_range("mission.constant_speed_kmh", v, 5.0, 130.0)?;
        }
        check_range(
            "mission.road_height_scale",
            self.road_height_scale,
            0.0,
            10.0,
        )?;
        check_range("mission.waviness", self.waviness, 1.0, 4.0)?;
        check_range(
            "mission.lateral_accel_rms_m_s2",
            self.lateral_accel_rms_m_s2,
            0.0,
            5.0,
        )?;
        check_range("mission.ambient_temp_c", self.ambient_temp_c, -50.0, 60.0)?;
        check_positive("mission.air_density_kg_m3", self.air_density_kg_m3)?;
        self.economics.validate_at("mission.economics")?;
        let r = &self.requirements;
        check_range(
            "mission.requirements.startability_grade_pct",
            r.startability_grade_pct,
            0.0,
            100.0,
        )?;
        if r.handling_min_deg_per_g
            .partial_cmp(&r.handling_max_deg_per_g)
            != Some(std::cmp::Ordering::Less)
        {
            return Err(Error::invalid(
                "mission.requirements.handling_min_deg_per_g",
                "must be below handling_max_deg_per_g",
            ));
        }
        check_positive(
            "mission.requirements.comfort_limit_m_s2",
            r.comfort_limit_m_s2,
        )?;
        self.driver.validate()?;
        parse_roughness(&self.roughness)?;
        Ok(())
    }
}

/// The road roughness of a mission's `roughness` key: Φ0 [m³] at Ω0 = 1 rad/m.
fn parse_roughness(s: &str) -> Result<f64> {
    road::roughness_phi0_m3(s).map_err(|e| match e {
        Error::Invalid { message, .. } => Error::invalid("mission.roughness", message),
        e => e,
    })
}

/// A validated mission: a [`MissionSpec`] checked once, with its road profile and the driver's
/// acceleration limits loaded into memory and its roughness parsed. Read its inputs through
/// `Deref` (`mission.payload_kg`).
#[derive(Debug, Clone)]
pub struct Mission {
    spec: MissionSpec,
    road: Arc<RoadProfile>,
    limits: Arc<AccelLimits>,
    phi0_m3: f64,
    derived: Arc<RoadCache>,
}

/// What the evaluation derives from a loaded road alone: computed once per road and shared by
/// the missions on it — those made with [`Mission::with_spec`], and those a
/// [`crate::formats::load::Loader`] makes for the same road file — so a payload or price sweep
/// does not walk the road's rows again.
#[derive(Debug)]
pub struct RoadCache {
    /// The road it belongs to (a mission on another road does not use it).
    road: Arc<RoadProfile>,
    /// Whether any row has a curvature.
    curved: bool,
    /// The road on the fine grid, per (step \[m\], height scale) bit patterns; the most recent
    /// few kept.
    grids: std::sync::Mutex<Vec<GridEntry>>,
}

/// A resampled road and its key: the (step \[m\], height scale) bit patterns.
type GridEntry = ((u64, u64), Arc<driver::RoadGrid>);

/// How many resampled grids a road keeps (sweeps over the step or the height scale).
const ROAD_GRIDS_KEPT: usize = 8;

impl RoadCache {
    /// An empty cache for `road` (its curvature flag taken now, grids on first use).
    pub fn new(road: &Arc<RoadProfile>) -> Self {
        RoadCache {
            road: road.clone(),
            curved: road.curvature_per_m.iter().any(|k| *k != 0.0),
            grids: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl std::ops::Deref for Mission {
    type Target = MissionSpec;
    fn deref(&self) -> &MissionSpec {
        &self.spec
    }
}

impl PartialEq for Mission {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec && *self.road == *other.road
    }
}

impl Serialize for Mission {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.spec.serialize(s)
    }
}

impl Mission {
    /// Check `spec` once and join it with its loaded road and acceleration limits (see
    /// `formats::load`).
    pub fn new(
        spec: MissionSpec,
        road: Arc<RoadProfile>,
        limits: Arc<AccelLimits>,
    ) -> Result<Self> {
        let derived = Arc::new(RoadCache::new(&road));
        Self::with_cache(spec, road, limits, derived)
    }

    /// [`Mission::new`] sharing `cache` (the road's derived data) with the other missions on
    /// the same road; a cache made for another road is not used.
    pub fn with_cache(
        spec: MissionSpec,
        road: Arc<RoadProfile>,
        limits: Arc<AccelLimits>,
        cache: Arc<RoadCache>,
    ) -> Result<Self> {
        let derived = if Arc::ptr_eq(&cache.road, &road) {
            cache
        } else {
            Arc::new(RoadCache::new(&road))
        };
        spec.validate()?;
        let phi0_m3 = parse_roughness(&spec.roughness)?;
        Ok(Mission {
            spec,
            road,
            limits,
            phi0_m3,
            derived,
        })
    }

    /// The same road and limits with another spec (for sweeps over mission inputs). The spec's
    /// `road` and `driver.acceleration_limits` must name the same files (otherwise load anew).
    pub fn with_spec(&self, spec: MissionSpec) -> Result<Self> {
        if spec.road != self.spec.road {
            return Err(Error::invalid(
                "mission.road",
                "a different road must be loaded (formats::load), not swapped into a mission",
            ));
        }
        if spec.driver.acceleration_limits != self.spec.driver.acceleration_limits {
            return Err(Error::invalid(
                "mission.driver.acceleration_limits",
                "different limits must be loaded (formats::load), not swapped into a mission",
            ));
        }
        Mission::with_cache(
            spec,
            self.road.clone(),
            self.limits.clone(),
            self.derived.clone(),
        )
    }

    /// Whether the road has curvature on any row.
    pub fn road_is_curved(&self) -> bool {
        self.derived.curved
    }

    /// The road resampled on this mission's fine grid (`driver.step_m`, `road_height_scale`),
    /// computed on first use and shared with the missions on the same road.
    pub fn road_grid(&self) -> Result<Arc<driver::RoadGrid>> {
        let key = (
            self.spec.driver.step_m.to_bits(),
            self.spec.road_height_scale.to_bits(),
        );
        // resampled under the lock: threads compiling on the same road at once wait for one
        let mut grids = self
            .derived
            .grids
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, g)) = grids.iter().find(|(k, _)| *k == key) {
            return Ok(g.clone());
        }
        let g = Arc::new(driver::resample(
            &self.road,
            self.spec.driver.step_m,
            self.spec.road_height_scale,
        )?);
        if grids.len() >= ROAD_GRIDS_KEPT {
            grids.remove(0);
        }
        grids.push((key, g.clone()));
        Ok(g)
    }

    /// The inputs as given.
    pub fn spec(&self) -> &MissionSpec {
        &self.spec
    }

    /// The road profile.
    pub fn road(&self) -> &Arc<RoadProfile> {
        &self.road
    }

    /// The driver's acceleration limits.
    pub fn limits(&self) -> &Arc<AccelLimits> {
        &self.limits
    }

    /// Road roughness Φ0 \[m³\] at Ω0 = 1 rad/m (from `roughness`).
    pub fn phi0_m3(&self) -> f64 {
        self.phi0_m3
    }
}
