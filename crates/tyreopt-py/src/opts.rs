//! The CLI's scenario options as keyword arguments: Python values → [`Opts`] (with the GIL),
//! then [`Opts::resolve`] → specs (without it), exactly as `tyreopt-cli`'s `output::inputs`.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};
use tyreopt::scenario::{self, Options};
use tyreopt::{Error, FitmentSpec, MissionSpec, TruckSpec, TyreSpec};

/// A truck, tyre or mission as given: a file path, or the TOML's shape as a dict (JSON text).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Source {
    /// A TOML file.
    Path(PathBuf),
    /// A dict (or, for tyres, a list of dicts), as JSON text.
    Json(String),
}

/// A fast non-cryptographic hash, a word at a time (for grouping options; equality is
/// always checked after it).
#[derive(Default)]
pub struct WordHash(pub u64);

impl WordHash {
    pub fn word(&mut self, w: u64) {
        self.0 = (self.0.rotate_left(5) ^ w).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    /// `tag`, the length, then the bytes 8 at a time.
    pub fn bytes(&mut self, tag: u64, b: &[u8]) {
        self.word(tag);
        self.word(b.len() as u64);
        let mut it = b.chunks_exact(8);
        for c in &mut it {
            self.word(u64::from_le_bytes([
                c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7],
            ]));
        }
        let mut last = [0u8; 8];
        last[..it.remainder().len()].copy_from_slice(it.remainder());
        self.word(u64::from_le_bytes(last));
    }
}

/// The scenario keyword arguments (`tyreopt evaluate` flags; units as there).
#[derive(Debug, Clone, Default)]
pub struct Opts {
    pub truck: Option<Source>,
    /// An embedded vehicle by name (`--vehicle`), instead of `truck`.
    pub vehicle: Option<String>,
    pub tyre: Option<Source>,
    /// The steer axle's tyre (`--steer-tyre`; default: the first of `tyre`).
    pub steer_tyre: Option<Source>,
    /// The drive axle's tyre (`--drive-tyre`, alias `rear_tyre`; default: the first of `tyre`).
    pub drive_tyre: Option<Source>,
    /// The semitrailer's tyre (`--trailer-tyre`; default: the drive tyre).
    pub trailer_tyre: Option<Source>,
    pub mission: Vec<Source>,
    pub road: Option<String>,
    pub payload_kg: Option<f64>,
    pub load: Option<tyreopt::truck::LoadType>,
    pub constant_speed_kmh: Option<f64>,
    pub road_height_scale: Option<f64>,
    pub roughness: Option<String>,
    pub rrc_model: Option<tyreopt::tyre::RrcChoice>,
    pub rrc_policy: Option<tyreopt::tyre::rrc_surrogate::OutsidePolicy>,
    pub rrc_samples: Option<String>,
    pub shift: Option<tyreopt::truck::ShiftStrategy>,
    pub step_m: Option<f64>,
}

/// The option names [`Opts`] accepts.
pub const OPTION_NAMES: &[&str] = &[
    "truck",
    "vehicle",
    "tyre",
    "steer_tyre",
    "drive_tyre",
    "rear_tyre",
    "trailer_tyre",
    "mission",
    "road",
    "payload_kg",
    "load",
    "constant_speed_kmh",
    "road_height_scale",
    "roughness",
    "rrc_model",
    "rrc_policy",
    "rrc_samples",
    "shift",
    "step_m",
];

/// A Python-side input error (becomes `tyreopt.InputError`).
pub fn invalid(key: &str, msg: impl std::fmt::Display) -> Error {
    Error::invalid(key, msg.to_string())
}

fn path_of(v: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Some(s.to_str()?.to_string()));
    }
    // A plain dict or list has no __fspath__ (asking raises and clears an AttributeError,
    // ~1 µs per option of every scenario).
    if v.cast_exact::<PyDict>().is_ok() || v.cast_exact::<PyList>().is_ok() {
        return Ok(None);
    }
    // os.PathLike
    if v.hasattr("__fspath__")? {
        let p = v.call_method0("__fspath__")?;
        if let Ok(s) = p.cast::<PyString>() {
            return Ok(Some(s.to_str()?.to_string()));
        }
    }
    Ok(None)
}

/// The JSON texts of nested dicts and lists already written (by identity, each kept alive
/// here), for those referenced from elsewhere too: the sub-tables of a tyre dict that many
/// scenarios share through shallow copies (`dict(base, pressure_kpa=p)`) are written once.
pub type Nested<'py> = HashMap<usize, (Bound<'py, PyAny>, Vec<u8>)>;

