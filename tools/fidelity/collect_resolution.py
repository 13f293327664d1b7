#!/usr/bin/env python3
"""collect_resolution.py OUTDIR R1 R2 ... -- resolution.sh's runs as one table
(OUTDIR/resolution.csv): per radius and scene the answers of issue 18 item 4
and the run's cost.  Standard library only."""
import csv
import json
import os
import sys

KEYS = ["critical_length_m", "onset_time_s", "crack_speed_wl_front_mps", "crack_speed_mps", "sigma_xx_max_pa",
        "collapse_height_m", "outcome", "propagation_distance_m", "slab_cracks", "rebound_over_hc"]


def main():
    out, radii = sys.argv[1], sys.argv[2:]
    with open(os.path.join(out, "resolution.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["radius_m", "scene"] + KEYS + ["particles", "steps", "dt_s", "wall_time_s", "threads"])
        for r in radii:
            for scene in ("default", "sf"):
                p = os.path.join(out, "r" + r, scene, "summary.json")
                if not os.path.isfile(p):
                    continue
                with open(p) as g:
                    d = json.load(g)
                a = d["analysis"]
                row = [r, scene] + [a.get(k) for k in KEYS] + [d.get("particles"), d.get("steps"), d.get("dt_s"),
                                                               d.get("wall_time_s"), d.get("threads")]
                w.writerow(["nan" if v is None else ("%.6g" % v if isinstance(v, float) else v) for v in row])


if __name__ == "__main__":
    main()
