"""Studies on a Dask cluster: the same results as in-process, spread over many machines.

The scenarios are cut into chunks; each chunk is one Dask task that runs
:func:`tyreopt.evaluate_many` in the worker (so each worker compiles a (truck, mission) once per
chunk, with the GIL released). Tasks are ordinary futures: they show in the dashboard's task
stream and progress panes under the ``tyreopt-evaluate`` / ``tyreopt-fleet`` prefixes, and
``distributed.progress(futures)`` draws the usual progress bar. A task whose worker dies is
rerun elsewhere by the scheduler (each chunk is a pure function of its scenarios), so a study
survives a lost worker with identical results. Each chunk travels to its worker as one
pickled blob (each distinct truck-and-mission part once) and its reports come back as one
bytes object (their compact JSON texts), received while the other tasks still run.

Files named in the scenarios (TOML, roads, engine maps) must be readable by the workers under
the same path (a shared file system), or be given as dicts / ``embedded:`` references.
"""

from __future__ import annotations

from typing import Any, Sequence

from . import Report, _native
from . import evaluate_many as _evaluate_many

__all__ = ["chunks", "submit_many", "evaluate_many", "fleet"]


def chunks(items: Sequence[Any], chunk_size: int) -> list[list[Any]]:
    """Cut ``items`` into consecutive lists of at most ``chunk_size``."""
    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise _native.InputError(f"chunk_size: must be an integer >= 1, got {chunk_size!r}")
    items = list(items)
    return [items[i : i + chunk_size] for i in range(0, len(items), chunk_size)]


