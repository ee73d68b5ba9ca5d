//! The loading layer: the only place that reads files. Specs ([`TruckSpec`], [`TyreSpec`],
//! [`MissionSpec`]) come from TOML; the files they name (roads, engine maps, acceleration limits,
//! RRC samples) are read and parsed here into memory, and joined with the specs into the
//! validated [`Truck`], [`Mission`] and [`Fitment`] that the model computes with.
//!
//! A [`Loader`] caches what it has read (by file name, for the lifetime of the loader), so a
//! study that builds many scenarios from the same files reads and parses each file once, fits an
//! RRC surrogate once per sample set, and builds the truck-only tables once per truck.
//! [`Loader::shared`] is a process-wide loader for the one-call [`crate::evaluate`]; it caches
//! user files by name, length and modification time, so an edited file is read again.

use crate::error::{Error, Result};
use crate::mission::driver::AccelLimits;
use crate::mission::{Mission, MissionSpec, RoadProfile};
use crate::truck::{Curve, Engine, EngineData, EngineSpec, Truck, TruckSpec};
use crate::tyre::rrc_surrogate::RrcSurrogate;
use crate::tyre::{Fitment, FitmentSpec, RrcSetup, TyreSpec};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use super::embedded::{embedded, embedded_str, road_display_name};

/// Read a file to bytes, mapping failures to [`Error::Io`] (the one read helper).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Read a UTF-8 text file.
pub fn read_text(path: &Path) -> Result<String> {
    let b = read_bytes(path)?;
    String::from_utf8(b).map_err(|_| Error::parse(path.display().to_string(), 0, "not UTF-8 text"))
}

/// Write `bytes` to `path` atomically (the one atomic writer): into a temporary file beside it,
/// then renamed over it, so a reader sees the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write as _;
    let io = |e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Parse a TOML document into `T`, with errors naming the file, line and field.
pub fn from_toml<T: serde::de::DeserializeOwned>(text: &str, source: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
            .unwrap_or(0);
        let msg = e.message().replace('\n', " ");
        Error::parse(source, line, msg)
    })
}

#[derive(Deserialize)]
struct TyreList {
    tyre: Vec<TyreSpec>,
}

/// Parse a tyre file: either one tyre (top-level keys) or a list of `[[tyre]]` tables.
pub fn parse_tyres(text: &str, source: &str) -> Result<Vec<TyreSpec>> {
    if text.contains("[[tyre]]") {
        let l: TyreList = from_toml(text, source)?;
        if l.tyre.is_empty() {
            return Err(Error::parse(source, 0, "no [[tyre]] tables"));
        }
        Ok(l.tyre)
    } else {
        Ok(vec![from_toml(text, source)?])
    }
}

/// The default truck (`data/truck.toml`).
pub fn default_truck() -> Result<TruckSpec> {
    from_toml(embedded_str("truck.toml")?, "embedded:truck.toml")
}

/// The default tyres: the thesis's three (`data/tyres.toml`).
pub fn default_tyres() -> Result<Vec<TyreSpec>> {
    parse_tyres(embedded_str("tyres.toml")?, "embedded:tyres.toml")
}

/// The default missions: LongHaul (highway) and RegionalDelivery (regional), full liquid load.
pub fn default_missions() -> Result<Vec<MissionSpec>> {
    Ok(vec![
        from_toml(embedded_str("longhaul.toml")?, "embedded:longhaul.toml")?,
        from_toml(embedded_str("regional.toml")?, "embedded:regional.toml")?,
    ])
}

/// Make a file reference (not `embedded:…`) relative to the folder of the file naming it.
fn resolve_relative(spec: &mut String, referrer: &Path) {
    if spec.starts_with("embedded:") {
        return;
    }
    let p = Path::new(spec.as_str());
    if let (true, Some(dir)) = (p.is_relative(), referrer.parent()) {
        *spec = dir.join(p).display().to_string();
    }
}

/// Read a truck TOML file; relative engine-file paths are made relative to the file's folder.
pub fn read_truck(path: &Path) -> Result<TruckSpec> {
    let mut t: TruckSpec = from_toml(&read_text(path)?, &path.display().to_string())?;
    for spec in [&mut t.engine.fuel_map, &mut t.engine.full_load_curve] {
        resolve_relative(spec, path);
    }
    Ok(t)
}

/// Read a tyre TOML file (one tyre or a `[[tyre]]` list).
pub fn read_tyres(path: &Path) -> Result<Vec<TyreSpec>> {
    parse_tyres(&read_text(path)?, &path.display().to_string())
}

/// Read a mission TOML file; a relative `road` path is made relative to the file's folder.
pub fn read_mission(path: &Path) -> Result<MissionSpec> {
    let mut m: MissionSpec = from_toml(&read_text(path)?, &path.display().to_string())?;
    resolve_relative(&mut m.road, path);
    resolve_relative(&mut m.driver.acceleration_limits, path);
    Ok(m)
}

