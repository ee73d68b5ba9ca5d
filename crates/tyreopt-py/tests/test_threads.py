"""Threads: the GIL is released, evaluate_many keeps input order at any thread count, and
inputs and results pickle."""

from __future__ import annotations

import pickle
import threading
import time

import pytest

import tyreopt


def scenarios(n: int, step_m: float = 100.0) -> list[dict]:
    tyres = tyreopt.default_tyres()
    return [
        {"tyre": tyres[i % 3], "payload_kg": 1000.0 * (i % 11), "step_m": step_m,
         "mission": tyreopt.default_missions()[i % 2]}
        for i in range(n)
    ]


def test_evaluate_many_order_and_thread_count_independent():
    sc = scenarios(12)
    one = tyreopt.evaluate_many(sc, threads=1)
    two = tyreopt.evaluate_many(sc, threads=2)
    default = tyreopt.evaluate_many(sc)
    assert [r.to_json() for r in one] == [r.to_json() for r in two] == [r.to_json() for r in default]
    # input order: each report is the one-by-one evaluation of its own scenario
    for s, r in zip(sc, one):
        assert r == tyreopt.evaluate(**s)
        assert r.subject.payload_kg == s["payload_kg"]
        assert r.subject.tyre == s["tyre"]["name"]


def test_scenarios_sharing_a_truck_and_mission():
    """Scenarios that select the same truck and mission resolve them once per thread; each
    report is still its own scenario's, whatever else differs (payload, step, load, shift,
    vehicle, tyres), and a tyre's error on a known truck and mission is the one-by-one one."""
    t = tyreopt.default_tyres()
    m = tyreopt.default_missions()[0]
    base = {"mission": m, "step_m": 200.0}
    sc = [dict(base, tyre=t[0]), dict(base, tyre=t[1]), dict(base, tyre=t[0], payload_kg=3000.0),
          dict(base, tyre=t[2], steer_tyre=t[0]), dict(base, tyre=t[1], step_m=100.0),
          dict(base, tyre=t[1], load="solid"), dict(base, tyre=t[2], shift="fuel-optimal"),
          dict(base, tyre=t[2], vehicle="tractor-semitrailer-40t", trailer_tyre=t[1]),
          dict(base, tyre=t[0]), dict(base, tyre=t[1], payload_kg=3000.0)]
    for k in (1, 2):
        got = tyreopt.evaluate_many(sc, threads=k)
        assert [g.to_json() for g in got] == [tyreopt.evaluate(**s).to_json() for s in sc]
    assert got[2].subject.payload_kg == 3000.0 and got[7].axles[2]["tyre"] == t[1]["name"]
    usd = dict(t[1], currency="USD")
    bad = sc[:3] + [dict(base, tyre=usd)]
    with pytest.raises(tyreopt.InputError) as one:
        tyreopt.evaluate(**bad[3])
    with pytest.raises(tyreopt.InputError) as many:
        tyreopt.evaluate_many(bad, threads=1)
    assert str(many.value) == f"scenarios[3]: {one.value}"


def test_dicts_read_as_json_dumps_reads_them():
    """Option dicts are read in Rust (json.dumps only for what that does not take): the same
    reports for numpy floats and ints, tuples for lists, ints for floats, sub-dicts shared by
    shallow copies, a dict object named by many scenarios; and json.dumps's errors where it
    raised."""
    import json

    import numpy as np

    base = tyreopt.default_tyres()[1]
    mission = tyreopt.default_missions()[1]
    plain = [{"tyre": json.loads(json.dumps(dict(base, pressure_kpa=p))), "step_m": 200.0,
              "mission": json.loads(json.dumps(mission))} for p in (750.0, 800.0, 850.0)]

    def odd(x):
        if isinstance(x, dict):
            return {k: odd(v) for k, v in x.items()}
        if isinstance(x, list):
            return tuple(odd(v) for v in x)
        if isinstance(x, float):
            return int(x) if x == int(x) else np.float64(x)
        return x

    shared = odd(base)
    variants = [
        [dict(shared, pressure_kpa=p) for p in (750, np.float64(800.0), 850)],  # shared sub-dicts
        [dict(base, pressure_kpa=p) for p in (750.0, 800.0, 850.0)],
    ]
    ref = [r.to_json() for r in tyreopt.evaluate_many(plain, threads=2)]
    for tyres in variants:
        sc = [{"tyre": t, "step_m": 200.0, "mission": mission} for t in tyres]
        assert [r.to_json() for r in tyreopt.evaluate_many(sc, threads=2)] == ref
        assert [tyreopt.evaluate(**s).to_json() for s in sc] == ref
    # NumPy scalars (DataFrame values) are their Python values, which json.dumps refuses
    sc = [{"tyre": dict(base, pressure_kpa=p), "step_m": 200.0, "mission": mission}
          for p in (np.int64(750), np.float32(800.0), np.int16(850))]
    assert [r.to_json() for r in tyreopt.evaluate_many(sc)] == ref
    # what json.dumps refuses or writes as invalid JSON is still an input error of the key
    for bad in (np.array([1.0, 2.0]), float("nan"), {1: 2}):
        with pytest.raises(tyreopt.InputError) as e:
            tyreopt.evaluate_many([{"tyre": dict(base, pressure_kpa=bad)}])
        assert str(e.value).startswith("scenarios[0]: ") and "tyre" in str(e.value)


