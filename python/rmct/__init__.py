"""rmct: design exploration for reconfigurable magnetic-coupling thrusters (RMCT), in-process.

The engine of the ``studies`` command line (Rust), with results as pandas DataFrames. Every
function calls the library functions its command calls, so the values are the command line's
to the bit. Units are SI except where a name says ``_deg`` (degrees) or ``_mm`` (millimetres);
every DataFrame column carries its unit in its name, as in the CSV files
(``propeller_torque_nm``, ``omega_m_rpm``, ``t_s``).

    >>> import rmct
    >>> d = rmct.load_design("geometry/chocron2014.toml", set={"motor.resistance_ohm": 1.6})
    >>> rmct.torque(d, alpha_deg=[0, 30])                # studies torque
    >>> rmct.simulate(d, voltage_v=6.44, duration_s=3)    # studies simulate
    >>> rmct.run_study("magnet_count")                   # studies run (results.csv)

Long calls release the GIL. Ctrl-C raises ``KeyboardInterrupt``; a study run stops cleanly and
its output directory keeps every finished row (``run_study(..., out=DIR, resume=True)`` or
``studies run --resume`` continues it). Input errors raise :class:`DesignError` (a
``ValueError``) with ``file``, ``line`` and ``key``; other failures :class:`RunError`.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import pandas as pd

from . import _rmct
from ._errors import DesignError, RunError
from ._frames import frame

__all__ = [
    "Design",
    "DesignError",
    "RunError",
    "load_design",
    "check",
    "torque",
    "simulate",
    "run_study",
    "evaluate",
    "compare",
    "optimize",
    "metric_names",
    "set_values",
    "find_study",
]

Design = _rmct.Design
PathLike = Union[str, "os.PathLike[str]"]
DesignLike = Union[PathLike, "_rmct.Design"]


def _toml(key: str, value: Any) -> str:
    """A Python value as the TOML text of a ``--set KEY=VALUE`` value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # shortest round-trip text: the same f64 on the Rust side
    if isinstance(value, str):
        return json.dumps(value)
    raise DesignError(
        f"--set {key}: a value must be a bool, int, float or str, got {type(value).__name__}",
        key=key,
    )


def set_values(values: Optional[Mapping[str, Any]]) -> list:
    """``{"motor.resistance_ohm": 1.6}`` as the command line's ``--set`` arguments
    (``["motor.resistance_ohm=1.6"]``)."""
    if not values:
        return []
    return [f"{k}={_toml(k, v)}" for k, v in values.items()]


def load_design(path: PathLike, set: Optional[Mapping[str, Any]] = None) -> Design:
    """Reads and validates a design file (``geometry/*.toml``), applying overrides.

    Args:
        path: the design file.
        set: overrides by dotted key, as ``--set`` on the command line, in the file's units
            (``{"motor.resistance_ohm": 1.6, "magnetics.pole_count": 6}``).

    Returns:
        a :class:`Design` (``name``, ``path``, ``overrides``, ``describe()``, ``to_dict()``,
        ``validate()``).

    Raises:
        DesignError: the file is missing or invalid (``file``, ``line``, ``key``), or an
            override is (``key``: the override's key).
    """
    return _rmct.load(os.fspath(path), set_values(set))


def _design(design: DesignLike, set: Optional[Mapping[str, Any]] = None) -> Design:
    if isinstance(design, _rmct.Design):
        if set:
            return _rmct.load(os.fspath(design.path), list(design.overrides) + set_values(set))
        return design
    return load_design(design, set)


def _design_to_dict(self: Design) -> Dict[str, Any]:
    """The resolved design (SI values) as nested dicts."""
    return json.loads(self.to_json())


def _design_with(self: Design, set: Mapping[str, Any]) -> Design:
    """This design with more overrides (``--set``); later ones win."""
    return _design(self, set)


Design.to_dict = _design_to_dict  # type: ignore[attr-defined]
Design.with_set = _design_with  # type: ignore[attr-defined]


def check(design: DesignLike, set: Optional[Mapping[str, Any]] = None) -> str:
    """Validates a design as ``studies check`` does (including that a ``[coupling_table]``
    forms a grid) and returns its printout: every resolved value in SI with its origin.

    Raises:
        DesignError: the design is invalid.
    """
    d = _design(design, set)
    d.validate()
    return d.describe()