/// Parse a road profile from its bytes; `spec` names it (`embedded:NAME` or a path).
fn parse_road(bytes: &[u8], spec: &str) -> Result<RoadProfile> {
    if let Some(name) = spec.strip_prefix("embedded:") {
        let mut r = super::parse_vdri(bytes, spec)?;
        r.name = road_display_name(name).to_string();
        return Ok(r);
    }
    let path = Path::new(spec);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let mut r = match ext.as_str() {
        "vdri" => super::parse_vdri(bytes, spec)?,
        "csv" => super::parse_road_csv(bytes, spec)?,
        _ => {
            return Err(Error::invalid(
                "mission.road",
                format!("{spec}: unknown road format; use a .vdri or .csv file"),
            ));
        }
    };
    r.name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("road")
        .to_string();
    Ok(r)
}

/// The bytes a file reference names: `embedded:NAME` (looked up as `NAME.suffix`) or a path.
fn source_bytes(
    spec: &str,
    embedded_suffix: &str,
    field: &str,
    what: &str,
    hint: &str,
) -> Result<Vec<u8>> {
    if let Some(name) = spec.strip_prefix("embedded:") {
        let key = if embedded_suffix.is_empty() {
            name.to_string()
        } else {
            format!("{name}.{embedded_suffix}")
        };
        embedded(&key).map(<[u8]>::to_vec).ok_or_else(|| {
            Error::invalid(
                field,
                format!("unknown embedded {what} {spec:?}; use {hint} or a file path"),
            )
        })
    } else {
        read_bytes(Path::new(spec))
    }
}

/// Parse the engine of an [`EngineSpec`] from its files.
fn parse_engine(spec: &EngineSpec) -> Result<Engine> {
    let hint = "embedded:vecto-12.7l";
    let mb = source_bytes(&spec.fuel_map, "vmap", "truck.engine", "engine data", hint)?;
    let map = if spec.fuel_map.to_ascii_lowercase().ends_with(".csv") {
        super::parse_fuel_mg_per_stroke_csv(&mb, &spec.fuel_map, spec.cylinders)?
    } else {
        super::parse_vmap(&mb, &spec.fuel_map)?
    };
    let fb = source_bytes(
        &spec.full_load_curve,
        "vfld",
        "truck.engine",
        "engine data",
        hint,
    )?;
    let fl = super::parse_vfld(&fb, &spec.full_load_curve)?;
    Engine::new(
        &EngineData {
            map_speed_rpm: map.speed_rpm,
            map_torque_nm: map.torque_nm,
            map_fuel_g_per_h: map.fuel_g_per_h,
            curve_speed_rpm: fl.speed_rpm,
            full_load_nm: fl.full_load_nm,
            drag_nm: fl.drag_nm,
            idle_speed_rpm: spec.idle_speed_rpm,
        },
        &spec.fuel_map,
    )
}

/// Parse the driver's acceleration limits (`.vacc`).
fn parse_accel_limits(spec: &str) -> Result<AccelLimits> {
    let b = source_bytes(
        spec,
        "vacc",
        "mission.driver.acceleration_limits",
        "acceleration limits",
        "embedded:vecto-truck",
    )?;
    let l = super::parse_vacc(&b, spec)?;
    if l.acc_mps2.first().is_none_or(|a| *a <= 0.0) {
        return Err(Error::invalid(
            format!("{spec}: acc"),
            "the acceleration limit at the lowest speed must be > 0 m/s² (the truck must be able to drive off)",
        ));
    }
    let v: Vec<f64> = l.speed_kmh.iter().map(|v| v / 3.6).collect();
    Ok(AccelLimits {
        acc: Curve::new(spec, v.clone(), l.acc_mps2)?,
        dec: Curve::new(spec, v, l.dec_mps2)?,
    })
}

/// A small cache: key → value, oldest dropped beyond `cap` entries.
#[derive(Debug)]
struct Cache<V> {
    cap: usize,
    entries: Mutex<Vec<(String, V)>>,
}

impl<V: Clone> Cache<V> {
    fn new(cap: usize) -> Self {
        Cache {
            cap,
            entries: Mutex::new(Vec::new()),
        }
    }

    fn get_or(&self, key: &str, make: impl FnOnce() -> Result<V>) -> Result<V> {
        if let Ok(e) = self.entries.lock()
            && let Some((_, v)) = e.iter().find(|(k, _)| k == key)
        {
            return Ok(v.clone());
        }
        let v = make()?;
        if let Ok(mut e) = self.entries.lock() {
            if e.len() >= self.cap {
                e.remove(0);
            }
            e.push((key.to_string(), v.clone()));
        }
        Ok(v)
    }
}

/// A cache key for a file reference: the name, plus length and modification time for files.
fn file_key(spec: &str) -> String {
    if spec.starts_with("embedded:") {
        return spec.to_string();
    }
    match std::fs::metadata(spec) {
        Ok(m) => format!("{spec}\u{0}{}\u{0}{:?}", m.len(), m.modified().ok()),
        Err(_) => spec.to_string(),
    }
}

