"""tyreopt — what each truck tyre costs to run: fuel + wear over a mission, subject to
startability, handling and ride comfort (TyreOpt, Chalmers/Volvo GTT 2013).

Every function takes the options of the ``tyreopt`` command line as keyword arguments, with the
flag's units in its name (``payload_kg=``, ``step_m=``, ``constant_speed_kmh=``):

* ``truck=``, ``tyre=``, ``mission=``: a TOML file path, or a dict of the TOML's shape
  (``default_truck()`` etc. return such dicts to start from); ``tyre=`` may name a ``[[tyre]]``
  list or be a list of dicts; ``mission=`` may be a list (``compare``, ``fleet``).
* ``vehicle=``: an embedded vehicle by name instead of ``truck=`` (:func:`vehicles` lists them:
  ``"rigid-18t"``, ``"rigid-12t"``, ``"tractor-semitrailer-40t"``,
  ``"tractor-6x2-tag-semitrailer"``, ``"rigid-drawbar-36t"``); without ``mission=`` or
  ``payload_kg=`` it runs fully loaded, as ``--vehicle`` does.
* ``steer_tyre=``, ``drive_tyre=`` (alias ``rear_tyre=``), ``trailer_tyre=`` (a semitrailer
  only): a tyre per axle position for :func:`evaluate`, :func:`evaluate_many`, :func:`trace`,
  :func:`compare` (each compared tyre at the other positions), :func:`select` (the catalogue
  ranked at the other positions) and :func:`sweep`, as ``--steer-tyre``, ``--drive-tyre`` and
  ``--trailer-tyre`` (default: the first tyre of ``tyre=``; the semitrailer's: the drive
  tyre); ``optimize`` and ``fleet`` refuse them.
* ``road=`` (``.vdri``/``.csv``), ``payload_kg=`` [kg], ``load=`` (``"liquid"``/``"solid"``),
  ``constant_speed_kmh=`` [km/h], ``road_height_scale=`` [-], ``roughness=`` (``"good"``,
  ``"normal"``, ``"bad"``, ``"very-bad"`` or Φ0 [m³]), ``rrc_model=`` (``"anchored"``, the
  default: the label RRC carried to the operating point by the FEA surrogate; ``"surrogate"``;
  ``"declared"``), ``rrc_policy=`` (``"error"``/``"clamp"``), ``rrc_samples=`` (CSV path),
  ``shift=`` (``"thesis"``/``"fuel-optimal"``/``"vecto-amt"``), ``step_m=`` [m].

Money is in the mission's currency, and every result that holds money names it: a report's
``cost.currency`` (costs per 100 km, ``cost.per_year`` per truck and year when the mission gives
``economics.annual_km``), the ``currency`` key of :func:`optimize`'s dict, of each Pareto row
and of :func:`fleet`'s dict. Units are in the key names as the library's report has them
(``fuel.l_per_100km`` [L/100 km], ``wear.front_mm_per_100km`` [mm/100 km]).
The GIL is released during every computation. Bad input raises :class:`InputError` (a
``ValueError``) with the command line's one-line message.
"""

from __future__ import annotations

import copy as _copy
import json as _json
import numbers as _numbers
from typing import Any, Iterable, Mapping

from . import _native
from ._native import InputError, ModelError

__version__: str = _native.__version__

__all__ = [
    "InputError",
    "ModelError",
    "Model",
    "Report",
    "Section",
    "compare",
    "compile",
    "default_catalogue",
    "default_missions",
    "default_truck",
    "default_tyres",
    "evaluate",
    "evaluate_many",
    "fleet",
    "flatten",
    "optimize",
    "option_names",
    "vehicle",
    "vehicles",
    "select",
    "sweep",
    "trace",
]


