//! Shared CLI helpers: building scenarios from flags, atomic file output, number formatting.

use crate::args::ScenarioArgs;
use anyhow::Result;
use std::path::Path;
use tyreopt::formats::load::Loader;
use tyreopt::scenario::{self, Options};
use tyreopt::tyre::RrcSetup;
use tyreopt::{
    Compiled, Fitment, FitmentSpec, Mission, MissionSpec, Truck, TruckSpec, Tyre, TyreSpec,
};

/// A usage error found by the CLI itself (exit code 2).
#[derive(Debug)]
pub struct UsageError(pub String);
impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for UsageError {}

/// Usage error shorthand.
pub fn usage(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg.into()))
}

/// The inputs the flags select: truck, tyres, missions, options (as specs), and the loader that
/// reads the files they name once.
pub struct Inputs {
    pub truck: TruckSpec,
    pub tyres: Vec<TyreSpec>,
    /// The tyres `--steer-tyre`, `--drive-tyre` and `--trailer-tyre` give.
    pub per_position: PositionTyres,
    pub missions: Vec<MissionSpec>,
    pub options: Options,
    pub loader: Loader,
}

impl Inputs {
    /// The validated truck.
    pub fn truck(&self) -> tyreopt::Result<Truck> {
        self.loader.truck(&self.truck)
    }

    /// A validated mission.
    pub fn mission(&self, m: &MissionSpec) -> tyreopt::Result<Mission> {
        self.loader.mission(m)
    }

    /// The run's RRC setup (the surrogate fitted once).
    pub fn rrc(&self) -> tyreopt::Result<RrcSetup> {
        self.loader.rrc_setup(&self.options)
    }

    /// A validated tyre under the run's RRC setup.
    pub fn tyre(&self, t: &TyreSpec) -> tyreopt::Result<Tyre> {
        Tyre::new(t.clone(), &self.rrc()?)
    }

    /// A validated fitment under the run's RRC setup.
    pub fn fitment(&self, f: &FitmentSpec) -> tyreopt::Result<Fitment> {
        Fitment::new(f, &self.rrc()?)
    }

    /// Compile the truck on a mission.
    pub fn compile(&self, m: &MissionSpec) -> tyreopt::Result<Compiled> {
        tyreopt::compile(&self.truck()?, &self.mission(m)?)
    }
}

/// A path that specs can hold (they name files as text): a path that is not UTF-8 is a usage
/// error naming the flag, not a lossy name that then reads as "not found".
fn utf8_path(p: &Path, flag: &str) -> Result<String> {
    p.to_str().map(str::to_string).ok_or_else(|| {
        usage(format!(
            "{flag} {}: the path is not UTF-8; rename the file or link it under a UTF-8 name",
            p.display()
        ))
    })
}

/// Build inputs from flags; `all_missions`: default to both default roads (compare).
pub fn inputs(a: &ScenarioArgs, all_missions: bool) -> Result<Inputs> {
    let mut truck = match (&a.truck, &a.vehicle) {
        (Some(p), _) => scenario::read_truck(p)?,
        (None, Some(v)) => scenario::embedded_vehicle(v)?,
        (None, None) => scenario::default_truck()?,
    };
    let tyres = match &a.tyre {
        Some(p) => tyre_list(p)?,
        None => scenario::default_tyres()?,
    };
    let per_position = position_tyres(a, truck.semitrailer.is_some())?;
    let mut missions = if a.mission.is_empty() {
        let d = scenario::default_missions()?;
        if all_missions { d } else { vec![d[0].clone()] }
    } else {
        a.mission
            .iter()
            .map(|p| scenario::read_mission(p))
            .collect::<tyreopt::Result<Vec<_>>>()?
    };
    for m in &mut missions {
        if let Some(r) = &a.road {
            m.road = utf8_path(r, "--road")?;
            m.name = r
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("road")
                .to_string();
        }
        if let Some(p) = a.payload_kg {
            m.payload_kg = p;
        } else if a.vehicle.is_some() && a.mission.is_empty() {
            m.payload_kg = truck.payload_capacity();
        }
        if let Some(l) = a.load {
            m.load_type = l;
        }
        if a.constant_speed_kmh.is_some() {
            m.constant_speed_kmh = a.constant_speed_kmh;
        }
        if let Some(h) = a.road_height_scale {
            m.road_height_scale = h;
        }
        if let Some(r) = &a.roughness {
            m.roughness = r.clone();
        }
        if let Some(s) = a.step_m {
            m.driver.step_m = s;
        }
    }
    if let Some(s) = a.shift {
        truck.powertrain.shift.strategy = s;
    }
    let tyre_src = tyre_source(a.tyre.as_deref(), "embedded:tyres.toml");
    check_currencies(&tyres, &tyre_src, &missions, &a.mission)?;
    for (flag, p, t) in per_position.given() {
        check_currencies(
            std::slice::from_ref(t),
            &format!("{flag} {}", p.display()),
            &missions,
            &a.mission,
        )?;
    }
    let mut options = Options::default();
    if let Some(m) = a.rrc_model {
        options.rrc_model = m;
    }
    if let Some(p) = a.rrc_policy {
        options.rrc_policy = p;
    }
    if let Some(p) = &a.rrc_samples {
        options.rrc_samples = Some(utf8_path(p, "--rrc-samples")?);
    }
    Ok(Inputs {
        truck,
        tyres,
        per_position,
        missions,
        options,
        loader: Loader::new(),
    })
}