def _floats(name: str, values: Union[float, Iterable[float]]) -> list:
    if isinstance(values, (int, float)):
        return [float(values)]
    return [float(v) for v in values]


def torque(
    design: DesignLike,
    alpha_deg: Union[float, Sequence[float]] = (0.0,),
    theta_h_deg: Union[float, Sequence[float]] = (0.0,),
    step_deg: float = 0.5,
    coupling: str = "reluctance",
    set: Optional[Mapping[str, Any]] = None,
) -> pd.DataFrame:
    """Static torque–twist curves of a coupling law (``studies torque``, paper Fig. 7).

    Args:
        design: a design file or a :class:`Design`.
        alpha_deg: reconfiguration angles α [deg].
        theta_h_deg: propeller angles θh [deg].
        step_deg: twist step [deg]; the twist spans one period, −180/N to +180/N.
        coupling: ``"reluctance"`` (the network of ``[magnetics]``), ``"fem-fit"`` (eq. 15)
            or ``"table"`` (the design's ``[coupling_table]``).
        set: overrides (``--set``).

    Returns:
        one row per (α, θh, twist): ``alpha_deg``, ``theta_h_deg``, ``twist_deg`` [deg],
        ``motor_torque_nm`` (on the motor about z1), ``propeller_torque_nm`` (on the
        propeller about z3), ``fork_torque_nm`` (on the inner rotor about the fork axis)
        [N·m]; all float64, the values of the CSV of ``studies torque``.
    """
    d = _design(design, set)
    cols = _rmct.torque(
        d, coupling, _floats("alpha_deg", alpha_deg), _floats("theta_h_deg", theta_h_deg), float(step_deg)
    )
    return frame(cols)


def simulate(
    design: DesignLike,
    voltage_v: float = 6.44,
    alpha_deg: float = 0.0,
    alpha_to_deg: Optional[float] = None,
    alpha_move_at_s: float = 1.0,
    duration_s: float = 3.0,
    dt_s: Optional[float] = None,
    sample_interval_s: float = 1e-3,
    load_torque_nm: float = 0.0,
    model: str = "reduced",
    coupling: str = "fem-fit",
    bushing_load_friction: bool = True,
    force: bool = False,
    set: Optional[Mapping[str, Any]] = None,
    info: bool = False,
) -> Union[pd.DataFrame, Tuple[pd.DataFrame, Dict[str, Any]]]:
    """The time series of one scenario on one design (``studies simulate``): a voltage step
    from rest at t = 0, α constant or moved by the servo.

    Args:
        design: a design file or a :class:`Design`.
        voltage_v: motor voltage step [V].
        alpha_deg: reconfiguration angle α [deg] (the start angle of a move).
        alpha_to_deg: end angle of a servo move [deg]; ``None`` keeps α constant.
        alpha_move_at_s: start time of the move [s].
        duration_s: simulated time [s] (at most 1e4 s unless ``force``).
        dt_s: integrator / physics step [s] (``None``: the model's default).
        sample_interval_s: output sampling interval [s].
        load_torque_nm: constant load torque on the propeller [N·m].
        model: ``"reduced"`` (eq. 14) or ``"rigid"`` (Rapier).
        coupling: ``"fem-fit"``, ``"reluctance"`` or ``"table"``.
        bushing_load_friction: rigid model: the bushing's radial-load friction.
        force: lift the size limits of duration, sampling and step.
        set: overrides (``--set``).
        info: also return a dict: ``slip_margin`` (closed form, worst α; ``None`` without a
            propeller load) and ``slip`` (the first slip event's description, or ``None``).

    Returns:
        one row per sample, the columns of the CSV of ``studies simulate`` (float64):
        ``t_s``; ``omega_m_rpm``, ``omega_h_rpm`` [r/min]; ``current_a`` [A]; ``alpha_deg``,
        ``twist_deg`` [deg]; ``coupling_torque_nm``, ``propeller_torque_nm``,
        ``servo_torque_nm``, ``servo_torque_eq11_nm`` [N·m]; ``bushing_radial_load_n`` [N],
        ``bushing_friction_nm`` [N·m] (NaN without a bushing); ``thrust_n``,
        ``thrust_axial_n``, ``thrust_lateral_n`` [N]; ``hydro_torque_nm`` [N·m].
    """
    d = _design(design, set)
    cols, extra = _rmct.simulate(
        d,
        model,
        coupling,
        float(voltage_v),
        float(alpha_deg),
        None if alpha_to_deg is None else float(alpha_to_deg),
        float(alpha_move_at_s),
        float(duration_s),
        None if dt_s is None else float(dt_s),
        float(sample_interval_s),
        float(load_torque_nm),
        bool(bushing_load_friction),
        bool(force),
    )
    df = frame(cols)
    return (df, extra) if info else df


