"""Bad input raises tyreopt.InputError (a ValueError) with the CLI's one-line message."""

from __future__ import annotations

import struct

import pytest

import tyreopt
from conftest import DATA, run_cli


def cli_error(*args: str) -> str:
    p = run_cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert "\n" not in line
    prefix = "tyreopt: error: "
    assert line.startswith(prefix)
    return line[len(prefix):]


def py_error(**options) -> str:
    with pytest.raises(tyreopt.InputError) as e:
        tyreopt.evaluate(**options)
    assert isinstance(e.value, ValueError)
    msg = str(e.value)
    assert "\n" not in msg
    return msg


def test_bad_tyre_file_names_file_line_and_key(tmp_path):
    p = tmp_path / "bad_tyre.toml"
    p.write_text('name = "X"\nsize = "315/70 R22.5"\npressure_kp = 800\n'
                 "tread_depth_mm = 15\nprice = 2000\n")
    msg = py_error(tyre=str(p))
    assert msg == cli_error("evaluate", "--tyre", str(p))
    assert msg.startswith(f"{p}:3:") and "pressure_kp" in msg and "pressure_kpa" in msg
    # a value of the wrong type: file and line
    p.write_text('name = "X"\nsize = "315/70 R22.5"\npressure_kpa = "high"\n'
                 "tread_depth_mm = 15\nprice = 2000\n")
    msg = py_error(tyre=str(p))
    assert msg == cli_error("evaluate", "--tyre", str(p))
    assert msg.startswith(f"{p}:3:") and "high" in msg


def test_invalid_value_names_key():
    msg = py_error(payload_kg=-5)
    assert msg == cli_error("evaluate", "--payload-kg", "-5")
    assert msg.startswith("mission.payload_kg:")


def test_bad_mission_key(tmp_path):
    text = (DATA / "missions" / "longhaul.toml").read_text()
    text = text.replace('road = "embedded:longhaul"', 'road = "embedded:longhaul"\nroad_colour = 3')
    p = tmp_path / "m.toml"
    p.write_text(text)
    msg = py_error(mission=str(p))
    assert msg == cli_error("evaluate", "--mission", str(p))
    assert str(p) in msg and "road_colour" in msg


def test_missing_file_and_bad_choice():
    assert py_error(truck="/no/such/truck.toml") == cli_error(
        "evaluate", "--truck", "/no/such/truck.toml")
    msg = py_error(load="gas")
    assert "load" in msg and "liquid" in msg


def test_unknown_vehicle_and_vehicle_with_truck():
    msg = py_error(vehicle="bus")
    assert msg == cli_error("evaluate", "--vehicle", "bus")
    assert "tractor-semitrailer-40t" in msg
    with pytest.raises(tyreopt.InputError, match="^vehicle: give either truck"):
        tyreopt.evaluate(vehicle="rigid-18t", truck=str(DATA / "truck.toml"))


def test_unknown_option_and_batch_index():
    assert py_error(payload=3).startswith(
        "payload: unknown option; allowed: truck, vehicle, tyre, steer_tyre, drive_tyre")
    with pytest.raises(tyreopt.InputError, match=r"^scenarios\[1\]: mission.payload_kg:"):
        tyreopt.evaluate_many([{"step_m": 100}, {"payload_kg": -1, "step_m": 100}])
    with pytest.raises(ValueError, match="dict"):
        tyreopt.evaluate(tyre=42)


def test_errors_pickle():
    """The errors cross processes (a Dask worker's error reaches the client as the same
    class and message)."""
    import pickle

    with pytest.raises(tyreopt.InputError) as e:
        tyreopt.evaluate(payload_kg=-5)
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is tyreopt.InputError and isinstance(back, ValueError)
    assert str(back) == str(e.value)
    m = pickle.loads(pickle.dumps(tyreopt.ModelError("no root")))
    assert type(m) is tyreopt.ModelError and str(m) == "no root"


def test_per_position_tyres_where_they_do_not_apply():
    """A trailer tyre on a rigid, every position fixed for compare, and per-position tyres
    for the studies that rank or design one tyre for all positions are refused, never
    ignored."""
    t = tyreopt.default_tyres()
    with pytest.raises(tyreopt.InputError, match=r"^trailer_tyre: this vehicle has no semitrailer"):
        tyreopt.evaluate(trailer_tyre=t[2], step_m=200)
    with pytest.raises(tyreopt.InputError, match=r"^scenarios\[1\]: trailer_tyre: this vehicle"):
        tyreopt.evaluate_many([{"step_m": 200}, {"trailer_tyre": t[2], "step_m": 200}])
    with pytest.raises(tyreopt.InputError, match=r"^trailer_tyre: the compiled vehicle has no"):
        tyreopt.compile(step_m=200).evaluate(t[0], trailer_tyre=t[2])
    with pytest.raises(tyreopt.InputError, match="nothing is left for the compared tyres"):
        tyreopt.compare(steer_tyre=t[1], drive_tyre=t[0], step_m=200)
    # on a semitrailer the trailer's tyre defaults to the drive tyre: fixed as well
    with pytest.raises(tyreopt.InputError, match="nothing is left for the compared tyres"):
        tyreopt.compare(vehicle="tractor-semitrailer-40t", steer_tyre=t[0], drive_tyre=t[1],
                        step_m=200)
    for f in (tyreopt.optimize, tyreopt.fleet):
        with pytest.raises(tyreopt.InputError, match=r"^steer_tyre: tyreopt\.\w+ does not take"):
            f(steer_tyre=t[1], step_m=200)