/// A tyre named on the command line: a TOML file, or (when no such file exists) the name of a
/// tyre of the embedded catalogue or of the default tyres. A name that matches neither reads as
/// the file it names, so the error is the file's ("not found").
fn named_tyre(p: &Path) -> Option<TyreSpec> {
    if p.exists() {
        return None;
    }
    let name = p.to_str()?;
    let catalogue = tyreopt::study::select::default_catalogue().ok()?;
    let defaults = scenario::default_tyres().ok()?;
    catalogue
        .into_iter()
        .chain(defaults)
        .find(|t| t.name == name)
}

/// `--tyre`: a TOML file (one tyre or a list) or one catalogue name.
fn tyre_list(p: &Path) -> Result<Vec<TyreSpec>> {
    match named_tyre(p) {
        Some(t) => Ok(vec![t]),
        None => Ok(scenario::read_tyres(p)?),
    }
}

/// One tyre for a per-position flag: the first tyre of a TOML file, or a catalogue name.
fn one_tyre(p: &Path) -> Result<TyreSpec> {
    Ok(tyre_list(p)?.remove(0))
}

pub use tyreopt::study::select::Position;

/// The tyres `--steer-tyre`, `--drive-tyre` (`--rear-tyre`) and `--trailer-tyre` give, and
/// whether the vehicle has the trailer position. The one place the CLI turns those flags into
/// fitments: every command that evaluates a fitment goes through [`PositionTyres::fitment`]
/// (or [`PositionTyres::place`] for a tyre that a study varies at one position).
#[derive(Debug, Clone, Default)]
pub struct PositionTyres {
    pub steer: Option<(std::path::PathBuf, TyreSpec)>,
    pub drive: Option<(std::path::PathBuf, TyreSpec)>,
    pub trailer: Option<(std::path::PathBuf, TyreSpec)>,
    /// The vehicle has a semitrailer (the trailer position exists).
    pub has_trailer: bool,
}

/// The flag that sets each position's tyre.
pub fn position_flag(p: Position) -> &'static str {
    match p {
        Position::Steer => "--steer-tyre",
        Position::Drive => "--drive-tyre",
        Position::Trailer => "--trailer-tyre",
    }
}

/// Read the per-position flags; `--trailer-tyre` needs a vehicle with a semitrailer.
pub fn position_tyres(a: &ScenarioArgs, has_trailer: bool) -> Result<PositionTyres> {
    if a.trailer_tyre.is_some() && !has_trailer {
        return Err(usage(
            "--trailer-tyre: this vehicle has no semitrailer; a rigid takes --steer-tyre and \
             --drive-tyre (a semitrailer: --vehicle tractor-semitrailer-40t or a truck TOML \
             with [semitrailer])",
        ));
    }
    let read = |p: &Option<std::path::PathBuf>, flag: &str| -> Result<_> {
        p.as_ref()
            .map(|p| {
                utf8_path(p, flag)?;
                Ok((p.clone(), one_tyre(p)?))
            })
            .transpose()
    };
    Ok(PositionTyres {
        steer: read(&a.steer_tyre, "--steer-tyre")?,
        drive: read(&a.rear_tyre, "--drive-tyre")?,
        trailer: read(&a.trailer_tyre, "--trailer-tyre")?,
        has_trailer,
    })
}