def run_study(
    path: PathLike,
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    resume: bool = False,
    set: Optional[Mapping[str, Any]] = None,
    force: bool = False,
    info: bool = False,
) -> Union[pd.DataFrame, Tuple[pd.DataFrame, Dict[str, Any]]]:
    """Runs a study file (``studies run``), in parallel, and returns its results.

    Args:
        path: a study file, or a name looked up in ``studies/`` (``"magnet_count"``), as the
            command line resolves it.
        out: the output directory to write (``results.csv``, ``results.jsonl``,
            ``study.json``, ``summary.md``, plots), as ``studies run --out``; ``None`` runs in
            a temporary directory that is removed afterwards.
        jobs: worker threads (default: every CPU); the results do not depend on it.
        resume: continue a partial ``out`` of the same study (``--resume``).
        set: overrides of the base design for every point (``--set``).
        force: lift the study size limits (``--force``).
        info: also return the run's summary (``points``, ``resumed``, ``evaluated``,
            ``failed``, ``interrupted``, ``out_dir``, ``path``).

    Returns:
        the rows of ``results.csv``, in design-point order: ``point`` (int64), the swept
        parameters (int64, float64, bool or object, by their values; units in their keys,
        e.g. ``magnetics.magnet_thickness_mm``, ``operating.alpha_deg``), the metrics
        (float64, NaN where not defined; ``stiffness_nm_per_rad``, ``slip_torque_nm``…, see
        docs/metrics.md), ``error`` (object: ``None``, or why the point failed).

    Raises:
        DesignError: the study or its base design is invalid.
        RunError: the output directory is locked by another run or cannot be written.
        KeyboardInterrupt: Ctrl-C; the points in progress finish and ``out`` keeps every
            finished row.
    """
    cols, extra = _rmct.run_study(
        os.fspath(path),
        None if out is None else os.fspath(out),
        None if jobs is None else int(jobs),
        bool(resume),
        set_values(set),
        bool(force),
    )
    df = frame(cols)
    return (df, extra) if info else df


def optimize(
    path: PathLike,
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    resume: bool = False,
    export_designs: bool = False,
    set: Optional[Mapping[str, Any]] = None,
    force: bool = False,
) -> Tuple[pd.DataFrame, pd.DataFrame, Dict[str, Any]]:
    """Runs an optimisation file (``studies optimize``), generation by generation, each one a
    parallel batch, and returns its front and every evaluation.

    Args:
        path: an optimisation file, or a name looked up in ``studies/``
            (``"optimize_coupling"``).
        out: the output directory (``history.csv``, ``front.csv``, ``convergence.csv``, plots,
            ``summary.md``, ``checkpoint.json``), as ``--out``; ``None``: ``out/<name>/``.
        jobs: worker threads (default: every CPU); the files do not depend on it.
        resume: continue from ``out``'s checkpoint (``--resume``): the same files as one run.
        export_designs: also write one design file per front member (``--export-designs``).
        set: overrides of the base design for every design (``--set``).
        force: lift the size limits (``--force``).

    Returns:
        ``(front, history, info)``: the rows of ``front.csv`` and ``history.csv`` (the variables
        with their units in their keys, each metric at each α as ``<metric>@<α>deg``, in the
        metrics' SI units; ``generation``, ``rank``, ``crowding``, ``feasible``, ``violation``
        in the history), and the run's summary (``evaluations``, ``feasible``, ``front_size``,
        ``resumed_generations``, ``interrupted``, ``out_dir``, ``path``).

    Raises:
        DesignError: the file or its base design is invalid.
        RunError: the output directory cannot be written, or holds another run's checkpoint.
        KeyboardInterrupt: Ctrl-C; the generation in progress finishes and its checkpoint is
            written (``resume=True`` continues).
    """
    front, history, info = _rmct.optimize(
        os.fspath(path),
        None if out is None else os.fspath(out),
        None if jobs is None else int(jobs),
        bool(resume),
        bool(export_designs),
        set_values(set),
        bool(force),
    )
    return frame(front), frame(history), info


