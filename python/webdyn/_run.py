"""Runs: a scene through the reduced ODEs and/or the rapier engine, as the command line
runs it, with each solver's trajectory as numpy arrays."""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _webdyn
from ._scene import Scene

PathLike = Union[str, "os.PathLike[str]"]


class SolverRun:
    """One solver's run: its trajectory (the CSV contract's columns, SI units and
    radians, one sample every ``sample_dt`` from t = 0), its statistics and events.

    Columns are numpy arrays, read-only, in one block of memory that the run owns
    (``run["x"]`` or ``run.x``); :meth:`to_pandas` gives them as a DataFrame.

    Attributes
    ----------
    solver : str
        ``"ode"`` (the paper's reduced ODEs) or ``"engine"`` (the rapier scene).
    columns : tuple of str
        The CSV columns, in order, starting with ``t`` (DESIGN.md: whirl
        ``t,x,y,z,theta,zeta,pivot_x,pivot_y``; shake ``t,x,vx,phi``; vibrate
        ``t,x,y,vx,vy,taut``; web3d ``t,x,y,z,vx,vy,vz,phi,taut``).
    data : numpy.ndarray
        All columns, shape ``(len(columns), samples)``.
    sample_dt : float
        Spacing of the samples, s.
    end : dict
        How the run ended: ``{"kind": "completed"}``, ``{"kind": "halted", "t", "position"}``
        (the shake's Filippov halt, §3.1) or ``{"kind": "failed", "t", "reason"}``.
    stats : dict
        ``steps``, ``rhs_evaluations`` (ODE), ``step`` (engine, s), ``constraint_drift``
        (m), ``wall_time`` (s).
    events : list of dict
        The run's discrete events in time order, each with ``kind`` (``switch``, ``halt``,
        ``contact``, ``strand``, ``break``: a network thread's segment broke, with
        ``thread``, ``segment`` and ``strain``), ``t`` (s) and ``position`` (m), as the command
        line's ``--events`` rows (docs/results.md).
    summary : str
        The command line's summary of this solver's run.
    frequency_hz : float or None
        The frequency the two solvers are compared on, Hz.
    first_integral_drift : float
        Largest change of the motion's first integral along the run
        (:attr:`Result.first_integral` gives its unit).
    """

    __slots__ = (
        "solver", "columns", "data", "sample_dt", "end", "stats", "events", "summary",
        "frequency_hz", "first_integral_drift", "_index",
    )

    def __init__(self, solver: str, columns: List[str], samples: int, data: bytes, meta: Dict[str, Any]):
        self.solver = solver
        self.columns = tuple(columns)
        self.data = np.frombuffer(data, dtype=np.float64).reshape(len(columns), samples)
        self._index = {c: i for i, c in enumerate(self.columns)}
        self.sample_dt = meta["sample_dt"]
        self.end = meta["end"]
        self.stats = meta["stats"]
        self.events = meta["events"]
        self.summary = meta["summary"]
        self.frequency_hz = meta["frequency_hz"]
        self.first_integral_drift = meta["first_integral_drift"]

    def __getitem__(self, column: str) -> np.ndarray:
        """The column ``column`` (a CSV column name) as a read-only array."""
        try:
            return self.data[self._index[column]]
        except KeyError:
            raise KeyError(f"{column!r}: not a column; expected one of {', '.join(self.columns)}") from None

    def __getattr__(self, column: str) -> np.ndarray:
        try:
            return self.data[object.__getattribute__(self, "_index")[column]]
        except KeyError:
            raise AttributeError(column) from None

    def __len__(self) -> int:
        return self.data.shape[1]

    def __repr__(self) -> str:
        return f"SolverRun(solver={self.solver!r}, samples={len(self)}, columns={self.columns})"

    @property
    def failed(self) -> bool:
        """True when the run stopped before its end time (then :attr:`end` says why)."""
        return self.end["kind"] == "failed"

    def to_pandas(self):
        """The trajectory as a pandas DataFrame with the CSV's columns (a copy)."""
        import pandas as pd

        return pd.DataFrame({c: self.data[i].copy() for i, c in enumerate(self.columns)})


