"""Sweep and report tables open in the readers people use, with no options (issue 22,
item 4): `pandas.read_csv(path)` and `pyarrow.csv.read_csv(path)`. The metadata the `#`
comment lines held (both readers failed on them) is in the sidecar `PATH.meta.json`, and
a column's type does not depend on the grid: `whirl.omega` over `[8, 9]` (integers in the
spec), an integer range and floats is a float column each time; `reason` is text even
when nothing failed.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

from conftest import REPO, binary

# Outcomes whose cells are never all empty on this grid (an all-empty CSV column has no
# type to infer: pyarrow gives `null`, pandas float64; the sidecar and Parquet say it).
SPEC = """motion = "whirl"
solver = "ode"
outcomes = ["z_max_m", "touches_web", "theta_max_rad", "ode_steps"]
[base.run]
t_end = 0.3
[base.whirl]
initial = [0.04, 0.01, 0.01, 0.05]
[axes]
"whirl.omega" = {omega}
"""

# Grids that used to give different dtypes to the same column.
GRIDS = {
    "integer list": "[8, 9]",
    "integer range": "{ from = 8, to = 10, n = 3 }",
    "float list": "[8.0, 9.5]",
}

# What each column is, from the measures' catalogue (whirl.rs) and the table's layout.
PANDAS = {
    "point": "int64",
    "whirl.omega": "float64",
    "status": "str",
    "z_max_m": "float64",
    "touches_web": "bool",
    "theta_max_rad": "float64",
    "ode_steps": "int64",
    "reason": "str",
}
ARROW = {
    "point": pa.int64(),
    "whirl.omega": pa.float64(),
    "status": pa.string(),
    "z_max_m": pa.float64(),
    "touches_web": pa.bool_(),
    "theta_max_rad": pa.float64(),
    "ode_steps": pa.int64(),
    "reason": pa.string(),
}


def pandas_kind(dtype) -> str:
    if pd.api.types.is_bool_dtype(dtype):
        return "bool"
    if pd.api.types.is_string_dtype(dtype):
        return "str"
    return str(dtype)


def sweep(tmp_path: Path, name: str, omega: str, *extra: str) -> Path:
    spec = tmp_path / f"{name}.toml"
    spec.write_text(SPEC.format(omega=omega))
    out = tmp_path / f"{name}.csv"
    done = subprocess.run(
        [binary("sweep"), spec, "--out", out, *extra], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return out


@pytest.mark.parametrize("grid", GRIDS)
def test_sweep_csv_reads_with_no_options_and_the_same_dtypes_whatever_the_grid(tmp_path, grid):
    csv = sweep(tmp_path, grid.replace(" ", "-"), GRIDS[grid])
    frame = pd.read_csv(csv)
    assert {c: pandas_kind(t) for c, t in frame.dtypes.items()} == PANDAS
    assert (frame["status"] == "ok").all() and (frame["reason"] == "none").all()
    table = pacsv.read_csv(csv)
    assert {f.name: f.type for f in table.schema} == ARROW
    assert table.num_rows == len(frame) > 1
    # The sidecar names every column in order, with the types the table fixes.
    meta = json.loads(Path(f"{csv}.meta.json").read_text())
    assert meta["format"] == "webdyn sweep table 1" and meta["points"] == len(frame)
    assert [c["name"] for c in meta["columns"]] == list(frame.columns)
    for column in meta["columns"]:
        if "dtype" in column:
            assert PANDAS[column["name"]] == {"string": "str"}.get(column["dtype"], column["dtype"])
        assert column["unit"] is not None and column["about"]


def test_parquet_round_trips_with_pyarrow(tmp_path):
    csv = sweep(tmp_path, "csv", GRIDS["integer range"])
    parquet = tmp_path / "table.parquet"
    spec = tmp_path / "csv.toml"
    done = subprocess.run(
        [binary("sweep"), spec, "--out", parquet, "--format", "parquet"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    import pyarrow.parquet as pq

    table = pq.read_table(parquet)
    assert {f.name: f.type for f in table.schema} == ARROW
    # The same values as the CSV's, read back exactly (floats written shortest round-trip).
    assert table.equals(pacsv.read_csv(csv))
    # The metadata is in the schema's key-value metadata: the sidecar's JSON.
    meta = json.loads(table.schema.metadata[b"webdyn"])
    assert meta == json.loads(Path(f"{csv}.meta.json").read_text())
    assert pd.read_parquet(parquet).equals(pd.read_csv(csv))


REPORT = REPO / "docs" / "report"

# The report's web3d tables: their float columns (the others are counts, 0/1 flags and
# the start's name).
WEB3D_FLOATS = {
    "web3d-passive.csv": "stretch ratio amplitude largest_other_share_linearised "
    "largest_other_share_exact start_share_exact largest_strain t_reached",
    "web3d-active.csv": "stretch ratio in_plane_growth in_plane_share normal_amplitude "
    "takeoff_periods takeoff_normal_amplitude takeoff_strain largest_strain breaking_periods "
    "breaking_normal_amplitude breaking_growth t_reached",
    "web3d-active-growth.csv": "stretch ratio in_plane_growth normal_amplitude",
    "web3d-passive-peaks.csv": "amplitude grid_ratio grid_share_exact peak_ratio resolution "
    "peak_stretch peak_share_exact peak_share_linearised",
}


@pytest.mark.parametrize("name", ["orbits-vs-tension", "stabilimentum", "whirl-contacts", "shake-damping"])
def test_the_reports_sweep_tables_read_with_no_options(name):
    csv = REPORT / "sweeps" / f"{name}.csv"
    frame = pd.read_csv(csv)
    table = pacsv.read_csv(csv)
    meta = json.loads(Path(f"{csv}.meta.json").read_text())
    assert [c["name"] for c in meta["columns"]] == list(frame.columns) == table.schema.names
    assert len(frame) == meta["points"] == table.num_rows
    assert pandas_kind(frame["reason"].dtype) == "str" and table.schema.field("reason").type == pa.string()
    for column in meta["columns"]:
        kind = column.get("dtype")
        if kind is not None:
            assert pandas_kind(frame[column["name"]].dtype) == {"string": "str"}.get(kind, kind), column


@pytest.mark.parametrize("name", WEB3D_FLOATS)
def test_the_reports_web3d_tables_read_with_no_options_and_float_columns(name):
    csv = REPORT / "web3d" / name
    frame = pd.read_csv(csv)
    table = pacsv.read_csv(csv)
    assert len(frame) == table.num_rows > 0
    for column in WEB3D_FLOATS[name].split():
        assert frame[column].dtype == "float64", column
        assert table.schema.field(column).type == pa.float64(), column
