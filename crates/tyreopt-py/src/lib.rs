//! `tyreopt._native`: the Rust side of the `tyreopt` Python package (PyO3, abi3).
//!
//! Every function takes the CLI's scenario options as keyword arguments (module `opts`), reads
//! and validates them exactly as `tyreopt-cli` does, and releases the GIL for all file reading
//! and computation. Results cross to Python as the library's serde JSON (the CLI's `--json`), so
//! `Report.to_dict()` is the CLI's object by construction. The Python layer
//! (`python/tyreopt/`) adds pandas frames, attribute access, pickling and Dask.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;
use tyreopt::formats::load::Loader;
use tyreopt::study::optimize::{self as opt_study, CatalogueBest, Design, OptimizeSettings};
use tyreopt::study::select as select_study;
use tyreopt::study::sweep::{self as sweep_study, SweepParam};
use tyreopt::{Compiled, Fitment, FitmentSpec, Report, Scenario, TyreSpec};

mod opts;
mod packed;
use opts::{Opts, Source, SpecCache, invalid};

pyo3::create_exception!(
    tyreopt._native,
    InputError,
    PyValueError,
    "Bad input: the CLI's one-line message naming the file, line or key and what is allowed."
);
pyo3::create_exception!(
    tyreopt._native,
    ModelError,
    PyRuntimeError,
    "A numerical failure of the model (not the input's fault)."
);

/// A library error, kept as its one-line message and its kind (so it can cross threads).
#[derive(Debug, Clone)]
struct Fail {
    msg: String,
    input: bool,
}

impl From<tyreopt::Error> for Fail {
    fn from(e: tyreopt::Error) -> Self {
        Fail {
            msg: e.to_string().replace('\n', " "),
            input: e.is_input_error(),
        }
    }
}

impl Fail {
    fn prefixed(self, p: &str) -> Self {
        Fail {
            msg: format!("{p}: {}", self.msg),
            input: self.input,
        }
    }
}

impl From<Fail> for PyErr {
    fn from(f: Fail) -> PyErr {
        if f.input {
            InputError::new_err(f.msg)
        } else {
            ModelError::new_err(f.msg)
        }
    }
}

type Res<T> = std::result::Result<T, Fail>;

fn json<T: Serialize>(v: &T) -> Res<String> {
    serde_json::to_string(v).map_err(|e| Fail {
        msg: format!("json: {e}"),
        input: false,
    })
}

fn parse_kw(kw: Option<&Bound<'_, PyDict>>, extra: &[&str]) -> PyResult<Opts> {
    Ok(opts::parse(kw, extra)?.map_err(Fail::from)?)
}

/// The most rayon threads a call may ask for (a typo such as 100000 would start them all).
const MAX_THREADS: i64 = 1024;

/// The fleet's mission weights as given from Python: None or a sequence of numbers.
fn weights_arg(w: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
    match w {
        None => Ok(None),
        Some(w) if w.is_none() => Ok(None),
        Some(w) if w.cast::<pyo3::types::PyString>().is_ok() => Err(weights_err()),
        Some(w) => w.extract::<Vec<f64>>().map(Some).map_err(|_| weights_err()),
    }
}

fn weights_err() -> PyErr {
    InputError::new_err("fleet.weights: must be a list of numbers, one per mission (or None)")
}

/// `threads` as given from Python (None: all cores), checked into 1..=[`MAX_THREADS`].
fn threads_arg(threads: Option<i64>) -> PyResult<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(n) if (1..=MAX_THREADS).contains(&n) => Ok(Some(n as usize)),
        Some(n) => Err(InputError::new_err(format!(
            "threads: must be an integer from 1 to {MAX_THREADS} or None (all cores), got {n}"
        ))),
    }
}

/// A count or seed option as given from Python, checked to be >= 0.
fn non_negative(key: &str, v: i64) -> PyResult<usize> {
    usize::try_from(v)
        .map_err(|_| InputError::new_err(format!("{key}: must be an integer >= 0, got {v}")))
}

fn kw_get<'py>(kw: Option<&Bound<'py, PyDict>>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    match kw {
        Some(d) => Ok(d.get_item(key)?.filter(|v| !v.is_none())),
        None => Ok(None),
    }
}

/// Run `f` without the GIL, on a pool of `threads` threads when given (else rayon's global one).
fn run_detached<T: Send, F: FnOnce() -> Res<T> + Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: F,
) -> PyResult<T> {
    let r = py.detach(move || match threads {
        None => f(),
        Some(0) => Err(Fail::from(invalid(
            "threads",
            "must be >= 1 (or None: all cores)",
        ))),
        Some(n) => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
            Ok(pool) => pool.install(f),
            Err(e) => Err(Fail {
                msg: format!("threads: {e}"),
                input: false,
            }),
        },
    });
    Ok(r?)
}

/// How a received report is held until it is decoded.
#[derive(Clone)]
enum Received {
    /// Computed here: nothing but the decoded value.
    None,
    /// Its compact JSON text (one unpickled report).
    Text(Arc<str>),
    /// Report `.1` of a packed chunk (from a Dask worker, or a pickled list).
    Packed(Arc<packed::Packed>, usize),
}

/// One evaluation report (the library's `Report`). Either computed here, or received as its
/// compact JSON text or in a packed chunk (unpickled, or from a Dask worker) and decoded on
/// first use: `to_json()` of a received report is its text as computed (once it has decoded,
/// so that a damaged text is an error there too).
#[pyclass(module = "tyreopt._native", name = "NativeReport", frozen)]
struct NativeReport {
    report: OnceLock<std::result::Result<Arc<Report>, String>>,
    received: Received,
}

/// A report from its compact JSON text.
fn decode(text: &str) -> std::result::Result<Arc<Report>, String> {
    serde_json::from_str::<Report>(text)
        .map(Arc::new)
        .map_err(|e| format!("report JSON: {e}"))
}

impl NativeReport {
    /// The report, decoded from its text on first use (without the GIL).
    fn get(&self, py: Python<'_>) -> PyResult<Arc<Report>> {
        let r = match self.report.get() {
            Some(r) => r,
            None => py.detach(|| {
                self.report.get_or_init(|| {
                    let text = match &self.received {
                        Received::None => std::borrow::Cow::Borrowed(""),
                        Received::Text(t) => std::borrow::Cow::Borrowed(&**t),
                        Received::Packed(p, i) => std::borrow::Cow::Owned(p.text(*i)?),
                    };
                    decode(&text)
                })
            }),
        };
        r.clone().map_err(InputError::new_err)
    }