fn json_text<'py>(v: &Bound<'py, PyAny>, nested: &mut Nested<'py>) -> PyResult<String> {
    let mut out = Vec::with_capacity(2048);
    if write_json(v, &mut out, 0, nested)? {
        // Only UTF-8 pieces were written (str contents, numbers, punctuation).
        if let Ok(t) = String::from_utf8(out) {
            return Ok(t);
        }
    }
    let json = v.py().import("json")?;
    json.call_method1("dumps", (v,))?.extract()
}

/// Nesting deeper than this goes to `json.dumps` (which raises on cycles and deep nesting).
const MAX_DEPTH: usize = 64;

/// Write `v` as compact JSON text when it holds only what `json.dumps` writes the same way
/// without running Python code: exact dicts with str keys, exact lists, tuples (as lists),
/// str, bool, None, ints of 64 bits and finite floats (subclasses of the three by value, as
/// `json.dumps` takes them). Returns false when it holds anything else (NaN, a big int, a
/// non-str key, another type): then `json.dumps` decides, as it always did. The text differs
/// from `json.dumps`'s only in spacing and float notation, both the same values. This is
/// what `evaluate_many` spends with the GIL held per scenario, so it is kept lean: about 2.5x
/// faster than `json.dumps` (whose float repr dominates), and a shared nested dict (in
/// `nested`) is written once.
/// The items of a list or tuple as a JSON array ([`write_json`] of each); `false` when one
/// cannot be written.
fn write_json_array<'py>(
    items: impl Iterator<Item = Bound<'py, PyAny>>,
    out: &mut Vec<u8>,
    depth: usize,
    nested: &mut Nested<'py>,
) -> PyResult<bool> {
    out.push(b'[');
    for (i, it) in items.enumerate() {
        if i > 0 {
            out.push(b',');
        }
        if !write_json(&it, out, depth + 1, nested)? {
            return Ok(false);
        }
    }
    out.push(b']');
    Ok(true)
}

fn write_json<'py>(
    v: &Bound<'py, PyAny>,
    out: &mut Vec<u8>,
    depth: usize,
    nested: &mut Nested<'py>,
) -> PyResult<bool> {
    if depth > MAX_DEPTH {
        return Ok(false);
    }
    // A nested container held elsewhere too (beyond its parent and this borrow): maybe shared
    // by other scenarios, so its text is remembered.
    let shared = depth > 0
        && v.get_refcnt() > 2
        && (v.cast_exact::<PyDict>().is_ok() || v.cast_exact::<PyList>().is_ok());
    if shared {
        if let Some((_, t)) = nested.get(&(v.as_ptr() as usize)) {
            out.extend_from_slice(t);
            return Ok(true);
        }
        let start = out.len();
        if !write_value(v, out, depth, nested)? {
            return Ok(false);
        }
        let t = out[start..].to_vec();
        nested.insert(v.as_ptr() as usize, (v.clone(), t));
        return Ok(true);
    }
    write_value(v, out, depth, nested)
}

fn write_value<'py>(
    v: &Bound<'py, PyAny>,
    out: &mut Vec<u8>,
    depth: usize,
    nested: &mut Nested<'py>,
) -> PyResult<bool> {
    use pyo3::types::{PyBool, PyFloat, PyInt};
    if v.is_none() {
        out.extend_from_slice(b"null");
    } else if let Ok(b) = v.cast::<PyBool>() {
        out.extend_from_slice(if b.is_true() { b"true" } else { b"false" });
    } else if let Ok(s) = v.cast::<PyString>() {
        let Ok(s) = s.to_str() else {
            return Ok(false);
        };
        if serde_json::to_writer(&mut *out, s).is_err() {
            return Ok(false);
        }
    } else if v.cast::<PyInt>().is_ok() {
        if let Ok(i) = v.extract::<i64>() {
            out.extend_from_slice(i.to_string().as_bytes());
        } else if let Ok(u) = v.extract::<u64>() {
            out.extend_from_slice(u.to_string().as_bytes());
        } else {
            return Ok(false);
        }
    } else if let Ok(f) = v.cast::<PyFloat>() {
        let x = f.value();
        if !x.is_finite() || serde_json::to_writer(&mut *out, &x).is_err() {
            return Ok(false);
        }
    } else if let Ok(l) = v.cast_exact::<PyList>() {
        return write_json_array(l.iter(), out, depth, nested);
    } else if let Ok(t) = v.cast_exact::<PyTuple>() {
        return write_json_array(t.iter(), out, depth, nested);
    } else if let Some(item) = numpy_item(v)? {
        // a NumPy scalar (np.float32, np.int64, np.bool_, ... as DataFrame values are): its
        // Python value
        return write_value(&item, out, depth, nested);
    } else if let Ok(d) = v.cast_exact::<PyDict>() {
        out.push(b'{');
        for (i, (k, it)) in d.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            let Ok(k) = k.cast::<PyString>() else {
                return Ok(false);
            };
            let Ok(k) = k.to_str() else {
                return Ok(false);
            };
            if serde_json::to_writer(&mut *out, k).is_err() {
                return Ok(false);
            }
            out.push(b':');
            if !write_json(&it, out, depth + 1, nested)? {
                return Ok(false);
            }
        }
        out.push(b'}');
    } else {
        return Ok(false);
    }
    Ok(true)
}

