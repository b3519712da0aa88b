#!/usr/bin/env python3
"""Independent check of a dhm MCAP log with the Python `mcap` package.

Usage: check_mcap.py FILE.mcap [--signals N] [--tf N] [--scene N]

Asserts: the three channels /tf (foxglove.FrameTransforms), /scene (foxglove.SceneUpdate) and
/signals (dhm.Signals), all JSON with JSON-schema schemas; every message decodes as JSON of the
expected shape; message counts (the given ones, else > 0) agree with the summary statistics;
a `.urdf` attachment and the `scenario` and `software` metadata records are present.
Exits non-zero with a message on the first failure.
"""
import argparse
import json
import sys
from collections import Counter

from mcap.reader import make_reader

EXPECTED = {
    "/tf": "foxglove.FrameTransforms",
    "/scene": "foxglove.SceneUpdate",
    "/signals": "dhm.Signals",
}


def fail(msg):
    print(f"check_mcap: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("path")
    ap.add_argument("--signals", type=int)
    ap.add_argument("--tf", type=int)
    ap.add_argument("--scene", type=int)
    args = ap.parse_args()

    with open(args.path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None:
            fail("no summary section")
        channels = {c.topic: c for c in summary.channels.values()}
        if set(channels) != set(EXPECTED):
            fail(f"topics {sorted(channels)} != {sorted(EXPECTED)}")
        for topic, schema_name in EXPECTED.items():
            ch = channels[topic]
            schema = summary.schemas[ch.schema_id]
            if schema.name != schema_name or schema.encoding != "jsonschema" or ch.message_encoding != "json":
                fail(f"{topic}: schema {schema.name}/{schema.encoding}, encoding {ch.message_encoding}")
            json.loads(schema.data)  # the schema itself is JSON

        counts = Counter()
        signal_fields = None
        for schema, channel, message in reader.iter_messages():
            msg = json.loads(message.data)
            counts[channel.topic] += 1
            if channel.topic == "/tf":
                for t in msg["transforms"]:
                    for key in ("timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"):
                        if key not in t:
                            fail(f"/tf transform lacks {key}")
                    if set(t["rotation"]) != {"x", "y", "z", "w"}:
                        fail("/tf rotation is not a quaternion")
            elif channel.topic == "/scene":
                for e in msg["entities"]:
                    for key in ("frame_id", "id", "frame_locked", "cubes", "spheres", "cylinders"):
                        if key not in e:
                            fail(f"/scene entity lacks {key}")
            else:
                props = set(json.loads(schema.data)["properties"])
                if set(msg) != props:
                    fail(f"/signals fields {sorted(set(msg) ^ props)} differ from its schema")
                signal_fields = len(msg)

        stats = summary.statistics
        for topic, ch in channels.items():
            want = getattr(args, topic.strip("/"))
            got = counts[topic]
            if want is not None and got != want:
                fail(f"{topic}: {got} messages, expected {want}")
            if got == 0:
                fail(f"{topic}: no messages")
            if stats.channel_message_counts.get(ch.id) != got:
                fail(f"{topic}: statistics say {stats.channel_message_counts.get(ch.id)}, read {got}")

        attachments = [a.name for a in reader.iter_attachments()]
        if not any(a.endswith(".urdf") for a in attachments):
            fail(f"no URDF attachment among {attachments}")
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        for name in ("scenario", "software"):
            if name not in metadata:
                fail(f"metadata {name} missing (have {sorted(metadata)})")
        if "version" not in metadata["software"]:
            fail("software metadata lacks the version")

    print(f"check_mcap: OK {args.path}: " + ", ".join(f"{t} {counts[t]}" for t in sorted(counts))
          + f"; {signal_fields} signal fields; attachments {attachments}")


if __name__ == "__main__":
    main()