    fn compact_json(&self, py: Python<'_>) -> PyResult<std::borrow::Cow<'_, str>> {
        // A received text is handed on as it came, once it has decoded as a report (so a
        // damaged one is an InputError here too, not a JSON error or a wrong value later).
        match &self.received {
            Received::None => {}
            Received::Text(t) => {
                self.get(py)?;
                return Ok((&**t).into());
            }
            Received::Packed(p, i) => {
                // the text made once: decoded from it when not yet decoded, then handed on
                let text = py.detach(|| -> std::result::Result<String, String> {
                    let text = p.text(*i)?;
                    self.report.get_or_init(|| decode(&text)).clone()?;
                    Ok(text)
                });
                return text.map(Into::into).map_err(InputError::new_err);
            }
        }
        let r = self.get(py)?;
        py.detach(move || serde_json::to_string(&*r))
            .map(Into::into)
            .map_err(|e| ModelError::new_err(e.to_string()))
    }
}

#[pymethods]
impl NativeReport {
    /// The report as JSON text: compact, or pretty-printed like `tyreopt evaluate --json` when
    /// `pretty`.
    #[pyo3(signature = (pretty=false))]
    fn to_json(&self, py: Python<'_>, pretty: bool) -> PyResult<String> {
        if !pretty {
            return Ok(self.compact_json(py)?.into_owned());
        }
        let r = self.get(py)?;
        py.detach(move || serde_json::to_string_pretty(&*r))
            .map_err(|e| ModelError::new_err(e.to_string()))
    }

    /// Whether all three constraints are met.
    #[getter]
    fn feasible(&self, py: Python<'_>) -> PyResult<bool> {
        Ok(self.get(py)?.feasible)
    }

    /// Total cost [currency/100 km].
    #[getter]
    fn total_per_100km(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.cost.total_per_100km)
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        match other.cast::<NativeReport>() {
            Ok(o) => Ok(*self.get(py)? == *o.get().get(py)?),
            Err(_) => Ok(false),
        }
    }
}

fn native(r: Report) -> NativeReport {
    native_arc(Arc::new(r))
}

fn native_arc(r: Arc<Report>) -> NativeReport {
    NativeReport {
        report: OnceLock::from(Ok(r)),
        received: Received::None,
    }
}

fn received(r: Received) -> NativeReport {
    NativeReport {
        report: OnceLock::new(),
        received: r,
    }
}

/// A report from its compact JSON text (unpickling); decoded on first use, so a bad text
/// raises then (`InputError`, "report JSON: ...").
#[pyfunction]
fn report_from_json(text: String) -> NativeReport {
    received(Received::Text(Arc::from(text)))
}

/// Many reports as one compact bytes object (module `packed`: each report's JSON text with
/// its numbers as 8-byte values, the texts' shared parts once), without the GIL. The reports
/// of one received chunk, all and in order, are its bytes as received.
#[pyfunction]
fn pack_reports<'py>(
    py: Python<'py>,
    reports: Vec<Bound<'py, NativeReport>>,
) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
    // Each report as received, else its decoded value to serialise.
    let items = reports
        .iter()
        .map(|r| {
            let r = r.get();
            Ok(match &r.received {
                Received::None => Err(r.get(py)?),
                Received::Text(t) => {
                    r.get(py)?; // a text handed on has decoded as a report
                    Ok(Received::Text(t.clone()))
                }
                other => Ok(other.clone()),
            })
        })
        .collect::<PyResult<Vec<std::result::Result<Received, Arc<Report>>>>>()?;
    let buf = py.detach(move || -> std::result::Result<Vec<u8>, String> {
        if let Some(Ok(Received::Packed(p, _))) = items.first() {
            let whole = items.len() == p.len()
                && items.iter().enumerate().all(|(k, it)| {
                    matches!(it, Ok(Received::Packed(q, i)) if Arc::ptr_eq(p, q) && *i == k)
                });
            if whole {
                return Ok(p.raw().to_vec());
            }
        }
        let mut w = packed::Packer::default();
        for it in &items {
            match it {
                Err(r) => w.push_value(&**r)?,
                Ok(Received::Text(t)) => w.push_text(t),
                Ok(Received::Packed(p, i)) => w.push_packed(p, *i),
                Ok(Received::None) => {}
            }
        }
        w.finish()
    });
    // (a bad received text failed above, as an InputError, when it was decoded)
    let buf = buf.map_err(ModelError::new_err)?;
    Ok(pyo3::types::PyBytes::new(py, &buf))
}

/// The reports of a `pack_reports` bytes object, in order; each is decoded on first use.
#[pyfunction]
fn unpack_reports(py: Python<'_>, blob: &[u8]) -> PyResult<Vec<NativeReport>> {
    // The bytes object is immutable and alive for the call: read in place (one copy, kept
    // by the reports).
    let p = py
        .detach(move || packed::Packed::decode(blob.to_vec()))
        .map_err(InputError::new_err)?;
    let p = Arc::new(p);
    Ok((0..p.len())
        .map(|i| received(Received::Packed(p.clone(), i)))
        .collect())
}

/// For `tyreopt.dask`: each scenario's class, numbered in order of first appearance, such
/// that scenarios of one class have the same options outside `fitment` (the compile part):
/// the same keys in the same order, with values equal by exact type and value for `None`,
/// `bool`, `int`, `float` (by its bits: -0.0 is not 0.0) and `str`, and by identity for
/// anything else. Classes come from a 64-bit hash of that sequence, so two different compile
/// parts could (with a chance of about n²/2⁶⁴) share one; the classes only decide how a study
/// is cut into chunks, never what a scenario computes. A non-dict scenario is an input error
/// naming its index.
#[pyfunction]
fn _compile_classes(scenarios: &Bound<'_, PyList>, fitment: Vec<String>) -> PyResult<Vec<usize>> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
    use std::hash::{Hash, Hasher};
    let mut classes: HashMap<u64, usize> = HashMap::new();
    let mut out = Vec::with_capacity(scenarios.len());
    for (i, s) in scenarios.iter().enumerate() {
        let d = s.cast::<PyDict>().map_err(|_| {
            InputError::new_err(format!(
                "scenarios[{i}]: must be a dict of evaluate options"
            ))
        })?;
        let mut h = std::hash::DefaultHasher::new();
        for (k, v) in d.iter() {
            match k.cast_exact::<PyString>() {
                Ok(k) => {
                    let k = k.to_str()?;
                    if fitment.iter().any(|f| f == k) {
                        continue;
                    }
                    (0u8, k).hash(&mut h);
                }
                Err(_) => (1u8, k.as_ptr() as usize).hash(&mut h),
            }
            if v.is_none() {
                2u8.hash(&mut h);
            } else if let Ok(b) = v.cast_exact::<PyBool>() {
                (3u8, b.is_true()).hash(&mut h);
            } else if let Ok(f) = v.cast_exact::<PyFloat>() {
                (4u8, f.value().to_bits()).hash(&mut h);
            } else if let Some(n) = v
                .cast_exact::<PyInt>()
                .ok()
                .and_then(|n| n.extract::<i64>().ok())
            {
                (5u8, n).hash(&mut h);
            } else if let Ok(t) = v.cast_exact::<PyString>() {
                (6u8, t.to_str()?).hash(&mut h);
            } else {
                (7u8, v.as_ptr() as usize).hash(&mut h);
            }
        }
        let n = classes.len();
        out.push(*classes.entry(h.finish()).or_insert(n));
    }
    Ok(out)
}

/// The one scenario of `tyreopt evaluate`, evaluated with the process-wide loader.
fn evaluate_opts(o: &Opts) -> Res<Report> {
    let s = o.scenario(&mut SpecCache::default())?;
    Ok(tyreopt::evaluate(&s)?)
}

/// Nanoseconds the Rust work of the last `evaluate` call took (for the overhead benchmark).
static LAST_EVALUATE_NS: AtomicU64 = AtomicU64::new(0);