/// The Python value of a NumPy scalar (its `item()`: a bool, int or float), else None.
fn numpy_item<'py>(v: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyTypeMethods};
    let t = v.get_type();
    let numpy = t
        .module()
        .is_ok_and(|m| m.to_str().is_ok_and(|m| m == "numpy"));
    // a scalar, not an array (a 1-element array is not JSON-like to json.dumps either)
    let scalar = numpy
        && v.hasattr("item")?
        && v.getattr("ndim")
            .is_ok_and(|n| n.extract::<i64>().is_ok_and(|n| n == 0));
    if !scalar {
        return Ok(None);
    }
    let Ok(it) = v.call_method0("item") else {
        return Ok(None);
    };
    let plain = it.cast_exact::<PyBool>().is_ok()
        || it.cast_exact::<PyInt>().is_ok()
        || it.cast_exact::<PyFloat>().is_ok();
    Ok(plain.then_some(it))
}

/// A truck/tyre/mission argument: a path (str or os.PathLike) or a dict (tyres: also a list).
pub fn source(
    key: &str,
    v: &Bound<'_, PyAny>,
    list_ok: bool,
) -> PyResult<std::result::Result<Source, Error>> {
    source_with(key, v, list_ok, &mut Nested::new())
}

/// [`source`], reusing the texts of shared nested dicts in `nested`.
fn source_with<'py>(
    key: &str,
    v: &Bound<'py, PyAny>,
    list_ok: bool,
    nested: &mut Nested<'py>,
) -> PyResult<std::result::Result<Source, Error>> {
    if let Some(p) = path_of(v)? {
        return Ok(Ok(Source::Path(PathBuf::from(p))));
    }
    if v.cast::<PyDict>().is_ok() || (list_ok && v.cast::<PyList>().is_ok()) {
        return Ok(match json_text(v, nested) {
            Ok(t) => Ok(Source::Json(t)),
            Err(e) => Err(invalid(key, format!("not JSON-like data: {e}"))),
        });
    }
    Ok(Err(invalid(
        key,
        format!(
            "must be a file path or a dict of the TOML's shape{}, got {}",
            if list_ok { " (or a list of them)" } else { "" },
            v.get_type().name()?
        ),
    )))
}

fn number(key: &str, v: &Bound<'_, PyAny>) -> std::result::Result<f64, Error> {
    // (True is an int to Python, not a mass or a speed; nor is NumPy's)
    let numpy_bool = numpy_item(v)
        .ok()
        .flatten()
        .is_some_and(|i| i.cast::<pyo3::types::PyBool>().is_ok());
    if v.cast::<PyString>().is_ok() || v.cast::<pyo3::types::PyBool>().is_ok() || numpy_bool {
        return Err(invalid(key, "must be a number"));
    }
    v.extract::<f64>()
        .map_err(|_| invalid(key, "must be a number"))
}

fn text(key: &str, v: &Bound<'_, PyAny>) -> std::result::Result<String, Error> {
    v.extract::<String>()
        .map_err(|_| invalid(key, "must be a string"))
}

fn parsed<T: std::str::FromStr<Err: std::fmt::Display>>(
    key: &str,
    v: &Bound<'_, PyAny>,
) -> std::result::Result<T, Error> {
    text(key, v)?.parse::<T>().map_err(|e| invalid(key, e))
}

/// The sources of the dicts already read (by identity, each kept alive here): many scenarios
/// of one `evaluate_many` usually share their truck, mission or tyre dict objects.
#[derive(Default)]
pub struct SourceMemo<'py> {
    seen: HashMap<usize, (Bound<'py, PyAny>, Source)>,
    nested: Nested<'py>,
}

