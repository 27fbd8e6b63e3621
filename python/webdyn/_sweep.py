"""Sweeps: a grid over any scene keys, every point run and measured on all cores, as the
``sweep`` command runs it; and the catalogue of what a sweep can measure."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, List, Mapping, NamedTuple, Optional, Union

from . import _webdyn

PathLike = Union[str, "os.PathLike[str]"]


class Measure(NamedTuple):
    """A measure a sweep can ask for (a column of its table)."""

    name: str
    """The column name; its suffix is the unit (``_m``, ``_s``, ``_hz``, ``_deg``, ``_j``)."""
    unit: str
    """The unit, as the table's sidecar (``PATH.meta.json``) writes it."""
    needs: str
    """Which runs it needs: ``any``, ``ode``, ``engine``, ``both`` or ``model`` (none)."""
    about: str
    """What it is."""


def outcomes(motion: str) -> List[Measure]:
    """The measures a sweep of ``motion`` can list in its ``outcomes``, the common ones
    first: what ``sweep outcomes MOTION`` prints."""
    return [Measure(*m) for m in _webdyn.outcomes(motion)]


def sweep(
    spec: Union[PathLike, str, Mapping[str, Any]],
    out: Optional[PathLike] = None,
    threads: Optional[int] = None,
    large: bool = False,
):
    """Run a sweep spec and return its table as a pandas DataFrame.

    Parameters
    ----------
    spec : path, TOML text or dict
        A sweep spec file (``sweeps/whirl-contacts.toml``), its text, or its keys as a
        dict (``{"motion": "whirl", "outcomes": [...], "axes": {"whirl.omega": [8, 9]}}``).
        A relative ``scene`` is resolved against the spec file's folder (the current
        folder for text and dicts).
    out : path, optional
        Also keep the CSV there, and its sidecar ``out + ".meta.json"`` (the ``sweep``
        command's files, byte for byte); by default they are written to a temporary
        folder and removed.
    threads : int, optional
        Worker threads (default: all cores).
    large : bool
        Run a grid of more than 10⁷ points (refused otherwise with its size, as the
        command refuses one without ``--large``).

    Returns
    -------
    pandas.DataFrame
        The ``sweep`` command's rows and columns: ``point``, the axis keys, ``status``
        (``ok``/``failed``), the measures, ``reason`` (``none`` on an ok row), read by
        ``pandas.read_csv`` with no options. ``df.attrs["meta"]`` holds the table's
        sidecar (the spec, its digest, the webdyn version, each column's unit, type and
        meaning: :func:`read_meta`); ``df.attrs["failed"]`` and ``df.attrs["wall_time_s"]``
        the run's counts.

    Raises
    ------
    SceneError
        A bad spec (key, value, measure), naming the key and its allowed values.
    SolverError
        The sweep stopped (an output that could not be written).
    KeyboardInterrupt
        Ctrl-C: the points in progress finish their current step; nothing is returned.
    """
    import pandas as pd

    if isinstance(spec, Mapping):
        origin, text = "<dict>", _webdyn.dict_to_toml("<dict>", dict(spec))
    elif isinstance(spec, str) and ("\n" in spec or "=" in spec) and not os.path.exists(spec):
        origin, text = "<toml>", spec
    else:
        origin, text = os.fspath(spec), None
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise _webdyn.SceneError(f"threads={threads!r}: expected a positive whole number")
    with tempfile.TemporaryDirectory(prefix="webdyn-sweep-") as tmp:
        path = os.fspath(out) if out is not None else os.path.join(tmp, "sweep.csv")
        points, failed, wall_time = _webdyn.run_sweep(origin, text, path, threads, large)
        frame = pd.read_csv(path)
        meta = read_meta(path)
    frame.attrs["meta"] = meta
    frame.attrs["points"] = points
    frame.attrs["failed"] = failed
    frame.attrs["wall_time_s"] = wall_time
    return frame


def read_meta(table: PathLike) -> dict:
    """The sidecar of the sweep table ``table`` (``table + ".meta.json"``, which the
    ``sweep`` command writes beside its CSV) as a dict: ``format``, ``webdyn`` (the
    version that wrote it), ``spec``, ``motion``, ``solver``, ``points``, ``spec_digest``
    and ``columns``, one ``{"name", "unit", "dtype" (where the table fixes it), "about"}``
    per CSV column, in order."""
    with open(os.fspath(table) + ".meta.json", encoding="utf-8") as f:
        return json.load(f)