/// `tyreopt evaluate` with keyword options.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn evaluate(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<NativeReport> {
    let o = parse_kw(kwargs, &[])?;
    let r = run_detached(py, None, move || {
        let t = Instant::now();
        let r = evaluate_opts(&o);
        let ns = u64::try_from(t.elapsed().as_nanos()).unwrap_or(u64::MAX);
        LAST_EVALUATE_NS.store(ns, Ordering::Relaxed);
        r
    })?;
    Ok(native(r))
}

/// Seconds the Rust work (resolve, load, compile, evaluate) of the last `evaluate` took, timed
/// inside the call: `time of tyreopt.evaluate() - this` is that call's Python overhead.
#[pyfunction]
fn _last_evaluate_seconds() -> f64 {
    LAST_EVALUATE_NS.load(Ordering::Relaxed) as f64 * 1e-9
}

/// Per-call seconds (minimum, median) of the Rust work `evaluate(**kwargs)` does (resolve the
/// options, load, compile, evaluate), timed in Rust over `n` calls: the baseline of the
/// Python-overhead benchmark.
#[pyfunction]
#[pyo3(signature = (n, **kwargs))]
fn _bench_evaluate(
    py: Python<'_>,
    n: usize,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<(f64, f64)> {
    let o = parse_kw(kwargs, &[])?;
    run_detached(py, None, move || {
        let mut t = Vec::with_capacity(n.max(1));
        for _ in 0..n.max(1) {
            let t0 = Instant::now();
            std::hint::black_box(evaluate_opts(&o)?);
            t.push(t0.elapsed().as_secs_f64());
        }
        t.sort_by(f64::total_cmp);
        Ok((t[0], t[t.len() / 2]))
    })
}

/// Seconds of each phase of the last `evaluate_many` (for the benchmark): wall times, and for
/// the parallel phases also the summed busy time of their tasks.
#[derive(Default, Clone, Copy)]
struct Phases {
    parse: f64,
    resolve: f64,
    group: f64,
    compile: f64,
    compile_busy: f64,
    evaluate: f64,
    evaluate_busy: f64,
    resolve_cpu: f64,
    evaluate_cpu: f64,
    finish: f64,
    wrap: f64,
    parse_cpu: f64,
}

static LAST_PHASES: std::sync::Mutex<Phases> = std::sync::Mutex::new(Phases {
    parse: 0.0,
    resolve: 0.0,
    group: 0.0,
    compile: 0.0,
    compile_busy: 0.0,
    evaluate: 0.0,
    evaluate_busy: 0.0,
    resolve_cpu: 0.0,
    evaluate_cpu: 0.0,
    finish: 0.0,
    wrap: 0.0,
    parse_cpu: 0.0,
});

/// CPU time of this thread \[ns\] (Linux's schedstat; 0 where unavailable).
fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// CPU time of the current rayon pool's threads, summed \[s\].
fn pool_cpu() -> f64 {
    rayon::broadcast(|_| thread_cpu_ns()).iter().sum::<u64>() as f64 * 1e-9
}

/// Nanoseconds into an atomic sum.
fn add_ns(a: &AtomicU64, t: Instant) {
    let ns = u64::try_from(t.elapsed().as_nanos()).unwrap_or(u64::MAX);
    a.fetch_add(ns, Ordering::Relaxed);
}

/// Group items by their key (a hash and the text it hashes), the groups numbered in order of
/// first appearance: each item's group and each group's first item. Serially only by the
/// hash; every item's key is then checked against its group's first one on the pool, and only
/// a hash collision (never seen: 64 bits) falls back to comparing keys serially.
fn group_by_key(keys: &[(u64, &str)]) -> (Vec<usize>, Vec<usize>) {
    // The same text (shared by scenarios of one resolved compile part) is equal at once.
    let same = |a: &str, b: &str| std::ptr::eq(a, b) || a == b;
    let mut by_hash: HashMap<u64, usize> = HashMap::with_capacity(16);
    let mut first: Vec<usize> = Vec::new();
    let group: Vec<usize> = keys
        .iter()
        .enumerate()
        .map(|(i, (h, _))| {
            *by_hash.entry(*h).or_insert_with(|| {
                first.push(i);
                first.len() - 1
            })
        })
        .collect();
    let exact = keys
        .par_iter()
        .zip(group.par_iter())
        .with_min_len(64)
        .all(|((_, k), &g)| same(k, keys[first[g]].1));
    if exact {
        return (group, first);
    }
    let mut by_hash: HashMap<u64, Vec<usize>> = HashMap::new();
    let mut first: Vec<usize> = Vec::new();
    let mut group = Vec::with_capacity(keys.len());
    for (i, (h, k)) in keys.iter().enumerate() {
        let gs = by_hash.entry(*h).or_default();
        let g = match gs.iter().find(|&&g| same(keys[first[g]].1, k)) {
            Some(&g) => g,
            None => {
                gs.push(first.len());
                first.push(i);
                first.len() - 1
            }
        };
        group.push(g);
    }
    (group, first)
}

/// What a scenario compiles: its truck and mission, and their JSON text (with its hash) as
/// the key that groups the scenarios compiled together.
struct Part {
    truck: tyreopt::TruckSpec,
    mission: tyreopt::MissionSpec,
    /// All the missions the options name (the tyres' currencies are checked against each).
    missions: Vec<tyreopt::MissionSpec>,
    key: String,
    hash: u64,
}

/// A scenario resolved: its fitment and run options, and what it compiles (shared by the
/// scenarios whose options select the same truck and mission).
struct Resolved {
    fitment: FitmentSpec,
    options: tyreopt::scenario::Options,
    part: Arc<Part>,
}

/// How many distinct compile parts a resolver remembers (a study has a handful per thread;
/// one with a mission dict per scenario would only fill it).
const PART_MEMO_MAX: usize = 256;

/// A pool thread's spec cache and its memo of compile parts by the options that select them:
/// a scenario whose truck and mission options equal an earlier one's reads only its tyres.
#[derive(Default)]
struct Resolver {
    cache: SpecCache,
    parts: HashMap<u64, Vec<(Opts, Arc<Part>)>>,
    remembered: usize,
}

impl Resolver {
    fn resolve(&mut self, o: &Opts) -> Res<Resolved> {
        let h = o.compile_part_hash();
        let hit = self
            .parts
            .get(&h)
            .and_then(|v| v.iter().find(|(p, _)| p.same_compile_part(o)))
            .map(|(_, part)| part.clone());
        if let Some(part) = hit {
            let (fitment, options) =
                o.fitment_part(&mut self.cache, &part.truck, &part.missions)?;
            return Ok(Resolved {
                fitment,
                options,
                part,
            });
        }
        let (s, missions) = o.scenario_and_missions(&mut self.cache)?;
        let key = json(&(&s.truck, &s.mission))?;
        let mut kh = opts::WordHash::default();
        kh.bytes(0, key.as_bytes());
        let part = Arc::new(Part {
            truck: s.truck,
            mission: s.mission,
            missions,
            key,
            hash: kh.0,
        });
        if self.remembered < PART_MEMO_MAX {
            self.remembered += 1;
            self.parts
                .entry(h)
                .or_default()
                .push((o.clone(), part.clone()));
        }
        Ok(Resolved {
            fitment: s.fitment,
            options: s.options,
            part,
        })
    }
}

/// Evaluate many scenarios: each (truck, mission) is compiled once, then every scenario is
/// evaluated in parallel; results in input order, the same at any thread count. Everything
/// but the grouping's hash-map runs on the pool: the specs are resolved (each pool thread
/// with its own cache of parsed dicts and memo of compile parts, so the scenarios of one
/// truck and mission resolve and key them once per thread) in parallel.
fn evaluate_scenarios(opts: &[Opts], ph: &mut Phases) -> Res<Vec<Arc<Report>>> {
    let t = Instant::now();
    let cpu = pool_cpu();
    // One resolver per pool thread (each locked by its own thread only): a task's would be
    // made again for every piece rayon splits the work into.
    let resolvers: Vec<std::sync::Mutex<Resolver>> = (0..rayon::current_num_threads())
        .map(|_| std::sync::Mutex::default())
        .collect();
    let scen: Vec<Res<Resolved>> = opts
        .par_iter()
        .enumerate()
        .with_min_len(8)
        .map(|(i, o)| {
            let c = rayon::current_thread_index().unwrap_or(0) % resolvers.len();
            let mut r = resolvers[c].lock().unwrap_or_else(|e| e.into_inner());
            r.resolve(o)
                .map_err(|e| e.prefixed(&format!("scenarios[{i}]")))
        })
        .collect();
    // The first failure in input order, as a serial loop would stop at.
    let scen: Vec<Resolved> = scen.into_iter().collect::<Res<_>>()?;
    drop(resolvers);
    ph.resolve = t.elapsed().as_secs_f64();
    ph.resolve_cpu = pool_cpu() - cpu;
    let t = Instant::now();
    let keys: Vec<(u64, &str)> = scen
        .iter()
        .map(|s| (s.part.hash, s.part.key.as_str()))
        .collect();
    let (group, first) = group_by_key(&keys);
    drop(keys);
    ph.group = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let busy = AtomicU64::new(0);
    let loader = Loader::shared();
    let compiled: Vec<Res<Compiled>> = first
        .par_iter()
        .map(|&i| {
            let t = Instant::now();
            let p = &scen[i].part;
            let c = tyreopt::compile(&loader.truck(&p.truck)?, &loader.mission(&p.mission)?);
            add_ns(&busy, t);
            Ok(c?)
        })
        .collect();
    ph.compile = t.elapsed().as_secs_f64();
    ph.compile_busy = busy.swap(0, Ordering::Relaxed) as f64 * 1e-9;
    let t = Instant::now();
    let cpu = pool_cpu();
    // Each report boxed here, on the pool (a few kB moved once), not when it is wrapped.
    let results: Vec<Res<Arc<Report>>> = scen
        .par_iter()
        .zip(group.par_iter())
        .map(|(s, &g)| {
            let t = Instant::now();
            let c = compiled[g].as_ref().map_err(Clone::clone)?;
            let rrc = loader.rrc_setup(&s.options)?;
            let r = c.evaluate(&Fitment::new(&s.fitment, &rrc)?);
            add_ns(&busy, t);
            Ok(Arc::new(r?))
        })
        .collect();
    ph.evaluate = t.elapsed().as_secs_f64();
    ph.evaluate_busy = busy.load(Ordering::Relaxed) as f64 * 1e-9;
    ph.evaluate_cpu = pool_cpu() - cpu;
    let t = Instant::now();
    // The specs freed on the pool (each scenario's tyres, each compile part), not serially.
    scen.into_par_iter().for_each(drop);
    drop(compiled);
    let r = results
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.map_err(|e| e.prefixed(&format!("scenarios[{i}]"))))
        .collect();
    ph.finish = t.elapsed().as_secs_f64();
    r
}

