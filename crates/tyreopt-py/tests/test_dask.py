"""Dask: a LocalCluster with 2 worker processes gives the in-process results, also when a
worker is killed mid-study; progress through distributed.progress; the fleet study."""

from __future__ import annotations

import json
import os
import pickle
import signal
import time

import pytest

import tyreopt
import tyreopt.dask as tdask
from conftest import DATA, FIXTURES, run_cli

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def scenarios(n: int, step_m: float) -> list[dict]:
    tyres = tyreopt.default_tyres()
    return [{"tyre": tyres[i % 3], "payload_kg": 500.0 * (i % 23), "step_m": step_m}
            for i in range(n)]


def texts(reports) -> list[str]:
    return [r.to_json(False) for r in reports]


def test_dask_equals_in_process(client):
    sc = scenarios(30, step_m=200)
    ref = texts(tyreopt.evaluate_many(sc))
    # grouped by mission into chunks (reordered on the cluster, back in input order here)
    assert texts(tdask.evaluate_many(client, sc, chunk_size=4)) == ref
    assert texts(tdask.evaluate_many(client, sc, chunk_size=7, group=False)) == ref
    # both workers took part
    assert len(client.scheduler_info()["workers"]) == 2
    # tractor-semitrailers with a tyre per position, among rigid trucks
    t = tyreopt.default_tyres()
    mixed = [{"vehicle": "tractor-semitrailer-40t", "tyre": t[i % 3], "trailer_tyre": t[2],
              "steer_tyre": t[1], "step_m": 200} for i in range(3)] + sc[:3]
    ref = texts(tyreopt.evaluate_many(mixed))
    assert texts(tdask.evaluate_many(client, mixed, chunk_size=2)) == ref
    assert json.loads(ref[0])["axles"][2]["tyre"] == "Tyre 3"


def test_dask_reports_equal_in_process_reports(client):
    """The reports a chunk brings back (decoded on the client on first use) are equal to the
    in-process ones in every way the API shows; the chunks' futures hold lists of reports.
    Scenarios built with their keys in another order, or equal dicts that are other objects,
    give the same results."""
    t = tyreopt.default_tyres()
    m = tyreopt.default_missions()
    sc = [{"tyre": t[i % 3], "payload_kg": 3000.0 * (i % 4), "step_m": 200,
           "mission": m[i % 2]} for i in range(12)]
    sc += [{"mission": tyreopt.default_missions()[1], "step_m": 200, "tyre": t[2],
            "payload_kg": 3000.0},
           {"step_m": 200, "rear_tyre": t[0], "tyre": t[1], "mission": m[0]}]
    ref = tyreopt.evaluate_many(sc)
    out = tdask.evaluate_many(client, sc, chunk_size=3)
    assert out == ref
    assert [r.to_dict() for r in out] == [r.to_dict() for r in ref]
    assert [r.to_json() for r in out] == [r.to_json() for r in ref]
    assert [r.feasible for r in out] == [r.feasible for r in ref]
    assert [r.cost.total_per_100km for r in out] == [r.cost.total_per_100km for r in ref]
    assert pickle.loads(pickle.dumps(out)) == ref
    parts = client.gather(tdask.submit_many(client, sc, chunk_size=5))
    assert [len(p) for p in parts] == [5, 5, 4]
    assert all(isinstance(p, list) and all(isinstance(r, tyreopt.Report) for r in p)
               for p in parts)
    assert [r for p in parts for r in p] == ref
    # a client that is not the default one
    with distributed.Client(client.scheduler.address, set_as_default=False) as other:
        assert texts(tdask.evaluate_many(other, sc, chunk_size=4)) == texts(ref)
    with pytest.raises(tyreopt.InputError, match=r"scenarios\[1\]: must be a dict"):
        tdask.evaluate_many(client, [sc[0], ["tyre"]])


def test_killed_worker_mid_study(client):
    sc = scenarios(40, step_m=25)
    ref = tyreopt.evaluate_many(sc)
    futures = tdask.submit_many(client, sc, chunk_size=2)  # 20 tasks
    deadline = time.monotonic() + 120
    victim = None
    while time.monotonic() < deadline:
        busy = [w for w, keys in client.processing().items() if keys]
        if busy and any(f.status == "finished" for f in futures):
            victim = busy[0]
            break
        time.sleep(0.01)
    assert victim is not None, "no worker was busy"
    pid = client.run(os.getpid, workers=[victim])[victim]
    os.kill(pid, signal.SIGKILL)
    finished_at_kill = sum(f.status == "finished" for f in futures)
    assert 0 < finished_at_kill < len(futures), "the kill was not in the middle of the study"
    out = [r for part in client.gather(futures) for r in part]
    assert texts(out) == texts(ref)
    # the worker's nanny restarted it; the cluster is whole again for the next tests
    client.wait_for_workers(2, timeout=60)


def test_progress_bar(client, capsys):
    sc = scenarios(8, step_m=200)
    out = tdask.evaluate_many(client, sc, chunk_size=2, progress=True)
    assert texts(out) == texts(tyreopt.evaluate_many(sc))
    assert "100% Completed" in capsys.readouterr().out