impl<'py> SourceMemo<'py> {
    /// [`source`], remembered for exact dicts (whose reading runs no Python code, so the same
    /// object gives the same text while the GIL is held).
    fn source(
        &mut self,
        key: &str,
        v: &Bound<'py, PyAny>,
        list_ok: bool,
    ) -> PyResult<std::result::Result<Source, Error>> {
        // Only a dict held elsewhere too (beyond its scenario and this borrow) can be named
        // again: a fresh one is not copied into the memo.
        if v.cast_exact::<PyDict>().is_err() || v.get_refcnt() <= 2 {
            return source_with(key, v, list_ok, &mut self.nested);
        }
        let id = v.as_ptr() as usize;
        if let Some((_, s)) = self.seen.get(&id) {
            return Ok(Ok(s.clone()));
        }
        let r = source_with(key, v, list_ok, &mut self.nested)?;
        if let Ok(s) = &r {
            self.seen.insert(id, (v.clone(), s.clone()));
        }
        Ok(r)
    }
}

/// Parse keyword arguments. The outer `PyResult` is a Python failure (rare); the inner one an
/// input error with a one-line message naming the key.
pub fn parse(
    kwargs: Option<&Bound<'_, PyDict>>,
    extra_ok: &[&str],
) -> PyResult<std::result::Result<Opts, Error>> {
    parse_with(kwargs, extra_ok, &mut SourceMemo::default())
}

/// [`parse`], reusing the sources of dicts `memo` has read.
pub fn parse_with<'py>(
    kwargs: Option<&Bound<'py, PyDict>>,
    extra_ok: &[&str],
    memo: &mut SourceMemo<'py>,
) -> PyResult<std::result::Result<Opts, Error>> {
    let mut o = Opts::default();
    let Some(kw) = kwargs else {
        return Ok(Ok(o));
    };
    for (k, v) in kw.iter() {
        // Borrowed, not copied (a non-str key raises as extracting a String does).
        let k = match k.cast_into::<PyString>() {
            Ok(k) => k,
            Err(e) => {
                let k = e.into_inner();
                return Ok(Err(invalid(
                    "options",
                    format!(
                        "option names must be strings, got {} {}",
                        k.get_type().name()?,
                        k.repr()?
                    ),
                )));
            }
        };
        let key: &str = k.to_str()?;
        if v.is_none() {
            continue;
        }
        let r: std::result::Result<(), Error> = (|| {
            match key {
                "truck" => o.truck = Some(memo.source(key, &v, false).ok().transpose_err()?),
                "tyre" => o.tyre = Some(memo.source(key, &v, true).ok().transpose_err()?),
                "vehicle" => o.vehicle = Some(text(key, &v)?),
                "steer_tyre" => {
                    o.steer_tyre = Some(memo.source(key, &v, true).ok().transpose_err()?)
                }
                "drive_tyre" | "rear_tyre" => {
                    if o.drive_tyre.is_some() {
                        return Err(invalid(
                            key,
                            "drive_tyre and rear_tyre are one option (rear_tyre is an alias)",
                        ));
                    }
                    o.drive_tyre = Some(memo.source(key, &v, true).ok().transpose_err()?)
                }
                "trailer_tyre" => {
                    o.trailer_tyre = Some(memo.source(key, &v, true).ok().transpose_err()?)
                }
                "mission" => {
                    let items: Vec<Bound<'_, PyAny>> =
                        if v.cast::<PyList>().is_ok() || v.cast::<PyTuple>().is_ok() {
                            v.try_iter()
                                .map_err(|e| invalid(key, e))?
                                .collect::<PyResult<_>>()
                                .map_err(|e| invalid(key, e))?
                        } else {
                            vec![v.clone()]
                        };
                    for (i, it) in items.iter().enumerate() {
                        let s = memo
                            .source(&format!("{key}[{i}]"), it, false)
                            .ok()
                            .transpose_err()?;
                        o.mission.push(s);
                    }
                }
                "road" => {
                    o.road = Some(
                        path_of(&v)
                            .ok()
                            .flatten()
                            .ok_or_else(|| invalid(key, "must be a file path"))?,
                    )
                }
                "payload_kg" => o.payload_kg = Some(number(key, &v)?),
                "load" => o.load = Some(parsed(key, &v)?),
                "constant_speed_kmh" => o.constant_speed_kmh = Some(number(key, &v)?),
                "road_height_scale" => o.road_height_scale = Some(number(key, &v)?),
                "roughness" => {
                    o.roughness = Some(if v.cast::<PyString>().is_ok() {
                        text(key, &v)?
                    } else {
                        number(key, &v)?.to_string()
                    })
                }
                "rrc_model" => o.rrc_model = Some(parsed(key, &v)?),
                "rrc_policy" => o.rrc_policy = Some(parsed(key, &v)?),
                "rrc_samples" => {
                    o.rrc_samples = Some(
                        path_of(&v)
                            .ok()
                            .flatten()
                            .ok_or_else(|| invalid(key, "must be a file path"))?,
                    )
                }
                "shift" => o.shift = Some(parsed(key, &v)?),
                "step_m" => o.step_m = Some(number(key, &v)?),
                other if extra_ok.contains(&other) => {}
                other => {
                    return Err(invalid(
                        other,
                        format!("unknown option; allowed: {}", OPTION_NAMES.join(", ")),
                    ));
                }
            }
            Ok(())
        })();
        if let Err(e) = r {
            return Ok(Err(e));
        }
    }
    Ok(Ok(o))
}

