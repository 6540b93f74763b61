"""Reads an airride .rrd with the Rerun SDK (not airride's writer) and prints what it holds as
JSON: the stores, the entities with their sample counts on the `sim_time` timeline, the static
entities, the views of the blueprint, and the series the tests compare with the CSV.

Usage: python read_rrd.py RUN.rrd
"""

import json
import sys

from rerun.experimental import RrdReader


def column_entity(name: str) -> str:
    # Data columns are named `<entity path>:<archetype>:<component>`.
    return name.split(":", 1)[0]


def main(path: str) -> None:
    reader = RrdReader(path)
    recordings = reader.recordings()
    blueprints = reader.blueprints()
    store = reader.stream().collect()

    temporal = store.reader(index="sim_time").to_arrow_table()
    static = store.reader(index=None).to_arrow_table()
    static_columns = set(static.column_names)
    # Samples per entity on the timeline; static components (repeated on every row of the
    # timeline view) do not count.
    counts: dict[str, int] = {}
    for name in temporal.column_names:
        if name == "sim_time" or name in static_columns:
            continue
        entity = column_entity(name)
        valid = len(temporal[name]) - temporal[name].null_count
        counts[name] = valid
        counts.setdefault(entity, 0)
        counts[entity] = max(counts[entity], valid)
    static_entities = sorted({column_entity(n) for n in static.column_names})

    def series(entity: str, component: str = "Scalars:scalars") -> list:
        name = f"{entity}:{component}"
        rows = temporal.filter(temporal[name].is_valid()).sort_by("sim_time")
        return [list(v) if v is not None else None for v in rows[name].to_pylist()]

    views = []
    if blueprints:
        bp = reader.stream(store=blueprints[0]).collect()
        table = bp.reader(index=None).to_arrow_table()
        for name in table.column_names:
            if name.endswith(":display_name") or name.endswith("ViewBlueprint:display_name"):
                for v in table[name].to_pylist():
                    if v:
                        views.extend(v if isinstance(v, list) else [v])
        if not views:
            # Blueprint data is logged on the `blueprint` timeline.
            table = bp.reader(index="blueprint").to_arrow_table()
            for name in table.column_names:
                if "display_name" in name:
                    for v in table[name].to_pylist():
                        if v:
                            views.extend(v if isinstance(v, list) else [v])

    out = {
        "recordings": [r.application_id for r in recordings],
        "blueprints": len(blueprints),
        "views": sorted(set(views)),
        "counts": counts,
        "static_entities": static_entities,
        "sim_time_ns": [int(t.value) for t in temporal.sort_by("sim_time")["sim_time"].to_pandas()][:3],
        "roll_rad": [v[0] for v in series("/signals/roll_rad")],
        "stroke_m": series("/signals/corners/stroke_m"),
        "roll_deg": [v[0] for v in series("/plots/roll_deg")],
    }
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
