"""Typed stubs of the tyreopt package. Units are in the option names (payload_kg [kg], step_m [m],
constant_speed_kmh [km/h], road_height_scale [-]); costs are [currency/100 km], and every result
holding money names its currency (report: cost.currency)."""

from os import PathLike
from typing import Any, Iterator, Literal, Mapping, Sequence, TypedDict

import pandas

__version__: str

PathOrSpec = str | PathLike[str] | Mapping[str, Any]
TyreArg = str | PathLike[str] | Mapping[str, Any] | Sequence[Mapping[str, Any]]

class InputError(ValueError):
    """Bad input: the CLI's one-line message naming the file, line or key and what is allowed."""

class ModelError(RuntimeError):
    """A numerical failure of the model (not the input's fault)."""

class Options(TypedDict, total=False):
    """The scenario keyword options (the `tyreopt evaluate` flags)."""
    truck: PathOrSpec
    vehicle: str
    tyre: TyreArg
    steer_tyre: TyreArg
    drive_tyre: TyreArg
    rear_tyre: TyreArg
    trailer_tyre: TyreArg
    mission: PathOrSpec | Sequence[PathOrSpec]
    road: str | PathLike[str]
    payload_kg: float
    load: Literal["liquid", "solid"]
    constant_speed_kmh: float
    road_height_scale: float
    roughness: str | float
    rrc_model: Literal["anchored", "surrogate", "declared"]
    rrc_policy: Literal["error", "clamp"]
    rrc_samples: str | PathLike[str]
    shift: Literal["thesis", "fuel-optimal", "vecto-amt"]
    step_m: float

class Section:
    """Read-only attribute access to one report section."""
    def __getattr__(self, key: str) -> Any: ...
    def __getitem__(self, key: str) -> Any: ...
    def __iter__(self) -> Iterator[str]: ...
    def to_dict(self) -> dict[str, Any]: ...

class Report:
    """One evaluation (`tyreopt evaluate --json`); sections as attributes."""
    subject: Section
    distance_km: float
    duration_s: float
    mean_speed_kmh: float
    fuel: Section
    energy_kwh: Section
    rrc: Section
    wear: Section
    cost: Section
    co2: Section
    constraints: Section
    violations: list[str]
    gear_shifts: int
    # VECTO's AMT only (shift "vecto-amt"): shifts, clutch_open_s [s], delay_s [s]; for the
    # other strategies the key is absent and the attribute raises AttributeError
    traction_interruption: Section
    warnings: list[str]
    axles: list[dict[str, Any]]
    @property
    def feasible(self) -> bool: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self, pretty: bool = True) -> str: ...
    def flat(self) -> dict[str, Any]: ...
    def __getattr__(self, key: str) -> Any: ...

class Model:
    """A truck compiled on a mission."""
    def evaluate(self, tyre: TyreArg, drive_tyre: TyreArg | None = None, *,
                 steer_tyre: TyreArg | None = None, trailer_tyre: TyreArg | None = None,
                 rear_tyre: TyreArg | None = None) -> Report: ...
    def evaluate_many(self, tyres: list[TyreArg], threads: int | None = None) -> list[Report]: ...
    @property
    def cells(self) -> int: ...
    @property
    def options(self) -> dict[str, Any]: ...

def flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]: ...
def evaluate(**options: Any) -> Report: ...
def evaluate_many(scenarios: list[dict[str, Any]], threads: int | None = None) -> list[Report]: ...
def compile(**options: Any) -> Model: ...
def compare(**options: Any) -> pandas.DataFrame: ...
def sweep(param: str, start: float | None = None, stop: float | None = None, steps: int = 21,
          **options: Any) -> pandas.DataFrame: ...
def select(catalogue: str | PathLike[str] | Sequence[Mapping[str, Any]] | None = None,
           pairs: bool = False, **options: Any) -> pandas.DataFrame: ...
def optimize(starts: int = 16, seed: int = 2013, max_evals: int = 150, pareto: bool = False,
             points: int = 8, **options: Any) -> Any: ...
def fleet(catalogue: str | PathLike[str] | Sequence[Mapping[str, Any]] | None = None,
          weights: list[float] | None = None, **options: Any) -> dict[str, Any]: ...
def trace(**options: Any) -> pandas.DataFrame: ...
def vehicles() -> list[str]: ...
def vehicle(name: str) -> dict[str, Any]: ...
def default_truck() -> dict[str, Any]: ...
def default_tyres() -> list[dict[str, Any]]: ...
def default_missions() -> list[dict[str, Any]]: ...
def default_catalogue() -> list[dict[str, Any]]: ...
def option_names() -> list[str]: ...