def test_dask_fleet_equals_fleet(client, small_catalogue):
    kw = dict(catalogue=str(small_catalogue), step_m=200, payload_kg=10000)
    ref = tyreopt.fleet(**kw)
    assert ref["fleet_tyre"] is not None and len(ref["missions"]) == 9
    assert tdask.fleet(client, **kw) == ref
    w = [1, 2, 3, 4, 5, 6, 7, 8, 9.5]
    assert tdask.fleet(client, weights=w, **kw) == tyreopt.fleet(weights=w, **kw)
    with pytest.raises(tyreopt.InputError, match=r"fleet.weights: 2 weights for 9 missions"):
        tdask.fleet(client, weights=[1, 2], **kw)
    # missions in two currencies are refused with the same message as in-process and the CLI
    mixed = [str(DATA / "missions" / "longhaul.toml"), str(FIXTURES / "mission_eur_rates.toml")]
    kw = dict(catalogue=str(small_catalogue), mission=mixed, step_m=200)
    with pytest.raises(tyreopt.InputError) as local:
        tyreopt.fleet(**kw)
    with pytest.raises(tyreopt.InputError) as remote:
        tdask.fleet(client, **kw)
    cli = run_cli("fleet", "--catalogue", str(small_catalogue), "--mission", mixed[0],
                  "--mission", mixed[1], "--step-m", "200", check=False)
    assert str(remote.value) == str(local.value) == cli.stderr.strip().removeprefix(
        "tyreopt: error: ")
    assert str(local.value).startswith("fleet missions' economics.currency:")


def test_automatic_chunks_and_error_indices(client):
    """Without chunk_size, about 4 chunks per worker thread, 64..1000 scenarios each; the
    results are those in-process. An input error in a chunk names the scenario's index in the
    study, as in-process."""
    assert tdask.auto_chunk_size(client, 30) == 64
    assert tdask.auto_chunk_size(client, 2000) == 250  # 2 threads
    assert tdask.auto_chunk_size(client, 100_000) == 1000
    sc = scenarios(130, step_m=200)
    assert texts(tdask.evaluate_many(client, sc)) == texts(tyreopt.evaluate_many(sc))
    bad = scenarios(12, step_m=200)
    bad[7] = dict(bad[7], payload_kg=-5.0)
    with pytest.raises(tyreopt.InputError) as local:
        tyreopt.evaluate_many(bad)
    for group in (True, False):
        with pytest.raises(tyreopt.InputError) as remote:
            tdask.evaluate_many(client, bad, chunk_size=3, group=group)
        assert str(remote.value) == str(local.value)
    assert str(local.value).startswith("scenarios[7]: ")
    # bad scenarios in three chunks: the first in input order, whichever chunk finishes
    # first
    bad[40 % len(bad)] = dict(bad[0], payload_kg=-7.0)
    bad2 = bad + scenarios(30, step_m=200) + [dict(bad[0], payload_kg=-9.0)]
    for _ in range(3):
        with pytest.raises(tyreopt.InputError, match=r"^scenarios\[4\]: "):
            tdask.evaluate_many(client, bad2, chunk_size=5, group=False)


def test_grouping_by_compile_part():
    """Scenarios with the same truck and mission go into the same chunks whether they share
    the dict objects or hold equal copies; equal-looking values of other types or signs are
    other compile parts; the order within a group is the input order."""
    m = tyreopt.default_missions()
    t = tyreopt.default_tyres()
    sc = [{"tyre": t[0], "mission": m[0]}, {"tyre": t[1], "mission": m[1]},
          {"tyre": t[2], "mission": json.loads(json.dumps(m[0]))},  # an equal copy
          {"tyre": t[0], "mission": m[1], "payload_kg": 0.0},
          {"tyre": t[1], "mission": m[1], "payload_kg": -0.0},
          {"tyre": t[2], "mission": m[1], "payload_kg": 0},
          {"tyre": t[0], "mission": m[1], "payload_kg": 0.0},
          {"tyre": t[1], "mission": m[0]}]
    assert tdask._grouped(sc) == [0, 2, 7, 1, 3, 6, 4, 5]
    with pytest.raises(tyreopt.InputError, match=r"scenarios\[1\]: must be a dict"):
        tdask._grouped([sc[0], "LongHaul"])


def test_changed_files_are_read_again(client, tmp_path):
    """The same scenarios submitted again after a file they name changed are computed again
    (the task keys are not a hash of the scenarios), while the first run's futures live."""
    path = tmp_path / "mission.toml"
    text = (DATA / "missions" / "longhaul.toml").read_text()
    path.write_text(text)
    sc = [{"mission": str(path), "step_m": 200, "tyre": t} for t in tyreopt.default_tyres()]
    first = tdask.submit_many(client, sc, chunk_size=2)
    before = [r for part in client.gather(first) for r in part]
    path.write_text(text.replace("payload_kg = 11000.0", "payload_kg = 2000.0"))
    os.utime(path, (time.time() + 5, time.time() + 5))
    after = tdask.evaluate_many(client, sc, chunk_size=2)
    assert {r.subject.payload_kg for r in before} == {11000.0}
    assert {r.subject.payload_kg for r in after} == {2000.0}
    assert texts(after) == texts(tyreopt.evaluate_many(sc))
    del first


def test_chunk_size_checked(client):
    with pytest.raises(ValueError, match="chunk_size"):
        tdask.evaluate_many(client, scenarios(2, 200), chunk_size=0)
    # threads per task are checked here, not on every worker
    for bad in (0, -1, 2.0, 100_000):
        with pytest.raises(tyreopt.InputError, match="^threads: must be an integer"):
            tdask.evaluate_many(client, scenarios(2, 200), threads=bad)