impl PositionTyres {
    /// The positions of the vehicle: steer, drive, and trailer with a semitrailer.
    pub fn positions(&self) -> Vec<Position> {
        let mut v = vec![Position::Steer, Position::Drive];
        if self.has_trailer {
            v.push(Position::Trailer);
        }
        v
    }

    /// The positions [`Self::fitment`] gives the `--tyre` tyre: those without a flag of their
    /// own; the trailer's default is the drive tyre, so it is free only when neither
    /// `--trailer-tyre` nor `--drive-tyre` is given.
    pub fn free(&self) -> Vec<Position> {
        self.positions()
            .into_iter()
            .filter(|&p| {
                self.at(p).is_none()
                    && (p != Position::Trailer || self.at(Position::Drive).is_none())
            })
            .collect()
    }

    /// The tyre its flag gives a position.
    pub fn at(&self, p: Position) -> Option<&TyreSpec> {
        match p {
            Position::Steer => self.steer.as_ref(),
            Position::Drive => self.drive.as_ref(),
            Position::Trailer => self.trailer.as_ref(),
        }
        .map(|(_, t)| t)
    }

    /// The flags given: (flag, path, tyre).
    pub fn given(&self) -> Vec<(&'static str, &Path, &TyreSpec)> {
        [Position::Steer, Position::Drive, Position::Trailer]
            .into_iter()
            .filter_map(|p| {
                let x = match p {
                    Position::Steer => self.steer.as_ref(),
                    Position::Drive => self.drive.as_ref(),
                    Position::Trailer => self.trailer.as_ref(),
                }?;
                Some((position_flag(p), x.0.as_path(), &x.1))
            })
            .collect()
    }

    /// `evaluate`'s rule: `tyre` (the first of `--tyre`) on every position without a flag of
    /// its own; the trailer (a semitrailer only) takes `--trailer-tyre`, else the drive tyre.
    pub fn fitment(&self, tyre: &TyreSpec) -> FitmentSpec {
        let pick = |p: Position| self.at(p).cloned().unwrap_or_else(|| tyre.clone());
        FitmentSpec {
            front: pick(Position::Steer),
            rear: pick(Position::Drive),
            trailer: if self.has_trailer {
                self.at(Position::Trailer).cloned()
            } else {
                None
            },
        }
    }

    /// [`Self::fitment`] of `base`, with the trailer's tyre written out (a semitrailer only),
    /// so that changing the drive tyre afterwards leaves the trailer's as it was.
    pub fn fixed(&self, base: &TyreSpec) -> FitmentSpec {
        let mut f = self.fitment(base);
        if self.has_trailer && f.trailer.is_none() {
            f.trailer = Some(f.rear.clone());
        }
        f
    }

    /// `--position P` must be a position of the vehicle (the trailer needs a semitrailer).
    pub fn check_position(&self, p: Position) -> Result<()> {
        if p == Position::Trailer && !self.has_trailer {
            return Err(usage(
                "--position trailer: this vehicle has no semitrailer; allowed: steer, drive \
                 (a semitrailer: --vehicle tractor-semitrailer-40t)",
            ));
        }
        Ok(())
    }

    /// The positions a study's tyre takes: `at`, or (None) every position without a flag of
    /// its own. A usage error names the flags when that leaves nothing, when `at` is a
    /// position that also has its own flag, or when `at` is the trailer of a rigid. `what`
    /// names the study's tyre in messages ("the compared tyres").
    pub fn varied(&self, at: Option<Position>, what: &str) -> Result<Vec<Position>> {
        if let Some(p) = at {
            self.check_position(p)?;
        }
        match at {
            Some(p) if self.at(p).is_some() => Err(usage(format!(
                "--position {p}: {flag} already fixes the {p} tyre; drop {flag} to put {what} \
                 there, or choose another position",
                flag = position_flag(p)
            ))),
            Some(p) => Ok(vec![p]),
            None => {
                let free = self.free();
                if free.is_empty() {
                    let flags: Vec<&str> = self.given().iter().map(|g| g.0).collect();
                    return Err(usage(format!(
                        "{} fix every position: nothing is left for {what}; drop one, or name a \
                         --position (evaluate runs this fitment as it is)",
                        flags.join(", ")
                    )));
                }
                Ok(free)
            }
        }
    }