/// `evaluate` for each dict of keyword options, on rayon (`threads`: pool size; None: all
/// cores). Reports in input order.
#[pyfunction]
#[pyo3(signature = (scenarios, threads=None))]
fn evaluate_many(
    py: Python<'_>,
    scenarios: &Bound<'_, PyList>,
    threads: Option<i64>,
) -> PyResult<Vec<NativeReport>> {
    let threads = threads_arg(threads)?;
    let t = Instant::now();
    let cpu = thread_cpu_ns();
    let mut opts = Vec::with_capacity(scenarios.len());
    let mut memo = opts::SourceMemo::default();
    for (i, s) in scenarios.iter().enumerate() {
        let d = s.cast::<PyDict>().map_err(|_| {
            InputError::new_err(format!(
                "scenarios[{i}]: must be a dict of evaluate options"
            ))
        })?;
        let o = opts::parse_with(Some(d), &[], &mut memo)?
            .map_err(|e| Fail::from(e).prefixed(&format!("scenarios[{i}]")))?;
        opts.push(o);
    }
    drop(memo);
    let parse = t.elapsed().as_secs_f64();
    let parse_cpu = thread_cpu_ns().saturating_sub(cpu) as f64 * 1e-9;
    let (rs, mut ph) = run_detached(py, threads, move || {
        let mut ph = Phases {
            parse,
            parse_cpu,
            ..Phases::default()
        };
        let rs = evaluate_scenarios(&opts, &mut ph)?;
        Ok((rs, ph))
    })?;
    let t = Instant::now();
    let out: Vec<NativeReport> = rs.into_iter().map(native_arc).collect();
    ph.wrap = t.elapsed().as_secs_f64();
    if let Ok(mut p) = LAST_PHASES.lock() {
        *p = ph;
    }
    Ok(out)
}

/// The phases of the last `evaluate_many` call, in seconds (for the benchmark): `parse` (the
/// dicts read, with the GIL), `resolve` (specs from the options), `group` (scenarios grouped
/// by truck and mission), `compile` and `evaluate` (parallel; `*_busy`: their tasks' summed
/// wall time; `*_cpu`: the pool threads' CPU time, where Linux's schedstat tells it),
/// `finish` (the specs freed, the results checked), `wrap` (the report objects made, with the
/// GIL); `parse_cpu`: the CPU time of `parse`.
#[pyfunction]
fn _last_evaluate_many_phases() -> HashMap<&'static str, f64> {
    let p = LAST_PHASES.lock().map(|p| *p).unwrap_or_default();
    HashMap::from([
        ("parse", p.parse),
        ("resolve", p.resolve),
        ("group", p.group),
        ("compile", p.compile),
        ("compile_busy", p.compile_busy),
        ("evaluate", p.evaluate),
        ("evaluate_busy", p.evaluate_busy),
        ("resolve_cpu", p.resolve_cpu),
        ("evaluate_cpu", p.evaluate_cpu),
        ("finish", p.finish),
        ("parse_cpu", p.parse_cpu),
        ("wrap", p.wrap),
    ])
}

/// `what` (optimize, fleet) designs or ranks one tyre for every position: a per-position tyre
/// option would be ignored, so it is refused (the CLI's commands take them).
fn no_positions(o: &Opts, what: &str) -> Res<()> {
    match o.position_keys().first() {
        Some(k) => Err(Fail::from(invalid(
            k,
            format!(
                "tyreopt.{what} does not take per-position tyres (the CLI's `tyreopt {what} \
                 --{}` does); evaluate such fitments with evaluate or evaluate_many",
                k.replace('_', "-")
            ),
        ))),
        None => Ok(()),
    }
}

