#!/usr/bin/env python3
"""Time FASTSim 3.x `SimDrive.run()` against tyreopt's hot `evaluate` on the same road.

The road is tyreopt's default LongHaul scenario as driven by tyreopt's driver model
(`tyreopt evaluate --trace`). Its distance-stepped trace is turned into a 1 Hz FASTSim cycle
(time, speed, grade), FASTSim's Line Haul Conv truck drives it, and `run()` is timed. In the
same process tyreopt's `bench --json` is run on the same binary, interleaved with the FASTSim
batches. One JSON document goes to stdout; progress goes to stderr.

See README.md beside this file for how to run it and what the numbers mean.
"""

from __future__ import annotations

import argparse
import bisect
import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
VEHICLE = HERE / "Line_Haul_Conv.f2.yaml"

# Only for the sanity-check litre figure: FASTSim reports fuel as energy.
DIESEL_LHV_MJ_PER_L = 35.8  # 43.0 MJ/kg x 0.832 kg/L (EN 590 typical), an assumption of this script


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# tyreopt side


def tyreopt_trace(binary: str, workdir: Path) -> tuple[list[dict], dict]:
    """Per-step trace and the report of tyreopt's default scenario (LongHaul)."""
    trace = workdir / "trace.csv"
    out = subprocess.run(
        [binary, "evaluate", "--trace", str(trace), "--json"],
        check=True,
        capture_output=True,
        text=True,
    )
    report = json.loads(out.stdout)
    with open(trace, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows, report


def tyreopt_bench(binary: str, seconds: float) -> dict:
    out = subprocess.run(
        [binary, "bench", "--json", "--seconds", str(seconds)],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout)


# --------------------------------------------------------------------------------------------
# trace -> 1 Hz cycle


def segments_from_trace(rows: list[dict]) -> list[dict]:
    """Rebuild tyreopt's piecewise-constant-acceleration motion from its trace.

    Each trace row is one simulation step: `distance_m` and `time_s` at the step's end,
    `speed_kmh` the step's mean speed (mean of its end speeds), `accel_mps2` its constant
    acceleration, `grade_pct` its grade. A step whose time exceeds distance / mean speed starts
    with a stop of the difference (tyreopt's `stop_s`). Start speed is 0.
    """
    segs = []
    t0 = d0 = v0 = 0.0
    for r in rows:
        t1 = float(r["time_s"])
        d1 = float(r["distance_m"])
        vbar = float(r["speed_kmh"]) / 3.6
        a = float(r["accel_mps2"])
        g = float(r["grade_pct"]) / 100.0
        move = (d1 - d0) / vbar if vbar > 0 else 0.0
        stop = max((t1 - t0) - move, 0.0)
        segs.append({"t0": t0, "t_move": t0 + stop, "t1": t1, "d0": d0, "v0": v0, "a": a, "grade": g})
        v1 = v0 + a * move
        # the end speed must also equal 2*mean - start speed (constant acceleration)
        if abs(v1 - (2.0 * vbar - v0)) > 1e-6:
            raise ValueError(f"trace row at {d1} m is not constant-acceleration: {v1} vs {2 * vbar - v0}")
        t0, d0, v0 = t1, d1, max(v1, 0.0)
    return segs


def resample_1hz(segs: list[dict], t_end: float) -> dict:
    """Sample the rebuilt motion at t = 0, 1, 2, ... s (exact speed at each sample).

    Grade of sample i (FASTSim applies it to the step i-1 -> i) is tyreopt's grade at the
    middle of that second. The cycle ends at ceil(t_end) standing still.
    """
    n = math.ceil(t_end - 1e-9) + 1
    starts = [s["t0"] for s in segs]
    time_s, speed, grade = [], [], []
    for i in range(n):
        t = float(i)
        j = max(bisect.bisect_right(starts, t) - 1, 0)
        s = segs[j]
        if t <= s["t_move"] or t > s["t1"] + 1e-9:
            v = 0.0
        else:
            v = max(s["v0"] + s["a"] * (t - s["t_move"]), 0.0)
        k = max(bisect.bisect_right(starts, t - 0.5) - 1, 0)
        time_s.append(t)
        speed.append(v)
        grade.append(segs[k]["grade"])
    return {"time_seconds": time_s, "speed_meters_per_second": speed, "grade": grade}


# --------------------------------------------------------------------------------------------
# FASTSim side


def fastsim_objects(fsim, cyc_dict: dict, trace_miss: str):
    cyc = fsim.Cycle.from_dict(dict(cyc_dict, init_elev_meters=0.0))
    veh = fsim.Vehicle.from_file(str(VEHICLE))
    sp = fsim.SimParams.default().to_dict()
    sp["trace_miss_opts"] = trace_miss
    params = fsim.SimParams.from_dict(sp)
    return cyc, veh, params


def time_runs(fsim, veh, cyc, params, n: int) -> tuple[list[float], list[float], object]:
    """n timed `run()` calls, each on a fresh SimDrive (built outside the timer)."""
    run_s, build_s = [], []
    sd = None
    for _ in range(n):
        tb = time.perf_counter()
        sd = fsim.SimDrive(veh, cyc, params)
        ta = time.perf_counter()
        sd.run()
        te = time.perf_counter()
        build_s.append(ta - tb)
        run_s.append(te - ta)
    return run_s, build_s, sd


def fastsim_result(sd) -> dict:
    d = sd.to_dict()
    vs = d["veh"]["state"]
    fc = d["veh"]["pt_type"]["Conv"]["fc"]["state"]
    dist_km = vs["dist_meters"] / 1000.0
    fuel_mj = fc["energy_fuel_joules"] / 1e6
    return {
        "achieved_distance_km": dist_km,
        "fuel_energy_MJ": fuel_mj,
        "fuel_l_per_100km_diesel_equiv": fuel_mj / DIESEL_LHV_MJ_PER_L / dist_km * 100.0,
        "energy_tractive_MJ": vs["energy_tractive_joules"] / 1e6,
        "energy_ascent_MJ": vs["energy_ascent_joules"] / 1e6,
        "cyc_met_overall": vs["cyc_met_overall"],
    }


def grade_diagnostics(fsim, veh, cyc, params) -> dict:
    """One untimed run with history: how often FASTSim used a grade other than the cycle's."""
    v = veh.copy()
    v.set_save_interval(1)
    sd = fsim.SimDrive(v, cyc, params)
    sd.run()
    df = sd.to_dataframe()
    g_used = df["veh.history.grade_curr"].to_numpy()[1:]
    g_cyc = df["cyc.grade"].to_numpy()[1:]
    v_ach = df["veh.history.speed_ach_meters_per_second"].to_numpy()[1:]
    v_cyc = df["cyc.speed_meters_per_second"].to_numpy()[1:]
    return {
        "steps": int(len(g_cyc)),
        "steps_grade_differs_from_cycle": int((abs(g_used - g_cyc) > 1e-9).sum()),
        "steps_speed_missed_by_over_0.1_mps": int((abs(v_ach - v_cyc) > 0.1).sum()),
        "max_speed_shortfall_mps": float((v_cyc - v_ach).max()),
    }


def stats(xs: list[float], scale: float) -> dict:
    return {"best": min(xs) * scale, "median": statistics.median(xs) * scale, "n": len(xs)}


# --------------------------------------------------------------------------------------------


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "tyreopt",
        nargs="?",
        default=str(REPO / "target" / "release" / "tyreopt"),
        help="tyreopt binary (default: target/release/tyreopt of this repo)",
    )
    ap.add_argument("-n", "--runs", type=int, default=10, help="timed FASTSim run() calls per batch (default 10)")
    ap.add_argument("--batches", type=int, default=3, help="FASTSim batches, each followed by one tyreopt bench (default 3)")
    ap.add_argument("--warmup", type=int, default=2, help="untimed FASTSim run() calls first (default 2)")
    ap.add_argument("--bench-seconds", type=float, default=2.0, help="tyreopt bench --seconds (default 2)")
    ap.add_argument(
        "--trace-miss",
        default="AllowChecked",
        help="FASTSim SimParams.trace_miss_opts (default AllowChecked; FASTSim's own default Error stops "
        "this truck on the first speed shortfall)",
    )
    ap.add_argument("--save-cycle", type=Path, help="also write the 1 Hz FASTSim cycle as CSV here")
    a = ap.parse_args()

    binary = str(Path(a.tyreopt).resolve())
    if not os.access(binary, os.X_OK):
        log(f"tyreopt binary not found or not executable: {binary} (build it: cargo build --release -p tyreopt-cli)")
        return 2

    import fastsim as fsim

    with tempfile.TemporaryDirectory() as td:
        rows, report = tyreopt_trace(binary, Path(td))
    segs = segments_from_trace(rows)
    t_end = max(float(report["duration_s"]), segs[-1]["t1"])
    cyc_dict = resample_1hz(segs, t_end)
    if a.save_cycle:
        with open(a.save_cycle, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time_seconds", "speed_meters_per_second", "grade"])
            w.writerows(zip(*(cyc_dict[k] for k in ("time_seconds", "speed_meters_per_second", "grade"))))

    cyc, veh, params = fastsim_objects(fsim, cyc_dict, a.trace_miss)
    v_quiet = veh.copy()
    v_quiet.set_save_interval(None)
    cyc_flat = fsim.Cycle.from_dict(dict(cyc_dict, grade=[0.0] * len(cyc_dict["grade"]), init_elev_meters=0.0))

    log(f"cycle: {cyc.len()} samples at 1 s; warm-up {a.warmup} run()s")
    time_runs(fsim, veh, cyc, params, a.warmup)
    time_runs(fsim, v_quiet, cyc, params, a.warmup)

    fs_hist, fs_quiet, fs_build, tyre = [], [], [], []
    sd_quiet = None
    for b in range(a.batches):
        log(f"batch {b + 1}/{a.batches}: FASTSim {a.runs} run()s with history, {a.runs} without; tyreopt bench")
        r, bl, _ = time_runs(fsim, veh, cyc, params, a.runs)
        fs_hist += r
        fs_build += bl
        r, _, sd_quiet = time_runs(fsim, v_quiet, cyc, params, a.runs)
        fs_quiet += r
        tyre.append(tyreopt_bench(binary, a.bench_seconds))

    _, _, sd_flat = time_runs(fsim, v_quiet, cyc_flat, params, 1)
    us = [t["us_per_evaluate"] for t in tyre]
    t_best, t_med = min(us), statistics.median(us)
    hist = stats(fs_hist, 1e6)
    quiet = stats(fs_quiet, 1e6)
    dist_cyc_km = sum(
        (cyc_dict["speed_meters_per_second"][i] + cyc_dict["speed_meters_per_second"][i - 1]) / 2
        for i in range(1, len(cyc_dict["time_seconds"]))
    ) / 1000.0

    out = {
        "what": "FASTSim SimDrive.run() vs tyreopt hot evaluate, same road (tyreopt LongHaul as driven by tyreopt)",
        "machine": {
            "cpu": _cpu(),
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "fastsim": getattr(fsim, "__version__", "?"),
            "note": "shared machine: wall-clock times are noisy",
        },
        "cycle": {
            "tyreopt": {
                "duration_s": report["duration_s"],
                "distance_km": report["distance_km"],
                "steps": len(rows),
                "step": "distance-based, 10 m base (see bench.step_m)",
            },
            "fastsim": {
                "duration_s": cyc_dict["time_seconds"][-1],
                "distance_km": dist_cyc_km,
                "steps": cyc.len(),
                "step": "1 s",
            },
        },
        "fastsim_run_us": {
            "with_history": hist,
            "without_history": quiet,
            "note": "with_history: vehicle as loaded (save_interval 1, per-step history kept); "
            "without_history: set_save_interval(None). SimDrive construction is outside the timer.",
        },
        "fastsim_simdrive_build_us": stats(fs_build, 1e6),
        "tyreopt_us_per_evaluate": {"best": t_best, "median": t_med, "runs": us, "binary": binary},
        "tyreopt_bench_last": tyre[-1],
        "ratio_fastsim_run_over_tyreopt_evaluate": {
            "with_history_best": hist["best"] / t_best,
            "with_history_median": hist["median"] / t_med,
            "without_history_best": quiet["best"] / t_best,
            "without_history_median": quiet["median"] / t_med,
        },
        "sanity": {
            "tyreopt": {
                "truck": report["subject"]["truck"],
                "mass_kg": report["subject"]["mass_kg"],
                "fuel_l_per_100km": report["fuel"]["l_per_100km"],
            },
            "fastsim_graded": fastsim_result(sd_quiet),
            "fastsim_flat_same_speeds": fastsim_result(sd_flat),
            "fastsim_graded_diagnostics": grade_diagnostics(fsim, veh, cyc, params),
            "fastsim_trace_miss_opts": a.trace_miss,
            "fastsim_vehicle": "Line Haul Conv (FASTSim-2 file), 31,978 kg",
            "diesel_lhv_MJ_per_L": DIESEL_LHV_MJ_PER_L,
        },
    }
    print(json.dumps(out, indent=2))
    return 0


def _cpu() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


if __name__ == "__main__":
    sys.exit(main())
