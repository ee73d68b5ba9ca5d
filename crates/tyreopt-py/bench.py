"""Benchmarks of the Python package (not a test): Python overhead per evaluate over the Rust
call, evaluate_many from 1 to 2 threads, and Dask from 1 to 2 worker processes.

    .venv/bin/python crates/tyreopt-py/bench.py [--dask-n 10000]

with a release wheel installed in .venv (scripts/test installs a dev build; see the README).

Times are wall-clock on whatever machine runs it; on a shared machine compare the ratios.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import tyreopt
from tyreopt import _native


def _overhead_of(label: str, n: int, kw: dict) -> None:
    tyreopt.evaluate(**kw)  # warm the caches (RRC surrogate, parsed files)
    over, py, rust = [], [], []
    for _ in range(n):
        t0 = time.perf_counter()
        tyreopt.evaluate(**kw)
        t = time.perf_counter() - t0
        r = _native._last_evaluate_seconds()
        py.append(t)
        rust.append(r)
        over.append(t - r)
    med = statistics.median
    over.sort()
    r_min, r_med = _native._bench_evaluate(n, **kw)
    print(f"evaluate, {label}, {n} calls: tyreopt.evaluate() median {med(py)*1e6:.1f} µs, "
          f"its Rust work median {med(rust)*1e6:.1f} µs (in a Rust loop: median "
          f"{r_med*1e6:.1f} µs)")
    print(f"  Python overhead per evaluate: median {med(over)*1e6:.2f} µs, "
          f"10th percentile {over[n // 10]*1e6:.2f} µs, 90th {over[9 * n // 10]*1e6:.2f} µs; "
          f"median wall time minus the Rust loop's: {(med(py) - r_med)*1e6:.2f} µs")
    return med(over)


def overhead(n: int, tmp: str) -> dict[str, float]:
    """Per call: wall time of tyreopt.evaluate() minus the Rust work of that same call (timed
    inside it), so machine load that slows both cancels out. Two scenarios: a 1 km road (the
    call path itself) and LongHaul at step_m=200 (100 km; after the Rust work has been through
    the CPU caches)."""
    import os

    road = os.path.join(tmp, "road_1km.csv")
    with open(road, "w") as f:
        f.write("distance_m,speed_kmh,grade_pct\n0,60,0\n1000,60,0\n")
    return {"1 km road": _overhead_of("1 km road", n, {"road": road, "step_m": 200.0}),
            "LongHaul": _overhead_of("LongHaul step_m=200", n, {"step_m": 200.0})}


def _machine() -> tuple[float, float]:
    """This machine's busy CPU time (all processes, the kernel and the hypervisor's steal)
    and its steal time alone, in seconds since boot (Linux /proc/stat; zeros elsewhere)."""
    import os

    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return 0.0, 0.0
    hz = os.sysconf("SC_CLK_TCK")
    busy = sum(v) - v[3] - v[4]  # all but idle and iowait (guest time is within user)
    return busy / hz, (v[7] if len(v) > 7 else 0) / hz


# --fresh: every scenario with its own dict copies.
_FRESH = False


def scenarios(n: int, fresh: bool | None = None) -> list[dict]:
    """``n`` distinct scenarios (up to 10 020): 2 missions x 3 tyres x 167 pressures (700 to
    899.2 kPa in 1.2 kPa steps) x 10 payloads (0 to 9 t), the mission changing fastest, as a
    study built from lists is: the scenarios share the missions' and the tyre variants' dict
    objects. ``fresh``: every scenario its own copies instead (the costliest case for reading
    and sending them). No two scenarios are the same, so no cache can skip one."""
    fresh = _FRESH if fresh is None else fresh
    tyres = tyreopt.default_tyres()
    missions = tyreopt.default_missions()
    variants: dict[tuple[int, int], dict] = {}
    out = []
    for i in range(n):
        key = ((i // 2) % 3, (i // 6) % 167)
        t = variants.get(key)
        if t is None or fresh:
            t = dict(tyres[key[0]])
            t["pressure_kpa"] = 700.0 + key[1] * 1.2
            variants[key] = t
        m = missions[i % 2]
        out.append({"tyre": t, "payload_kg": 1000.0 * ((i // 1002) % 10), "step_m": 200.0,
                    "mission": copy.deepcopy(m) if fresh else m})
    return out


def threads(n: int, reps: int) -> dict[str, float]:
    """evaluate_many on 1 and 2 threads, the runs alternating 1, 2, 1, 2, ... (``reps``
    pairs, so that each pair sees about the same machine load): the median of the pairs'
    ratios, and the best run of each against the other's best. Where the time goes: the
    phases of the last call of each (`_native._last_evaluate_many_phases`). The serial ones
    (reading the dicts with the GIL, grouping, finishing, making the report objects) against
    the CPU time of the parallel ones (resolving the specs, compiling, evaluating) bound the
    speed-up as Amdahl's law does, 1 / (s + (1 - s) / 2) for a serial share s; CPU times
    hardly change with the machine's load, wall times do."""
    sc = scenarios(n)
    tyreopt.evaluate_many(sc[:10])
    wall: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}
    phases: dict[int, dict[str, float]] = {}
    other: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(reps):
        for k in (1, 2):
            m0 = _machine()
            c0, w0 = time.process_time(), time.perf_counter()
            tyreopt.evaluate_many(sc, threads=k)
            wall[k].append(time.perf_counter() - w0)
            cpu[k].append(time.process_time() - c0)
            m1 = _machine()
            # CPU the rest of the machine took meanwhile (other processes, steal), in cores
            other[k].append(max(0.0, m1[0] - m0[0] - cpu[k][-1]) / wall[k][-1])
            phases[k] = _native._last_evaluate_many_phases()
    share: dict[int, float] = {}
    med = statistics.median
    for k in (1, 2):
        p = phases[k]
        serial = p["parse_cpu"] + p["group"] + p["finish"] + p["wrap"]
        par = p["resolve_cpu"] + p["compile_busy"] + p["evaluate_cpu"]
        share[k] = serial / (serial + par) if serial + par > 0 else 0.0
        print(f"evaluate_many, {n} scenarios, {k} thread(s), {reps} runs: median "
              f"{med(wall[k]):.3f} s, best {min(wall[k]):.3f} s ({n/min(wall[k]):.0f}/s), CPU "
              f"time / wall time {med(c / w for c, w in zip(cpu[k], wall[k])):.2f}; the rest "
              f"of the machine meanwhile: median {med(other[k]):.2f} cores")
        print(f"  last call's phases per scenario: serial {serial/n*1e6:.1f} µs (reading the "
              f"dicts {p['parse_cpu']/n*1e6:.1f} µs CPU, grouping {p['group']/n*1e6:.1f}, "
              f"finishing {p['finish']/n*1e6:.1f}, report objects {p['wrap']/n*1e6:.1f}); "
              f"parallel, CPU: resolving {p['resolve_cpu']/n*1e6:.1f} µs, compiling "
              f"{p['compile_busy']/n*1e6:.1f}, evaluating {p['evaluate_cpu']/n*1e6:.1f} "
              f"(evaluate phase CPU / wall {p['evaluate_cpu']/max(p['evaluate'], 1e-9):.2f})")
    pairs = sorted(zip((a / b for a, b in zip(wall[1], wall[2])), other[2]))
    ratios = [r for r, _ in pairs]
    s = share[2]
    best = min(wall[1]) / min(wall[2])
    quiet = [r for r, o in pairs if o < 0.05]
    print(f"  pairs whose 2-thread run had the machine to itself (the rest < 0.05 cores): "
          f"{len(quiet)}" + (f", median {med(quiet):.2f}x" if quiet else ""))
    print(f"  speed-up 1 -> 2 threads: median of the pairs {med(ratios):.2f}x (pairs: "
          f"{', '.join(f'{r:.2f}' for r in ratios)}), best/best {best:.2f}x; serial share of "
          f"the CPU time {s:.1%}, bounding it at {1 / (s + (1 - s) / 2):.2f}x")
    return {"ratio": med(ratios), "best": best, "ratio_min": ratios[0],
            "ratio_max": ratios[-1], "share": s, "bound": 1 / (s + (1 - s) / 2)}


