"""Values equal to the CLI's JSON (the same Rust code behind both, compared as data)."""

from __future__ import annotations

import json
import math

import pytest

import tyreopt
from conftest import DATA, FIXTURES, SMALL_ROWS, cli_json, run_cli

STEP = ["--step-m", "100"]


def missing(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def same(a, b) -> bool:
    """Equal values, a missing value (None in JSON, NaN or None in a frame) equal to another."""
    return (missing(a) and missing(b)) or a == b


def test_evaluate_equals_cli_json():
    r = tyreopt.evaluate(step_m=100)
    cli = run_cli("evaluate", "--json", *STEP).stdout
    assert r.to_dict() == json.loads(cli)
    # to_json() is the CLI's text itself
    assert r.to_json() == cli.rstrip("\n")
    # attribute access reads the same numbers
    d = r.to_dict()
    assert r.fuel.l_per_100km == d["fuel"]["l_per_100km"]
    assert r.constraints.ride.aw_rms_m_s2 == d["constraints"]["ride"]["aw_rms_m_s2"]
    assert r.feasible is d["feasible"]
    assert r.flat()["cost.total_per_100km"] == d["cost"]["total_per_100km"]


def test_evaluate_options_and_files_equal_cli(tmp_path):
    tyres = DATA / "tyres.toml"
    args = dict(tyre=str(tyres), mission=str(DATA / "missions" / "regional.toml"),
                payload_kg=6000, load="solid", roughness="bad", rrc_model="declared",
                shift="fuel-optimal", step_m=100)
    r = tyreopt.evaluate(**args)
    cli = cli_json("evaluate", "--json", "--tyre", str(tyres), "--mission",
                   str(DATA / "missions" / "regional.toml"), "--payload-kg", "6000",
                   "--load", "solid", "--roughness", "bad", "--rrc-model", "declared",
                   "--shift", "fuel-optimal", *STEP)
    assert r.to_dict() == cli
    assert r.subject.payload_kg == 6000


def test_dicts_equal_files():
    # the TOML's shape as dicts gives the same report as the embedded files
    base = tyreopt.evaluate(step_m=100)
    m = tyreopt.default_missions()[0]
    m["driver"]["step_m"] = 100
    r = tyreopt.evaluate(truck=tyreopt.default_truck(), tyre=tyreopt.default_tyres()[0], mission=m)
    assert r == base
    # a changed dict changes the result the expected way: more drag → more fuel
    t = tyreopt.default_truck()
    t["cd_a_m2"] = t["cd_a_m2"] * 1.2
    assert tyreopt.evaluate(truck=t, step_m=100).fuel.l_per_100km > base.fuel.l_per_100km


def test_compare_frame_equals_cli():
    df = tyreopt.compare(step_m=100)
    cli = cli_json("compare", "--format", "json", *STEP)
    assert len(df) == len(cli) == 6
    for (_, row), c in zip(df.iterrows(), cli):
        flat = tyreopt.flatten(c)
        assert list(df.columns) == list(flat)
        for k, v in flat.items():
            assert row[k] == v, k


def test_compare_and_sweep_take_per_position_tyres_as_the_cli():
    """compare puts each tyre at the positions without their own tyre option (the CLI's
    `compare --steer-tyre`), sweep keeps the given positions' tyres at every point."""
    t = tyreopt.default_tyres()
    df = tyreopt.compare(steer_tyre=t[1], step_m=200)
    cli = cli_json("compare", "--format", "json", "--steer-tyre", "Tyre 2", "--step-m", "200")
    assert list(df["subject.tyre"]) == [c["subject"]["tyre"] for c in cli]
    assert df["subject.tyre"][0] == "Tyre 2 + Tyre 3"
    for (_, row), c in zip(df.iterrows(), cli):
        for k, v in tyreopt.flatten(c).items():
            assert same(row[k], v), k
    sw = tyreopt.sweep("payload", start=0, stop=8000, steps=2, steer_tyre=t[1], step_m=200)
    for _, row in sw.iterrows():
        one = tyreopt.evaluate(payload_kg=row["value"], steer_tyre=t[1], step_m=200)
        assert row["subject.tyre"] == one.subject.tyre == "Tyre 2 + Tyre 1"
        assert row["cost.total_per_100km"] == one.cost.total_per_100km


# The CLI's `select --format json` row keys and where the same number is in the report.
SELECT_FROM_REPORT = {
    "total_per_100km": "cost.total_per_100km",
    "fuel_l_per_100km": "fuel.l_per_100km",
    "front_wear_mm_per_100km": "wear.front_mm_per_100km",
    "tyre_price": "subject.tyre_price",
    "startability_margin_pct": "constraints.startability.margin_pct",
    "handling_margin_deg_per_g": "constraints.handling.margin_deg_per_g",
    "ride_margin_m_s2": "constraints.ride.margin_m_s2",
    "load_index": "subject.tyre_data.front.load_index",
    "declared_rrc_kg_per_t": "subject.tyre_data.front.declared_rrc_kg_per_t",
    "size": "subject.tyre_data.front.size",
}


def check_select_rows(df, cli):
    assert list(df["rank"]) == [c["rank"] for c in cli]
    for (_, row), c in zip(df.iterrows(), cli):
        for k in ("rank", "name", "front", "rear", "evaluable", "feasible"):
            assert row[k] == c[k], k
        assert same(row["note"], c["note"])
        if not c["evaluable"]:
            assert missing(row["cost.total_per_100km"]) and c["total_per_100km"] is None
            continue
        for k, col in SELECT_FROM_REPORT.items():
            assert same(row[col], c[k]), (c["name"], k)
        assert "; ".join(row["violations"]) == c["violations"]
        for k, v in tyreopt.flatten(c["constraints"], "constraints").items():
            assert same(row[k], v), (c["name"], k)
        # money comes with its currency
        assert row["cost.currency"] == "SEK"


def test_select_equals_cli(small_catalogue):
    df = tyreopt.select(catalogue=str(small_catalogue), step_m=100)
    cli = cli_json("select", "--format", "json", "--catalogue", str(small_catalogue), *STEP)
    check_select_rows(df, cli)
    # default (anchored) RRC: all six evaluable; the 385/65 is not rated for twin fitment
    assert list(df["evaluable"]) == [True] * 6
    assert list(df["feasible"]) == [True] * 4 + [False] * 2
    bad = df[df["name"] == "ValueLine 385/65 R22.5"].iloc[0]
    assert any("twin" in v for v in bad["violations"])
    assert not bad["constraints.limits.ok"] and not bad["constraints.limits.rear.width_mm.ok"]
    assert bad["constraints.limits.rear.width_mm.value"] == 385.0
    # the surrogate alone cannot evaluate the 17.5" tyre: listed last with the reason
    df = tyreopt.select(catalogue=str(small_catalogue), rrc_model="surrogate", step_m=100)
    cli = cli_json("select", "--format", "json", "--catalogue", str(small_catalogue),
                   "--rrc-model", "surrogate", *STEP)
    check_select_rows(df, cli)
    assert list(df["evaluable"]) == [True] * 5 + [False]
    assert "outside the allowed range" in df["note"].iloc[-1]


def test_select_with_per_position_tyres_equals_cli(small_catalogue, tmp_path):
    """A steer tyre given stays at the steer axle and the catalogue is ranked at the drive
    axle, as `tyreopt select --steer-tyre`; on a tractor-semitrailer a drive tyre given also
    takes the trailer, the catalogue is ranked at the steer axle."""
    t = tyreopt.default_tyres()[1]
    steer = tmp_path / "steer.toml"
    text = (DATA / "tyres.toml").read_text()
    steer.write_text(text)  # its first tyre is taken
    first = tyreopt.default_tyres()[0]
    df = tyreopt.select(catalogue=str(small_catalogue), steer_tyre=str(steer), step_m=200)
    cli = cli_json("select", "--format", "json", "--catalogue", str(small_catalogue),
                   "--steer-tyre", str(steer), "--step-m", "200")
    check_select_rows(df, cli)
    assert set(df["front"]) == {first["name"]} and len(set(df["rear"])) > 1
    kw = dict(catalogue=str(small_catalogue), vehicle="tractor-semitrailer-40t", step_m=200)
    df = tyreopt.select(drive_tyre=str(steer), **kw)
    cli = cli_json("select", "--format", "json", "--catalogue", str(small_catalogue),
                   "--vehicle", "tractor-semitrailer-40t", "--drive-tyre", str(steer),
                   "--step-m", "200")
    check_select_rows(df, cli)
    assert set(df["rear"]) == {first["name"]}
    with pytest.raises(tyreopt.InputError, match=r"^pairs: ranks steer × drive pairs"):
        tyreopt.select(steer_tyre=t, pairs=True, step_m=200)


def test_compare_lists_tyres_it_cannot_evaluate(tmp_path, small_catalogue):
    # the thesis's tyres and a 17.5" tyre (outside the surrogate's region) in one TOML list
    p = tmp_path / "tyres.toml"
    p.write_text((DATA / "tyres.toml").read_text() + """
[[tyre]]
name = "Small"
size = "245/70 R17.5"
pressure_kpa = 800.0
tread_depth_mm = 14.0
price = 2000.0
""")
    df = tyreopt.compare(tyre=str(p), rrc_model="surrogate", step_m=200)
    run = run_cli("compare", "--format", "json", "--tyre", str(p), "--rrc-model", "surrogate",
                  "--step-m", "200")
    cli = json.loads(run.stdout)
    assert len(df) == len(cli) == 6
    assert "Small" not in set(df["subject.tyre"])
    for (_, row), c in zip(df.iterrows(), cli):
        for k, v in tyreopt.flatten(c).items():
            assert same(row[k], v), k
    failed = df.attrs["not_evaluable"]
    assert [(f["mission"], f["tyre"]) for f in failed] == [
        ("LongHaul", "Small"), ("RegionalDelivery", "Small")]
    # the CLI prints the same lines to stderr
    lines = [l for l in run.stderr.splitlines() if l.startswith("not evaluable on ")]
    assert lines == [f"not evaluable on {f['mission']}: {f['tyre']} — {f['reason']}"
                     for f in failed]
    # none evaluable: the first one's reason is the error, as on the command line
    only = tmp_path / "only.toml"
    parts = p.read_text().split("[[tyre]]")
    only.write_text(parts[0] + "[[tyre]]" + parts[-1])
    with pytest.raises(tyreopt.InputError) as e:
        tyreopt.compare(tyre=str(only), rrc_model="surrogate", step_m=200)
    err = run_cli("compare", "--tyre", str(only), "--rrc-model", "surrogate", "--step-m", "200",
                  check=False)
    assert err.returncode == 2
    assert str(e.value) == err.stderr.strip().removeprefix("tyreopt: error: ")
    assert str(e.value).startswith("no tyre could be evaluated; Small:")


def test_sweep_points_equal_single_evaluations():
    df = tyreopt.sweep("payload", start=0, stop=10000, steps=3, step_m=100)
    assert list(df["value"]) == [0.0, 5000.0, 10000.0]
    for _, row in df.iterrows():
        r = tyreopt.evaluate(payload_kg=row["value"], step_m=100).flat()
        for k, v in r.items():
            if v is None or (isinstance(v, float) and math.isnan(v)):
                assert row[k] is None or math.isnan(row[k]), k
            else:
                assert row[k] == v, k
    # heavier → more fuel (the physics, not just the plumbing)
    assert df["fuel.l_per_100km"].is_monotonic_increasing
    # the CLI's sweep CSV of the same sweep
    csv = run_cli("sweep", "--param", "payload", "--from", "0", "--to", "10000", "--steps", "3",
                  *STEP).stdout.splitlines()
    head = csv[0].split(",")
    cols = {"payload_kg": "value", "fuel_l_per_100km": "fuel.l_per_100km",
            "front_wear_mm_per_100km": "wear.front_mm_per_100km",
            "total_cost_per_100km": "cost.total_per_100km",
            "startability_max_grade_pct": "constraints.startability.max_grade_pct",
            "handling_k_us_deg_per_g": "constraints.handling.k_us_deg_per_g",
            "ride_aw_rms_m_s2": "constraints.ride.aw_rms_m_s2", "feasible": "feasible"}
    assert set(head) == set(cols)
    for line, (_, row) in zip(csv[1:], df.iterrows()):
        for k, v in zip(head, line.split(",")):
            want = (v == "true") if k == "feasible" else float(v)
            assert row[cols[k]] == want, k


def test_fleet_equals_cli(small_catalogue):
    missions = [str(DATA / "missions" / "longhaul.toml"), str(DATA / "missions" / "regional.toml")]
    r = tyreopt.fleet(catalogue=str(small_catalogue), weights=[3.0, 1.0], mission=missions,
                      step_m=200)
    cli = cli_json("fleet", "--format", "json", "--catalogue", str(small_catalogue),
                   "--weights", "3,1", "--mission", missions[0], "--mission", missions[1],
                   "--step-m", "200")
    assert r == cli
    assert [m["weight"] for m in r["missions"]] == [3.0, 1.0]
    assert r["fleet_tyre"] is not None and r["currency"] == "SEK"
    assert [m["evaluable_count"] for m in r["missions"]] == [6, 6]
    # the weighted mean of the fleet tyre's per-mission costs, recomputed here
    per = [m["fleet_tyre_total_per_100km"] for m in r["missions"]]
    assert r["fleet_tyre_total_per_100km"] == pytest.approx((3 * per[0] + per[1]) / 4, rel=1e-12)
    s = tyreopt.fleet(catalogue=str(small_catalogue), mission=missions, rrc_model="surrogate",
                      step_m=200)
    assert s == cli_json("fleet", "--format", "json", "--catalogue", str(small_catalogue),
                         "--mission", missions[0], "--mission", missions[1],
                         "--rrc-model", "surrogate", "--step-m", "200")
    assert [m["evaluable_count"] for m in s["missions"]] == [5, 5]


def test_optimize_equals_cli():
    r = tyreopt.optimize(starts=2, max_evals=15, step_m=200)
    cli = cli_json("optimize", "--format", "json", "--starts", "2", "--max-evals", "15",
                   "--step-m", "200")
    assert r == cli
    assert set(r["design"]) == {"pressure_kpa", "diameter_mm", "width_mm", "groove_mm"}
    assert r["currency"] == r["report"]["cost"]["currency"] == "SEK"
    assert r["total_per_100km"] == r["report"]["cost"]["total_per_100km"]
    b = r["buildable"]
    assert b is not None
    assert b["total_per_100km"] == b["report"]["cost"]["total_per_100km"]
    assert b["pressure_kpa"] % 25 == 0 and (b["tread_depth_mm"] * 2) % 1 == 0
    assert b["report"]["subject"]["tyre_data"]["front"]["size"] == b["size"]


def test_pareto_equals_cli_with_currency():
    rows = tyreopt.optimize(starts=4, max_evals=60, pareto=True, points=4, step_m=200)
    cli = cli_json("optimize", "--pareto", "--format", "json", "--starts", "4", "--max-evals",
                   "60", "--points", "4", "--step-m", "200")
    assert len(rows) == len(cli) >= 1
    for r, c in zip(rows, cli):
        assert r.pop("currency") == "SEK"
        assert r == c
    assert list(rows[0]) == ["fuel_max_l_per_100km", "fuel_l_per_100km", "wet_start_pct",
                             "ride_m_s2", "total_per_100km", "feasible", "pressure_kpa",
                             "diameter_mm", "width_mm", "groove_mm", "evaluations"]
    # a front: each point is feasible and keeps under its fuel limit; more fuel buys lower cost
    assert len(rows) >= 3
    for r in rows:
        assert r["feasible"]
        assert r["fuel_l_per_100km"] <= r["fuel_max_l_per_100km"] + 1e-9
    for a, b in zip(rows, rows[1:]):
        assert a["fuel_l_per_100km"] < b["fuel_l_per_100km"]
        assert a["total_per_100km"] > b["total_per_100km"]


def test_per_year_money_and_currency_equal_cli():
    m = str(FIXTURES / "mission_eur_rates.toml")
    r = tyreopt.evaluate(mission=m, step_m=100)
    assert r.to_dict() == cli_json("evaluate", "--json", "--mission", m, *STEP)
    c = r.cost
    assert c.currency == "EUR" and c.annual_km == 120000.0
    # per truck and year = per 100 km × annual_km / 100
    k = c.annual_km / 100
    assert c.per_year.total == pytest.approx(c.total_per_100km * k, rel=1e-12)
    assert c.per_year.fuel == pytest.approx(c.fuel_per_100km * k, rel=1e-12)
    assert c.per_year.tyre == pytest.approx(c.tyre_per_100km * k, rel=1e-12)
    assert c.per_year.fuel_l == pytest.approx(r.fuel.l_per_100km * k, rel=1e-12)
    # the same truck, tyre and road in SEK: the fuel cost at the EUR fuel price, the tyre cost
    # converted at the mission's rate (0.087 EUR/SEK)
    sek = tyreopt.evaluate(mission=str(DATA / "missions" / "longhaul.toml"), step_m=100)
    assert sek.cost.currency == "SEK" and sek.fuel.l_per_100km == r.fuel.l_per_100km
    assert c.fuel_per_100km == pytest.approx(1.60 * r.fuel.l_per_100km, rel=1e-12)
    assert c.tyre_per_100km == pytest.approx(sek.cost.tyre_per_100km * 0.087, rel=1e-12)
    # the default missions give no annual_km: no per-year costs
    base = tyreopt.evaluate(step_m=100)
    assert base.cost.annual_km is None and base.cost.per_year is None
    df = tyreopt.compare(mission=m, step_m=200)
    assert set(df["cost.currency"]) == {"EUR"} and df["cost.per_year.total"].notna().all()


def test_prices_in_an_unconvertible_currency_are_refused_like_the_cli(small_catalogue):
    m = str(FIXTURES / "mission_eur.toml")
    with pytest.raises(tyreopt.InputError) as e:
        tyreopt.evaluate(mission=m, step_m=100)
    cli = run_cli("evaluate", "--mission", m, *STEP, check=False)
    assert cli.returncode == 2
    assert str(e.value) == cli.stderr.strip().removeprefix("tyreopt: error: ")
    assert "currency" in str(e.value) and m in str(e.value)
    # a catalogue row priced in USD on a SEK mission: refused naming the catalogue and tyre
    usd = small_catalogue.with_name("usd.csv")
    lines = small_catalogue.read_text().splitlines()
    cur = lines[0].split(",").index("currency")
    row = lines[2].split(",")
    row[cur] = "USD"
    usd.write_text("\n".join(lines[:2] + [",".join(row)] + lines[3:]) + "\n")
    with pytest.raises(tyreopt.InputError) as e:
        tyreopt.select(catalogue=str(usd), step_m=100)
    cli = run_cli("select", "--catalogue", str(usd), *STEP, check=False)
    assert cli.returncode == 2
    assert str(e.value) == cli.stderr.strip().removeprefix("tyreopt: error: ")
    assert str(e.value).startswith(f'{usd}: tyre "{row[0]}" currency:')
    # the same rows as dicts: named as the catalogue list
    with pytest.raises(tyreopt.InputError, match=r'^<catalogue list>: tyre ".*" currency:'):
        tyreopt.select(catalogue=[dict(t, currency="USD") for t in tyreopt.default_catalogue()[:2]],
                       step_m=100)
    # a model compiled on a EUR mission with a SEK rate takes SEK tyres, and refuses a USD
    # one naming the compiled mission
    model = tyreopt.compile(mission=str(FIXTURES / "mission_eur_rates.toml"), step_m=200)
    t = tyreopt.default_tyres()[0]
    assert model.evaluate(t).cost.currency == "EUR"
    t["currency"] = "USD"
    with pytest.raises(tyreopt.InputError, match=r"currency.*compiled mission LongHaul EUR"):
        model.evaluate(t)


def test_report_identities():
    """Energy balance, cost arithmetic, masses and wear shares of every compare row: checks
    of the numbers against each other, not against the code that made them."""
    df = tyreopt.compare(step_m=100)
    sinks = ["roll_steer", "roll_drive", "roll_trailer", "air", "grade", "inertia", "brake",
             "engine_drag", "driveline_loss", "retarder", "aux"]
    truck = tyreopt.default_truck()
    for _, r in df.iterrows():
        e = sum(r[f"energy_kwh.{k}"] for k in sinks)
        assert r["energy_kwh.engine_positive"] == pytest.approx(e, rel=1e-6)
        assert 0 <= r["energy_kwh.tyre_slip"] < r["energy_kwh.driveline_loss"]
        assert r["fuel.litres"] / r["distance_km"] * 100 == pytest.approx(
            r["fuel.l_per_100km"], rel=1e-9)
        assert r["cost.fuel_per_100km"] == pytest.approx(
            r["cost.fuel_price_per_l"] * r["fuel.l_per_100km"], rel=1e-9)
        assert r["cost.total_per_100km"] == pytest.approx(
            r["cost.fuel_per_100km"] + r["cost.tyre_per_100km"], rel=1e-9)
        assert r["cost.tyre_per_100km"] == pytest.approx(
            r["cost.tyre_front_per_100km"] + r["cost.tyre_rear_per_100km"], rel=1e-9)
        # a rigid truck: no semitrailer, nothing rolls or wears on one
        assert r["energy_kwh.roll_trailer"] == 0 and r["cost.tyre_trailer_per_100km"] == 0
        assert [a["position"] for a in r["axles"]] == ["steer", "drive"]
        assert r["subject.mass_kg"] == pytest.approx(
            r["subject.front_axle_kg"] + r["subject.rear_axle_kg"], rel=1e-9)
        # gross mass: curb + payload + what the fitment's tyres weigh more than the ones the
        # curb mass includes (curb_tyre_mass_kg, default 62 kg)
        m0 = truck.get("curb_tyre_mass_kg") or 62.0
        tyres = (truck["tyres_front"] * (r["subject.tyre_data.front.mass_kg"] - m0)
                 + truck["tyres_rear"] * (r["subject.tyre_data.rear.mass_kg"] - m0))
        assert r["subject.mass_kg"] == pytest.approx(
            truck["curb_mass_kg"] + r["subject.payload_kg"] + tyres, rel=1e-12)
        assert r["constraints.limits.gross_mass_kg.value"] == r["subject.mass_kg"]
        # every hard limit (all maxima): margin = limit − value, ok = margin ≥ 0
        margins = [c for c in r.index
                   if c.startswith("constraints.limits.") and c.endswith(".margin")]
        assert len(margins) == 13  # 6 per axle position and the gross mass
        for k in margins:
            base = k[: -len(".margin")]
            v, lim, mg = r[base + ".value"], r[base + ".limit"], r[k]
            assert mg == pytest.approx(lim - v, abs=1e-9), k
            assert bool(r[base + ".ok"]) == (mg >= 0), k
        for axle in ("front", "rear"):
            shares = [r[f"wear.{axle}_sources.{k}"] for k in ("traction", "braking", "toe",
                                                               "lateral")]
            assert all(0 <= x <= 1 for x in shares)
            assert sum(shares) == pytest.approx(1, abs=1e-12)
        assert r["co2.kg_per_100km"] > 0 and r["cost.currency"] == "SEK"


def test_trace_equals_cli_csv(tmp_path):
    import pandas as pd

    df = tyreopt.trace(step_m=100)
    out = tmp_path / "trace.csv"
    cli = cli_json("evaluate", "--json", "--trace", str(out), *STEP)
    ref = pd.read_csv(out)
    assert list(df.columns) == list(ref.columns)
    assert len(df) == len(ref) > 100
    for c in ref.columns:
        assert (df[c].to_numpy() == ref[c].to_numpy()).all(), c
    assert df.attrs["report"] == cli
    # the trace ends where the report's distance does
    assert df["distance_m"].iloc[-1] == pytest.approx(cli["distance_km"] * 1000, rel=1e-9)


def test_compile_once_evaluate_many():
    m = tyreopt.compile(step_m=100)
    assert m.cells > 100
    for t in tyreopt.default_tyres():
        assert m.evaluate(t) == tyreopt.evaluate(tyre=t, step_m=100)
    rs = m.evaluate_many(tyreopt.default_tyres())
    assert [r.subject.tyre for r in rs] == ["Tyre 1", "Tyre 2", "Tyre 3"]
    t1, t2 = tyreopt.default_tyres()[:2]
    mixed = m.evaluate(t1, drive_tyre=t2)
    assert mixed == tyreopt.evaluate(tyre=t1, drive_tyre=t2, step_m=100)
    assert mixed.subject.tyre_rear == "Tyre 2"
    # rear_tyre: the CLI's alias of drive_tyre; one of them only
    assert m.evaluate(t1, rear_tyre=t2) == mixed == tyreopt.evaluate(tyre=t1, rear_tyre=t2,
                                                                      step_m=100)
    with pytest.raises(tyreopt.InputError, match="alias"):
        m.evaluate(t1, drive_tyre=t2, rear_tyre=t2)
    steer = m.evaluate(t1, steer_tyre=t2)
    assert steer == tyreopt.evaluate(tyre=t1, steer_tyre=t2, step_m=100)
    assert (steer.subject.tyre_front, steer.subject.tyre_rear) == ("Tyre 2", "Tyre 1")


def one_tyre_file(tmp_path, i: int):
    """A TOML file holding only the thesis's tyre i (0-based) of data/tyres.toml."""
    parts = (DATA / "tyres.toml").read_text().split("[[tyre]]")
    p = tmp_path / f"tyre{i + 1}.toml"
    p.write_text(parts[0] + "[[tyre]]" + parts[1 + i])
    return p


def test_tractor_semitrailer_equals_cli(tmp_path):
    """vehicle= and a per-position trailer tyre: the CLI's --vehicle and --trailer-tyre."""
    # the same vehicles, in the same order, as the CLI's `tyreopt vehicles`
    assert tyreopt.vehicles() == [v["vehicle"] for v in cli_json("vehicles", "--format", "json")]
    assert "tractor-semitrailer-40t" in tyreopt.vehicles()
    v = "tractor-semitrailer-40t"
    step = ["--step-m", "200"]
    r = tyreopt.evaluate(vehicle=v, step_m=200)
    assert r.to_dict() == cli_json("evaluate", "--json", "--vehicle", v, *step)
    # fully loaded without mission= or payload_kg=, as --vehicle runs
    truck = tyreopt.vehicle(v)
    st = truck["semitrailer"]
    assert r.subject.payload_kg == st["payload_capacity_kg"]
    assert r.subject.mass_kg == pytest.approx(truck["limits"]["gross_kg"], rel=1e-9)
    assert [a["position"] for a in r.axles] == ["steer", "drive", "trailer"]
    d = r.flat()
    assert d["energy_kwh.roll_trailer"] > 0
    assert d["energy_kwh.engine_positive"] == pytest.approx(sum(
        d[f"energy_kwh.{k}"] for k in ("roll_steer", "roll_drive", "roll_trailer", "air",
                                       "grade", "inertia", "brake", "engine_drag", "driveline_loss",
                                       "retarder", "aux")),
        rel=1e-6)
    assert d["cost.tyre_per_100km"] == pytest.approx(
        d["cost.tyre_front_per_100km"] + d["cost.tyre_rear_per_100km"]
        + d["cost.tyre_trailer_per_100km"], rel=1e-9)
    assert d["cost.tyre_trailer_per_100km"] == pytest.approx(
        sum(a["tyre_cost_per_100km"] for a in r.axles if a["position"] == "trailer"), rel=1e-9)
    # another tyre on the semitrailer only (the first of the file, as on the command line)
    t2 = one_tyre_file(tmp_path, 1)
    mixed = tyreopt.evaluate(vehicle=v, trailer_tyre=str(t2), step_m=200)
    assert mixed.to_dict() == cli_json("evaluate", "--json", "--vehicle", v, "--trailer-tyre",
                                       str(t2), *step)
    assert [a["tyre"] for a in mixed.axles] == ["Tyre 1", "Tyre 1", "Tyre 2"]
    assert mixed.cost.tyre_trailer_per_100km != r.cost.tyre_trailer_per_100km
    # the same through a compiled model (payload given: vehicle= without mission fills it)
    m = tyreopt.compile(vehicle=v, step_m=200)
    assert m.evaluate(tyreopt.default_tyres()[0]) == r
    assert m.evaluate(tyreopt.default_tyres()[0], trailer_tyre=str(t2)) == mixed
    # the vehicle as a truck dict with the payload stated gives the same report
    assert tyreopt.evaluate(truck=truck, payload_kg=r.subject.payload_kg, step_m=200) == r


def test_select_catalogue_as_dicts_equals_csv(small_catalogue):
    a = tyreopt.select(catalogue=str(small_catalogue), step_m=100)
    cat = tyreopt.default_catalogue()
    b = tyreopt.select(catalogue=[cat[i] for i in SMALL_ROWS], step_m=100)
    assert list(a["name"]) == list(b["name"])
    assert list(a["cost.total_per_100km"])[:5] == list(b["cost.total_per_100km"])[:5]
    with pytest.raises(tyreopt.InputError, match="^catalogue: must be a file path"):
        tyreopt.select(catalogue=3)
