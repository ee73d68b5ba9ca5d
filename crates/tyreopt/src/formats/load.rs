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

/// Read a file to bytes, mapping failures to [`Error::Io`] (the one read helper). Only regular
/// files are read (devices and FIFOs are refused before they are opened for reading), and at
/// most [`crate::limits::MAX_INPUT_BYTES`]: a larger file is an error, not a memory exhaustion.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read as _;
    let limit = crate::limits::MAX_INPUT_BYTES;
    let io = |message: String| Error::Io {
        path: path.display().to_string(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| io(e.to_string()))?;
    if !meta.is_file() {
        return Err(io(
            "not a regular file (devices, FIFOs and folders are not read)".into(),
        ));
    }
    if meta.len() > limit {
        return Err(io(format!(
            "file of {} bytes is larger than the input limit of {limit} bytes",
            meta.len()
        )));
    }
    let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut out = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    f.take(limit + 1)
        .read_to_end(&mut out)
        .map_err(|e| io(e.to_string()))?;
    if out.len() as u64 > limit {
        return Err(io(format!(
            "file is larger than the input limit of {limit} bytes"
        )));
    }
    remember_input(path);
    Ok(out)
}

/// The files read so far by this process (canonical paths, at most 4096), so that writers can
/// refuse to overwrite an input of the same run.
static INPUTS_READ: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn remember_input(path: &Path) {
    if let (Ok(c), Ok(mut v)) = (std::fs::canonicalize(path), INPUTS_READ.lock())
        && !v.contains(&c)
        && v.len() < 4096
    {
        v.push(c);
    }
}

/// Whether `path` names a file this process has read as an input (an [`Error::Io`] for
/// `what`, e.g. `--trace`, if so): outputs must never overwrite their run's inputs.
pub fn refuse_input_overwrite(path: &Path, what: &str) -> Result<()> {
    let Ok(c) = std::fs::canonicalize(path) else {
        return Ok(()); // does not exist yet: not an input
    };
    let is_input = INPUTS_READ.lock().map(|v| v.contains(&c)).unwrap_or(false);
    if is_input {
        return Err(Error::Io {
            path: path.display().to_string(),
            message: format!(
                "{what} would overwrite an input file of this run; choose another output path"
            ),
        });
    }
    Ok(())
}

/// Read a UTF-8 text file; a non-UTF-8 file is an [`Error::Parse`] at the line of its first
/// invalid byte.
pub fn read_text(path: &Path) -> Result<String> {
    let b = read_bytes(path)?;
    utf8_text(b, &path.display().to_string())
}

/// Bytes as UTF-8 text; otherwise an [`Error::Parse`] naming the line of the first invalid byte.
pub fn utf8_text(bytes: Vec<u8>, source: &str) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line = b[..at].iter().filter(|&&c| c == b'\n').count() + 1;
        let col = at
            - b[..at]
                .iter()
                .rposition(|&c| c == b'\n')
                .map_or(0, |i| i + 1)
            + 1;
        Error::parse(
            source,
            line,
            format!(
                "not UTF-8 text: invalid byte 0x{:02x} at column {col}",
                b[at]
            ),
        )
    })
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
    refuse_input_overwrite(path, "the output")?;
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp-{}-{k}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)?;
        // Make the rename itself durable (best effort: not every file system syncs folders).
        if let Ok(d) = std::fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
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

/// The embedded vehicles: (name, embedded file). The first is the default truck.
pub const VEHICLES: &[(&str, &str)] = &[
    ("rigid-18t", "truck.toml"),
    ("rigid-12t", "vehicles/rigid-12t.toml"),
    (
        "tractor-semitrailer-40t",
        "vehicles/tractor-semitrailer-40t.toml",
    ),
    (
        "tractor-6x2-tag-semitrailer",
        "vehicles/tractor-6x2-tag-semitrailer.toml",
    ),
    ("rigid-drawbar-36t", "vehicles/rigid-drawbar-36t.toml"),
];