class Section:
    """Read-only attribute access to one section of a report (``r.fuel.l_per_100km``)."""

    __slots__ = ("_d",)

    def __init__(self, d: Mapping[str, Any]) -> None:
        object.__setattr__(self, "_d", d)

    def __getattr__(self, key: str) -> Any:
        if key.startswith("__"):  # copy/pickle probing before _d is set
            raise AttributeError(key)
        try:
            v = self._d[key]
        except KeyError:
            raise AttributeError(key) from None
        return Section(v) if isinstance(v, dict) else v

    def __getitem__(self, key: str) -> Any:
        try:
            v = self._d[key]
        except KeyError:
            raise KeyError(key) from None
        return Section(v) if isinstance(v, dict) else v

    def __len__(self) -> int:
        return len(self._d)

    def __contains__(self, key: object) -> bool:
        return key in self._d

    def keys(self):
        """The section's keys, in the report's order (so ``dict(section)`` works)."""
        return self._d.keys()

    def __reduce__(self):
        return (Section, (self.to_dict(),))

    def __copy__(self) -> "Section":
        return Section(self._d)

    def __deepcopy__(self, memo: dict) -> "Section":
        return Section(self.to_dict())

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError("report sections are read-only")

    def __dir__(self) -> list[str]:
        return list(self._d)

    def __iter__(self):
        return iter(self._d)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Section) and self._d == other._d

    def to_dict(self) -> dict[str, Any]:
        """A copy of the section as plain dicts/lists."""
        return _json.loads(_json.dumps(self._d))

    def __repr__(self) -> str:
        return f"Section({self._d!r})"


# The most rayon threads a call may ask for (as the native side's MAX_THREADS).
_MAX_THREADS = 1024


def _threads_arg(threads: Any) -> int | None:
    """``threads`` checked: None (all cores) or an integer from 1 to 1024 (not a bool)."""
    if threads is None:
        return None
    if (isinstance(threads, bool) or not isinstance(threads, _numbers.Integral)
            or not 1 <= threads <= _MAX_THREADS):
        raise InputError(f"threads: must be an integer from 1 to {_MAX_THREADS} or None "
                         f"(all cores), got {threads!r}")
    return int(threads)


def _count_arg(key: str, v: Any) -> int:
    """A count or seed checked: an integer >= 0 (not a bool) that fits 63 bits."""
    if isinstance(v, bool) or not isinstance(v, _numbers.Integral) or not 0 <= v < 2**63:
        raise InputError(f"{key}: must be an integer >= 0, got {v!r}")
    return int(v)


def _report_from_json(text: str) -> "Report":
    return Report(_native.report_from_json(text))