    /// `tyre` at the positions `at` (from [`Self::varied`]), the other positions as in
    /// [`Self::fixed`] of `base`. With every free position varied this is
    /// [`Self::fitment`] of `tyre`, i.e. what `evaluate --tyre TYRE` with the same flags runs.
    pub fn place(&self, base: &TyreSpec, tyre: &TyreSpec, at: &[Position]) -> FitmentSpec {
        if self.free().as_slice() == at {
            return self.fitment(tyre);
        }
        let mut f = self.fixed(base);
        for &p in at {
            match p {
                Position::Steer => f.front = tyre.clone(),
                Position::Drive => f.rear = tyre.clone(),
                Position::Trailer => f.trailer = Some(tyre.clone()),
            }
        }
        f
    }
}

/// Write `bytes` to `path` atomically (the library's one atomic writer: a temporary file in the
/// same folder, fsynced, then renamed), so a failed run never leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if path.file_name().is_none() {
        return Err(usage(format!("{}: not a file path", path.display())));
    }
    Ok(tyreopt::formats::load::write_atomic(path, bytes)?)
}

/// Name of the manifest of a multi-file output folder: written last, it lists every file of the
/// set with its size; a folder without it (or with files of other sizes) is incomplete.
pub const MANIFEST: &str = "tyreopt-manifest.txt";

/// A multi-file output (sweep, validate) written as one transaction: every file goes into a
/// staging folder beside the target (`.NAME.tyreopt-staging-PID`), fsynced, with the
/// [`MANIFEST`] last. [`OutputSet::commit`] then renames the staging folder onto the target
/// when the target is absent or empty (one atomic rename), and otherwise removes the target's
/// old manifest, renames the files in, and renames the manifest in last, so a run killed midway
/// leaves a folder without a manifest rather than a mix that looks complete. The staging folder
/// is removed on every failure (and a stale one of a killed run at the next run).
pub struct OutputSet {
    target: std::path::PathBuf,
    staging: std::path::PathBuf,
    done: bool,
}

impl OutputSet {
    /// Start a set for the folder `target`.
    pub fn begin(target: &Path) -> Result<Self> {
        let io = |p: &Path, e: std::io::Error| tyreopt::Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        };
        // `.` or `..` name a folder only through their canonical path.
        let canonical;
        let target = if target.file_name().is_none() {
            canonical = std::fs::canonicalize(target).map_err(|e| io(target, e))?;
            canonical.as_path()
        } else {
            target
        };
        let name = target
            .file_name()
            .ok_or_else(|| usage(format!("{}: not a folder path", target.display())))?
            .to_string_lossy()
            .into_owned();
        let parent = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| io(&parent, e))?;
        let prefix = format!(".{name}.tyreopt-staging-");
        // Stale staging folders of killed runs (their process is gone).
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for e in entries.flatten() {
                let f = e.file_name().to_string_lossy().into_owned();
                if let Some(pid) = f.strip_prefix(&prefix)
                    && !Path::new(&format!("/proc/{pid}")).exists()
                {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let staging = parent.join(format!("{prefix}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| io(&staging, e))?;
        Ok(OutputSet {
            target: target.to_path_buf(),
            staging,
            done: false,
        })
    }

    /// The folder to write the set's files into.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Write the manifest and move the set into place (see the type's docs).
    pub fn commit(mut self) -> Result<()> {
        let io = |p: &Path, e: std::io::Error| tyreopt::Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        };
        let mut files: Vec<(String, u64)> = Vec::new();
        for e in std::fs::read_dir(&self.staging).map_err(|e| io(&self.staging, e))? {
            let e = e.map_err(|e| io(&self.staging, e))?;
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') {
                continue; // a writer's temporary file
            }
            let len = e.metadata().map_err(|x| io(&e.path(), x))?.len();
            // Fsync each file (write_atomic already did; the PNG writer's too, but be sure).
            std::fs::File::open(e.path())
                .and_then(|f| f.sync_all())
                .map_err(|x| io(&e.path(), x))?;
            tyreopt::formats::load::refuse_input_overwrite(&self.target.join(&name), "--out")?;
            files.push((name, len));
        }
        files.sort();
        let manifest: String = files.iter().map(|(n, l)| format!("{l}\t{n}\n")).collect();
        tyreopt::formats::load::write_atomic(&self.staging.join(MANIFEST), manifest.as_bytes())?;
        let empty = match std::fs::read_dir(&self.target) {
            Ok(mut d) => d.next().is_none(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => true,
            Err(e) => return Err(io(&self.target, e).into()),
        };
        if empty && std::fs::rename(&self.staging, &self.target).is_ok() {
            self.done = true;
            sync_dir(self.target.parent());
            return Ok(());
        }
        if !self.target.is_dir() {
            return Err(usage(format!(
                "{}: exists and is not a folder",
                self.target.display()
            )));
        }
        let old = self.target.join(MANIFEST);
        match std::fs::remove_file(&old) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&old, e).into()),
        }
        sync_dir(Some(&self.target));
        for (name, _) in &files {
            let to = self.target.join(name);
            std::fs::rename(self.staging.join(name), &to).map_err(|e| io(&to, e))?;
        }
        sync_dir(Some(&self.target));
        std::fs::rename(self.staging.join(MANIFEST), &old).map_err(|e| io(&old, e))?;
        sync_dir(Some(&self.target));
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Fsync a folder so renames in it are durable (best effort).
fn sync_dir(dir: Option<&Path>) {
    if let Some(d) = dir
        && let Ok(f) = std::fs::File::open(if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        })
    {
        let _ = f.sync_all();
    }
}

