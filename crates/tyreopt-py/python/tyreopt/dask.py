"""Studies on a Dask cluster: the same results as in-process, spread over many machines.

The scenarios are cut into chunks; each chunk is one Dask task that runs
:func:`tyreopt.evaluate_many` in the worker (so each worker compiles a (truck, mission) once per
chunk, with the GIL released). Tasks are ordinary futures: they show in the dashboard's task
stream and progress panes under the ``tyreopt-evaluate`` / ``tyreopt-fleet`` prefixes, and
``distributed.progress(futures)`` draws the usual progress bar. A task whose worker dies is
rerun elsewhere by the scheduler (each chunk is a pure function of its scenarios), so a study
survives a lost worker with identical results. Each chunk travels to its worker as one
pickled blob (an object its scenarios share, once) and its reports come back as one compact
bytes object, received while the other tasks still run. An input error
names the scenario by its index in the study.

Files named in the scenarios (TOML, roads, engine maps) must be readable by the workers under
the same path (a shared file system), or be given as dicts / ``embedded:`` references.
"""

from __future__ import annotations

from typing import Any, Sequence

from . import Report, _native, _threads_arg
from . import evaluate_many as _evaluate_many

__all__ = ["chunks", "auto_chunk_size", "submit_many", "evaluate_many", "fleet"]


def chunks(items: Sequence[Any], chunk_size: int) -> list[list[Any]]:
    """Cut ``items`` into consecutive lists of at most ``chunk_size``."""
    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise _native.InputError(f"chunk_size: must be an integer >= 1, got {chunk_size!r}")
    items = list(items)
    return [items[i : i + chunk_size] for i in range(0, len(items), chunk_size)]


class _Reports(list):
    """One chunk's reports (a list of :class:`Report`), as a task returns them. It pickles as
    one bytes object (``_native.pack_reports``: each report's JSON text with its numbers as
    8-byte values and the texts' shared parts once, about a quarter of the text's size), and
    unpickles in one native call into reports that are decoded on first use; so the client
    decodes nothing to receive a chunk (it makes one small Python object per report).
    """

    __slots__ = ()

    def __reduce__(self):
        return (_unpack_reports, (_native.pack_reports([r._n for r in self]),))


def _unpack_reports(blob: bytes) -> _Reports:
    return _Reports(map(Report, _native.unpack_reports(blob)))


def _as_text(reports: list[Report]) -> _Reports:
    """The reports serialised now, in the task (in parallel with the other workers), rather
    than when the worker sends them (after the last task, when the client is waiting)."""
    return _unpack_reports(_native.pack_reports([r._n for r in reports]))


def _run_chunk_blob(blob: bytes, threads: int | None) -> list[Report]:
    import pickle

    idx, scenarios = pickle.loads(blob)
    try:
        reports = _evaluate_many(scenarios, threads=threads)
    except (_native.InputError, _native.ModelError) as e:
        raise _reindexed(e, idx) from None
    return _as_text(reports)


def _reindexed(e: Exception, idx: list[int]) -> Exception:
    """An input error of a chunk's scenario ``j`` ("scenarios[j]: ...") as the study's
    scenario ``idx[j]``, so the message names the scenario the caller gave."""
    msg = str(e)
    head, sep, rest = msg.partition("]")
    if sep and head.startswith("scenarios["):
        try:
            return type(e)(f"scenarios[{idx[int(head[10:])]}]{rest}")
        except (ValueError, IndexError):
            pass
    return e


def _scenario_index(e: BaseException) -> int:
    """N of an error "scenarios[N]: ..." (errors without one last)."""
    head, sep, _ = str(e).partition("]")
    try:
        return int(head[10:]) if sep and head.startswith("scenarios[") else 1 << 62
    except ValueError:
        return 1 << 62


# Options that do not change what is compiled (the truck on the mission).
_FITMENT_KEYS = ("tyre", "steer_tyre", "drive_tyre", "rear_tyre", "trailer_tyre", "rrc_model",
                 "rrc_policy", "rrc_samples")
