#!/usr/bin/env python3
"""Reads an MCAP recording with PyPI's `mcap` and `mcap-ros2-support` (an
independent reader: none of snn-nav's code) and prints, as JSON, what the
recording test checks: per topic its schema name and encodings, how many
messages decode, whether log times are monotonic, and a few decoded values.

    .venv/bin/python scripts/mcap_check.py RUN.mcap            # whole file (summary, seeking reader)
    .venv/bin/python scripts/mcap_check.py --stream CUT.mcap   # a file cut short: read until it breaks
"""
import json
import sys

from mcap.reader import NonSeekingReader, make_reader
from mcap_ros2.decoder import DecoderFactory


def main():
    args = sys.argv[1:]
    stream = "--stream" in args
    path = [a for a in args if a != "--stream"][0]
    out = {"topics": {}, "error": None, "summary_counts": None}
    times = {}
    with open(path, "rb") as f:
        if stream:
            reader = NonSeekingReader(f, decoder_factories=[DecoderFactory()])
            it = reader.iter_decoded_messages(log_time_order=False)
        else:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            summary = reader.get_summary()
            if summary is not None and summary.statistics is not None:
                out["summary_counts"] = {
                    summary.channels[cid].topic: n
                    for cid, n in summary.statistics.channel_message_counts.items()
                }
            it = reader.iter_decoded_messages(log_time_order=False)
        try:
            for schema, channel, message, decoded in it:
                t = out["topics"].setdefault(
                    channel.topic,
                    {
                        "schema": schema.name,
                        "schema_encoding": schema.encoding,
                        "message_encoding": channel.message_encoding,
                        "count": 0,
                        "monotonic": True,
                        "last_log_time": 0,
                        "values": [],
                    },
                )
                t["count"] += 1
                times.setdefault(channel.topic, set()).add(message.log_time)
                if message.log_time < t["last_log_time"]:
                    t["monotonic"] = False
                t["last_log_time"] = message.log_time
                # A few fields per type, read from the decoded message.
                if schema.name == "snn_nav_msgs/msg/EpisodeEvent":
                    t["values"].append([decoded.event, decoded.phase, decoded.episode])
                elif schema.name == "std_msgs/msg/Float32":
                    t["values"].append(decoded.data)
                elif schema.name == "snn_nav_msgs/msg/GroupWeights":
                    t["values"].append(len(decoded.mean_weight))
                elif schema.name == "visualization_msgs/msg/MarkerArray":
                    t["values"].append(sorted({m.ns for m in decoded.markers if m.ns}))
                    # Obstacle 0 where each message puts it (moving obstacles).
                    o0 = [m for m in decoded.markers if m.ns == "obstacles" and m.id == 0]
                    if o0 and len(t.setdefault("obstacle0", [])) < 5000:
                        t["obstacle0"].append([o0[0].pose.position.x, o0[0].pose.position.y])
                elif schema.name == "tf2_msgs/msg/TFMessage" and t["count"] == 1:
                    tf = decoded.transforms[0]
                    t["values"].append([tf.header.frame_id, tf.child_frame_id])
                elif schema.name == "sensor_msgs/msg/Image":
                    lit = sum(1 for b in decoded.data if b)
                    t["values"].append([decoded.height, decoded.width, decoded.encoding, decoded.step, len(decoded.data), lit])
                elif schema.name == "sensor_msgs/msg/Range" and t["count"] == 1:
                    t["values"].append([decoded.radiation_type, decoded.max_range])
        except Exception as e:  # a file cut short ends in an error
            out["error"] = f"{type(e).__name__}: {e}"
    for topic, t in out["topics"].items():
        # A frame re-sent by the lockstep (no command came in time) is
        # published again with the same stamp: counted once here.
        t["distinct_log_times"] = len(times.get(topic, ()))
        if len(t["values"]) > 200:
            t["values"] = t["values"][:200]
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