/// A tyre `compare` could not evaluate on a mission (an input error of the tyre there, e.g.
/// outside the RRC surrogate's region), as the CLI lists it.
#[derive(Serialize)]
struct NotEvaluable {
    mission: String,
    tyre: String,
    reason: String,
}

/// `tyreopt compare`: every tyre on every mission (default: both default roads), in the CLI's
/// order (mission order, then feasible first, ascending total cost, ties by input order). A
/// tyre that cannot be evaluated on a mission is left out and listed with the reason (JSON
/// text); when none can be, the first one's reason is the error.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn compare(
    py: Python<'_>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Vec<NativeReport>, String)> {
    let o = parse_kw(kwargs, &[])?;
    let (rs, failed) = run_detached(py, None, move || {
        let mut cache = SpecCache::default();
        let s = o.resolve(&mut cache, true)?;
        o.check_free_position(&s.truck, "the compared tyres")?;
        // each tyre at the positions without their own tyre option, as the CLI's compare
        let fitments = s
            .tyres
            .iter()
            .map(|t| o.fitment_with(&mut cache, t.clone(), &s.missions))
            .collect::<tyreopt::Result<Vec<FitmentSpec>>>()?;
        let loader = Loader::shared();
        let truck = loader.truck(&s.truck)?;
        let rrc = loader.rrc_setup(&s.options)?;
        let mut all = Vec::new();
        let mut failed = Vec::new();
        for m in &s.missions {
            let c = tyreopt::compile(&truck, &loader.mission(m)?)?;
            let results: Vec<(usize, tyreopt::Result<Report>)> = fitments
                .par_iter()
                .enumerate()
                .map(|(i, f)| (i, Fitment::new(f, &rrc).and_then(|f| c.evaluate(&f))))
                .collect();
            let mut rs: Vec<(usize, Report)> = Vec::new();
            for (i, r) in results {
                match r {
                    Ok(r) => rs.push((i, r)),
                    Err(e) if e.is_input_error() => failed.push(NotEvaluable {
                        mission: m.name.clone(),
                        tyre: s.tyres[i].name.clone(),
                        reason: e.to_string(),
                    }),
                    Err(e) => return Err(e.into()),
                }
            }
            rs.sort_by(|x, y| {
                y.1.feasible
                    .cmp(&x.1.feasible)
                    .then(
                        x.1.cost
                            .total_per_100km
                            .total_cmp(&y.1.cost.total_per_100km),
                    )
                    .then(x.0.cmp(&y.0))
            });
            all.extend(rs.into_iter().map(|(_, r)| r));
        }
        if all.is_empty()
            && let Some(f) = failed.first()
        {
            return Err(Fail {
                msg: format!("no tyre could be evaluated; {}: {}", f.tyre, f.reason),
                input: true,
            });
        }
        Ok((all, json(&failed)?))
    })?;
    Ok((rs.into_iter().map(native).collect(), failed))
}

/// `tyreopt sweep`: `param` from `start` to `stop` in `steps` values (named parameters default
/// to the thesis's range). Returns (value, report) pairs in order.
#[pyfunction]
#[pyo3(signature = (param, start=None, stop=None, steps=21, **kwargs))]
fn sweep(
    py: Python<'_>,
    param: String,
    start: Option<f64>,
    stop: Option<f64>,
    steps: i64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(f64, NativeReport)>> {
    let steps = non_negative("steps", steps)?;
    let o = parse_kw(kwargs, &[])?;
    let pts = run_detached(py, None, move || {
        let p = SweepParam::parse(&param)?;
        let mut cache = SpecCache::default();
        let s = o.resolve(&mut cache, false)?;
        let base_tyre = s
            .tyres
            .first()
            .cloned()
            .ok_or_else(|| invalid("tyre", "no tyre given"))?;
        // the per-position tyre options at their positions, as the CLI's sweep
        o.check_positions(&s.truck)?;
        let fitment = o.fitment_with(&mut cache, base_tyre, &s.missions)?;
        let base = Scenario {
            truck: s.truck,
            fitment,
            mission: s
                .missions
                .into_iter()
                .next()
                .ok_or_else(|| invalid("mission", "no mission given"))?,
            options: s.options,
        };
        let (from, to) = match (start, stop, p.thesis_range()) {
            (Some(f), Some(t), _) => (f, t),
            (f, t, Some((lo, hi))) => {
                let hi = if p == SweepParam::Payload {
                    base.truck.payload_capacity()
                } else {
                    hi
                };
                (f.unwrap_or(lo), t.unwrap_or(hi))
            }
            _ => {
                return Err(Fail::from(invalid(
                    "param",
                    format!("{param}: give start and stop (no default range for scenario paths)"),
                )));
            }
        };
        let values = sweep_study::linspace(from, to, steps)?;
        Ok(sweep_study::run(&base, &p, &values)?)
    })?;
    Ok(pts
        .into_iter()
        .map(|p| (p.value, native(p.report)))
        .collect())
}

/// A catalogue: a CSV path (`tyreopt select --catalogue`), a list of tyre dicts, or the
/// embedded one.
fn catalogue_of(c: Option<&Source>) -> tyreopt::Result<Vec<TyreSpec>> {
    match c {
        None => select_study::default_catalogue(),
        Some(Source::Path(p)) => {
            let text = tyreopt::formats::load::read_text(p)?;
            select_study::read_catalogue(&text, &p.display().to_string())
        }
        Some(Source::Json(j)) => serde_json::from_str::<Vec<TyreSpec>>(j).map_err(|e| {
            tyreopt::Error::parse("<catalogue list>", 0, e.to_string().replace('\n', " "))
        }),
    }
}

fn catalogue_arg(c: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Source>> {
    match c.filter(|c| !c.is_none()) {
        None => Ok(None),
        Some(c) => Ok(Some(
            opts::source("catalogue", c, true)?.map_err(Fail::from)?,
        )),
    }
}

/// One ranked fitment (`tyreopt select --format json` row, with the full report).
#[derive(Serialize)]
struct RankedRow<'a> {
    rank: usize,
    front_index: usize,
    rear_index: usize,
    name: &'a str,
    front: &'a str,
    rear: &'a str,
    evaluable: bool,
    feasible: bool,
    note: Option<&'a str>,
    report: Option<&'a Report>,
}

fn select_json(ranked: &[select_study::Ranked], tyres: &[TyreSpec]) -> Res<String> {
    let rows: Vec<RankedRow> = ranked
        .iter()
        .map(|r| RankedRow {
            rank: r.rank,
            front_index: r.front_index,
            rear_index: r.rear_index,
            name: &r.name,
            front: &tyres[r.front_index].name,
            rear: &tyres[r.rear_index].name,
            evaluable: r.report.is_some(),
            feasible: r.feasible(),
            note: r.not_evaluable.as_deref(),
            report: r.report.as_ref(),
        })
        .collect();
    json(&rows)
}

/// `tyreopt select`: rank a catalogue (or `tyre=` list) for the first mission. JSON rows.
/// `check_currencies`: refuse tyres priced in a currency the mission cannot convert, as the
/// CLI's `select` does (off for the Dask fleet study's per-mission ranking, as `fleet` ranks).
#[pyfunction]
#[pyo3(signature = (catalogue=None, pairs=false, check_currencies=true, **kwargs))]
fn select(
    py: Python<'_>,
    catalogue: Option<&Bound<'_, PyAny>>,
    pairs: bool,
    check_currencies: bool,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let cat = catalogue_arg(catalogue)?;
    let o = parse_kw(kwargs, &[])?;
    run_detached(py, None, move || {
        if cat.is_some() && o.tyre.is_some() {
            return Err(Fail::from(invalid(
                "catalogue",
                "give either catalogue (CSV or list of tyres) or tyre, not both",
            )));
        }
        let mut cache = SpecCache::default();
        let tyres = match (&cat, &o.tyre) {
            (None, Some(_)) => o.resolve(&mut cache, false)?.tyres,
            (c, _) => catalogue_of(c.as_ref())?,
        };
        let mut o2 = o.clone();
        o2.tyre = None;
        let s = o2.resolve(&mut cache, false)?;
        let loader = Loader::shared();
        let m = s
            .missions
            .first()
            .ok_or_else(|| invalid("mission", "no mission given"))?;
        let src = match (&cat, &o.tyre) {
            (Some(c), _) => opts::source_name(Some(c), "<catalogue list>", ""),
            (None, Some(t)) => opts::source_name(Some(t), "<tyre dict>", ""),
            (None, None) => select_study::EMBEDDED_CATALOGUE_NAME.to_string(),
        };
        if check_currencies {
            opts::check_currencies(&tyres, &src, std::slice::from_ref(m), &o.mission)?;
        }
        // The per-position tyres stay at their positions and the catalogue's are ranked at
        // the others, as the CLI's `select --steer-tyre ...` (its rows name the tyres).
        o.check_positions(&s.truck)?;
        let given = o.position_tyres(&mut cache, std::slice::from_ref(m))?;
        let mut tyres = tyres;
        let mut pinned = select_study::NO_PINS;
        for (k, t) in given.into_iter().enumerate() {
            if let Some(t) = t {
                tyres.push(t);
                pinned[k] = Some(tyres.len() - 1);
            }
        }
        // a semitrailer's tyre follows the drive tyre given
        if s.truck.semitrailer.is_some() && pinned[2].is_none() {
            pinned[2] = pinned[1];
        }
        if pairs && (pinned[0].is_some() || pinned[1].is_some()) {
            return Err(Fail::from(invalid(
                "pairs",
                "ranks steer × drive pairs: it takes trailer_tyre but not steer_tyre or \
                 drive_tyre",
            )));
        }
        o.check_free_position(&s.truck, "the ranked tyres")?;
        let c = tyreopt::compile(&loader.truck(&s.truck)?, &loader.mission(m)?)?;
        let rrc = loader.rrc_setup(&s.options)?;
        let ranked = select_study::rank_pinned(&c, &rrc, &tyres, pairs, &pinned)?;
        select_json(&ranked, &tyres)
    })
}

#[derive(Serialize)]
struct OptJson<'a> {
    design: Design,
    total_per_100km: f64,
    feasible: bool,
    active_constraints: &'a [String],
    active_bounds: &'a [String],
    evaluations: usize,
    starts: usize,
    feasible_starts: usize,
    tyre_price: f64,
    currency: &'a str,
    best_catalogue: Option<CatalogueBest>,
    saving_per_100km: Option<f64>,
    report: &'a Report,
    /// The design rounded to an ETRTO size, a 25 kPa pressure step and a 0.5 mm tread step.
    buildable: Option<&'a opt_study::Buildable>,
    /// The positions the design runs at: every position of the vehicle (the CLI's default).
    positions: Vec<&'static str>,
}