def _phases(client, sc: list[dict], chunk: int | None, idle: float) -> dict[str, float]:
    """One run of tyreopt.dask.evaluate_many, its time line from the task stream (the
    workers' clocks are this machine's): `head`, from the call to the first task's start
    (the client prepares and submits the chunks); `tail`, from the last task's end to the
    return (the last results sent, received and put in input order); the workers' compute
    time in all; and the client's CPU time (this process: the client and LocalCluster's
    scheduler), net of ``idle`` CPU seconds per second."""
    import distributed
    import tyreopt.dask as tdask

    with distributed.get_task_stream(client) as ts:
        t0, c0 = time.time(), time.process_time()
        tdask.evaluate_many(client, sc, chunk_size=chunk)
        t1, c1 = time.time(), time.process_time()
    ss = [s for task in ts.data for s in task["startstops"] if s["action"] == "compute"]
    return {"total": t1 - t0, "cpu": c1 - c0 - idle * (t1 - t0),
            "head": min(s["start"] for s in ss) - t0, "tail": t1 - max(s["stop"] for s in ss),
            "compute": sum(s["stop"] - s["start"] for s in ss)}


def _workers_cpu(client) -> float:
    return sum(client.run(time.process_time).values())


def _warm(sc: list[dict]) -> int:
    return len(tyreopt.evaluate_many(sc, threads=1))