/// `Option<Result<Result<T>>>` from `source(..).ok()` → `Result<T>` (a Python failure while
/// reading the argument counts as an input error of that argument).
trait TransposeErr<T> {
    fn transpose_err(self) -> std::result::Result<T, Error>;
}
impl<T> TransposeErr<T> for Option<std::result::Result<T, Error>> {
    fn transpose_err(self) -> std::result::Result<T, Error> {
        match self {
            Some(r) => r,
            None => Err(invalid("argument", "could not be read")),
        }
    }
}

/// Specs read once per call: the same file named by many scenarios is parsed once.
#[derive(Default)]
pub struct SpecCache {
    trucks: HashMap<Source, TruckSpec>,
    tyres: HashMap<Source, Vec<TyreSpec>>,
    missions: HashMap<Source, MissionSpec>,
    /// The embedded vehicles by name (the default truck under `None`), from the process-wide
    /// parse.
    vehicles: HashMap<Option<String>, TruckSpec>,
    default_tyres: Option<Vec<TyreSpec>>,
    default_missions: Option<Vec<MissionSpec>>,
}

fn from_json<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> tyreopt::Result<T> {
    serde_json::from_str(text).map_err(|e| {
        Error::parse(
            format!("<{what} dict>"),
            0,
            e.to_string().replace('\n', " "),
        )
    })
}

impl SpecCache {
    fn truck(&mut self, s: &Source) -> tyreopt::Result<TruckSpec> {
        if let Some(t) = self.trucks.get(s) {
            return Ok(t.clone());
        }
        let t = match s {
            Source::Path(p) => scenario::read_truck(p)?,
            Source::Json(j) => from_json(j, "truck")?,
        };
        self.trucks.insert(s.clone(), t.clone());
        Ok(t)
    }

    /// The tyres of a source (a file's list, a dict, a list of dicts), read once.
    pub fn tyres(&mut self, s: &Source) -> tyreopt::Result<Vec<TyreSpec>> {
        if let Some(t) = self.tyres.get(s) {
            return Ok(t.clone());
        }
        let t = match s {
            Source::Path(p) => scenario::read_tyres(p)?,
            Source::Json(j) if j.trim_start().starts_with('[') => {
                let v: Vec<TyreSpec> = from_json(j, "tyre")?;
                if v.is_empty() {
                    return Err(invalid("tyre", "an empty list of tyres"));
                }
                v
            }
            Source::Json(j) => vec![from_json(j, "tyre")?],
        };
        self.tyres.insert(s.clone(), t.clone());
        Ok(t)
    }

    /// An embedded vehicle by name, `None`: the default truck (parsed once per process).
    fn vehicle(&mut self, name: Option<&str>) -> tyreopt::Result<TruckSpec> {
        let key = name.map(str::to_string);
        if let Some(t) = self.vehicles.get(&key) {
            return Ok(t.clone());
        }
        static PARSED: Mutex<Vec<(Option<String>, TruckSpec)>> = Mutex::new(Vec::new());
        let known = PARSED
            .lock()
            .ok()
            .and_then(|p| p.iter().find(|(k, _)| *k == key).map(|(_, t)| t.clone()));
        let t = match known {
            Some(t) => t,
            None => {
                let t = match name {
                    Some(v) => scenario::embedded_vehicle(v)?,
                    None => scenario::default_truck()?,
                };
                if let Ok(mut p) = PARSED.lock() {
                    p.push((key.clone(), t.clone()));
                }
                t
            }
        };
        self.vehicles.insert(key, t.clone());
        Ok(t)
    }

    fn default_tyres(&mut self) -> tyreopt::Result<Vec<TyreSpec>> {
        if self.default_tyres.is_none() {
            self.default_tyres = Some(embedded_once(&DEFAULT_TYRES, scenario::default_tyres)?);
        }
        Ok(self.default_tyres.clone().unwrap_or_default())
    }

    fn default_missions(&mut self) -> tyreopt::Result<Vec<MissionSpec>> {
        if self.default_missions.is_none() {
            self.default_missions = Some(embedded_once(
                &DEFAULT_MISSIONS,
                scenario::default_missions,
            )?);
        }
        Ok(self.default_missions.clone().unwrap_or_default())
    }

