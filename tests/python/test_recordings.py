"""The recordings of the three default runs and of an interrupted run, opened by the
formats' own clients: the `rerun` CLI and Python SDK of the crate's version, and the
Python `mcap` reader."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader
from rerun.experimental import RrdReader

from conftest import RUNS, Recorded, binary, rerun_cli

COMMANDS = list(RUNS)

# What each motion's recording must show: 3D entities and plotted series.
ENTITIES = {
    "shake": ["/world/web/anchors", "/world/ode/strands", "/world/ode/legs",
              "/plots/ode/state/x", "/plots/ode/state/phi", "/plots/ode/energy",
              "/plots/ode/tension"],
    "whirl": ["/world/pivot_circle", "/world/ode/pivot", "/world/ode/legs",
              "/plots/ode/state/theta", "/plots/ode/state/zeta", "/plots/ode/jacobi"],
    "vibrate": ["/world/web/anchors", "/world/ode/strands", "/plots/ode/state/x",
                "/plots/ode/state/y", "/plots/ode/energy", "/plots/ode/tension"],
}
COMMON_ENTITIES = ["/world", "/world/ode/body", "/world/ode/trail", "/parameters",
                   "/run/ode/end"]
# The default runs have both solvers: the ODE's body is the ghost beside the engine's, and
# the engine − ODE error has its own channel.
TOPICS = {"/scene/fixed", "/scene/ode", "/scene/engine", "/tf", "/ode/state", "/engine/state", "/error"}
# A column of the CSV and the series that logs it.
CHECKED_SERIES = {"shake": "x", "whirl": "theta", "vibrate": "y"}


def csv_rows(path: Path) -> list[dict[str, float]]:
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def recording_name(chunks) -> str:
    (info,) = [c for c in chunks if c.entity_path == "/__properties"]
    return info.to_record_batch().column("RecordingInfo:name").to_pylist()[0][0]


def test_rerun_cli_is_the_crates_version() -> None:
    result = rerun_cli("--version")
    assert result.returncode == 0
    assert " 0.36.3 " in result.stdout


@pytest.mark.parametrize("command", COMMANDS)
def test_default_run_succeeds_and_writes_both_recordings(recordings, command) -> None:
    run = recordings[command]
    assert run.returncode == 0, run.stderr
    assert run.rrd.stat().st_size > 0
    assert run.mcap.stat().st_size > 0
    leftovers = [p.name for p in run.rrd.parent.iterdir() if "partial" in p.name]
    assert leftovers == []


@pytest.mark.parametrize("command", COMMANDS)
def test_rrd_verify_accepts_the_recording(recordings, command) -> None:
    result = rerun_cli("rrd", "verify", str(recordings[command].rrd))
    assert result.returncode == 0, result.stderr
    assert "verified without error" in result.stdout + result.stderr


@pytest.mark.parametrize("command", COMMANDS)
def test_rrd_contents_match_the_run(recordings, command) -> None:
    run = recordings[command]
    reader = RrdReader(run.rrd)
    (recording,) = reader.recordings()
    # Per command and solvers (src/record/rerun.rs, `application_id`): one layout each.
    assert recording.application_id == f"webdyn:{command}:ode-engine"
    assert reader.blueprints(), "a default blueprint is stored with the recording"

    chunks = reader.stream(store=recording).to_chunks()
    assert recording_name(chunks) == RUNS[command]
    (scene,) = [c for c in chunks if c.entity_path == "/__properties/scene"]
    assert scene.to_record_batch().column("command").to_pylist() == [[command]]
    paths = {c.entity_path for c in chunks}
    for entity in COMMON_ENTITIES + ENTITIES[command]:
        assert entity in paths, f"{entity} missing from {sorted(paths)}"
    for chunk in chunks:
        if not chunk.is_static:
            assert sorted(chunk.timeline_names) == ["sim_time", "step"], chunk.entity_path

    # The logged series equals the CSV of the same run at the logged steps.
    column = CHECKED_SERIES[command]
    rows = csv_rows(run.csv)
    series = [
        c for c in chunks if c.entity_path == f"/plots/ode/state/{column}" and not c.is_static
    ]
    logged = 0
    for chunk in series:
        batch = chunk.to_record_batch()
        steps = batch.column("step").to_pylist()
        times = batch.column("sim_time").to_pylist()
        values = batch.column("Scalars:scalars").to_pylist()
        for step, time, value in zip(steps, times, values):
            row = rows[step]
            assert value == [row[column]]
            assert abs(time.total_seconds() - row["t"]) < 1e-6
            logged += 1
    assert logged > 10
    # The last sample of the run is always logged.
    last_steps = max(max(c.to_record_batch().column("step").to_pylist()) for c in series)
    assert last_steps == len(rows) - 1


@pytest.mark.parametrize("command", COMMANDS)
def test_rerun_mcap_check_accepts_the_mcap(recordings, command) -> None:
    result = rerun_cli("mcap", "check", str(recordings[command].mcap))
    assert result.returncode == 0, result.stderr
    assert "/scene/fixed" in result.stdout
    # One row per channel: status, id, chunks, topic, issues.
    rows = [line.split() for line in result.stdout.splitlines() if " /" in line]
    assert len(rows) == len(TOPICS)
    assert all(row[0] == "ok" and row[-1] == "—" for row in rows), result.stdout


def summary_of(path: Path):
    with path.open("rb") as f:
        reader = make_reader(f)
        return reader.get_summary(), reader.get_header()


# Channels carrying Foxglove's own messages (protobuf, the official schemas); the others
# are JSON under JSON schemas.
FOXGLOVE_TOPICS = {"/scene/fixed": "SceneUpdate", "/scene/ode": "SceneUpdate",
                   "/scene/engine": "SceneUpdate", "/tf": "FrameTransform"}


@pytest.mark.parametrize("command", COMMANDS)
def test_mcap_summary_schemas_and_counts_match_the_run(recordings, command) -> None:
    import foxglove.messages

    run = recordings[command]
    summary, _ = summary_of(run.mcap)
    schemas = {s.name: s for s in summary.schemas.values()}
    # Foxglove's official schemas, byte for byte as the foxglove-sdk package has them.
    for name in ["SceneUpdate", "FrameTransform"]:
        official = getattr(foxglove.messages, name).get_schema()
        stored = schemas[f"foxglove.{name}"]
        assert (stored.encoding, stored.data) == (official.encoding, official.data)
        assert stored.encoding == "protobuf"
    assert schemas[f"webdyn.{command}.State"].encoding == "jsonschema"
    topics = {c.topic: c for c in summary.channels.values()}
    assert set(topics) == TOPICS
    for topic, channel in topics.items():
        expected = "protobuf" if topic in FOXGLOVE_TOPICS else "json"
        assert channel.message_encoding == expected, topic

    stats = summary.statistics
    counts = {topic: stats.channel_message_counts[c.id] for topic, c in topics.items()}
    assert counts["/scene/fixed"] == 1
    assert counts["/scene/ode"] == counts["/ode/state"] > 10
    assert counts["/scene/engine"] == counts["/engine/state"] == counts["/error"] == counts["/ode/state"]
    # One body frame per solver on /tf.
    assert counts["/tf"] == 2 * counts["/ode/state"]
    rows = csv_rows(run.csv)
    assert stats.message_start_time == 0
    assert stats.message_end_time == round(rows[-1]["t"] * 1e9)
    assert summary.chunk_indexes and all(c.compression == "zstd" for c in summary.chunk_indexes)


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("solver", ["ode", "engine"])
def test_mcap_state_messages_hold_the_samples(recordings, command, solver) -> None:
    run = recordings[command]
    rows = csv_rows(run.csv.with_name(run.csv.name.replace("-ode.csv", f"-{solver}.csv")))
    column = CHECKED_SERIES[command]
    with run.mcap.open("rb") as f:
        messages = list(make_reader(f).iter_messages(topics=[f"/{solver}/state"]))
    assert messages
    for _, _, message in messages:
        state = json.loads(message.data)
        row = rows[state["step"]]
        assert state["t"] == row["t"]
        assert message.log_time == round(row["t"] * 1e9)
        assert state["state"][column] == row[column]


def test_sigint_halfway_leaves_recordings_the_readers_accept(interrupted: Recorded) -> None:
    assert interrupted.returncode == 1, interrupted.stderr
    assert "interrupted" in interrupted.stderr
    assert rerun_cli("rrd", "verify", str(interrupted.rrd)).returncode == 0
    assert rerun_cli("mcap", "check", str(interrupted.mcap)).returncode == 0
    summary, _ = summary_of(interrupted.mcap)
    end = summary.statistics.message_end_time * 1e-9
    assert 0 < end < 100000
    reader = RrdReader(interrupted.rrd)
    (recording,) = reader.recordings()
    assert recording_name(reader.stream(store=recording).to_chunks()) == "whirl-omega9"
    leftovers = [p.name for p in interrupted.rrd.parent.iterdir() if "partial" in p.name]
    assert leftovers == []


def strict(schema):
    """The schema with every object closed: a message field the schema does not declare
    fails validation (the schemas themselves leave objects open, as Foxglove's do)."""
    if isinstance(schema, dict):
        schema = {k: strict(v) for k, v in schema.items()}
        if schema.get("type") == "object":
            schema["additionalProperties"] = False
            schema["required"] = list(schema.get("properties", {}))
        return schema
    if isinstance(schema, list):
        return [strict(v) for v in schema]
    return schema


def foxglove_parser_accepts(schema, path="") -> None:
    """Foxglove's JSON-schema parser rules (Foxglove Studio's parseJsonSchema, as in
    Lichtblick): an object at the root, and every property an enum (oneOf of numeric
    consts) or exactly one type out of boolean/string/number/integer/object/array, with
    objects recursing and array items primitive or object. It rejects anything else
    (e.g. "type": ["number", "null"]) and drops the topic."""
    assert schema.get("type") == "object", f"{path}: root/nested type must be object"
    for name, field in schema.get("properties", {}).items():
        at = f"{path}.{name}"
        if "oneOf" in field:
            assert all(isinstance(v.get("const"), (int, float)) for v in field["oneOf"]), at
            continue
        kind = field.get("type")
        assert isinstance(kind, str), f"{at}: unsupported type {kind!r}"
        if kind == "object":
            foxglove_parser_accepts(field, at)
        elif kind == "array":
            items = field.get("items", {})
            if items.get("type") == "object":
                foxglove_parser_accepts(items, at)
            else:
                assert items.get("type") in {"boolean", "string", "number", "integer"}, at
        else:
            assert kind in {"boolean", "string", "number", "integer"}, f"{at}: {kind!r}"


def test_parser_rules_refuse_nullable_numbers() -> None:
    with pytest.raises(AssertionError):
        foxglove_parser_accepts({"type": "object",
                                 "properties": {"energy": {"type": ["number", "null"]}}})


@pytest.mark.parametrize("command", COMMANDS)
def test_mcap_messages_conform_to_their_schemas(recordings, command) -> None:
    """JSON channels: the schema passes Foxglove's parser rules and every message
    validates against it (closed). Foxglove channels: every message parses with the
    official protobuf schema of the foxglove-sdk package, completely (serialising it again
    gives the same bytes, so no field is unknown to the schema)."""
    import foxglove.messages
    import jsonschema
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    def protobuf_class(name):
        schema = getattr(foxglove.messages, name).get_schema()
        pool = descriptor_pool.DescriptorPool()
        for file in descriptor_pb2.FileDescriptorSet.FromString(schema.data).file:
            pool.Add(file)
        return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))

    classes = {name: protobuf_class(name) for name in set(FOXGLOVE_TOPICS.values())}
    checked = {}
    with recordings[command].mcap.open("rb") as f:
        reader = make_reader(f)
        validators = {}
        for schema, channel, message in reader.iter_messages():
            topic = channel.topic
            if topic in FOXGLOVE_TOPICS:
                decoded = classes[FOXGLOVE_TOPICS[topic]].FromString(message.data)
                assert decoded.SerializeToString(deterministic=True) == message.data, topic
            else:
                if topic not in validators:
                    parsed = json.loads(schema.data)
                    foxglove_parser_accepts(parsed, schema.name)
                    validators[topic] = jsonschema.Draft202012Validator(strict(parsed))
                validators[topic].validate(json.loads(message.data))
            checked[topic] = checked.get(topic, 0) + 1
    assert set(checked) == TOPICS
    # The scenes are what the 3D panel draws: the body and strands/legs in frame world.
    assert checked["/scene/fixed"] == 1


def test_two_runs_record_the_same_data(tmp_path) -> None:
    """Issue 13, item 10: two runs of one scene write the same data to their .rrd files.

    The bytes differ (random recording, blueprint, chunk and row ids, the wall-clock start
    time, timed batching and the footer's HashMap order: docs/recordings.md), so the files
    are compared as Rerun compares them, chunk by chunk with the ids and `log_time` left
    out.
    """
    paths = []
    for name in ("a", "b"):
        result = subprocess.run(
            [
                str(binary("whirl")), "--t-end", "2", "--rrd", f"{name}.rrd",
                "--mcap", f"{name}.mcap",
            ],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            check=False,
        )
        assert result.returncode == 0, result.stderr
        paths.append(str(tmp_path / f"{name}.rrd"))
    compared = rerun_cli("rrd", "compare", "--unordered", *paths)
    assert compared.returncode == 0, compared.stdout + compared.stderr
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()
