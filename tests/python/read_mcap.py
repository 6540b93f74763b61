"""Reads an airride .mcap with the `mcap` package (not airride's writer): checks the summary,
decodes every protobuf message through the schemas stored in the file, and prints JSON with the
schemas, the channels, their message counts and the series the tests compare with the CSV.

Usage: python read_mcap.py RUN.mcap
"""

import json
import sys

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def main(path: str) -> None:
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        profile = reader.get_header().profile
        summary = reader.get_summary()
        assert summary is not None, "no summary section"
        schemas = {s.name: s.encoding for s in summary.schemas.values()}
        channels = {
            c.topic: {
                "schema": summary.schemas[c.schema_id].name,
                "encoding": c.message_encoding,
                "count": summary.statistics.channel_message_counts.get(c.id, 0),
            }
            for c in summary.channels.values()
        }
        decoded = {topic: 0 for topic in channels}
        roll, stroke_fl, log_times = [], [], []
        children = set()
        scene_ids = []
        arrows_per_update = set()
        struts, attitude, kicks = {}, [], []
        for schema, channel, message, proto in reader.iter_decoded_messages(log_time_order=True):
            decoded[channel.topic] += 1
            if channel.topic == "/signals":
                roll.append(proto.roll_rad)
                stroke_fl.append(proto.fl.stroke_m)
                log_times.append(message.log_time)
            elif channel.topic == "/tf":
                assert proto.parent_frame_id == "world"
                children.add(proto.child_frame_id)
            elif channel.topic == "/scene":
                scene_ids.extend(e.id for e in proto.entities)
            elif channel.topic == "/tire_forces":
                arrows_per_update.add(sum(len(e.arrows) for e in proto.entities))
            elif channel.topic == "/struts":
                for e in proto.entities:
                    if e.id.startswith("struts/"):
                        line = e.lines[0]
                        struts.setdefault(e.id, []).append(
                            [message.log_time, len(line.points), line.color.g > line.color.r, e.texts[0].text]
                        )
                    elif e.id == "attitude":
                        attitude.append([message.log_time, e.texts[0].text])
                    elif e.id.startswith("kicks/"):
                        kicks.append([message.log_time, e.id, e.frame_id, e.texts[0].text])
    json.dump(
        {
            "profile": profile,
            "schemas": schemas,
            "channels": channels,
            "decoded": decoded,
            "roll_rad": roll,
            "stroke_m_fl": stroke_fl,
            "log_time_ns": log_times[:3],
            "tf_children": sorted(children),
            "scene_ids": scene_ids,
            "arrows_per_update": sorted(arrows_per_update),
            "struts": struts,
            "attitude": attitude,
            "kicks": kicks,
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main(sys.argv[1])