    fn mission(&mut self, s: &Source) -> tyreopt::Result<MissionSpec> {
        if let Some(m) = self.missions.get(s) {
            return Ok(m.clone());
        }
        let m = match s {
            Source::Path(p) => scenario::read_mission(p)?,
            Source::Json(j) => from_json(j, "mission")?,
        };
        self.missions.insert(s.clone(), m.clone());
        Ok(m)
    }
}

static DEFAULT_TYRES: OnceLock<Vec<TyreSpec>> = OnceLock::new();
static DEFAULT_MISSIONS: OnceLock<Vec<MissionSpec>> = OnceLock::new();

/// Embedded (compiled-in) specs parsed once per process: `evaluate` parsed the default truck,
/// tyres and missions' TOML on every call. An error is not remembered (it recurs).
fn embedded_once<T: Clone>(
    cell: &OnceLock<T>,
    parse: impl FnOnce() -> tyreopt::Result<T>,
) -> tyreopt::Result<T> {
    if let Some(v) = cell.get() {
        return Ok(v.clone());
    }
    let v = parse()?;
    Ok(cell.get_or_init(|| v).clone())
}

/// How a tyre or catalogue source is named in messages, as the CLI names it: its path, data
/// given as dicts by `data` (`<tyre dict>`), the embedded default by its name.
pub fn source_name(s: Option<&Source>, data: &str, embedded: &str) -> String {
    match s {
        Some(Source::Path(p)) => p.display().to_string(),
        Some(Source::Json(_)) => data.to_string(),
        None => embedded.to_string(),
    }
}

/// Every tyre's price currency must be each mission's (or have the mission's exchange rate),
/// as the CLI's `output::check_currencies`: the error names the tyre source and the mission.
pub fn check_currencies(
    tyres: &[TyreSpec],
    tyre_source: &str,
    missions: &[MissionSpec],
    sources: &[Source],
) -> tyreopt::Result<()> {
    for (i, m) in missions.iter().enumerate() {
        let src = match sources.get(i) {
            Some(Source::Path(p)) => p.display().to_string(),
            Some(Source::Json(_)) => format!("<mission dict> {}", m.name),
            None => format!("embedded mission {}", m.name),
        };
        tyreopt::mission::economics::check_price_currencies(
            tyres,
            tyre_source,
            &m.economics,
            &src,
        )?;
    }
    Ok(())
}

/// The inputs the options select, as specs (the CLI's `output::Inputs` without the loader).
#[derive(Debug, Clone)]
pub struct Specs {
    pub truck: TruckSpec,
    pub tyres: Vec<TyreSpec>,
    pub missions: Vec<MissionSpec>,
    pub options: Options,
}