/// One point of the cost–fuel front: the CLI's `optimize --pareto --format json` row, and the
/// currency of its cost.
#[derive(Serialize)]
struct ParetoRow<'a> {
    fuel_max_l_per_100km: f64,
    fuel_l_per_100km: f64,
    wet_start_pct: f64,
    ride_m_s2: f64,
    total_per_100km: f64,
    currency: &'a str,
    feasible: bool,
    pressure_kpa: f64,
    diameter_mm: f64,
    width_mm: f64,
    groove_mm: f64,
    evaluations: usize,
}

/// `tyreopt optimize --format json` (or `--pareto`: the rows of the front). JSON text.
#[pyfunction]
#[pyo3(signature = (starts=16, seed=2013, max_evals=150, pareto=false, points=8, **kwargs))]
fn optimize(
    py: Python<'_>,
    starts: i64,
    seed: i64,
    max_evals: i64,
    pareto: bool,
    points: i64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let starts = non_negative("starts", starts)?;
    let seed = non_negative("seed", seed)? as u64;
    let max_evals = non_negative("max_evals", max_evals)?;
    let points = non_negative("points", points)?;
    let o = parse_kw(kwargs, &[])?;
    run_detached(py, None, move || {
        no_positions(&o, "optimize")?;
        let s = o.resolve(&mut SpecCache::default(), false)?;
        let loader = Loader::shared();
        let rrc = loader.rrc_setup(&s.options)?;
        let base = s
            .tyres
            .first()
            .cloned()
            .ok_or_else(|| invalid("tyre", "no tyre given"))?;
        let m = s
            .missions
            .first()
            .ok_or_else(|| invalid("mission", "no mission given"))?;
        let base = tyreopt::Tyre::new(base, &rrc).map_err(|e| e.prefixed("tyre"))?;
        let c = tyreopt::compile(&loader.truck(&s.truck)?, &loader.mission(m)?)?;
        let mut st = OptimizeSettings::for_base(&base)?;
        st.starts = starts;
        st.seed = seed;
        st.max_evals_per_start = max_evals;
        let cur = c.mission().economics.currency.clone();
        if pareto {
            let front = opt_study::pareto(&c, &base, &st, points)?;
            let rows: Vec<ParetoRow> = front
                .iter()
                .map(|p| ParetoRow {
                    fuel_max_l_per_100km: p.fuel_max_l_per_100km,
                    fuel_l_per_100km: p.optimum.report.fuel.l_per_100km,
                    wet_start_pct: p.optimum.report.constraints.startability_wet.max_grade_pct,
                    ride_m_s2: p.optimum.report.constraints.ride.aw_rms_m_s2,
                    total_per_100km: p.optimum.total_per_100km,
                    currency: &cur,
                    feasible: p.optimum.feasible,
                    pressure_kpa: p.optimum.design.pressure_kpa,
                    diameter_mm: p.optimum.design.diameter_mm,
                    width_mm: p.optimum.design.width_mm,
                    groove_mm: p.optimum.design.groove_mm,
                    evaluations: p.optimum.evaluations,
                })
                .collect();
            return json(&rows);
        }
        let opt = opt_study::optimize(&c, &base, &st)?;
        let best = opt_study::best_catalogue(&c, &rrc, &select_study::default_catalogue()?)?;
        let saving = best
            .as_ref()
            .map(|b| b.total_per_100km - opt.total_per_100km);
        json(&OptJson {
            design: opt.design,
            total_per_100km: opt.total_per_100km,
            feasible: opt.feasible,
            active_constraints: &opt.active_constraints,
            active_bounds: &opt.active_bounds,
            evaluations: opt.evaluations,
            starts: opt.starts,
            feasible_starts: opt.feasible_starts,
            tyre_price: opt.tyre.price,
            currency: &cur,
            best_catalogue: best,
            saving_per_100km: saving,
            report: &opt.report,
            buildable: opt.buildable.as_ref(),
            positions: if c.truck().semitrailer.is_some() {
                vec!["steer", "drive", "trailer"]
            } else {
                vec!["steer", "drive"]
            },
        })
    })
}