def evaluate(
    design: DesignLike,
    metrics: Sequence[str],
    alpha_deg: float = 0.0,
    coupling: str = "reluctance",
    dynamic: str = "none",
    voltage_v: float = 6.44,
    load_torque_nm: float = 0.0,
    duration_s: float = 6.0,
    window_s: float = 1.0,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Optional[Any]]:
    """One design at one α, as one row of a study (the runner's own evaluation).

    Args:
        design: a design file or a :class:`Design`.
        metrics: metric names (:func:`metric_names`), e.g. ``["stiffness_nm_per_rad",
            "slip_torque_nm"]``.
        alpha_deg: reconfiguration angle α [deg].
        coupling: ``"reluctance"``, ``"fem-fit"`` or ``"table"``.
        dynamic: ``"none"``, ``"reduced"`` or ``"rigid"`` (needed by dynamic metrics).
        voltage_v: motor voltage of the dynamic runs [V].
        load_torque_nm: load torque on the propeller in the dynamic runs [N·m].
        duration_s: simulated time of each dynamic run [s].
        window_s: averaging window at the end of each dynamic run [s].
        set: overrides (``--set``).

    Returns:
        ``{metric: value}`` in the metrics' units (their names say them; ``None`` where not
        defined) and ``"error"``: ``None``, or why the point failed (as a study's error row).
    """
    d = _design(design, set)
    return _rmct.evaluate(
        d,
        list(metrics),
        float(alpha_deg),
        coupling,
        dynamic,
        float(voltage_v),
        float(load_torque_nm),
        float(duration_s),
        float(window_s),
    )


def compare(
    a: PathLike,
    b: PathLike,
    coupling_a: str = "fem-fit",
    coupling_b: str = "fem-fit",
    alpha_deg: Sequence[float] = (0.0, 30.0),
    theta_h_deg: Sequence[float] = (0.0,),
    step_deg: float = 2.5,
) -> Tuple[pd.DataFrame, str, Dict[str, Any]]:
    """Compares two coupling laws, or a law against a torque table (``studies compare``, the
    fast reluctance network for a ``reluctance`` side).

    Args:
        a: reference: a design file (law ``coupling_a``) or a torque table (``.csv``).
        b: candidate: a design file (law ``coupling_b``) or a torque table.
        alpha_deg, theta_h_deg: grid angles [deg] when neither side is a table.
        step_deg: grid twist step [deg], twist from 0 to 180/N.

    Returns:
        ``(points, markdown, summary)``: the per-pose DataFrame of ``compare.csv``
        (``alpha_deg``, ``theta_h_deg``, ``twist_deg`` [deg]; reference and candidate motor,
        propeller and fork torques [N·m]), the report of ``compare.md``, and the headline
        numbers (``rms_propeller_nm`` [N·m], ``rms_propeller_pct`` [% of the reference
        peak], ``reference_peak_nm`` [N·m], ``pose_count``).
    """
    cols, md, summary = _rmct.compare(
        os.fspath(a),
        os.fspath(b),
        coupling_a,
        coupling_b,
        _floats("alpha_deg", alpha_deg),
        _floats("theta_h_deg", theta_h_deg),
        float(step_deg),
    )
    return frame(cols), md, summary


def find_study(name: PathLike) -> Path:
    """The study file ``run_study(name)`` runs: ``name`` if it is a file, else
    ``studies/NAME`` or ``studies/NAME.toml`` (relative to the working directory), as the
    command line resolves it.

    Raises:
        DesignError: no such study file (``file``: ``name``).
    """
    return _rmct.resolve_study(os.fspath(name))


def metric_names() -> list:
    """Every metric a study or :func:`evaluate` can compute (names carry the units)."""
    return list(_rmct.metric_names())