/// Write formatted text to stdout and flush (what the CLI's `print!`/`println!` expand to).
/// EPIPE (the reader went away) exits quietly with code 0; any other error exits with code 1 and
/// a one-line message naming stdout. Never panics.
pub fn stdout_write(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    let result = out.write_fmt(args).and_then(|()| out.flush());
    if let Err(e) = result {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("tyreopt: error: writing to stdout: {e}");
        std::process::exit(1);
    }
}

/// Serialize rows to CSV text.
pub fn csv_text<T: serde::Serialize>(rows: &[T]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// Flatten a JSON value into dotted keys (`fuel.l_per_100km`), in schema order.
pub fn flatten(v: &serde_json::Value, prefix: &str, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(x, &key, out);
            }
        }
        serde_json::Value::Array(a) => {
            let s: Vec<String> = a
                .iter()
                .map(|x| match x {
                    serde_json::Value::String(s) => s.clone(),
                    o => o.to_string(),
                })
                .collect();
            out.push((prefix.to_string(), s.join(";")));
        }
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        serde_json::Value::Null => out.push((prefix.to_string(), String::new())),
        o => out.push((prefix.to_string(), o.to_string())),
    }
}

/// Reports as CSV: one row per report, one column per dotted key.
pub fn reports_csv(reports: &[tyreopt::Report]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for (i, r) in reports.iter().enumerate() {
        let mut kv = Vec::new();
        flatten(&serde_json::to_value(r)?, "", &mut kv);
        if i == 0 {
            w.write_record(kv.iter().map(|(k, _)| k.as_str()))?;
        }
        w.write_record(kv.iter().map(|(_, v)| v.as_str()))?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// How a tyre source is named in messages: its path, or the embedded default's name.
pub fn tyre_source(path: Option<&Path>, embedded: &str) -> String {
    path.map(|p| p.display().to_string())
        .unwrap_or_else(|| embedded.to_string())
}

/// Every tyre's price currency must be each mission's (or have the mission's exchange rate);
/// the error names the tyre source and the mission file.
pub fn check_currencies(
    tyres: &[TyreSpec],
    tyre_source: &str,
    missions: &[MissionSpec],
    mission_paths: &[std::path::PathBuf],
) -> tyreopt::Result<()> {
    for (i, m) in missions.iter().enumerate() {
        let src = mission_paths
            .get(i)
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| format!("embedded mission {}", m.name));
        tyreopt::mission::economics::check_price_currencies(
            tyres,
            tyre_source,
            &m.economics,
            &src,
        )?;
    }
    Ok(())
}
