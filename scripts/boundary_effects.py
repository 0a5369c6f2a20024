"""Chart and table of the boundary-effect study (scripts/boundary_effects.sh).

usage: boundary_effects.py OUTPUT_DIR DOCS_DIR
Reads OUTPUT_DIR/{coupled,pure_dem}_plane_{stress,strain}/{timeseries.csv,summary.json};
writes DOCS_DIR/boundary_effects.png and DOCS_DIR/boundary_effects.csv.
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

out, docs = sys.argv[1], sys.argv[2]
cases = [(m, p) for p in ("plane_stress", "plane_strain") for m in ("pure_dem", "coupled")]
fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
rows = []
for m, p in cases:
    d = os.path.join(out, f"{m}_{p}")
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    dist, cof, frag = [], [], []
    with open(os.path.join(d, "timeseries.csv")) as f:
        for r in csv.DictReader(f):
            dist.append(float(r["sliding_distance_m"]) * 1e6)
            cof.append(float(r["cof_window_mean"]))
            frag.append(int(r["fragments"]))
    col = 0 if p == "plane_stress" else 1
    label = f"{'coupled' if m == 'coupled' else 'pure DEM'} ({s['wall_s']:.0f} s, {s['elements']:.0f} el.)"
    axes[0][col].plot(dist, cof, label=label, lw=1.2)
    axes[1][col].plot(dist, frag, label=label, lw=1.2)
    axes[0][col].set_title(p.replace("_", " "))
    rows.append({
        "model": "coupled" if m == "coupled" else "pure DEM",
        "plane_state": p.replace("_", " "),
        "dem_elements": int(s["elements"]),
        "steps": int(s["steps"]),
        "wall_s": round(s["wall_s"], 2),
        "element_steps_per_s": round(s["element_steps_per_s"]),
        "mean_cof_first_third": round(s["mean_cof_first_third"], 4),
        "mean_cof_second_third": round(s["mean_cof_second_third"], 4),
        "mean_cof_last_third": round(s["mean_cof_last_third"], 4),
        "fragments_end": int(s["fragments"]),
        "mean_fragment_elements": round(s["mean_fragment_elements"], 2),
        "welds_completed": int(s["welds_completed"]),
        "breaks_completed": int(s["breaks_completed"]),
        "dem_layer_too_thin": s.get("dem_layer_too_thin", ""),
    })
for a in axes[0]:
    a.set_ylabel("COF (window mean)")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
for a in axes[1]:
    a.set_ylabel("fragments")
    a.set_xlabel("sliding distance (um)")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
fig.suptitle("Quick sliding scene: coupled (DEM layers on FE blocks) vs pure DEM")
fig.tight_layout()
os.makedirs(docs, exist_ok=True)
save_png(fig, os.path.join(docs, "boundary_effects.png"))
write_csv(os.path.join(docs, "boundary_effects.csv"), rows)
for r in rows:
    print(r)