/// The missions of a fleet study: the given ones, or the CLI's demonstration fleet.
fn fleet_missions(o: &Opts, s: &opts::Specs) -> Vec<tyreopt::MissionSpec> {
    if o.mission.is_empty() {
        tyreopt::study::fleet::demo_missions(&s.missions[0])
    } else {
        s.missions.clone()
    }
}

/// `tyreopt fleet --format json`. JSON text of the fleet result.
#[pyfunction]
#[pyo3(signature = (catalogue=None, weights=None, **kwargs))]
fn fleet(
    py: Python<'_>,
    catalogue: Option<&Bound<'_, PyAny>>,
    weights: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let weights = weights_arg(weights)?;
    let cat = catalogue_arg(catalogue)?;
    let o = parse_kw(kwargs, &[])?;
    run_detached(py, None, move || {
        no_positions(&o, "fleet")?;
        let tyres = catalogue_of(cat.as_ref())?;
        let s = o.resolve(&mut SpecCache::default(), false)?;
        let loader = Loader::shared();
        let missions = fleet_missions(&o, &s)
            .iter()
            .map(|m| loader.mission(m))
            .collect::<tyreopt::Result<Vec<_>>>()?;
        let w = weights.as_deref().filter(|w| !w.is_empty());
        let r = tyreopt::study::fleet::run(
            &loader.truck(&s.truck)?,
            &missions,
            w,
            &tyres,
            &loader.rrc_setup(&s.options)?,
        )?;
        json(&r)
    })
}

/// The specs the options select, as JSON `{truck, tyres, missions, options}` (files read, the
/// overrides applied); `fleet`: the fleet study's missions (the CLI's demonstration fleet when
/// no mission is given); `catalogue`: also the catalogue's tyres (`catalogue` key).
#[pyfunction]
#[pyo3(signature = (fleet=false, catalogue=None, **kwargs))]
fn resolve(
    py: Python<'_>,
    fleet: bool,
    catalogue: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let cat = catalogue_arg(catalogue)?;
    let o = parse_kw(kwargs, &[])?;
    run_detached(py, None, move || {
        if fleet {
            no_positions(&o, "fleet")?;
        }
        let s = o.resolve(&mut SpecCache::default(), false)?;
        let missions = if fleet {
            fleet_missions(&o, &s)
        } else {
            s.missions.clone()
        };
        #[derive(Serialize)]
        struct J<'a> {
            truck: &'a tyreopt::TruckSpec,
            tyres: &'a [TyreSpec],
            missions: &'a [tyreopt::MissionSpec],
            options: &'a tyreopt::Options,
            catalogue: Vec<TyreSpec>,
        }
        json(&J {
            truck: &s.truck,
            tyres: &s.tyres,
            missions: &missions,
            options: &s.options,
            catalogue: catalogue_of(cat.as_ref())?,
        })
    })
}

/// The fleet study's checks before it ranks, as `study::fleet::run` makes them: the mission
/// weights (None: equal) and one currency for all missions (`missions`: their JSON list, as
/// `resolve(fleet=True)` gives it). Returns the weights.
#[pyfunction]
#[pyo3(signature = (weights, missions))]
fn fleet_check(weights: Option<&Bound<'_, PyAny>>, missions: String) -> PyResult<Vec<f64>> {
    let weights = weights_arg(weights)?;
    let missions: Vec<tyreopt::MissionSpec> =
        serde_json::from_str(&missions).map_err(|e| ModelError::new_err(e.to_string()))?;
    let n = missions.len();
    let w = match weights.filter(|w| !w.is_empty()) {
        Some(w) if w.len() == n => w,
        Some(w) => {
            return Err(Fail::from(invalid(
                "fleet.weights",
                format!("{} weights for {} missions", w.len(), n),
            ))
            .into());
        }
        None => vec![1.0; n],
    };
    for (i, x) in w.iter().enumerate() {
        tyreopt::error::check_positive(&format!("fleet.weights[{i}]"), *x).map_err(Fail::from)?;
    }
    if let Some(first) = missions.first() {
        let cur = &first.economics.currency;
        if let Some(m) = missions.iter().find(|m| &m.economics.currency != cur) {
            return Err(Fail::from(invalid(
                "fleet missions' economics.currency",
                format!(
                    "mission {:?} counts in {} but {:?} in {cur}: a fleet's costs must share one currency (convert the fuel price and give exchange rates for tyre prices)",
                    m.name, m.economics.currency, first.name
                ),
            ))
            .into());
        }
    }
    Ok(w)
}