/// Run-wide RRC options as written (CLI flags, a scenario file): the default model, the policy
/// outside the validity region, and the FEA sample file of the surrogate.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// RRC model for tyres that do not choose one.
    pub rrc_model: crate::tyre::RrcChoice,
    /// What the surrogate does outside its (extended) validity region.
    pub rrc_policy: crate::tyre::rrc_surrogate::OutsidePolicy,
    /// FEA sample CSV for the surrogate; `None`: the shipped reference set.
    pub rrc_samples: Option<String>,
}

/// Reads and caches inputs; see the module docs.
#[derive(Debug)]
pub struct Loader {
    roads: Cache<Arc<RoadProfile>>,
    engines: Cache<Arc<Engine>>,
    limits: Cache<Arc<AccelLimits>>,
    surrogates: Cache<Arc<RrcSurrogate>>,
    trucks: Cache<Truck>,
}

impl Default for Loader {
    fn default() -> Self {
        Loader {
            roads: Cache::new(64),
            engines: Cache::new(16),
            limits: Cache::new(16),
            surrogates: Cache::new(8),
            trucks: Cache::new(32),
        }
    }
}

impl Loader {
    /// A new, empty loader.
    pub fn new() -> Self {
        Self::default()
    }

    /// The process-wide loader (used by [`crate::evaluate`]).
    pub fn shared() -> &'static Loader {
        static L: OnceLock<Loader> = OnceLock::new();
        L.get_or_init(Loader::new)
    }

    /// A road profile: `embedded:NAME`, a `.vdri` or a road `.csv` path.
    pub fn road(&self, spec: &str) -> Result<Arc<RoadProfile>> {
        self.roads.get_or(&file_key(spec), || {
            let bytes = if let Some(name) = spec.strip_prefix("embedded:") {
                embedded(name).map(<[u8]>::to_vec).ok_or_else(|| {
                    Error::invalid(
                        "mission.road",
                        format!("unknown embedded road {name:?}; use embedded:longhaul, embedded:regional, embedded:urban or a file path"),
                    )
                })?
            } else {
                read_bytes(Path::new(spec))?
            };
            Ok(Arc::new(parse_road(&bytes, spec)?))
        })
    }

    /// The engine an [`EngineSpec`] names.
    pub fn engine(&self, spec: &EngineSpec) -> Result<Arc<Engine>> {
        let key = format!(
            "{}\u{0}{}\u{0}{}\u{0}{}",
            file_key(&spec.fuel_map),
            file_key(&spec.full_load_curve),
            spec.cylinders,
            spec.idle_speed_rpm
        );
        self.engines
            .get_or(&key, || Ok(Arc::new(parse_engine(spec)?)))
    }

    /// The driver's acceleration limits (`embedded:vecto-truck` or a `.vacc` path).
    pub fn accel_limits(&self, spec: &str) -> Result<Arc<AccelLimits>> {
        self.limits
            .get_or(&file_key(spec), || Ok(Arc::new(parse_accel_limits(spec)?)))
    }

    /// The RRC surrogate of a sample file (fitted once per file), or the shipped one.
    pub fn surrogate(&self, samples: Option<&str>) -> Result<Arc<RrcSurrogate>> {
        match samples {
            None => crate::tyre::embedded_surrogate(),
            Some(path) => self.surrogates.get_or(&file_key(path), || {
                let text = read_text(Path::new(path))?;
                Ok(Arc::new(RrcSurrogate::from_csv(&text, path)?))
            }),
        }
    }

    /// The RRC setup of run options (the surrogate is fitted only when some tyre may use it:
    /// always for the surrogate model, lazily from the shipped set otherwise).
    pub fn rrc_setup(&self, options: &Options) -> Result<RrcSetup> {
        let surrogate = match &options.rrc_samples {
            Some(p) => Some(self.surrogate(Some(p))?),
            None => None,
        };
        Ok(RrcSetup {
            model: options.rrc_model,
            policy: options.rrc_policy,
            surrogate,
        })
    }

    /// A validated truck with its engine (cached: equal specs share their truck-only tables).
    pub fn truck(&self, spec: &TruckSpec) -> Result<Truck> {
        let key = serde_json::to_string(spec).map_err(|e| Error::Numerical(e.to_string()))?;
        let key = format!(
            "{key}\u{0}{}\u{0}{}",
            file_key(&spec.engine.fuel_map),
            file_key(&spec.engine.full_load_curve)
        );
        self.trucks.get_or(&key, || {
            spec.validate()?;
            Truck::new(spec.clone(), self.engine(&spec.engine)?)
        })
    }

    /// A validated mission with its road and acceleration limits.
    pub fn mission(&self, spec: &MissionSpec) -> Result<Mission> {
        spec.validate()?;
        Mission::new(
            spec.clone(),
            self.road(&spec.road)?,
            self.accel_limits(&spec.driver.acceleration_limits)?,
        )
    }

    /// A validated fitment under the run options.
    pub fn fitment(&self, spec: &FitmentSpec, options: &Options) -> Result<Fitment> {
        Fitment::new(spec, &self.rrc_setup(options)?)
    }
}
