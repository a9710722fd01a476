"""Type stubs of the rmct package (see the docstrings in rmct/__init__.py for units)."""

import os
from pathlib import Path
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import pandas as pd

from ._errors import DesignError as DesignError, RunError as RunError

PathLike = Union[str, os.PathLike[str]]
Coupling = Literal["reluctance", "fem-fit", "table"]

class Design:
    """A loaded, validated design file with its overrides applied."""

    @property
    def name(self) -> str: ...
    @property
    def path(self) -> Path: ...
    @property
    def source(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    def describe(self) -> str: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def validate(self) -> None: ...
    def with_set(self, set: Mapping[str, Any]) -> "Design": ...

DesignLike = Union[PathLike, Design]

def set_values(values: Optional[Mapping[str, Any]]) -> List[str]: ...
def load_design(path: PathLike, set: Optional[Mapping[str, Any]] = ...) -> Design: ...
def check(design: DesignLike, set: Optional[Mapping[str, Any]] = ...) -> str: ...
def torque(
    design: DesignLike,
    alpha_deg: Union[float, Sequence[float]] = ...,
    theta_h_deg: Union[float, Sequence[float]] = ...,
    step_deg: float = ...,
    coupling: Coupling = ...,
    set: Optional[Mapping[str, Any]] = ...,
) -> pd.DataFrame: ...
@overload
def simulate(
    design: DesignLike,
    voltage_v: float = ...,
    alpha_deg: float = ...,
    alpha_to_deg: Optional[float] = ...,
    alpha_move_at_s: float = ...,
    duration_s: float = ...,
    dt_s: Optional[float] = ...,
    sample_interval_s: float = ...,
    load_torque_nm: float = ...,
    model: Literal["reduced", "rigid"] = ...,
    coupling: Coupling = ...,
    bushing_load_friction: bool = ...,
    force: bool = ...,
    set: Optional[Mapping[str, Any]] = ...,
    info: Literal[False] = ...,
) -> pd.DataFrame: ...
@overload
def simulate(
    design: DesignLike,
    voltage_v: float = ...,
    alpha_deg: float = ...,
    alpha_to_deg: Optional[float] = ...,
    alpha_move_at_s: float = ...,
    duration_s: float = ...,
    dt_s: Optional[float] = ...,
    sample_interval_s: float = ...,
    load_torque_nm: float = ...,
    model: Literal["reduced", "rigid"] = ...,
    coupling: Coupling = ...,
    bushing_load_friction: bool = ...,
    force: bool = ...,
    set: Optional[Mapping[str, Any]] = ...,
    *,
    info: Literal[True],
) -> Tuple[pd.DataFrame, Dict[str, Any]]: ...
@overload
def run_study(
    path: PathLike,
    out: Optional[PathLike] = ...,
    jobs: Optional[int] = ...,
    resume: bool = ...,
    set: Optional[Mapping[str, Any]] = ...,
    force: bool = ...,
    info: Literal[False] = ...,
) -> pd.DataFrame: ...
@overload
def run_study(
    path: PathLike,
    out: Optional[PathLike] = ...,
    jobs: Optional[int] = ...,
    resume: bool = ...,
    set: Optional[Mapping[str, Any]] = ...,
    force: bool = ...,
    *,
    info: Literal[True],
) -> Tuple[pd.DataFrame, Dict[str, Any]]: ...
def optimize(
    path: PathLike,
    out: Optional[PathLike] = ...,
    jobs: Optional[int] = ...,
    resume: bool = ...,
    export_designs: bool = ...,
    set: Optional[Mapping[str, Any]] = ...,
    force: bool = ...,
) -> Tuple[pd.DataFrame, pd.DataFrame, Dict[str, Any]]: ...
def evaluate(
    design: DesignLike,
    metrics: Sequence[str],
    alpha_deg: float = ...,
    coupling: Coupling = ...,
    dynamic: Literal["none", "reduced", "rigid"] = ...,
    voltage_v: float = ...,
    load_torque_nm: float = ...,
    duration_s: float = ...,
    window_s: float = ...,
    set: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, Optional[Any]]: ...
def compare(
    a: PathLike,
    b: PathLike,
    coupling_a: Coupling = ...,
    coupling_b: Coupling = ...,
    alpha_deg: Sequence[float] = ...,
    theta_h_deg: Sequence[float] = ...,
    step_deg: float = ...,
) -> Tuple[pd.DataFrame, str, Dict[str, Any]]: ...
def metric_names() -> List[str]: ...
def find_study(name: PathLike) -> Path: ...
