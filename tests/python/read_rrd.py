"""Reads an airride .rrd with the Rerun SDK (not airride's writer) and prints what it holds as
JSON: the stores, the entities with their sample counts on the `sim_time` timeline, the static
entities, the views of the blueprint, the series the tests compare with the CSV, and the
struts' colours and labels, the kick markers' and the attitude label's rows as logged.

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
    spatial_views = []
    tracked = []
    origins = {}
    if blueprints:
        # The views by their blueprint entity: class, name, origin, and the eyes' tracked
        # entities.
        table = reader.stream(store=blueprints[0]).collect().reader(index="blueprint").to_arrow_table()
        columns = {n: table[n].to_pylist() for n in table.column_names}

        def first(name: str):
            values = [v for v in columns.get(name, []) if v]
            return values[0][0] if values else None

        for name in columns:
            if name.endswith(":ViewBlueprint:class_identifier") and first(name) == "3D":
                view = name.split(":", 1)[0]
                display = first(f"{view}:ViewBlueprint:display_name")
                spatial_views.append(display)
                origins[display] = first(f"{view}:ViewBlueprint:space_origin")
            if name.endswith(":EyeControls3D:tracking_entity"):
                tracked.append(first(name))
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

    def sparse(entity: str, component: str) -> list:
        """The rows of a component that was logged, as [time ns, value]."""
        name = f"{entity}:{component}"
        if name not in temporal.column_names:
            return []
        rows = temporal.filter(temporal[name].is_valid()).sort_by("sim_time")
        times = [int(t.value) for t in rows["sim_time"].to_pandas()]
        return [[t, v] for t, v in zip(times, rows[name].to_pylist())]

    corners = ["fl", "fr", "rl", "rr"]
    struts = {
        c: {
            "colors": sparse(f"/world/struts/{c}", "LineStrips3D:colors"),
            "labels": sparse(f"/world/struts/{c}", "LineStrips3D:labels"),
            "strips": len(sparse(f"/world/struts/{c}", "LineStrips3D:strips")),
        }
        for c in corners
    }
    kicks = {c: sparse(f"/world/car/chassis/kicks/{c}", "Points3D:labels") for c in corners}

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
        "spatial_views": sorted(spatial_views),
        "origins": origins,
        "tracked": sorted(tracked),
        "struts": struts,
        "kicks": kicks,
        "attitude": sparse("/world/follow/attitude", "Points3D:labels"),
    }
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