def _rate_during(call) -> tuple[float, float]:
    """How fast a Python thread counts while ``call()`` runs once in this thread [counts/s],
    and how long the call took [s]. Had the call held the GIL, the counter could not have run
    during it at all."""
    count = 0
    stop = threading.Event()
    started = threading.Event()

    def counter():
        nonlocal count
        started.set()
        while not stop.is_set():
            count += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        started.wait()
        time.sleep(0.02)
        before = count
        t0 = time.perf_counter()
        call()
        elapsed = time.perf_counter() - t0
        during = count - before
    finally:
        stop.set()
        t.join()
    return during / elapsed, elapsed


def test_gil_probe_sees_a_held_gil():
    """The probe of the next tests: the counter runs at full speed while this thread sleeps,
    and hardly at all while it sorts a list of floats (C code that holds the GIL)."""
    import random

    free, _ = _rate_during(lambda: time.sleep(0.1))
    data = [random.random() for _ in range(300_000)]
    held, elapsed = _rate_during(data.sort)
    assert elapsed > 0.01
    assert held < 0.1 * free, (held, free)


def test_gil_released_during_evaluate_many():
    sc = scenarios(400, step_m=50.0)
    t0 = time.perf_counter()
    tyreopt.evaluate_many(sc[:1], threads=1)
    one = time.perf_counter() - t0
    n = max(2, min(len(sc), int(0.1 / one) + 1))  # one call of about 0.1 s
    free, _ = _rate_during(lambda: time.sleep(0.1))
    rs = []
    rate, elapsed = _rate_during(lambda: rs.extend(tyreopt.evaluate_many(sc[:n], threads=1)))
    assert len(rs) == n
    assert rate > 0.3 * free, (rate, free, elapsed, n)


def test_gil_released_during_evaluate():
    free, _ = _rate_during(lambda: time.sleep(0.1))
    rate, elapsed = _rate_during(lambda: tyreopt.evaluate(step_m=5))
    assert rate > 0.3 * free, (rate, free, elapsed)


def test_pickle_round_trip():
    r = tyreopt.evaluate(step_m=100)
    r2 = pickle.loads(pickle.dumps(r))
    assert r2 == r and r2.to_dict() == r.to_dict() and r2.to_json() == r.to_json()
    assert r2.fuel.l_per_100km == r.fuel.l_per_100km
    # the inputs: option dicts, and a compiled model (recompiled from its options)
    sc = scenarios(3)
    assert pickle.loads(pickle.dumps(sc)) == sc
    m = tyreopt.compile(payload_kg=5000, step_m=100)
    m2 = pickle.loads(pickle.dumps(m))
    t = tyreopt.default_tyres()[1]
    assert m2.evaluate(t) == m.evaluate(t)
    assert m2.cells == m.cells
    # a list of reports (what a Dask task returns)
    rs = tyreopt.evaluate_many(sc)
    assert pickle.loads(pickle.dumps(rs)) == rs


def test_sections_and_models_pickle_and_copy():
    """A report's sections pickle, copy and convert like the read-only mappings they are; a
    compiled model keeps the options it was compiled with, whatever the caller edits later."""
    import copy

    r = tyreopt.evaluate(step_m=200)
    for back in (pickle.loads(pickle.dumps(r.fuel)), copy.copy(r.fuel), copy.deepcopy(r.fuel)):
        assert back == r.fuel and back.l_per_100km == r.fuel.l_per_100km
    assert dict(r.fuel) == r.to_dict()["fuel"] and len(r.fuel) == len(r.to_dict()["fuel"])
    assert "l_per_100km" in r.fuel and r.wear["front_sources"].lateral > 0
    truck = tyreopt.default_truck()
    m = tyreopt.compile(truck=truck, step_m=200)
    ref = m.evaluate(tyreopt.default_tyres()[0]).to_json()
    truck["curb_mass_kg"] += 3000  # the caller's dict, edited after compiling
    m.options["truck"]["curb_mass_kg"] += 3000  # a copy, not the model's
    back = pickle.loads(pickle.dumps(m))
    assert back.evaluate(tyreopt.default_tyres()[0]).to_json() == ref