def _cluster(w: int):
    import distributed

    return distributed.LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                                    dashboard_address=None)


def dask(n: int, chunk: int | None, reps: int) -> dict:
    """Dask on a 1-worker and a 2-worker LocalCluster (one thread per worker process), the
    runs alternating 1, 2, 1, 2, ... so that each pair sees about the same machine load; the
    speed-up is the median of the pairs' ratios. Each run has its cluster to itself: the
    cluster is started, warmed (every worker has compiled both missions and fitted the
    tyres' surrogates once, as in any long study) and closed around it, so an idle second
    cluster (its scheduler in this process, its worker processes) takes no CPU from it.

    What bounds the speed-up is the client-side cost: the CPU time of this process during a
    run (preparing and submitting the chunks, LocalCluster's scheduler, receiving the reports)
    against the workers' CPU time (their processes', over the run). CPU times hardly change
    with the machine's load, wall times do; counting all of the client's CPU time as serial
    (pessimistic: most of it overlaps the workers'), 2 workers can be at most
    (C + W) / (C + W / 2) times faster than 1. C is net of what this process spends with the
    cluster idle (its scheduler's and client's periodic work, per second of wall time,
    measured just before), which is not a cost of the study."""
    import distributed
    import tyreopt.dask as tdask

    sc = scenarios(n)
    ref = [r.to_json(False) for r in tyreopt.evaluate_many(sc)]
    med = statistics.median
    wall: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}
    wcpu: dict[int, list[float]] = {1: [], 2: []}
    idles: dict[int, list[float]] = {1: [], 2: []}
    other: dict[int, list[float]] = {1: [], 2: []}
    ph: dict[int, dict[str, float]] = {}
    for rep in range(reps):
        for w in (1, 2):
            with _cluster(w) as cl, distributed.Client(cl, set_as_default=False) as k:
                k.wait_for_workers(w)
                # warm: every worker evaluates a few scenarios of both missions (loads the
                # roads and fits the tyres' surrogates, as at the start of any long study)
                k.run(_warm, sc[:12])
                if rep == 0 and w == 2:
                    print(f"dask: chunk size {chunk or tdask.auto_chunk_size(k, n)} on 2 "
                          f"workers{'' if chunk else ' (automatic)'}")
                p0, t0 = time.process_time(), time.perf_counter()
                time.sleep(0.5)
                idle = (time.process_time() - p0) / (time.perf_counter() - t0)
                idles[w].append(idle)
                w0 = _workers_cpu(k)
                m0 = _machine()
                t0, p0 = time.perf_counter(), time.process_time()
                out = tdask.evaluate_many(k, sc, chunk_size=chunk)
                wall[w].append(time.perf_counter() - t0)
                ours = time.process_time() - p0
                m1 = _machine()
                cpu[w].append(ours - idle * wall[w][-1])
                wcpu[w].append(_workers_cpu(k) - w0)
                # the rest of the machine meanwhile (other processes, steal; the nannies'
                # little is counted here too), in cores
                other[w].append(max(0.0, m1[0] - m0[0] - ours - wcpu[w][-1]) / wall[w][-1])
                assert [r.to_json(False) for r in out] == ref, "Dask results differ"
                del out
                if rep == reps - 1:
                    ph[w] = _phases(k, sc, chunk, idle)
    pairs = sorted(zip((a / b for a, b in zip(wall[1], wall[2])), other[2]))
    ratios = [r for r, _ in pairs]
    quiet = [r for r, o in pairs if o < 0.05]
    share = {w: med(c / (c + x) for c, x in zip(cpu[w], wcpu[w])) for w in (1, 2)}
    print(f"dask: this process with the cluster idle: {med(idles[1]):.3f} (1 worker), "
          f"{med(idles[2]):.3f} (2 workers) s of CPU per s")
    for w in (1, 2):
        print(f"dask, {n} evaluations, {w} worker(s), {reps} runs: median {med(wall[w]):.2f} s "
              f"({n/med(wall[w]):.0f}/s; min {min(wall[w]):.2f}, max {max(wall[w]):.2f}); "
              f"CPU time: client {med(cpu[w]):.3f} s (net of idle), workers {med(wcpu[w]):.2f} s "
              f"(client share {share[w]:.1%}); the rest of the machine meanwhile: median "
              f"{med(other[w]):.2f} cores")
    print(f"  speed-up 1 -> 2 workers: median {med(ratios):.2f}x (pairs: "
          f"{', '.join(f'{r:.2f}' for r in ratios)}), best/best "
          f"{min(wall[1]) / min(wall[2]):.2f}x; results identical to in-process")
    print(f"  pairs whose 2-worker run had the machine to itself (the rest < 0.05 cores): "
          f"{len(quiet)}" + (f", median {med(quiet):.2f}x" if quiet else ""))
    for w, p in ph.items():
        print(f"  one more run, {w} worker(s), from the task stream: {p['total']:.2f} s; before "
              f"the first task {p['head']:.3f} s, after the last {p['tail']:.3f} s; the "
              f"workers' compute {p['compute']:.2f} s in all; client CPU {p['cpu']:.3f} s (net of idle)")
    c, x = med(cpu[1]), med(wcpu[1])
    return {"ratio": med(ratios), "ratio_min": ratios[0], "ratio_max": ratios[-1],
            "best": min(wall[1]) / min(wall[2]), "t1": med(wall[1]), "t2": med(wall[2]), "share_1": share[1], "share_2": share[2],
            "bound": (c + x) / (c + x / 2), "reps": reps}