_FITMENT_SET = frozenset(_FITMENT_KEYS)


def _grouped(scenarios: Sequence[dict[str, Any]]) -> list[int]:
    """The scenarios' indices with those of the same compile part (the options but the
    fitment's: what is compiled) together, the groups in order of first appearance and the
    scenarios in input order within each.

    A study built from lists shares its truck and mission objects, so the scenarios are first
    put in classes natively (`_native._compile_classes`: values by value for scalars, by
    identity for objects, no pickling); one scenario of each class is then pickled without
    its fitment, and classes whose bytes are equal (equal dicts that are other objects) are
    one group."""
    import pickle

    cls = _native._compile_classes(scenarios, list(_FITMENT_KEYS))
    first: dict[int, int] = {}
    for i, c in enumerate(cls):
        if c not in first:
            first[c] = i
    if len(first) <= 1:
        return list(range(len(cls)))
    fitset = _FITMENT_SET
    by_bytes: dict[bytes, int] = {}
    group_of = []
    for i in first.values():  # in class order, i.e. of first appearance
        part = {k: v for k, v in scenarios[i].items() if k not in fitset}
        group_of.append(by_bytes.setdefault(pickle.dumps(part, protocol=5), len(by_bytes)))
    g = [group_of[c] for c in cls]
    return sorted(range(len(cls)), key=g.__getitem__)  # stable: input order within a group


# Dask costs milliseconds of client and scheduler CPU per task (about 4 ms on this project's
# 2-core test machine, measured with empty tasks), and a scenario about 0.1-0.3 ms of worker
# time: chunks of up to 1000 keep that cost to a few per cent, 4 chunks per worker thread
# keep the load balanced (and a lost worker's rerun short), and at least 64 scenarios per
# chunk keep a small study from being cut finer than it is worth.
_CHUNK_MAX = 1000
_CHUNK_MIN = 64
_CHUNKS_PER_THREAD = 4