class _Reports(list):
    """One chunk's reports (a list of :class:`Report`), as a task returns them. It pickles as
    one bytes object (``_native.pack_reports``: each report's compact JSON text on a line),
    and unpickles in one native call into reports that are decoded on first use; so the
    client decodes nothing to receive a chunk (it makes one small Python object per report).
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

    rests, rows = pickle.loads(blob)
    rests = [pickle.loads(r) for r in rests]
    scenarios = []
    for ri, fit, keys in rows:
        rest = rests[ri]
        scenarios.append({k: fit[k] if k in fit else rest[k] for k in keys})
    return _as_text(_evaluate_many(scenarios, threads=threads))


# Options that do not change what is compiled (the truck on the mission).
_FITMENT_KEYS = ("tyre", "steer_tyre", "drive_tyre", "rear_tyre", "trailer_tyre", "rrc_model",
                 "rrc_policy", "rrc_samples")
_FITMENT_SET = frozenset(_FITMENT_KEYS)


def _split(scenarios: Sequence[dict[str, Any]]) -> tuple[list[bytes], list[tuple]]:
    """Each scenario as its pickled compile part (the options but the fitment's: what is
    compiled, the same bytes for the same truck and mission built the same way) and a row
    (fitment options, key order)."""
    import pickle

    dumps = pickle.dumps
    fitset = _FITMENT_SET
    rests: list[bytes] = []
    rows: list[tuple] = []
    for i, s in enumerate(scenarios):
        if not isinstance(s, dict):
            raise _native.InputError(f"scenarios[{i}]: must be a dict of evaluate options")
        if fitset.isdisjoint(s):
            rest, fit = s, {}
        else:
            rest = {k: v for k, v in s.items() if k not in fitset}
            fit = {k: v for k, v in s.items() if k in fitset}
        rests.append(dumps(rest, protocol=5))
        rows.append((fit, tuple(s)))
    return rests, rows


def _pack(rests: list[bytes], rows: list[tuple], idx: list[int]) -> bytes:
    """The blob of one chunk (scenarios ``idx``): its distinct compile parts once each, then
    one (compile part, fitment options, key order) row per scenario."""
    import pickle

    local: dict[bytes, int] = {}
    out = []
    for i in idx:
        r = rests[i]
        j = local.setdefault(r, len(local))
        fit, keys = rows[i]
        out.append((j, fit, keys))
    return pickle.dumps((list(local), out), protocol=5)


def _submit(client: Any, scenarios: Sequence[dict[str, Any]], chunk_size: int,
            threads: int | None, group: bool) -> tuple[list[Any], list[int]]:
    """The chunk tasks and the order of the scenarios in them (input indices)."""
    import hashlib

    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise _native.InputError(f"chunk_size: must be an integer >= 1, got {chunk_size!r}")
    rests, rows = _split(scenarios)
    if group:
        # Scenarios with the same compile part go into the same chunks (so each chunk
        # compiles as few missions as possible), the groups in order of first appearance.
        groups: dict[bytes, list[int]] = {}
        for i, r in enumerate(rests):
            groups.setdefault(r, []).append(i)
        order = [i for g in groups.values() for i in g]
    else:
        order = list(range(len(rests)))
    # Each chunk travels as one pickled blob: `client.submit` walks every nested argument in
    # Python looking for futures (~0.4 ms per scenario dict, serially, on the client), and
    # dask's `tokenize` as much again; on bytes both are free. A chunk holds each distinct
    # compile part (the truck and mission dicts) once. The keys' token is a content hash of
    # the blobs, so the same study gets the same keys.
    blobs = [_pack(rests, rows, order[i : i + chunk_size])
             for i in range(0, len(order), chunk_size)]
    h = hashlib.blake2b(repr(threads).encode(), digest_size=16)
    for b in blobs:
        h.update(b)
    token = h.hexdigest()
    keys = [f"tyreopt-evaluate-{token}-{i}" for i in range(len(blobs))]
    if not blobs:
        return [], order
    # One message to the scheduler for all tasks (submit sends one per task). pure=False: the
    # keys are given (a content hash), so dask need not tokenize the blobs as well (~3 ms
    # per MB on the client).
    return client.map(_run_chunk_blob, blobs, key=keys, pure=False, threads=threads), order


def submit_many(client: Any, scenarios: Sequence[dict[str, Any]], chunk_size: int = 64,
                threads: int | None = 1) -> list[Any]:
    """Submit the chunks as tasks; returns one future per chunk (a list of reports each), in
    order — for ``distributed.progress``, ``as_completed`` or ``client.gather``. ``threads``:
    rayon threads per task (default 1: Dask's worker threads give the parallelism)."""
    return _submit(client, list(scenarios), chunk_size, threads, group=False)[0]


def evaluate_many(client: Any, scenarios: Sequence[dict[str, Any]], chunk_size: int = 64,
                  threads: int | None = 1, progress: bool = False,
                  group: bool = True) -> list[Report]:
    """:func:`tyreopt.evaluate_many` on a Dask cluster: the reports, in input order, identical
    to the in-process run. ``group``: put scenarios with the same truck and mission into the
    same chunks (so each chunk compiles as few missions as possible); the output order is
    still the input order. ``progress``: also draw ``distributed.progress`` (a notebook
    widget, or a text bar in a terminal).

    Each chunk's reports arrive as one bytes object and are decoded lazily, on first use
    (attribute access, ``to_dict``, equality); ``to_json(pretty=False)`` is their text as
    computed on the worker."""
    futures, order = _submit(client, list(scenarios), chunk_size, threads, group)
    if progress:
        from distributed import progress as _progress

        _progress(futures)
    # Each chunk's reports are fetched as soon as its task finishes (while the other tasks
    # still run), not all after the last one.
    from distributed import as_completed

    index = {f.key: i for i, f in enumerate(futures)}
    parts: list[list[Report]] = [[]] * len(futures)
    for f, part in as_completed(futures, loop=client.loop, with_results=True):
        parts[index[f.key]] = part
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
# workers: they get the resolved truck and missions), and the per-position tyres (unused by
# the ranking, as by ``tyreopt fleet``).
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
    from dask.base import tokenize

    token = tokenize(tyres, missions, rest)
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