/// An embedded vehicle by name (see [`VEHICLES`]); an unknown name is an error listing them.
pub fn embedded_vehicle(name: &str) -> Result<TruckSpec> {
    match VEHICLES.iter().find(|(n, _)| *n == name) {
        Some((_, file)) => from_toml(embedded_str(file)?, &format!("embedded:{file}")),
        None => Err(crate::Error::invalid(
            "--vehicle",
            format!(
                "unknown vehicle {name:?}; the embedded vehicles are {}",
                VEHICLES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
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

/// Make a file reference (not `embedded:…`) relative to the folder of the file naming it. Specs
/// hold file names as text, so a folder whose path is not UTF-8 is an error (a lossy name would
/// then read as "not found").
fn resolve_relative(spec: &mut String, referrer: &Path) -> Result<()> {
    if spec.starts_with("embedded:") {
        return Ok(());
    }
    let p = Path::new(spec.as_str());
    if let (true, Some(dir)) = (p.is_relative(), referrer.parent()) {
        let joined = dir.join(p);
        *spec = joined
            .to_str()
            .ok_or_else(|| Error::Io {
                path: referrer.display().to_string(),
                message: "the folder's path is not UTF-8, so relative file names in it cannot be resolved; rename the folder".into(),
            })?
            .to_string();
    }
    Ok(())
}

/// The 1-based line where the dotted `key` (relative to the document, or to the table that
/// starts at `from_line`) is set in a TOML text, else the line of its table header, else
/// `fallback`. A key repeated as a segment (`friction.friction.mu0_dry`) is matched once.
fn toml_key_line(
    text: &str,
    key: &str,
    from_line: usize,
    until_line: usize,
    fallback: usize,
) -> usize {
    let mut want: Vec<&str> = Vec::new();
    for seg in key.split('.') {
        let seg = seg.split('[').next().unwrap_or(seg);
        if want.last() != Some(&seg) {
            want.push(seg);
        }
    }
    let mut table: Vec<String> = Vec::new();
    let mut header_line = None;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        if line_no < from_line || line_no > until_line {
            continue;
        }
        let l = raw.trim();
        if l.starts_with('[') {
            let inner = l.trim_start_matches('[');
            let inner = inner.split(']').next().unwrap_or("");
            table = inner
                .split('.')
                .map(|x| x.trim().trim_matches('"').to_string())
                .collect();
            // Sub-tables of a `[[tyre]]` item (`[tyre.friction]`) are relative to the item.
            if l.starts_with("[tyre.") {
                table.remove(0);
            }
            if line_no == from_line {
                table.clear(); // the [[tyre]] header of the table itself
            }
            if want.len() > 1
                && table.len() + 1 == want.len()
                && table.iter().zip(&want).all(|(a, b)| a == b)
            {
                header_line.get_or_insert(line_no);
            }
            continue;
        }
        let Some((k, _)) = l.split_once('=') else {
            continue;
        };
        let full: Vec<String> = table
            .iter()
            .cloned()
            .chain(k.split('.').map(|x| x.trim().trim_matches('"').to_string()))
            .collect();
        if full.len() == want.len() && full.iter().zip(&want).all(|(a, b)| a == b) {
            return line_no;
        }
    }
    header_line.unwrap_or(fallback)
}

/// An [`Error::Invalid`] of a spec read from `path` as an [`Error::Parse`] at the key's line;
/// `root` is the field prefix that the file does not spell (`truck.`, `mission.`), `what` a
/// label for list items (`tyre[2] "Name"`), `range` the lines of that item.
fn locate(
    e: Error,
    path: &Path,
    text: &str,
    root: &str,
    what: &str,
    range: (usize, usize),
) -> Error {
    match e {
        Error::Invalid { field, message } => {
            let key = field.strip_prefix(root).unwrap_or(&field);
            let line = toml_key_line(text, key, range.0, range.1, range.0.max(1));
            // `friction.friction.mu0_dry` (a check prefixed twice) reads as `friction.mu0_dry`.
            let mut shown: Vec<&str> = Vec::new();
            for seg in field.split('.') {
                if shown.last() != Some(&seg) {
                    shown.push(seg);
                }
            }
            Error::parse(
                path.display().to_string(),
                line,
                format!("{what}key `{}`: {message}", shown.join(".")),
            )
        }
        other => other,
    }
}

/// Check that a file reference of a spec names a readable regular file, so a missing file is
/// reported with the TOML file and key that refer to it.
fn check_reference(spec: &str, written: &str, path: &Path, text: &str, key: &str) -> Result<()> {
    if spec.starts_with("embedded:") {
        return Ok(());
    }
    let problem = match std::fs::metadata(spec) {
        Ok(m) if m.is_file() => return Ok(()),
        Ok(_) => "is not a regular file".to_string(),
        Err(e) => e.to_string(),
    };
    Err(Error::parse(
        path.display().to_string(),
        toml_key_line(text, key, 1, usize::MAX, 0),
        format!("key `{key}`: {written:?}: {problem}"),
    ))
}

/// Read a truck TOML file; relative engine-file paths are made relative to the file's folder.
/// The spec is validated here, so an error names the file, the key's line and the key, and a
/// missing engine file names the key that refers to it.
pub fn read_truck(path: &Path) -> Result<TruckSpec> {
    let text = read_text(path)?;
    let mut t: TruckSpec = from_toml(&text, &path.display().to_string())?;
    let written = (t.engine.fuel_map.clone(), t.engine.full_load_curve.clone());
    for spec in [&mut t.engine.fuel_map, &mut t.engine.full_load_curve] {
        resolve_relative(spec, path)?;
    }
    check_reference(
        &t.engine.fuel_map,
        &written.0,
        path,
        &text,
        "engine.fuel_map",
    )?;
    check_reference(
        &t.engine.full_load_curve,
        &written.1,
        path,
        &text,
        "engine.full_load_curve",
    )?;
    t.validate()
        .map_err(|e| locate(e, path, &text, "truck.", "", (1, usize::MAX)))?;
    Ok(t)
}

/// Read a tyre TOML file (one tyre or a `[[tyre]]` list). Each tyre's values are checked here
/// (everything but the RRC model, which depends on the run's options), so an error names the
/// file, the line, which tyre and the key.
pub fn read_tyres(path: &Path) -> Result<Vec<TyreSpec>> {
    let text = read_text(path)?;
    let tyres = parse_tyres(&text, &path.display().to_string())?;
    // Line ranges of the [[tyre]] tables (the whole file for a single tyre).
    let headers: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[tyre]]"))
        .map(|(i, _)| i + 1)
        .collect();
    for (i, t) in tyres.iter().enumerate() {
        let range = match (headers.get(i), headers.get(i + 1)) {
            (Some(&a), Some(&b)) => (a, b - 1),
            (Some(&a), None) => (a, usize::MAX),
            _ => (1, usize::MAX),
        };
        let what = if tyres.len() > 1 || !headers.is_empty() {
            format!(
                "tyre[{}] \"{}\": ",
                i + 1,
                crate::limits::token(t.name.as_bytes())
            )
        } else {
            String::new()
        };
        check_tyre_values(t).map_err(|e| locate(e, path, &text, "", &what, range))?;
    }
    Ok(tyres)
}

/// The checks of [`crate::tyre::Tyre::new`] that do not depend on the RRC setup.
fn check_tyre_values(t: &TyreSpec) -> Result<()> {
    t.geometry()?;
    t.wear.validate_at("wear")?;
    t.temperature.validate_at("temperature")?;
    crate::error::at("cornering", t.cornering.validate())?;
    crate::error::at("friction", t.friction.validate())
}

/// Read a mission TOML file; a relative `road` path is made relative to the file's folder. The
/// spec is validated here (errors name the file, line and key), and a missing road or
/// acceleration file names the key that refers to it.
pub fn read_mission(path: &Path) -> Result<MissionSpec> {
    let text = read_text(path)?;
    let mut m: MissionSpec = from_toml(&text, &path.display().to_string())?;
    let written = (m.road.clone(), m.driver.acceleration_limits.clone());
    resolve_relative(&mut m.road, path)?;
    resolve_relative(&mut m.driver.acceleration_limits, path)?;
    check_reference(&m.road, &written.0, path, &text, "road")?;
    check_reference(
        &m.driver.acceleration_limits,
        &written.1,
        path,
        &text,
        "driver.acceleration_limits",
    )?;
    m.validate()
        .map_err(|e| locate(e, path, &text, "mission.", "", (1, usize::MAX)))?;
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
    .map_err(|e| blame_engine_files(e, &spec.fuel_map, &spec.full_load_curve))
}

/// Engine errors name the fuel map's source; put the full-load file where it is at fault (its
/// own curves, or a map/curve mismatch when the two come from different files).
fn blame_engine_files(e: Error, fuel_map: &str, full_load: &str) -> Error {
    if fuel_map == full_load {
        return e;
    }
    let fl = |s: String| {
        for part in [": full-load curve", ": drag curve"] {
            let from = format!("{fuel_map}{part}");
            if s.starts_with(&from) {
                return s.replacen(fuel_map, full_load, 1);
            }
        }
        s
    };
    match e {
        Error::Invalid { field, message } => Error::Invalid {
            field: fl(field),
            message,
        },
        Error::OutOfRange { what, message } => Error::OutOfRange {
            what: format!("{what} (with the full-load curve of {full_load})"),
            message,
        },
        other => other,
    }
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

    /// The value for `key`, made once: `make` runs under the cache's lock, so threads asking
    /// for the same input at the same time wait for one read (one surrogate fit, one road
    /// parse) instead of each doing it. (`make` must not use this same cache.)
    fn get_or(&self, key: &str, make: impl FnOnce() -> Result<V>) -> Result<V> {
        let Ok(mut e) = self.entries.lock() else {
            return make(); // poisoned by a panic elsewhere: no caching
        };
        if let Some((_, v)) = e.iter().find(|(k, _)| k == key) {
            return Ok(v.clone());
        }
        let v = make()?;
        if e.len() >= self.cap {
            e.remove(0);
        }
        e.push((key.to_string(), v.clone()));
        Ok(v)
    }
}

/// The loss maps a powertrain names, read and checked (None: constant efficiencies).
fn driveline_losses(
    p: &crate::truck::Powertrain,
) -> Result<Option<Arc<crate::truck::losses::DrivelineLosses>>> {
    use crate::truck::losses::{DrivelineLosses, LossGrid, RetarderLoss};
    let Some(axle) = &p.axle_loss_map else {
        return Ok(None);
    };
    let grid = |path: &str, field: &str| -> Result<LossGrid> {
        let m = super::vecto::parse_vtlm(&read_bytes(Path::new(path))?, path)?;
        LossGrid::new(
            &format!("{field} ({path})"),
            &m.input_speed_rpm,
            &m.input_torque_nm,
            &m.torque_loss_nm,
        )
    };
    let gears = p
        .gear_loss_maps
        .iter()
        .enumerate()
        .map(|(g, m)| grid(m, &format!("truck.powertrain.gear_loss_maps[{g}]")))
        .collect::<Result<Vec<_>>>()?;
    let axle = grid(axle, "truck.powertrain.axle_loss_map")?;
    let retarder = match &p.retarder {
        None => None,
        Some(r) => {
            let m = super::vecto::parse_vrlm(&read_bytes(Path::new(&r.loss_map))?, &r.loss_map)?;
            Some(RetarderLoss {
                loss: Curve::new("truck.powertrain.retarder.loss_map", m.speed_rpm, m.loss_nm)?,
                ratio: r.ratio,
                position: r.position,
            })
        }
    };
    Ok(Some(Arc::new(DrivelineLosses {
        gears,
        axle,
        retarder,
    })))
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
    /// What is derived from each road (its fine grids), shared by the missions on it.
    road_caches: Cache<Arc<crate::mission::RoadCache>>,
    engines: Cache<Arc<Engine>>,
    limits: Cache<Arc<AccelLimits>>,
    surrogates: Cache<Arc<RrcSurrogate>>,
    trucks: Cache<Truck>,
}

impl Default for Loader {
    fn default() -> Self {
        Loader {
            roads: Cache::new(64),
            road_caches: Cache::new(64),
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
        let key = spec
            .powertrain
            .gear_loss_maps
            .iter()
            .fold(key, |k, m| format!("{k}\u{0}{}", file_key(m)));
        self.trucks.get_or(&key, || {
            spec.validate()?;
            let losses = driveline_losses(&spec.powertrain)?;
            Truck::with_losses(spec.clone(), self.engine(&spec.engine)?, losses)
        })
    }

    /// A validated mission with its road and acceleration limits.
    pub fn mission(&self, spec: &MissionSpec) -> Result<Mission> {
        spec.validate()?;
        let road = self.road(&spec.road)?;
        let cache = self.road_caches.get_or(&file_key(&spec.road), || {
            Ok(Arc::new(crate::mission::RoadCache::new(&road)))
        })?;
        Mission::with_cache(
            spec.clone(),
            road,
            self.accel_limits(&spec.driver.acceleration_limits)?,
            cache,
        )
    }

    /// A validated fitment under the run options.
    pub fn fitment(&self, spec: &FitmentSpec, options: &Options) -> Result<Fitment> {
        Fitment::new(spec, &self.rrc_setup(options)?)
    }
}