class Result:
    """What :func:`run` gives: each solver's run and the figures the command prints.

    Attributes
    ----------
    motion, name : str
        The scene's motion and name.
    ode, engine : SolverRun or None
        The reduced ODEs' and the engine's runs (``None`` for a solver not run, or the
        engine where the scene has no engine form: then :attr:`engine_skipped` says why).
    model_summary : str
        The model's own figures for the scene (equilibria, linear frequencies).
    agreement : dict or None
        With both solvers: ``samples`` compared, ``max_position_error_m`` and its time
        ``at_s``, and the command's ``summary`` lines (frequencies, first-integral drifts).
    first_integral : str
        What the motion's first integral is, with its unit.
    warnings : list of str
        The command's warnings (also issued as ``RuntimeWarning``).
    """

    __slots__ = ("motion", "name", "ode", "engine", "model_summary", "agreement",
                 "first_integral", "warnings", "engine_skipped", "_engine_heading")

    def __init__(self, meta: Dict[str, Any], arrays: List[Tuple[str, List[str], int, bytes]]):
        self.motion = meta["motion"]
        self.name = meta["name"]
        self.model_summary = meta["model_summary"]
        self.agreement = meta["agreement"]
        self.first_integral = meta["first_integral"]
        self.warnings = meta["warnings"]
        self.engine_skipped = meta["engine_skipped"]
        self._engine_heading = meta["engine_heading"]
        runs = {
            solver: SolverRun(solver, columns, samples, data, outcome)
            for (solver, columns, samples, data), outcome in zip(arrays, meta["outcomes"])
        }
        self.ode: Optional[SolverRun] = runs.get("ode")
        self.engine: Optional[SolverRun] = runs.get("engine")

    def summary(self) -> str:
        """The text the command line prints for this run (``""`` with ``figures=False``)."""
        if self.model_summary is None:
            return ""
        parts = [self.model_summary]
        if self.ode is not None:
            parts.append("[ode]\n" + self.ode.summary)
        if self.engine_skipped:
            parts.append(f"[engine: skipped — {self.engine_skipped}]\n")
        if self.engine is not None:
            parts.append(self._engine_heading + self.engine.summary)
        if self.agreement is not None:
            parts.append(self.agreement["summary"])
        return "".join(parts)

    def __repr__(self) -> str:
        solvers = [s.solver for s in (self.ode, self.engine) if s is not None]
        return f"Result(motion={self.motion!r}, name={self.name!r}, solvers={solvers})"


def run(
    scene: Scene,
    solver: str = "both",
    rrd: Optional[PathLike] = None,
    mcap: Optional[PathLike] = None,
    log_hz: Optional[float] = None,
    figures: bool = True,
) -> Result:
    """Run ``scene`` as its command does (``whirl --scene ...``), printing nothing.

    Parameters
    ----------
    scene : Scene
        The validated scene.
    solver : {"both", "ode", "engine"}
        The paper's reduced ODEs, the rapier engine, or both side by side (then the
        result has their agreement). The engine is left out where the scene has none
        (the continuum web); ``"engine"`` alone is then refused.
    rrd, mcap : path, optional
        Write the Rerun (.rrd) and MCAP recordings there (none by default, unlike the
        command, which writes them to ``recordings/``). Written atomically.
    log_hz : float, optional
        Samples logged per simulated second to the recordings (default 200).
    figures : bool
        Compute the command's summaries (:attr:`Result.model_summary`, each run's
        ``summary``, ``frequency_hz``, ``first_integral_drift``, the agreement's text).
        ``False`` leaves them ``None`` for loops of many runs: a whirl's model summary
        (its fold search) is most of a short run's time (docs/python.md).

    Returns
    -------
    Result

    Raises
    ------
    SceneError
        Bad input, as the command's exit code 2: a scene whose work is unbounded or
        whose engine step is unstable, an unwritable recording path, a bad ``solver``.
    SolverError
        The run failed (a non-finite state, a solver failure): the command's message,
        with the partial result as the exception's ``result``.
    KeyboardInterrupt
        Ctrl-C: the run stops after its current step; nothing is written.

    The computation releases the GIL: two threads run two scenes at once.
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"run() takes a webdyn.Scene, not {type(scene).__name__}")
    meta_json, arrays = _webdyn.run_scene(
        scene.origin,
        scene.to_toml(),
        solver,
        None if rrd is None else os.fspath(rrd),
        None if mcap is None else os.fspath(mcap),
        log_hz,
        figures,
    )
    meta = json.loads(meta_json)
    if meta.get("interrupted"):
        raise KeyboardInterrupt
    result = Result(meta, arrays)
    for warning in result.warnings:
        warnings.warn(f"{result.motion}: {warning}", RuntimeWarning, stacklevel=2)
    failure = meta["failure"] or meta["recording_error"]
    if failure:
        error = _webdyn.SolverError(failure)
        error.result = result
        raise error
    return result