/// `tyreopt evaluate --trace`: the report and the per-step trace (JSON list of steps).
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn trace(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<(NativeReport, String)> {
    let o = parse_kw(kwargs, &[])?;
    let (r, t) = run_detached(py, None, move || {
        let s = o.scenario(&mut SpecCache::default())?;
        let i = s.load()?;
        let c = i.compile()?;
        let mut steps: Vec<tyreopt::drive::Step> = Vec::with_capacity(c.cycle().len());
        let r = c.evaluate_with(&i.fitment, &mut steps)?;
        Ok((r, json(&steps)?))
    })?;
    Ok((native(r), t))
}

/// A truck compiled on a mission: evaluate many tyres on it (compile once, evaluate many).
#[pyclass(module = "tyreopt._native", name = "NativeModel", frozen)]
struct NativeModel {
    compiled: Arc<Compiled>,
    rrc: tyreopt::tyre::RrcSetup,
}

fn tyre_arg(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Source> {
    Ok(opts::source(key, v, true)?.map_err(Fail::from)?)
}

fn first_tyre(
    src: &Source,
    cache: &mut SpecCache,
    key: &str,
    c: &Compiled,
) -> tyreopt::Result<TyreSpec> {
    let t = cache
        .tyres(src)?
        .into_iter()
        .next()
        .ok_or_else(|| invalid(key, "no tyre given"))?;
    let m = c.mission();
    tyreopt::mission::economics::check_price_currencies(
        std::slice::from_ref(&t),
        &opts::source_name(Some(src), "<tyre dict>", ""),
        &m.economics,
        &format!("compiled mission {}", m.name),
    )?;
    Ok(t)
}

#[pymethods]
impl NativeModel {
    /// Evaluate a tyre (path, dict; a list or `[[tyre]]` file: its first tyre) on every axle,
    /// but `drive_tyre` (alias `rear_tyre`) on the drive axle, `steer_tyre` on the steer axle
    /// and `trailer_tyre` on the semitrailer's (default: the drive tyre) when given.
    #[pyo3(signature = (tyre, drive_tyre=None, *, steer_tyre=None, trailer_tyre=None, rear_tyre=None))]
    fn evaluate(
        &self,
        py: Python<'_>,
        tyre: &Bound<'_, PyAny>,
        drive_tyre: Option<&Bound<'_, PyAny>>,
        steer_tyre: Option<&Bound<'_, PyAny>>,
        trailer_tyre: Option<&Bound<'_, PyAny>>,
        rear_tyre: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<NativeReport> {
        let arg = |key: &str, v: Option<&Bound<'_, PyAny>>| -> PyResult<Option<Source>> {
            match v {
                Some(v) if !v.is_none() => Ok(Some(tyre_arg(key, v)?)),
                _ => Ok(None),
            }
        };
        let base = tyre_arg("tyre", tyre)?;
        let drive = match (arg("drive_tyre", drive_tyre)?, arg("rear_tyre", rear_tyre)?) {
            (Some(_), Some(_)) => {
                return Err(InputError::new_err(
                    "rear_tyre: drive_tyre and rear_tyre are one option (rear_tyre is an alias)",
                ));
            }
            (d, r) => d.or(r),
        };
        let steer = arg("steer_tyre", steer_tyre)?;
        let trailer = arg("trailer_tyre", trailer_tyre)?;
        let c = self.compiled.clone();
        let rrc = self.rrc.clone();
        let r = run_detached(py, None, move || {
            let mut cache = SpecCache::default();
            let t = first_tyre(&base, &mut cache, "tyre", &c)?;
            let mut one = |s: &Option<Source>, key: &str| match s {
                Some(s) => first_tyre(s, &mut cache, key, &c).map(Some),
                None => Ok(None),
            };
            if trailer.is_some() && c.truck().spec().semitrailer.is_none() {
                return Err(Fail::from(invalid(
                    "trailer_tyre",
                    "the compiled vehicle has no semitrailer; a rigid takes steer_tyre and \
                     drive_tyre",
                )));
            }
            let rear = one(&drive, "drive_tyre")?.unwrap_or_else(|| t.clone());
            let front = one(&steer, "steer_tyre")?.unwrap_or(t);
            let trailer = one(&trailer, "trailer_tyre")?;
            let fit = Fitment::new(
                &FitmentSpec {
                    front,
                    rear,
                    trailer,
                },
                &rrc,
            )?;
            Ok(c.evaluate(&fit)?)
        })?;
        Ok(native(r))
    }

    /// Evaluate each tyre (the same on every axle) in parallel; reports in input order.
    #[pyo3(signature = (tyres, threads=None))]
    fn evaluate_many(
        &self,
        py: Python<'_>,
        tyres: &Bound<'_, PyList>,
        threads: Option<i64>,
    ) -> PyResult<Vec<NativeReport>> {
        let threads = threads_arg(threads)?;
        let srcs = tyres
            .iter()
            .enumerate()
            .map(|(i, t)| tyre_arg(&format!("tyres[{i}]"), &t))
            .collect::<PyResult<Vec<_>>>()?;
        let c = self.compiled.clone();
        let rrc = self.rrc.clone();
        let rs: Vec<Report> = run_detached(py, threads, move || {
            let mut cache = SpecCache::default();
            let specs = srcs
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    first_tyre(s, &mut cache, "tyre", &c)
                        .map(FitmentSpec::same)
                        .map_err(|e| Fail::from(e).prefixed(&format!("tyres[{i}]")))
                })
                .collect::<Res<Vec<_>>>()?;
            tyreopt::study::batch::evaluate_specs(&c, &rrc, &specs)
                .into_iter()
                .enumerate()
                .map(|(i, r)| r.map_err(|e| Fail::from(e).prefixed(&format!("tyres[{i}]"))))
                .collect()
        })?;
        Ok(rs.into_iter().map(native).collect())
    }

    /// Number of simulation cells of the compiled speed trace.
    #[getter]
    fn cells(&self) -> usize {
        self.compiled.cycle().len()
    }
}

/// Compile a truck on a mission (the tyres are given to `evaluate` instead).
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn compile(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<NativeModel> {
    for k in [
        "tyre",
        "steer_tyre",
        "drive_tyre",
        "rear_tyre",
        "trailer_tyre",
    ] {
        if kw_get(kwargs, k)?.is_some() {
            return Err(InputError::new_err(format!(
                "{k}: compile takes the truck and mission; give tyres to Model.evaluate"
            )));
        }
    }
    let o = parse_kw(kwargs, &[])?;
    let (c, rrc) = run_detached(py, None, move || {
        let s = o.resolve(&mut SpecCache::default(), false)?;
        let loader = Loader::shared();
        let m = s
            .missions
            .first()
            .ok_or_else(|| invalid("mission", "no mission given"))?;
        let c = tyreopt::compile(&loader.truck(&s.truck)?, &loader.mission(m)?)?;
        Ok((c, loader.rrc_setup(&s.options)?))
    })?;
    Ok(NativeModel {
        compiled: Arc::new(c),
        rrc,
    })
}

/// The embedded defaults as JSON: `truck`, `tyres`, `missions` or `catalogue`.
#[pyfunction]
fn defaults(py: Python<'_>, what: String) -> PyResult<String> {
    run_detached(py, None, move || match what.as_str() {
        "truck" => json(&tyreopt::scenario::default_truck()?),
        "tyres" => json(&tyreopt::scenario::default_tyres()?),
        "missions" => json(&tyreopt::scenario::default_missions()?),
        "catalogue" => json(&select_study::default_catalogue()?),
        other => Err(Fail::from(invalid(
            "what",
            format!("{other:?}: use truck, tyres, missions or catalogue"),
        ))),
    })
}

/// The embedded vehicles' names (`tyreopt vehicles`), for `vehicle=`.
#[pyfunction]
fn vehicle_names() -> Vec<&'static str> {
    tyreopt::scenario::VEHICLES
        .iter()
        .map(|(n, _)| *n)
        .collect()
}

/// An embedded vehicle as JSON of the truck TOML's shape.
#[pyfunction]
fn vehicle(py: Python<'_>, name: &Bound<'_, PyAny>) -> PyResult<String> {
    let name: String = name
        .extract()
        .map_err(|_| InputError::new_err("vehicle: must be a string, a name vehicles() lists"))?;
    run_detached(py, None, move || {
        json(&tyreopt::scenario::embedded_vehicle(&name)?)
    })
}

/// The names of the scenario options every function accepts.
#[pyfunction]
fn option_names() -> Vec<&'static str> {
    opts::OPTION_NAMES.to_vec()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add_class::<NativeReport>()?;
    m.add_class::<NativeModel>()?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(_bench_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(_last_evaluate_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_many, m)?)?;
    m.add_function(wrap_pyfunction!(_last_evaluate_many_phases, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(select, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(fleet, m)?)?;
    m.add_function(wrap_pyfunction!(resolve, m)?)?;
    m.add_function(wrap_pyfunction!(fleet_check, m)?)?;
    m.add_function(wrap_pyfunction!(trace, m)?)?;
    m.add_function(wrap_pyfunction!(compile, m)?)?;
    m.add_function(wrap_pyfunction!(report_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(pack_reports, m)?)?;
    m.add_function(wrap_pyfunction!(_compile_classes, m)?)?;
    m.add_function(wrap_pyfunction!(unpack_reports, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(option_names, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_names, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // Whether this is a dev-profile build (what scripts/test installs; not for benchmarks).
    m.add("_debug_build", cfg!(debug_assertions))?;
    Ok(())
}