def auto_chunk_size(client: Any, n: int) -> int:
    """The chunk size ``chunk_size=None`` uses for ``n`` scenarios on ``client``'s cluster:
    about 4 chunks per worker thread, within 64..1000 scenarios. A cluster with no workers yet
    (one that scales up when work arrives) is taken as 16 threads."""
    threads = sum(client.nthreads().values()) or 16
    per = -(-n // (_CHUNKS_PER_THREAD * threads))  # ceil
    return max(_CHUNK_MIN, min(_CHUNK_MAX, per))


def _submit(client: Any, scenarios: Sequence[dict[str, Any]], chunk_size: int | None,
            threads: int | None, group: bool) -> tuple[list[Any], list[int]]:
    """The chunk tasks and the order of the scenarios in them (input indices)."""
    import pickle
    import uuid

    threads = _threads_arg(threads)
    if chunk_size is None:
        chunk_size = auto_chunk_size(client, len(scenarios))
    elif not isinstance(chunk_size, int) or chunk_size < 1:
        raise _native.InputError(
            f"chunk_size: must be an integer >= 1 or None (automatic), got {chunk_size!r}")
    if group:
        order = _grouped(scenarios)
    else:
        for i, s in enumerate(scenarios):
            if not isinstance(s, dict):
                raise _native.InputError(f"scenarios[{i}]: must be a dict of evaluate options")
        order = list(range(len(scenarios)))
    # Each chunk travels as one pickled blob (its input indices and its scenarios):
    # `client.submit` walks every nested argument in Python looking for futures (~0.4 ms per
    # scenario dict, serially, on the client), and dask's `tokenize` as much again; on bytes
    # both are free. Pickle writes an object the chunk's scenarios share (a truck, a mission,
    # a tyre) once, and the worker gets it back shared, so it reads it once.
    dumps = pickle.dumps
    blobs = []
    for j in range(0, len(order), chunk_size):
        idx = order[j : j + chunk_size]
        blobs.append(dumps((idx, [scenarios[i] for i in idx]), protocol=5))
    # The keys' token is random: files the scenarios name may change between two runs of
    # the same scenarios, and Dask would hand back a result it still holds under the same key.
    token = uuid.uuid4().hex
    keys = [f"tyreopt-evaluate-{token}-{i}" for i in range(len(blobs))]
    if not blobs:
        return [], order
    # One message to the scheduler for all tasks (submit sends one per task). pure=False: the
    # keys are given, so dask need not tokenize the blobs (~3 ms per MB on the client).
    return client.map(_run_chunk_blob, blobs, key=keys, pure=False, threads=threads), order


def submit_many(client: Any, scenarios: Sequence[dict[str, Any]], chunk_size: int | None = None,
                threads: int | None = 1) -> list[Any]:
    """Submit the chunks as tasks; returns one future per chunk (a list of reports each), in
    order — for ``distributed.progress``, ``as_completed`` or ``client.gather``.
    ``chunk_size``: scenarios per task (None: :func:`auto_chunk_size`). ``threads``: rayon
    threads per task (default 1: Dask's worker threads give the parallelism)."""
    return _submit(client, list(scenarios), chunk_size, threads, group=False)[0]


def evaluate_many(client: Any, scenarios: Sequence[dict[str, Any]],
                  chunk_size: int | None = None, threads: int | None = 1,
                  progress: bool = False, group: bool = True) -> list[Report]:
    """:func:`tyreopt.evaluate_many` on a Dask cluster: the reports, in input order, identical
    to the in-process run. ``chunk_size``: scenarios per task (None: about 4 tasks per
    worker thread, 64 to 1000 scenarios each; see :func:`auto_chunk_size`). ``group``: put scenarios with the same truck and mission into the
    same chunks (so each chunk compiles as few missions as possible); the output order is
    still the input order. ``progress``: also draw ``distributed.progress`` (a notebook
    widget, or a text bar in a terminal).

    Each chunk's reports arrive as one bytes object and are decoded lazily, on first use
    (attribute access, ``to_dict``, equality); ``to_json(pretty=False)`` is their text as
    computed on the worker. With bad scenarios, the study runs to its end and raises the
    error of the first bad one in input order (as in-process, unless an input error comes
    after a model error: in-process every scenario is read before any is evaluated)."""
    futures, order = _submit(client, list(scenarios), chunk_size, threads, group)
    if progress:
        from distributed import progress as _progress

        _progress(futures)
    # Each chunk's reports are fetched as soon as its task finishes (while the other tasks
    # still run), not all after the last one.
    from distributed import as_completed

    index = {f.key: i for i, f in enumerate(futures)}
    parts: list[list[Report]] = [[]] * len(futures)
    failed = []
    for f, part in as_completed(futures, loop=client.loop, with_results=True,
                                raise_errors=False):
        if f.status == "error":
            failed.append(f)
        else:
            parts[index[f.key]] = part
    if failed:
        # Each failed chunk stopped at its first bad scenario; the study's error is the one
        # of the first in input order, whichever chunk finished first.
        raise min((f.exception() for f in failed), key=_scenario_index)
    out: list[Report] = [None] * len(order)  # type: ignore[list-item]
    it = iter(order)
    for part in parts:
        for r in part:
            out[next(it)] = r
    return out


def _rank_mission(catalogue: list[dict[str, Any]], mission: dict[str, Any],
                  options: dict[str, Any]) -> list[dict[str, Any]]:
    import json

    return json.loads(_native.select(catalogue, False, False, mission=mission, **options))


# Options applied to the missions and the truck when they are resolved (not again on the
# workers: they get the resolved truck and missions), and the tyre options (the resolve call
# refuses per-position tyres for the fleet, as tyreopt.fleet does).
_MISSION_KEYS = ("mission", "road", "payload_kg", "load", "constant_speed_kmh",
                 "road_height_scale", "roughness", "step_m", "tyre", "steer_tyre",
                 "drive_tyre", "rear_tyre", "trailer_tyre", "vehicle", "truck", "shift")


def fleet(client: Any, catalogue: Any = None, weights: list[float] | None = None,
          **options: Any) -> dict[str, Any]:
    """:func:`tyreopt.fleet` on a Dask cluster: one task per mission ranks the catalogue on it
    (compiling the mission once); the per-mission and whole-fleet best are then chosen exactly
    as ``tyreopt fleet`` does. Returns the same dict as ``tyreopt.fleet``."""
    import json

    spec = json.loads(_native.resolve(True, catalogue, **options))
    missions = spec["missions"]
    tyres = spec["catalogue"]
    if not missions or not tyres:
        raise _native.InputError("fleet: needs at least one mission and one tyre")
    w = _native.fleet_check(weights, json.dumps(missions))
    rest = {k: v for k, v in options.items() if k not in _MISSION_KEYS}
    rest["truck"] = spec["truck"]
    rest.pop("catalogue", None)
    import uuid

    token = uuid.uuid4().hex  # random, as for evaluate_many (named files may change)
    futures = [
        client.submit(_rank_mission, tyres, m, rest, key=f"tyreopt-fleet-{token}-{i}")
        for i, m in enumerate(missions)
    ]
    ranked = client.gather(futures)
    return _aggregate(ranked, missions, w, tyres)


def _aggregate(ranked: list[list[dict[str, Any]]], missions: list[dict[str, Any]],
               w: list[float], tyres: list[dict[str, Any]]) -> dict[str, Any]:
    """The fleet study's choice from per-mission rankings (the rules of the library's
    ``study::fleet::run``: the fleet tyre is the lowest weighted mean total cost among the
    tyres feasible on every mission; sums in mission order)."""

    def total(r: dict[str, Any]) -> float | None:
        rep = r.get("report")
        return None if rep is None else rep["cost"]["total_per_100km"]

    def cost(mi: int, ti: int) -> float | None:
        for r in ranked[mi]:
            if r["front_index"] == ti:
                return total(r) if r["feasible"] else None
        return None

    wsum = 0.0
    for x in w:  # sequential, like Rust's iterator sum (not Python's compensated sum())
        wsum += x
    fleet_tyre: tuple[int, float] | None = None
    for ti in range(len(tyres)):
        acc = 0.0
        ok = True
        for mi in range(len(missions)):
            c = cost(mi, ti)
            if c is None:
                ok = False
                break
            acc += w[mi] * c
        if ok and (fleet_tyre is None or acc / wsum < fleet_tyre[1]):
            fleet_tyre = (ti, acc / wsum)
    per_mission = 0.0
    all_best = True
    currency = ""
    out = []
    for mi, m in enumerate(missions):
        first = ranked[mi][0] if ranked[mi] else None
        best = first if first is not None and first.get("report") is not None else None
        if best is not None:
            currency = best["report"]["cost"]["currency"]
        t = total(best) if best is not None else None
        if t is not None and best["feasible"]:
            per_mission += w[mi] * t
        else:
            all_best = False
        out.append({
            "mission": m["name"],
            "road": best["report"]["subject"]["road"] if best is not None else m["road"],
            "payload_kg": m["payload_kg"],
            "weight": w[mi],
            "best": best["name"] if best is not None else None,
            "best_total_per_100km": t,
            "best_feasible": bool(best is not None and best["feasible"]),
            "fleet_tyre_total_per_100km": cost(mi, fleet_tyre[0]) if fleet_tyre else None,
            "feasible_count": sum(1 for r in ranked[mi] if r["feasible"]),
            "evaluable_count": sum(1 for r in ranked[mi] if r.get("report") is not None),
        })
    return {
        "missions": out,
        "fleet_tyre": tyres[fleet_tyre[0]]["name"] if fleet_tyre else None,
        "fleet_tyre_total_per_100km": fleet_tyre[1] if fleet_tyre else None,
        "per_mission_total_per_100km": per_mission / wsum if all_best else None,
        "currency": currency,
    }
