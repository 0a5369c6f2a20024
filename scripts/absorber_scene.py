"""Chart and table of the absorber study (scripts/absorber_scene.sh).

usage: absorber_scene.py OUTPUT_DIR DOCS_DIR
Reads OUTPUT_DIR/{none,linear4,graded8}_plane_{stress,strain}_{0.2,0.199}/
{timeseries.csv,summary.json}; writes DOCS_DIR/absorber_scene.{csv,png}.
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
variants = [("none", "no absorbing layer"), ("linear4", "4 h linear (default)"),
            ("graded8", "8 h graded, t^3")]
colours = {"none": "tab:red", "linear4": "tab:blue", "graded8": "tab:green"}
shares = ["damping_J", "kinetic_J", "elastic_J", "fracture_J", "friction_J"]
fig, axes = plt.subplots(2, 2, figsize=(11, 7))
rows = []
for col, p in enumerate(("plane_stress", "plane_strain")):
    for v, vlabel in variants:
        for dtf, ls in (("0.2", "-"), ("0.199", "--")):
            # (the runs of one study must all have slid the same distance)
            d = os.path.join(out, f"{v}_{p}_{dtf}")
            if not os.path.exists(os.path.join(d, "summary.json")):
                sys.exit(f"absorber_scene.py: {d}/summary.json is missing (the run failed?)")
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            if not s.get("stable", False):
                sys.exit(f"absorber_scene.py: the run in {d} went unstable")
            with open(os.path.join(d, "timeseries.csv")) as f:
                ts = list(csv.DictReader(f))
            dist = [float(r["sliding_distance_m"]) * 1e6 for r in ts]
            cof = [float(r["cof_window_mean"]) for r in ts]
            axes[0][col].plot(dist, cof, ls, color=colours[v], lw=1.0,
                              label=f"{vlabel}, dt x{dtf}")
            last, work = ts[-1], float(ts[-1]["external_work_J"])
            row = {
                "absorber": v,
                "plane_state": p.replace("_", " "),
                "time_step_factor": float(dtf),
                "fine_damping_layer_h": s["fine_damping_layer_h"],
                "dem_layer_m": s["dem_layer_thickness_m"],
                "dem_elements": int(s["elements"]),
                "wall_s": round(s["wall_s"], 1),
                "mean_cof_first_third": round(s["mean_cof_first_third"], 4),
                "mean_cof_second_third": round(s["mean_cof_second_third"], 4),
                "mean_cof_last_third": round(s["mean_cof_last_third"], 4),
                "fragments_end": int(s["fragments"]),
                "welds_completed": int(s["welds_completed"]),
                "breaks_completed": int(s["breaks_completed"]),
                "energy_balance_error": round(s["energy_balance_error"], 5),
                "sliding_distance_m": s["sliding_distance_m"],
            }
            for k in shares:
                row[k.replace("_J", "_share_of_work")] = round(float(last[k]) / work, 5)
            rows.append(row)
    axes[0][col].set_title(p.replace("_", " "))
    axes[0][col].set_xlabel("sliding distance (um)")
    axes[0][col].set_ylabel("COF (window mean)")
    axes[0][col].grid(alpha=0.3)
    axes[0][col].legend(fontsize=7)
    # the energy shares at the end: one group of bars per quantity, a bar per run
    mine = [r for r in rows if r["plane_state"] == p.replace("_", " ")]
    w = 0.8 / max(1, len(mine))
    for i, r in enumerate(mine):
        xs = [j + i * w for j in range(3)]
        ys = [100 * r[k] for k in ("damping_share_of_work", "kinetic_share_of_work",
                                   "elastic_share_of_work")]
        axes[1][col].bar(xs, ys, w, color=colours[r["absorber"]],
                         alpha=1.0 if r["time_step_factor"] == 0.2 else 0.5)
    axes[1][col].set_xticks([j + 0.4 - w / 2 for j in range(3)])
    axes[1][col].set_xticklabels(["damping", "kinetic", "elastic"])
    axes[1][col].set_ylabel("% of the external work at the end")
    axes[1][col].set_title("bars: one per run, colour = absorber, pale = dt x0.199", fontsize=8)
    axes[1][col].grid(alpha=0.3, axis="y")
distances = {round(r["sliding_distance_m"], 9) for r in rows}
if len(distances) != 1:
    sys.exit(f"absorber_scene.py: the runs slid different distances: {sorted(distances)}")
for r in rows:
    del r["sliding_distance_m"]
fig.suptitle("Quick scene, coupled: three absorbing layers, two time steps each (the scene's own spread)")
fig.tight_layout()
write_csv(os.path.join(docs, "absorber_scene.csv"), rows)
save_png(fig, os.path.join(docs, "absorber_scene.png"))
print(f"wrote {os.path.join(docs, 'absorber_scene.csv')} ({len(rows)} runs) and absorber_scene.png")