class Report:
    """One evaluation: the library's report (``tyreopt evaluate --json``).

    Sections as attributes, exactly the keys of :meth:`to_dict`: ``subject`` (tyres, truck,
    mission, masses [kg], ``tyre_price`` [currency], ``tyre_data`` per axle: size, load index,
    label RRC [kg/t], tyre mass [kg]), ``distance_km``, ``duration_s``, ``mean_speed_kmh``,
    ``fuel`` (``l_per_100km`` [L/100 km], ``litres``, ``kg``, ``bsfc_g_per_kwh``),
    ``energy_kwh`` [kWh] (``roll_steer``, ``roll_drive``, ``roll_trailer`` (0 without a
    semitrailer), ``air``, ``grade``, ``inertia``, ``brake``, ``driveline_loss``, ``aux``,
    ``engine_positive``), ``rrc`` [-] (and the model per axle), ``wear``
    (``front_mm_per_100km`` [mm/100 km], ``front_life_km`` [km], ``front_sources``: shares of
    traction, braking, toe and lateral slip [-]), ``cost`` (``currency``, ``fuel_price_per_l``
    [currency/L], ``total_per_100km``, ``tyre_front_per_100km``, ``tyre_rear_per_100km``,
    ``tyre_trailer_per_100km`` … [currency/100 km], ``annual_km`` [km] and ``per_year``
    [currency/year, L/year] or None), ``co2`` (``kg_per_100km``), ``constraints``
    (``limits``: load capacity, axle loads, pressure, speed, packaging per axle position, with
    ``trailer`` for a semitrailer; ``startability``, ``startability_wet`` [% grade],
    ``handling`` [deg/g], ``ride`` [m/s²]), ``feasible``, ``violations``, ``gear_shifts``,
    ``traction_interruption`` (VECTO's AMT only: ``shifts``, ``clutch_open_s`` [s],
    ``delay_s`` [s]; absent otherwise), ``warnings``, ``axles`` (one dict per axle group:
    ``position`` steer/drive/tag/trailer,
    ``unit``, ``axles``, ``tyres``, ``load_kg``, ``load_per_tyre_kg`` [kg], ``tyre``,
    ``rrc_model``, ``rrc_mean`` [-], ``wear_mm_per_100km``, ``life_km``, ``surface_temp_c``,
    ``tyre_cost_per_100km``).
    Picklable (as its compact JSON text); equal when the underlying reports are equal. A
    report that arrived as text (unpickled, or from a Dask worker) is decoded on first use.
    """

    __slots__ = ("_n", "_d")

    def __init__(self, native: Any) -> None:
        self._n = native
        self._d: dict[str, Any] | None = None

    def _dict(self) -> dict[str, Any]:
        if self._d is None:
            self._d = _json.loads(self._n.to_json())
        return self._d

    def to_dict(self) -> dict[str, Any]:
        """The report as the command line's ``evaluate --json`` object (a fresh copy)."""
        return _json.loads(self._n.to_json())

    def to_json(self, pretty: bool = True) -> str:
        """The report as JSON text; ``pretty``: exactly what ``tyreopt evaluate --json`` prints."""
        return self._n.to_json(pretty)

    def flat(self) -> dict[str, Any]:
        """The report with dotted keys (``fuel.l_per_100km``), in schema order."""
        return flatten(self._dict())

    @property
    def feasible(self) -> bool:
        """Whether all three constraints are met."""
        return self._n.feasible

    def __getattr__(self, key: str) -> Any:
        if key.startswith("_"):
            raise AttributeError(key)
        d = self._dict()
        if key not in d:
            raise AttributeError(key)
        v = d[key]
        return Section(v) if isinstance(v, dict) else v

    def __dir__(self) -> list[str]:
        return sorted(set(object.__dir__(self)) | set(self._dict()))

    def __reduce__(self):
        return (_report_from_json, (self._n.to_json(False),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Report) and self._n == other._n

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        d = self._dict()
        s = d.get("subject", {})
        return (
            f"<Report {s.get('tyre')!s} on {s.get('mission')!s}: "
            f"{d['fuel']['l_per_100km']:.3f} L/100km, "
            f"{d['cost']['total_per_100km']:.3f} {d['cost'].get('currency', '')}/100km, "
            f"feasible={d['feasible']}>"
        )


def flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten nested dicts into dotted keys (``fuel.l_per_100km``), in order; lists are kept."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def _frame(rows: Iterable[Mapping[str, Any]]):
    import pandas as pd

    return pd.DataFrame([flatten(r) for r in rows])


def evaluate(**options: Any) -> Report:
    """Evaluate one scenario, as ``tyreopt evaluate``: the first tyre of ``tyre=`` (default: the
    thesis's Tyre 1) on every axle (but ``steer_tyre=``, ``drive_tyre=``, ``trailer_tyre=`` on
    their positions when given), on the first mission (default: VECTO LongHaul, full liquid
    load); ``vehicle=`` for an embedded vehicle, e.g. ``"tractor-semitrailer-40t"``."""
    return Report(_native.evaluate(**options))


def evaluate_many(scenarios: list[dict[str, Any]], threads: int | None = None) -> list[Report]:
    """Evaluate each dict of :func:`evaluate` options, in parallel on ``threads`` threads
    (None: all cores). Each distinct (truck, mission) is compiled once. Reports are in input
    order and identical at any thread count. The first bad scenario raises :class:`InputError`
    prefixed ``scenarios[i]:``."""
    return [Report(n) for n in _native.evaluate_many(list(scenarios), _threads_arg(threads))]


class Model:
    """A truck compiled on a mission: the speed trace and truck tables, ready for many tyres.

    Picklable (it is recompiled from its options on unpickling)."""

    __slots__ = ("_n", "_options")

    def __init__(self, native: Any, options: dict[str, Any]) -> None:
        self._n = native
        self._options = options

    def evaluate(self, tyre: Any, drive_tyre: Any = None, *, steer_tyre: Any = None,
                 trailer_tyre: Any = None, rear_tyre: Any = None) -> Report:
        """Evaluate ``tyre`` (path or dict; of a list, the first) on every axle, but
        ``drive_tyre`` (alias ``rear_tyre``) on the drive axle, ``steer_tyre`` on the steer axle
        and ``trailer_tyre`` on the semitrailer's (default: the drive tyre) when given."""
        return Report(self._n.evaluate(tyre, drive_tyre, steer_tyre=steer_tyre,
                                       trailer_tyre=trailer_tyre, rear_tyre=rear_tyre))

    def evaluate_many(self, tyres: list[Any], threads: int | None = None) -> list[Report]:
        """Evaluate each tyre (the same on every axle) in parallel; reports in input order."""
        return [Report(n) for n in self._n.evaluate_many(list(tyres), _threads_arg(threads))]

    @property
    def cells(self) -> int:
        """Number of simulation cells of the compiled speed trace."""
        return self._n.cells

    @property
    def options(self) -> dict[str, Any]:
        """The options it was compiled with (a copy)."""
        return _copy.deepcopy(self._options)

    def __reduce__(self):
        return (_compile_from, (self._options,))

    def __repr__(self) -> str:
        return f"<Model {self.cells} cells, options={self._options!r}>"


def _compile_from(options: dict[str, Any]) -> Model:
    return compile(**options)


def compile(**options: Any) -> Model:
    """Compile ``truck=`` on the first ``mission=`` (with the mission and RRC options) once;
    then ``Model.evaluate(tyre)`` for each tyre."""
    # A deep copy: the model pickles as these options, which must not follow later edits of
    # the caller's truck or mission dicts (nor be a way to edit them).
    return Model(_native.compile(**options), _copy.deepcopy(options))


def compare(**options: Any):
    """``tyreopt compare`` as a DataFrame: every tyre of ``tyre=`` (default: the thesis's three)
    on every mission (default: LongHaul and RegionalDelivery); per mission, feasible first then
    ascending total cost. One row per report, columns the report's dotted keys. A tyre that
    cannot be evaluated on a mission (e.g. outside the RRC surrogate's region) is left out, as
    by the command line, and listed in ``df.attrs["not_evaluable"]`` (dicts ``mission``,
    ``tyre``, ``reason``); when no tyre can be evaluated, :class:`InputError`."""
    reports, failed = _native.compare(**options)
    df = _frame(r._dict() for r in map(Report, reports))
    df.attrs["not_evaluable"] = _json.loads(failed)
    return df


def sweep(param: str, start: float | None = None, stop: float | None = None, steps: int = 21,
          **options: Any):
    """``tyreopt sweep``: ``param`` (``payload`` [kg], ``speed`` [km/h], ``pressure`` [kPa],
    ``diameter`` [mm], ``width`` [mm], ``groove`` [mm], ``wheelbase`` [m], ``height`` [-], or a
    path like ``truck.cd_a_m2``) from ``start`` to ``stop`` in ``steps`` values (named
    parameters default to the thesis's range). A DataFrame: ``value`` (in the parameter's
    units), then the report's dotted keys."""
    rows = []
    for value, n in _native.sweep(param, start, stop, _count_arg("steps", steps), **options):
        rows.append({"value": value, **Report(n)._dict()})
    return _frame(rows)


def select(catalogue: Any = None, pairs: bool = False, **options: Any):
    """``tyreopt select``: rank a catalogue (CSV path, list of tyre dicts; default: the
    embedded one) — or the ``tyre=`` list — for the mission: evaluable and feasible first, then
    ascending total cost. With ``steer_tyre=``/``drive_tyre=``/``trailer_tyre=``, those stay
    at their positions and the catalogue is ranked at the others (``pairs=`` ranks steer x
    drive pairs and takes only ``trailer_tyre=``). A DataFrame: ``rank``, ``front_index``,
    ``rear_index``, ``name``,
    ``front``, ``rear``, ``evaluable``, ``feasible``, ``note`` (why not evaluable), then the
    report's dotted keys (empty for tyres that could not be evaluated)."""
    rows = []
    for r in _json.loads(_native.select(catalogue, pairs, **options)):
        rep = r.pop("report")
        rows.append({**r, **(rep or {})})
    return _frame(rows)


def optimize(starts: int = 16, seed: int = 2013, max_evals: int = 150, pareto: bool = False,
             points: int = 8, **options: Any) -> Any:
    """``tyreopt optimize --format json``: the cheapest continuous design (``design``: pressure
    [kPa], diameter [mm], width [mm], groove [mm]) under the constraints and limits, as the
    command line's dict: ``total_per_100km`` and ``tyre_price`` in ``currency``, the best
    catalogue tyre and the saving against it, the optimum's ``report`` and ``buildable`` (the
    design rounded to an ETRTO size, 25 kPa and 0.5 mm steps, with its report; None when no
    size fits). ``pareto``: the cost–fuel front (ε-constraint), a list of the command line's
    ``--pareto`` rows (``fuel_max_l_per_100km``, ``fuel_l_per_100km``, ``wet_start_pct``,
    ``ride_m_s2``, ``total_per_100km``, the design, ``evaluations``), each with its
    ``currency``."""
    counts = [_count_arg(k, v) for k, v in
              (("starts", starts), ("seed", seed), ("max_evals", max_evals), ("points", points))]
    return _json.loads(_native.optimize(*counts[:3], pareto, counts[3], **options))


def fleet(catalogue: Any = None, weights: list[float] | None = None, **options: Any) -> dict[str, Any]:
    """``tyreopt fleet --format json``: the catalogue on every mission (``mission=[...]``;
    default: LongHaul, RegionalDelivery, UrbanDelivery each empty, half and fully loaded),
    the best tyre per mission and the one tyre for the whole fleet (``weights``: per mission,
    e.g. km per year; default equal). Costs [currency/100 km]."""
    return _json.loads(_native.fleet(catalogue, weights, **options))


def trace(**options: Any):
    """The per-step trace of :func:`evaluate` (``tyreopt evaluate --trace``) as a DataFrame,
    one row per simulation cell (``time_s``, ``distance_m``, ``speed_kmh``, ``gear``,
    ``engine_rpm``, ``fuel_g_per_s``, ``rrc_front``, …); the report is in
    ``df.attrs["report"]`` (as a dict)."""
    import pandas as pd

    n, steps = _native.trace(**options)
    df = pd.DataFrame(_json.loads(steps))
    df.attrs["report"] = Report(n).to_dict()
    return df


def vehicles() -> list[str]:
    """The embedded vehicles' names, for ``vehicle=`` (``tyreopt vehicles``)."""
    return list(_native.vehicle_names())


def vehicle(name: str) -> dict[str, Any]:
    """An embedded vehicle (see :func:`vehicles`) as a dict of the truck TOML's shape, to pass
    changed as ``truck=``."""
    return _json.loads(_native.vehicle(name))


def default_truck() -> dict[str, Any]:
    """The embedded default truck (18 t 4x2 rigid) as a dict of the truck TOML's shape."""
    return _json.loads(_native.defaults("truck"))


def default_tyres() -> list[dict[str, Any]]:
    """The thesis's three tyres as dicts of the tyre TOML's shape."""
    return _json.loads(_native.defaults("tyres"))


def default_missions() -> list[dict[str, Any]]:
    """LongHaul and RegionalDelivery (full liquid load) as dicts of the mission TOML's shape."""
    return _json.loads(_native.defaults("missions"))


def default_catalogue() -> list[dict[str, Any]]:
    """The embedded illustrative catalogue as tyre dicts."""
    return _json.loads(_native.defaults("catalogue"))


def option_names() -> list[str]:
    """The scenario options every function accepts."""
    return list(_native.option_names())

