#!/usr/bin/env python3
"""collect.py -- gathers the runs of tools/fidelity/doe.sh into two tables.

    tools/fidelity/collect.py DESIGNS.csv OUTDIR

OUTDIR/runs.csv     one row per run: the design, the scene, the answers read
                    from the run's summary.json;
OUTDIR/designs.csv  one row per design: the training score (the declared
                    calibration targets below) and every validation quantity of
                    issue 18, computed from the runs, never used in the score.

Training targets (docs/MODEL.md section 17), on the default scene
(case #1, rho = 250 kg/m^3): onset 0.25 s, h_c 1.8 cm, in-run a_c 0.30 m
(Fig. 8), and the marker crack speed of case #1 at rho = 250 read from
Fig. 12b, 37 m/s; the score is the sum of the squared deviations over the
half-widths 0.05 s, 0.3 cm, 0.1 m and 11 m/s (the issue's bands).
Standard library only (python3 of the base image).
"""
import csv
import json
import math
import os
import sys

TRAIN = [  # (quantity, target, half-width)
    ("onset_time_s", 0.25, 0.05),
    ("collapse_height_m", 0.018, 0.003),
    ("critical_length_m", 0.30, 0.10),
    ("crack_speed_mps", 37.0, 11.0),
]
RUN_KEYS = ["critical_length_m", "onset_time_s", "crack_speed_mps", "crack_speed_wl_front_mps",
            "sigma_xx_max_pa", "collapse_height_m", "rebound_over_hc", "slab_cracks", "outcome",
            "propagation_distance_m", "crack_length_at_touchdown_over_l0", "suspended_length_m"]


def num(v):
    if isinstance(v, bool):
        return float(v)
    if isinstance(v, (int, float)):
        return float(v)
    if v == "inf":
        return math.inf
    return math.nan


def read_run(path):
    with open(path) as f:
        d = json.load(f)
    a = d.get("analysis", {})
    bt = a.get("beam_theory") or {}
    row = {k: a.get(k) for k in RUN_KEYS}
    row["beam_sigma_pa"] = bt.get("sigma_xx_max_pa")
    row["compliant_sigma_pa"] = bt.get("compliant_sigma_xx_max_pa")
    row["foundation_k_pa_m"] = bt.get("foundation_stiffness_pa_per_m")
    row["wall_s"] = d.get("wall_time_s")
    return row


def fmt(v):
    if v is None:
        return "nan"
    if isinstance(v, float):
        return "%.6g" % v
    return str(v)


def crossing_down(xs, ys, level):
    """First x where ys - level changes sign from + to - (linear), or nan."""
    for k in range(1, len(xs)):
        a, b = ys[k - 1] - level[k - 1], ys[k] - level[k]
        if a > 0 and b <= 0:
            return xs[k - 1] + (xs[k] - xs[k - 1]) * a / (a - b)
    return math.nan


def sigma_t(rho):
    return 2.4e5 * (rho / 917.0) ** 2.44


def score_of(x):
    score = 0.0
    for k, t, h in TRAIN:
        v = num(x.get(k))
        score += ((v - t) / h) ** 2 if math.isfinite(v) else 100.0
    return score


def replicates(doe, out, ids):
    """replicates.csv: per design the default scene at 0, 1, 2 um saw shifts,
    the training quantities and score of each, and the mean score."""
    rows = []
    for did in ids:
        runs = []
        base = os.path.join(doe, did, "default")
        for rid in sorted(os.listdir(base)):
            p = os.path.join(base, rid, "summary.json")
            if os.path.isfile(p):
                runs.append(("0", read_run(p)))
        for sh in ("1", "2"):
            p = os.path.join(out, "%s-shift%s" % (did, sh), "summary.json")
            if os.path.isfile(p):
                runs.append((sh, read_run(p)))
        scores = [score_of(r) for _, r in runs]
        for sh, r in runs:
            rows.append([did, sh] + [fmt(r.get(k)) for k, _, _ in TRAIN] +
                        [fmt(r.get(k)) for k in ("rebound_over_hc", "slab_cracks", "outcome")] +
                        [fmt(score_of(r)), fmt(sum(scores) / len(scores))])
    with open(os.path.join(out, "replicates.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["design", "saw_shift_um"] + [k for k, _, _ in TRAIN] + ["rebound_over_hc", "slab_cracks", "outcome",
                                                                           "score", "mean_score"])
        w.writerows(rows)