def test_bad_arguments_are_input_errors():
    """Counts, seeds, thread counts, weights, names and option keys of the wrong kind are
    one-line InputErrors, not OverflowError/TypeError tracebacks (and True is no payload)."""
    sc = [{"step_m": 200}]
    cases = [
        (lambda: tyreopt.evaluate_many(sc, threads=-1), r"^threads: must be an integer from 1"),
        (lambda: tyreopt.evaluate_many(sc, threads=100_000), r"^threads: .* to 1024"),
        (lambda: tyreopt.evaluate_many(sc, threads=0), r"^threads: must be"),
        (lambda: tyreopt.sweep("payload", steps=-1, step_m=200), r"^steps: must be an integer >= 0"),
        (lambda: tyreopt.optimize(starts=-1, step_m=200), r"^starts: must be an integer >= 0"),
        (lambda: tyreopt.optimize(seed=-1, step_m=200), r"^seed: must be an integer >= 0"),
        (lambda: tyreopt.fleet(weights="ab", step_m=200), r"^fleet\.weights: must be a list"),
        (lambda: tyreopt.vehicle(3), r"^vehicle: must be a string"),
        (lambda: tyreopt.evaluate_many([{1: 2}]), r"^scenarios\[0\]: options: option names must"),
        (lambda: tyreopt.evaluate(payload_kg=True, step_m=200), r"^payload_kg: must be a number"),
        (lambda: tyreopt.evaluate_many(sc, threads=True), r"^threads: must be an integer"),
        (lambda: tyreopt.evaluate_many(sc, threads=2**70), r"^threads: must be an integer"),
        (lambda: tyreopt.evaluate_many(sc, threads=1.0), r"^threads: must be an integer"),
        (lambda: tyreopt.sweep("payload", steps=True, step_m=200), r"^steps: must be an integer"),
        (lambda: tyreopt.sweep("payload", steps=2**63, step_m=200), r"^steps: must be an integer"),
        (lambda: tyreopt.optimize(points=1.5, step_m=200), r"^points: must be an integer"),
    ]
    for call, msg in cases:
        with pytest.raises(tyreopt.InputError, match=msg):
            call()


def test_damaged_report_text_is_an_input_error():
    """A report unpickled from text that is not a report fails with InputError however it is
    first used (not a JSON error, a KeyError or a wrong value)."""
    from tyreopt import _native

    for text in ('{"x": 1}', '{"fuel": '):
        r = tyreopt.Report(_native.report_from_json(text))
        for use in (r.to_dict, r.to_json, lambda: r.to_json(False), lambda: r.fuel, r.flat,
                    lambda: repr(r)):
            with pytest.raises(tyreopt.InputError, match="report JSON"):
                use()
    # a packed chunk whose numbers are not finite (serde_json never writes those)
    good = _native.pack_reports([tyreopt.evaluate(step_m=200)._n])
    m = next(m for m in range(1, len(good) // 9)
             if int.from_bytes(good[-9 * m - 4 : -9 * m], "little") == m)
    assert good[-9 * m] == 0  # the first number is an f64
    nan = good[: len(good) - 8 * m] + struct.pack("<d", float("nan")) + good[len(good) - 8 * m + 8 :]
    with pytest.raises(tyreopt.InputError, match="packed reports: a non-finite number"):
        _native.unpack_reports(nan)


def test_numpy_values_and_currencies_of_every_mission():
    """NumPy scalars are numbers but a NumPy bool is not, nor a 1-element array; a tyre's
    price currency is checked against every mission a scenario names, also when an earlier
    scenario resolved the same truck and missions (evaluate_many), and per-position tyres'
    as the CLI's --steer-tyre."""
    import numpy as np

    from conftest import FIXTURES

    t = tyreopt.default_tyres()
    with pytest.raises(tyreopt.InputError, match=r"^payload_kg: must be a number"):
        tyreopt.evaluate(payload_kg=np.True_, step_m=200)
    with pytest.raises(tyreopt.InputError, match=r"^scenarios\[0\]: tyre"):
        tyreopt.evaluate_many([{"tyre": dict(t[0], pressure_kpa=np.array([800.0]))}])
    ms = [str(FIXTURES / "mission_eur_rates.toml"), str(FIXTURES / "mission_eur.toml")]
    sc = [{"tyre": dict(t[0], currency="EUR"), "mission": ms, "step_m": 200},
          {"tyre": t[1], "mission": ms, "step_m": 200}]
    with pytest.raises(tyreopt.InputError) as one:
        tyreopt.evaluate(**sc[1])
    assert "mission_eur.toml" in str(one.value)
    for k in (1, 2):
        with pytest.raises(tyreopt.InputError) as many:
            tyreopt.evaluate_many(sc, threads=k)
        assert str(many.value) == f"scenarios[1]: {one.value}"
    with pytest.raises(tyreopt.InputError, match=r"^steer_tyre <tyre dict>: tyre .*currency"):
        tyreopt.compare(steer_tyre=dict(t[1], currency="USD"), step_m=200)


def test_packing_a_damaged_text_is_an_input_error():
    from tyreopt import _native

    with pytest.raises(tyreopt.InputError, match="report JSON"):
        _native.pack_reports([_native.report_from_json('{"x": 1}')])