def main() -> None:
    import os

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--many-n", type=int, default=2000)
    ap.add_argument("--many-reps", type=int, default=7, help="evaluate_many runs per thread count")
    ap.add_argument("--dask-n", type=int, default=10000)
    ap.add_argument("--chunk", type=int, default=None,
                    help="scenarios per Dask task (default: tyreopt.dask's automatic size)")
    ap.add_argument("--reps", type=int, default=7, help="Dask runs per cluster size")
    ap.add_argument("--fresh", action="store_true",
                    help="every scenario its own copies of the tyre and mission dicts")
    a = ap.parse_args()
    global _FRESH
    _FRESH = a.fresh
    if _native._debug_build:
        print("warning: the installed tyreopt is a dev-profile build (scripts/test's); its "
              "times are not the release numbers (see the README to install a release build)")
    import tempfile

    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        over = overhead(a.calls, tmp)
    thr = threads(a.many_n, a.many_reps)
    d = dask(a.dask_n, a.chunk, a.reps)
    load1 = os.getloadavg()
    print()
    print("summary")
    print(f"  Python overhead per evaluate (median): {over['1 km road']*1e6:.1f} µs "
          f"(1 km road), {over['LongHaul']*1e6:.1f} µs (LongHaul step_m=200)")
    print(f"  evaluate_many 1 -> 2 threads ({a.many_n} scenarios): median {thr['ratio']:.2f}x "
          f"over {a.many_reps} pairs (min {thr['ratio_min']:.2f}, max {thr['ratio_max']:.2f}), "
          f"best/best {thr['best']:.2f}x (serial share {thr['share']:.1%} of the CPU time, "
          f"bounding it at {thr['bound']:.2f}x)")
    print(f"  Dask 1 -> 2 workers ({a.dask_n} evaluations, chunk {a.chunk or 'auto'}): median "
          f"{d['ratio']:.2f}x over {d['reps']} pairs (min {d['ratio_min']:.2f}, max "
          f"{d['ratio_max']:.2f}), best/best {d['best']:.2f}x; median {d['t1']:.2f} s -> "
          f"{d['t2']:.2f} s")
    print(f"  Dask client-side cost: {d['share_1']:.1%} (1 worker) / {d['share_2']:.1%} "
          f"(2 workers) of all CPU time (client + workers), bounding 1 -> 2 workers at "
          f"{d['bound']:.2f}x")
    print(f"  scenarios: {'each with its own dict copies' if a.fresh else 'sharing dicts'}")
    print(f"  cpu count {os.cpu_count()}; load average (1, 5, 15 min) at start "
          f"{', '.join(f'{x:.2f}' for x in load0)}, at end {', '.join(f'{x:.2f}' for x in load1)}")


if __name__ == "__main__":
    main()