def test_received_reports_behave_as_computed():
    """Reports that arrive as text (unpickled, or a Dask chunk's packed reports) decode on
    first use: attributes, to_dict, to_json (compact and pretty), equality, feasible and
    pickling are those of the computed reports."""
    import tyreopt.dask as tdask
    from tyreopt import _native

    sc = scenarios(4) + [{"vehicle": "tractor-semitrailer-40t", "step_m": 200}]
    rs = tyreopt.evaluate_many(sc)
    texts = [r.to_json(False) for r in rs]
    blob = _native.pack_reports([r._n for r in rs])
    got = [tyreopt.Report(n) for n in _native.unpack_reports(blob)]
    assert [g.to_json(False) for g in got] == texts  # the text as received, not re-encoded
    assert got == rs and rs == got
    assert [g.to_json() for g in got] == [r.to_json() for r in rs]  # pretty: decoded
    assert [g.to_dict() for g in got] == [r.to_dict() for r in rs]
    assert [g.feasible for g in got] == [r.feasible for r in rs]
    assert got[4].axles[2]["position"] == rs[4].axles[2]["position"] == "trailer"
    assert got[0].fuel.l_per_100km == rs[0].fuel.l_per_100km
    assert got[1].flat() == rs[1].flat() and repr(got[1]) == repr(rs[1])
    # a received report pickles to the same bytes as the computed one
    assert [pickle.dumps(g) for g in got] == [pickle.dumps(r) for r in rs]
    # re-packing received reports gives the same blob
    assert _native.pack_reports([g._n for g in got]) == blob
    # a chunk's list pickles as one blob and unpickles to equal reports
    chunk = tdask._Reports(rs)
    back = pickle.loads(pickle.dumps(chunk))
    assert isinstance(back, list) and back == rs
    assert [b.to_json(False) for b in back] == texts
    assert _native.unpack_reports(_native.pack_reports([])) == []
    assert pickle.loads(pickle.dumps(tdask._Reports())) == []
    # packed compactly: the numbers as 8-byte values, the texts' shared parts once (these
    # 30 reports share 11 templates: half the texts' size; a long study's chunk, 1/3.6)
    many = [r._n for r in tyreopt.evaluate_many(scenarios(30, step_m=200.0))]
    assert len(_native.pack_reports(many)) < sum(len(n.to_json()) for n in many) / 1.8
    # any mix packs and comes back as the same texts: reordered and repeated received
    # reports, computed ones, and one received as text
    one = tyreopt.Report(_native.report_from_json(texts[2]))
    mix = [got[3], rs[0], got[1], got[1], one, rs[4]]
    again = _native.unpack_reports(_native.pack_reports([m._n for m in mix]))
    assert [a.to_json(False) for a in again] == [texts[i] for i in (3, 0, 1, 1, 2, 4)]


def test_received_report_errors():
    from tyreopt import _native

    with pytest.raises(tyreopt.InputError, match="not a pack_reports blob"):
        _native.unpack_reports(b"[1, 2]")
    # a damaged blob is refused whole when it arrives, never decoded into a wrong text
    blob = _native.pack_reports([r._n for r in tyreopt.evaluate_many(scenarios(2))])
    # the layout's tail: u32 M, M tag bytes, M 8-byte values
    m = next(m for m in range(1, len(blob) // 9)
             if int.from_bytes(blob[-9 * m - 4 : -9 * m], "little") == m)
    tag = len(blob) - 9 * m
    for bad, why in ((blob[:-1], "truncated"), (blob + b"x", "trailing bytes"),
                     (blob[:tag] + b"\x09" + blob[tag + 1 :], "unknown number tag")):
        with pytest.raises(tyreopt.InputError, match=f"packed reports: {why}"):
            _native.unpack_reports(bad)
    with pytest.raises(tyreopt.InputError, match="report JSON: control character"):
        _native.pack_reports([_native.report_from_json('{"fuel": "\x01"}')])
    bad = tyreopt.Report(_native.report_from_json('{"fuel": 1}'))
    with pytest.raises(tyreopt.InputError, match="report JSON"):
        bad.feasible
    with pytest.raises(tyreopt.InputError, match="report JSON"):
        bad.to_json(pretty=True)
