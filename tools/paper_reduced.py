#!/usr/bin/env python3
"""Writes the reduced-resolution subsets of examples/paper/*.json that docs/validation/
ran on a 2-core machine: each preset with body.particle_radius (or body.N for sl9)
coarsened and the map grids thinned, under the campaign name NAME-reduced.

    tools/paper_reduced.py OUTDIR      # writes OUTDIR/NAME-reduced.json, prints their paths

The tables below are the whole choice; docs/validation/README.md says why."""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PRESETS = os.path.join(HERE, "..", "examples", "paper")
# (packing, paper particle radius in m) -> reduced one: RCP 40 -> 150 (N ~ 190), HCP 40 ->
# 100 (N = 527), HCP 59.3 -> 150 (N = 135). The reduced HCP bodies are both carved by the
# default rule, wholly inside (body.carve dropped): 527 / 135 = 3.9 keeps the paper's ratio of
# its two HCP bodies (11,577 / 2,953 = 3.9), and these are the jobs docs/validation/ ran.
RADIUS = {("rcp", 40): 150, ("hcp", 40): 100, ("hcp", 59.3): 150}
SL9_N = 300
# thinned map axes (every other q, six V_inf)
THIN = {
    "frictioneffect": {"encounter.q": [1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.5],
                       "encounter.v_inf": [0, 3, 6, 10, 15, 20]},
    "resolutioneffect": {"encounter.q": [1.1, 1.3, 1.5, 1.7, 1.9, 2.3],
                         "encounter.v_inf": [0, 3, 6, 10, 20]},
}
# run order: the small figure campaigns first, the maps last (they fill in interleaved)
ORDER = ["spin_path", "rollingfrictionv10", "rollingfrictionv6", "rollingfrictionv2v3",
         "tidalprocess_vinf5", "tidalprocess_q16", "pd_speed", "rel_speed", "snapshot",
         "velocityevolution", "sl9", "frictioneffect", "resolutioneffect"]


def coarsen(obj, packing):
    """Replaces every particle radius (base or case) by its reduced value and drops
    body.carve; packing: the base's, unless the dict sets its own."""
    if isinstance(obj, dict):
        packing = obj.get("packing", obj.get("body.packing", packing))
        for k in ("carve", "body.carve"):
            obj.pop(k, None)
        for k, v in obj.items():
            if k in ("particle_radius", "body.particle_radius") and not isinstance(v, list):
                obj[k] = RADIUS[(packing, v)]
            elif k == "field" and v == "body.particle_radius":
                obj["values"] = [RADIUS[(packing, x)] for x in obj["values"]]
            else:
                coarsen(v, packing)
    elif isinstance(obj, list):
        for v in obj:
            coarsen(v, packing)


def reduce(name):
    with open(os.path.join(PRESETS, name + ".json")) as f:
        spec = json.load(f)
    packing = spec["base"]["body"].get("packing", "rcp")
    coarsen(spec["base"], packing)
    coarsen(spec["axes"], packing)
    if "N" in spec["base"]["body"]:
        spec["base"]["body"]["N"] = SL9_N
    for ax in spec["axes"]:
        vals = THIN.get(name, {}).get(ax.get("field"))
        if vals is not None:
            ax.pop("range", None)
            ax["values"] = vals
    spec["name"] = name + "-reduced"
    spec["description"] = ("Reduced-resolution subset (tools/paper_reduced.py) of examples/paper/"
                           + name + ".json: " + spec["description"])
    return spec


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    for name in ORDER:
        path = os.path.join(out, name + "-reduced.json")
        with open(path, "w") as f:
            json.dump(reduce(name), f, indent=2)
            f.write("\n")
        print(path)


if __name__ == "__main__":
    main()
