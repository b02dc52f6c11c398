"""Our logs' Foxglove channels parse as Foxglove's own message definitions (the
``foxglove-schemas-protobuf`` package, independent of us): every ``/tf``, ``/scene/*`` and pose
message of a kinova-wall and a dual-arm log, strictly (an unknown or misspelt field fails)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict

import pytest

import impedance_control as imp
from impedance_control import _impedance

pb = pytest.importorskip("foxglove_schemas_protobuf", reason="pip install foxglove-schemas-protobuf")
from google.protobuf import json_format  # noqa: E402
from google.protobuf.duration_pb2 import Duration  # noqa: E402
from google.protobuf.timestamp_pb2 import Timestamp  # noqa: E402
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms  # noqa: E402
from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame  # noqa: E402
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate  # noqa: E402

# Foxglove's JSON encoding writes times as {sec, nsec}; protobuf's JSON mapping wants strings.
TIME_FIELDS = {"timestamp": Timestamp, "lifetime": Duration}


def _protobuf_json(value: Any) -> Any:
    if isinstance(value, dict):
        out: Dict[str, Any] = {}
        for k, v in value.items():
            if k in TIME_FIELDS and isinstance(v, dict):
                assert set(v) == {"sec", "nsec"}, v
                assert 0 <= v["nsec"] < 1_000_000_000
                t = TIME_FIELDS[k](seconds=v["sec"], nanos=v["nsec"])
                out[k] = t.ToJsonString()
            else:
                out[k] = _protobuf_json(v)
        return out
    if isinstance(value, list):
        return [_protobuf_json(v) for v in value]
    return value


CLASSES = {"/tf": FrameTransforms, "/scene/robot": SceneUpdate, "/scene/environment": SceneUpdate, "/scene/forces": SceneUpdate}
POSES = ("/ee/pose", "/ee/target", "/object/pose")


@pytest.mark.parametrize("scenario,duration", [("kinova-wall", 3.0), ("dual-arm", 0.3)])
def test_foxglove_channels_parse_as_foxglove_messages(tmp_path: Path, scenario: str, duration: float) -> None:
    out = tmp_path / "run.mcap"
    imp.run(scenario, out=out, duration=duration)
    topics, note = _impedance.read_log(str(out))
    assert note is None
    counts: Dict[str, int] = {}
    messages = [(topic, data) for topic, times, text in topics for data in json.loads(text)]
    assert sum(len(times) for _, times, _ in topics) == len(messages)
    for topic, data in messages:
        base = topic.split("/arm")[0] if topic.startswith(POSES) else topic
        if base in POSES:
            # Ours beside Foxglove's: the flat columns equal the nested pose.
            flat = {k: data.pop(k) for k in ("t", "position", "orientation")}
            p = data["pose"]
            assert flat["position"] == [p["position"][a] for a in "xyz"]
            assert flat["orientation"] == [p["orientation"][a] for a in "xyzw"]
            cls: Any = PoseInFrame
        elif base in CLASSES:
            cls = CLASSES[base]
        else:
            continue
        json_format.ParseDict(_protobuf_json(data), cls())
        counts[base] = counts.get(base, 0) + 1
    for topic in ("/tf", "/scene/robot", "/scene/environment", "/ee/pose"):
        assert counts.get(topic, 0) > 0, (topic, counts)


def test_a_misspelt_field_is_refused_by_the_check() -> None:
    with pytest.raises(json_format.ParseError):
        json_format.ParseDict({"entities": [{"frame_id": "world", "cubez": []}]}, SceneUpdate())
