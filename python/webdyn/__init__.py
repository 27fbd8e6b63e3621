"""webdyn from Python: the defence motions of spiders in their webs — shaking (§2.2/§3.1),
whirling (§3.2), vibrating (§2.3/§3.3) and the 3D web (§4) — as the paper's reduced ODEs
and as rapier rigid-body scenes.

The same scenes, checks, runs, sweeps and messages as the command-line programs, with
results as numpy arrays and pandas DataFrames::

    import webdyn
    scene = webdyn.Scene.load("scenes/fig4b.toml").with_(whirl={"omega": 9})
    result = webdyn.run(scene)                  # both solvers
    result.ode.to_pandas()                      # t, x, y, z, theta, zeta, pivot_x, pivot_y
    table = webdyn.sweep("sweeps/whirl-contacts.toml")   # the `sweep` command's rows

Units are SI and radians throughout (the CSV contract of DESIGN.md). A bad scene key or
value raises :class:`SceneError` (a ``ValueError``) with the command line's message; a
run that fails raises :class:`SolverError`; Ctrl-C raises ``KeyboardInterrupt`` with
nothing half-written. Computations release the GIL.
"""

from . import model
from ._run import Result, SolverRun, run
from ._scene import Scene
from ._sweep import Measure, outcomes, read_meta, sweep
from ._webdyn import MOTIONS, SceneError, SolverError, __version__

__all__ = [
    "MOTIONS",
    "Measure",
    "Result",
    "Scene",
    "SceneError",
    "SolverError",
    "SolverRun",
    "__version__",
    "model",
    "outcomes",
    "read_meta",
    "run",
    "sweep",
]