def main():
    if sys.argv[1] == "--replicates":
        replicates(sys.argv[2], sys.argv[3], sys.argv[4:])
        return
    designs, out = sys.argv[1], sys.argv[2]
    with open(designs) as f:
        rows = list(csv.reader(f))
    header, dl = rows[0], [r for r in rows[1:] if r]
    runs = []
    for r in dl:
        did = r[0]
        for sweep in ("elastic", "default"):
            base = os.path.join(out, did, sweep)
            if not os.path.isdir(base):
                continue
            for rid in sorted(os.listdir(base)):
                p = os.path.join(base, rid, "summary.json")
                if not os.path.isfile(p):
                    continue
                d = read_run(p)
                with open(p) as f:
                    s = json.load(f)
                d["density"] = s["parameters"]["slab"]["density"]
                d.update({"design": did, "scene": sweep})
                runs.append(d)
    cols = ["design", "scene", "density"] + RUN_KEYS + ["beam_sigma_pa", "compliant_sigma_pa", "foundation_k_pa_m", "wall_s"]
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for d in runs:
            w.writerow([fmt(d.get(c)) for c in cols])
    # per design
    dcols = header + ["status", "score", "onset_s", "hc_cm", "ac_m", "c250_mps",
                      "sig_bt_100", "sig_bt_150", "rho_prime", "rho_end_sigma", "c100_mps", "c300_mps",
                      "ac200_m", "ac250_el_m", "ac300_m", "rebound_hc", "slab_cracks", "outcome", "l_star_m"]
    table = []
    for r in dl:
        did = r[0]
        st_path = os.path.join(out, did, "status")
        status = open(st_path).read().split()[0] if os.path.isfile(st_path) else "missing"
        el = sorted([d for d in runs if d["design"] == did and d["scene"] == "elastic" and d["density"] is not None],
                    key=lambda d: d["density"])
        de = [d for d in runs if d["design"] == did and d["scene"] == "default"]
        res = dict(zip(header, r))
        res["status"] = status
        if de:
            x = de[0]
            res.update({"score": score_of(x), "onset_s": x.get("onset_time_s"), "hc_cm": num(x.get("collapse_height_m")) * 100,
                        "ac_m": x.get("critical_length_m"), "c250_mps": x.get("crack_speed_mps"),
                        "rebound_hc": x.get("rebound_over_hc"), "slab_cracks": x.get("slab_cracks"),
                        "outcome": x.get("outcome"), "l_star_m": x.get("propagation_distance_m")})
        by = {d["density"]: d for d in el}
        ratio = lambda rho: num(by[rho]["sigma_xx_max_pa"]) / num(by[rho]["beam_sigma_pa"]) if rho in by else math.nan
        res["sig_bt_100"], res["sig_bt_150"] = ratio(100), ratio(150)
        if el:
            xs = [d["density"] for d in el]
            ys = [num(d["sigma_xx_max_pa"]) for d in el]
            res["rho_prime"] = xs[max(range(len(ys)), key=lambda k: ys[k] if math.isfinite(ys[k]) else -1)]
            res["rho_end_sigma"] = crossing_down(xs, ys, [sigma_t(x) for x in xs])
        for rho, key in ((100, "c100_mps"), (300, "c300_mps")):
            res[key] = by[rho]["crack_speed_mps"] if rho in by else None
        for rho, key in ((200, "ac200_m"), (250, "ac250_el_m"), (300, "ac300_m")):
            res[key] = by[rho]["critical_length_m"] if rho in by else None
        table.append(res)
    table.sort(key=lambda r: r.get("score", math.inf) if isinstance(r.get("score"), float) else math.inf)
    with open(os.path.join(out, "designs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(dcols)
        for res in table:
            w.writerow([fmt(res.get(c)) for c in dcols])


if __name__ == "__main__":
    main()
