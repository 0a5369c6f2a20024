"""Table and chart of the pressed-contact equivalence study (scripts/equivalence.sh).

usage: equivalence.py OUTPUT_DIR DOCS_DIR LAYER...
Compares OUTPUT_DIR/coupled_<LAYER>/ with OUTPUT_DIR/pure_dem/: the normal approach
of the top (summary.json normal_approach_m) and the contact forces along X
(contact_forces.csv, bins of 2 d): L1 difference over bins and over contact spots
(runs of adjacent loaded bins), relative to the pure-DEM total.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_files import save_png, write_csv  # noqa: E402

out, docs, layers = sys.argv[1], sys.argv[2], sys.argv[3:]


def load(tag):
    d = os.path.join(out, tag)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(d, "contact_forces.csv")) as f:
        cf = [float(r["contact_force_N"]) for r in csv.DictReader(f)]
    return s, cf


def spots(a, b):
    res, cur = [], None
    for x, y in zip(a, b):
        if abs(x) + abs(y) > 0:
            cur = [0.0, 0.0] if cur is None else cur
            cur[0] += x
            cur[1] += y
        elif cur is not None:
            res.append(cur)
            cur = None
    if cur is not None:
        res.append(cur)
    return res


ref, ref_cf = load("pure_dem")
total = sum(ref_cf)
rows = []
for l in layers:
    s, cf = load(f"coupled_{l}")
    sp = spots(ref_cf, cf)
    rows.append({
        "dem_layer_thickness_m": float(l),
        "approach_m": s["normal_approach_m"],
        "approach_pure_dem_m": ref["normal_approach_m"],
        "approach_rel_diff": s["normal_approach_m"] / ref["normal_approach_m"] - 1,
        "contact_force_l1_bins": sum(abs(x - y) for x, y in zip(ref_cf, cf)) / total,
        "contact_force_l1_spots": sum(abs(p - q) for p, q in sp) / total,
        "contact_force_max_spot": max(abs(p - q) / p for p, q in sp if p > 0),
        "contact_spots": len(sp),
        "dem_elements": int(s["elements"]),
        "dem_elements_pure_dem": int(ref["elements"]),
        "wall_s": round(s["wall_s"], 2),
        "wall_pure_dem_s": round(ref["wall_s"], 2),
        "dem_layer_too_thin": s.get("dem_layer_too_thin"),
    })
os.makedirs(docs, exist_ok=True)
write_csv(os.path.join(docs, "equivalence.csv"), rows)

x = [r["dem_layer_thickness_m"] * 1e6 for r in rows]
fig, ax = plt.subplots(figsize=(7, 4.2))
ax.plot(x, [abs(r["approach_rel_diff"]) * 100 for r in rows], "o-", label="normal approach")
ax.plot(x, [r["contact_force_l1_bins"] * 100 for r in rows], "s-", label="contact forces, L1 over 2 d bins")
ax.plot(x, [r["contact_force_l1_spots"] * 100 for r in rows], "^-", label="contact forces, L1 over contact spots")
ax.axhline(2.0, color="k", ls="--", lw=0.8, label="2 % (issue 6)")
ax.set_xlabel("DEM layer thickness below/above the valleys (um)")
ax.set_ylabel("coupled vs pure DEM (%)")
ax.set_yscale("symlog", linthresh=0.1)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title("Pressed rough contact (quick scene, 36 MPa): coupled vs pure DEM")
fig.tight_layout()
save_png(fig, os.path.join(docs, "equivalence.png"))
for r in rows:
    print({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