impl Opts {
    /// Read the files and apply the overrides, exactly as the CLI's `output::inputs`;
    /// `all_missions`: default to both default roads (compare).
    pub fn resolve(&self, cache: &mut SpecCache, all_missions: bool) -> tyreopt::Result<Specs> {
        let mut truck = match (&self.truck, &self.vehicle) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "vehicle",
                    "give either truck (a file or dict) or vehicle (an embedded name), not both",
                ));
            }
            (Some(s), None) => cache.truck(s)?,
            (None, Some(v)) => cache.vehicle(Some(v))?,
            (None, None) => cache.vehicle(None)?,
        };
        let tyres = match &self.tyre {
            Some(s) => cache.tyres(s)?,
            None => cache.default_tyres()?,
        };
        let mut missions = if self.mission.is_empty() {
            let d = cache.default_missions()?;
            if all_missions { d } else { vec![d[0].clone()] }
        } else {
            self.mission
                .iter()
                .map(|s| cache.mission(s))
                .collect::<tyreopt::Result<Vec<_>>>()?
        };
        for m in &mut missions {
            if let Some(r) = &self.road {
                let p = std::path::Path::new(r);
                m.road = r.clone();
                m.name = p
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("road")
                    .to_string();
            }
            if let Some(p) = self.payload_kg {
                m.payload_kg = p;
            } else if self.vehicle.is_some() && self.mission.is_empty() {
                m.payload_kg = truck.payload_capacity();
            }
            if let Some(l) = self.load {
                m.load_type = l;
            }
            if self.constant_speed_kmh.is_some() {
                m.constant_speed_kmh = self.constant_speed_kmh;
            }
            if let Some(h) = self.road_height_scale {
                m.road_height_scale = h;
            }
            if let Some(r) = &self.roughness {
                m.roughness = r.clone();
            }
            if let Some(s) = self.step_m {
                m.driver.step_m = s;
            }
        }
        if let Some(s) = self.shift {
            truck.powertrain.shift.strategy = s;
        }
        check_currencies(
            &tyres,
            &source_name(self.tyre.as_ref(), "<tyre dict>", "embedded:tyres.toml"),
            &missions,
            &self.mission,
        )?;
        Ok(Specs {
            truck,
            tyres,
            missions,
            options: self.options(),
        })
    }

    /// The one scenario of `tyreopt evaluate`: the first tyre on every axle, but `steer_tyre`
    /// on the steer axle, `drive_tyre` on the drive axle and `trailer_tyre` on the
    /// semitrailer's (default: the drive tyre) when given; the first mission.
    pub fn scenario(&self, cache: &mut SpecCache) -> tyreopt::Result<tyreopt::Scenario> {
        Ok(self.scenario_and_missions(cache)?.0)
    }

    /// [`Opts::scenario`], and all the missions the options name (resolved; the scenario runs
    /// the first, the tyres' currencies were checked against each).
    pub fn scenario_and_missions(
        &self,
        cache: &mut SpecCache,
    ) -> tyreopt::Result<(tyreopt::Scenario, Vec<MissionSpec>)> {
        let s = self.resolve(cache, false)?;
        self.check_positions(&s.truck)?;
        let fitment = self.fitment(cache, &s.tyres, &s.missions)?;
        let mission = s
            .missions
            .first()
            .cloned()
            .ok_or_else(|| invalid("mission", "no mission given"))?;
        Ok((
            tyreopt::Scenario {
                truck: s.truck,
                fitment,
                mission,
                options: s.options,
            },
            s.missions,
        ))
    }

    /// Whether `self` and `o` select the same truck and mission, option by option (floats by
    /// their bits): then they resolve to the same compile part. (Options that differ may still
    /// resolve to equal ones, e.g. a file and a dict of its contents.)
    pub fn same_compile_part(&self, o: &Opts) -> bool {
        let bits = |x: Option<f64>| x.map(f64::to_bits);
        self.truck == o.truck
            && self.vehicle == o.vehicle
            && self.mission == o.mission
            && self.road == o.road
            && bits(self.payload_kg) == bits(o.payload_kg)
            && self.load == o.load
            && bits(self.constant_speed_kmh) == bits(o.constant_speed_kmh)
            && bits(self.road_height_scale) == bits(o.road_height_scale)
            && self.roughness == o.roughness
            && self.shift == o.shift
            && bits(self.step_m) == bits(o.step_m)
    }

    /// A hash of what [`Opts::same_compile_part`] compares (word at a time over the texts).
    pub fn compile_part_hash(&self) -> u64 {
        let mut h = WordHash::default();
        let src = |h: &mut WordHash, s: &Source| match s {
            Source::Path(p) => h.bytes(1, p.as_os_str().as_encoded_bytes()),
            Source::Json(j) => h.bytes(2, j.as_bytes()),
        };
        match &self.truck {
            Some(t) => src(&mut h, t),
            None => h.word(0),
        }
        h.bytes(3, self.vehicle.as_deref().unwrap_or("").as_bytes());
        for m in &self.mission {
            src(&mut h, m);
        }
        h.bytes(4, self.road.as_deref().unwrap_or("").as_bytes());
        h.bytes(5, self.roughness.as_deref().unwrap_or("").as_bytes());
        for x in [
            self.payload_kg,
            self.constant_speed_kmh,
            self.road_height_scale,
            self.step_m,
        ] {
            h.word(x.map_or(1, |x| x.to_bits() ^ 0x9e37_79b9));
        }
        h.word(self.load.map_or(0, |l| l as u64 + 1));
        h.word(self.shift.map_or(0, |s| s as u64 + 1));
        h.0
    }

    /// The fitment and run options of these options on `truck` and `missions` (what they
    /// compile to and all the missions they name, resolved before from options with the same
    /// [`Opts::same_compile_part`]): the tyres read and checked against every mission's
    /// currency exactly as [`Opts::scenario`] does.
    pub fn fitment_part(
        &self,
        cache: &mut SpecCache,
        truck: &TruckSpec,
        missions: &[MissionSpec],
    ) -> tyreopt::Result<(FitmentSpec, Options)> {
        let tyres = match &self.tyre {
            Some(s) => cache.tyres(s)?,
            None => cache.default_tyres()?,
        };
        check_currencies(
            &tyres,
            &source_name(self.tyre.as_ref(), "<tyre dict>", "embedded:tyres.toml"),
            missions,
            &self.mission,
        )?;
        self.check_positions(truck)?;
        Ok((self.fitment(cache, &tyres, missions)?, self.options()))
    }

    /// The run options (RRC model, policy and samples).
    fn options(&self) -> Options {
        let mut options = Options::default();
        if let Some(m) = self.rrc_model {
            options.rrc_model = m;
        }
        if let Some(p) = self.rrc_policy {
            options.rrc_policy = p;
        }
        if let Some(p) = &self.rrc_samples {
            options.rrc_samples = Some(p.clone());
        }
        options
    }

    /// The tyre per axle position: the first of `tyres` (the `tyre` option's), unless the
    /// steer, drive or trailer tyre is given.
    fn fitment(
        &self,
        cache: &mut SpecCache,
        tyres: &[TyreSpec],
        missions: &[MissionSpec],
    ) -> tyreopt::Result<FitmentSpec> {
        let tyre = tyres
            .first()
            .cloned()
            .ok_or_else(|| invalid("tyre", "no tyre given"))?;
        self.fitment_with(cache, tyre, missions)
    }

    /// A trailer tyre needs a semitrailer (as the CLI's `--trailer-tyre`).
    pub fn check_positions(&self, truck: &TruckSpec) -> tyreopt::Result<()> {
        if self.trailer_tyre.is_some() && truck.semitrailer.is_none() {
            return Err(invalid(
                "trailer_tyre",
                "this vehicle has no semitrailer; a rigid takes steer_tyre and drive_tyre (a \
                 semitrailer: vehicle=\"tractor-semitrailer-40t\" or a truck with [semitrailer])",
            ));
        }
        Ok(())
    }

    /// The per-position tyre options given, by name.
    pub fn position_keys(&self) -> Vec<&'static str> {
        [
            ("steer_tyre", self.steer_tyre.is_some()),
            ("drive_tyre", self.drive_tyre.is_some()),
            ("trailer_tyre", self.trailer_tyre.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, given)| given.then_some(k))
        .collect()
    }

    /// A study varies its tyres at the positions without their own option (as the CLI's
    /// compare and sweep): there must be one (`what` names the study's tyres).
    pub fn check_free_position(&self, truck: &TruckSpec, what: &str) -> tyreopt::Result<()> {
        self.check_positions(truck)?;
        // (the trailer's tyre defaults to the drive tyre)
        let trailer_fixed =
            truck.semitrailer.is_none() || self.trailer_tyre.is_some() || self.drive_tyre.is_some();
        if self.steer_tyre.is_some() && self.drive_tyre.is_some() && trailer_fixed {
            let keys = self.position_keys();
            return Err(invalid(
                keys[0],
                format!(
                    "{} fix every position: nothing is left for {what}; drop one (evaluate runs \
                     this fitment as it is)",
                    keys.join(", ")
                ),
            ));
        }
        Ok(())
    }

    /// The steer, drive and trailer tyre options' tyres (None where not given), each checked
    /// against `missions`' currencies as the CLI checks `--steer-tyre` and the others' (the
    /// message names the option and its source).
    pub fn position_tyres(
        &self,
        cache: &mut SpecCache,
        missions: &[MissionSpec],
    ) -> tyreopt::Result<[Option<TyreSpec>; 3]> {
        let mut one = |src: &Option<Source>, key: &str| -> tyreopt::Result<Option<TyreSpec>> {
            let Some(src) = src else {
                return Ok(None);
            };
            let t = cache
                .tyres(src)?
                .first()
                .cloned()
                .ok_or_else(|| invalid(key, "no tyre given"))?;
            check_currencies(
                std::slice::from_ref(&t),
                &format!("{key} {}", source_name(Some(src), "<tyre dict>", "")),
                missions,
                &self.mission,
            )?;
            Ok(Some(t))
        };
        // (read in the order the fitment was always read: drive, steer, trailer)
        let drive = one(&self.drive_tyre, "drive_tyre")?;
        let steer = one(&self.steer_tyre, "steer_tyre")?;
        let trailer = one(&self.trailer_tyre, "trailer_tyre")?;
        Ok([steer, drive, trailer])
    }

    /// `tyre` at every position without its own tyre option (the steer, drive and, with a
    /// semitrailer checked by [`Opts::check_positions`], trailer tyre options' tyres at
    /// theirs; see [`Opts::position_tyres`]).
    pub fn fitment_with(
        &self,
        cache: &mut SpecCache,
        tyre: TyreSpec,
        missions: &[MissionSpec],
    ) -> tyreopt::Result<FitmentSpec> {
        let [steer, drive, trailer] = self.position_tyres(cache, missions)?;
        let rear = drive.unwrap_or_else(|| tyre.clone());
        let front = steer.unwrap_or(tyre);
        Ok(FitmentSpec {
            front,
            rear,
            trailer,
        })
    }
}
