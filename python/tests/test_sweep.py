"""`webdyn.sweep` gives the `sweep` command's table: the same CSV bytes, the same rows and
values as a DataFrame, for a spec given as a file, as TOML text or as a dict; and the
measure catalogue is `sweep outcomes`'."""

import pandas as pd
import pytest

import webdyn

SPEC = """motion = "whirl"
solver = "ode"
outcomes = ["z_max_m", "touches_web", "first_contact_s", "jacobi0_j_per_kg", "excluded_by_jacobi"]

[base.run]
t_end = 5.0

[base.whirl]
initial = [0.2, 0.0, 0.0, 0.0]

[axes]
"whirl.omega" = [5.0, 9.0, 13.0]
"whirl.initial[0]" = { from = 0.2, to = 1.4, n = 3 }
"whirl.initial[1]" = [0.0, 8.0]
"""


def test_sweep_equals_the_sweep_command(cli, tmp_path):
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC)
    done = cli("sweep", spec, "--out", tmp_path / "cli.csv")
    assert done.returncode == 0, done.stderr
    frame = webdyn.sweep(spec, out=tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    # The table reads with no options (its metadata is in the sidecar, not in # lines).
    expected = pd.read_csv(tmp_path / "cli.csv")
    pd.testing.assert_frame_equal(frame, expected)
    assert (tmp_path / "py.csv.meta.json").read_bytes() == (tmp_path / "cli.csv.meta.json").read_bytes()
    assert frame.attrs["meta"] == webdyn.read_meta(tmp_path / "cli.csv")
    assert [c["name"] for c in frame.attrs["meta"]["columns"]] == list(frame.columns)
    assert len(frame) == 18 and (frame["status"] == "ok").all()
    # Some points of this grid touch the web and some do not: the table is not trivial.
    assert frame["touches_web"].any() and not frame["touches_web"].all()
    assert frame.attrs["points"] == 18 and frame.attrs["failed"] == 0


def test_sweep_from_text_and_from_dict_gives_the_same_rows(tmp_path):
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC)
    from_file = webdyn.sweep(spec)
    from_text = webdyn.sweep(SPEC)
    import tomllib

    from_dict = webdyn.sweep(tomllib.loads(SPEC))
    pd.testing.assert_frame_equal(from_text, from_file)
    pd.testing.assert_frame_equal(from_dict, from_file)


def test_bad_spec_raises_with_the_sweep_commands_message(cli, tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text(SPEC.replace('"z_max_m"', '"no_such_measure"'))
    done = cli("sweep", spec, "--out", tmp_path / "cli.csv")
    assert done.returncode == 2
    with pytest.raises(webdyn.SceneError) as raised:
        webdyn.sweep(spec)
    assert isinstance(raised.value, ValueError)
    assert str(raised.value) in done.stderr
    assert "no_such_measure" in str(raised.value) and "outcomes" in str(raised.value)


@pytest.mark.parametrize("motion", webdyn.MOTIONS)
def test_outcomes_are_the_catalogue_of_sweep_outcomes(motion, cli):
    done = cli("sweep", "outcomes", motion)
    assert done.returncode == 0, done.stderr
    listed = [line.split()[0] for line in done.stdout.splitlines()[1:] if line.startswith("  ")]
    measures = webdyn.outcomes(motion)
    assert [m.name for m in measures] == listed
    assert all(m.needs in {"any", "ode", "engine", "both", "model"} for m in measures)



def test_huge_grid_is_refused_with_its_size(cli, tmp_path):
    """11 × 1001 × 1001 points: over 10⁷, refused before any runs, as by the command."""
    spec = tmp_path / "huge.toml"
    spec.write_text(
        SPEC.replace('[5.0, 9.0, 13.0]', '{ from = 5, to = 13, n = 11 }')
        .replace('{ from = 0.2, to = 1.4, n = 3 }', '{ from = 0.2, to = 1.4, n = 1001 }')
        .replace('[0.0, 8.0]', '{ from = 0, to = 8, n = 1001 }')
    )
    done = cli("sweep", spec, "--out", tmp_path / "cli.csv")
    assert done.returncode == 2 and "needs --large" in done.stderr
    with pytest.raises(webdyn.SceneError, match="11022011 points to run.*needs large=True") as raised:
        webdyn.sweep(spec, out=tmp_path / "py.csv")
    assert str(raised.value).split("; more than")[0] in done.stderr
    assert not (tmp_path / "py.csv").exists()
