#!/usr/bin/env python3
"""Pictures of a coupled_slide run: OUTPUT_DIR/cof.png (COF against the sliding
distance, instantaneous and window mean, like the paper's Fig. 6) and, for every
snapshot, OUTPUT_DIR/zone_NNNN.png: the contact zone coloured by origin, by bonded
piece (bodies grey, fragments in colours) and by plastic strain (Figs. 2-7).
Usage: slide_pictures.py OUTPUT_DIR [--x-window X0 X1]
  --x-window X0 X1: draw the contact zone between x = X0 and X1 (um) only (the
  paper's 1000 um scene is too wide for one picture at element resolution).
A run in progress (no summary.json yet) is drawn from its tables and snapshots."""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def cof_picture(out):
    rows = list(csv.DictReader(open(os.path.join(out, "timeseries.csv"))))
    s = np.array([float(r["sliding_distance_m"]) for r in rows]) * 1e6
    cof = np.array([float(r["cof"]) for r in rows])
    mean = np.array([float(r["cof_window_mean"]) for r in rows])
    frag = np.array([float(r["fragments"]) for r in rows])
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(s, cof, lw=0.5, color="0.75", label="COF at the output step")
    if "cof_interval" in rows[0]:
        ci = np.array([float(r["cof_interval"]) for r in rows])
        ax.plot(s, ci, lw=0.7, color="0.35", label="COF over the output interval")
    ax.plot(s, mean, lw=2, color="C0", label="COF, window mean (100 points)")
    ax.set_xlabel("sliding distance (um)")
    ax.set_ylabel("COF = F_x / F_n")
    ax.grid(True, alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(s, frag, lw=1, color="C3", label="fragments")
    ax2.set_ylabel("fragments", color="C3")
    summary = load_summary(out)
    # stage boundaries (green, as in the paper's Fig. 6) and the stage III mean
    for key in ("stage_I_end_m", "stage_III_start_m"):
        x = summary.get(key, 0.0) * 1e6
        if 0.0 < x < s[-1]:
            ax.axvline(x, color="green", lw=1.2)
    if summary.get("stage_III_reached"):
        ax.axhline(summary["mean_cof_stage_III"], color="k", ls="--", lw=1,
                   label="stage III mean %.3f" % summary["mean_cof_stage_III"])
    if summary:
        ax.set_title("%s, %s: %d elements; stages %s" % (summary.get("model", ""),
                     summary.get("plane_state", ""), summary["elements"],
                     summary.get("stages", "?").split(" (")[0]), fontsize=9)
    else:
        ax.set_title("run in progress: %.1f um of sliding (no summary.json yet)" % s[-1],
                     fontsize=9)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper right", fontsize=8)
    save(fig, os.path.join(out, "cof.png"))


def load_summary(out):
    path = os.path.join(out, "summary.json")
    return json.load(open(path)) if os.path.exists(path) else {}


def zone_picture(out, h5file, d, summary=None, window=None):
    with h5py.File(h5file, "r") as f:
        x, y = f["x"][:], f["y"][:]
        origin, piece, eps = f["origin"][:], f["fragment"][:], f["eps_p"][:]
        t, dist = f["time_distance"][:]
    if d is None:
        # no summary: the generator lays the lattice row by row, so the first
        # two elements are neighbours of the base row, one element size apart
        d = float(np.hypot(x[1] - x[0], y[1] - y[0]))
    bodies = {piece[0], piece[-1]}  # the pieces holding the first and the last element
    if window:
        keep = (x >= window[0] * 1e-6) & (x <= window[1] * 1e-6)
        x, y, origin, piece, eps = x[keep], y[keep], origin[keep], piece[keep], eps[keep]
    # the contact zone: where the two origins meet, +- 12 element sizes
    lo = y[origin == 0].max() if np.any(origin == 0) else y.min()
    hi = y[origin == 1].min() if np.any(origin == 1) else y.max()
    ymin, ymax = min(lo, hi) - 12 * d, max(lo, hi) + 12 * d
    if summary and "overlap_height_m" in summary:
        # coupled: the DEM is only the layers; show all of it, bands included
        ymin, ymax = y.min() - d, y.max() + d
    sel = (y > ymin) & (y < ymax)
    width = 13.0
    aspect = (ymax - ymin) / (x.max() - x.min() + d)
    fig, axs = plt.subplots(3, 1, figsize=(width, max(3.0, 3 * width * aspect + 1.5)), sharex=True)
    size = (72.0 * width / ((x.max() - x.min()) / d)) ** 2 * 0.9
    xs, ys = x[sel] * 1e6, y[sel] * 1e6
    axs[0].scatter(xs, ys, s=size, c=np.where(origin[sel] == 0, "#4a7ab8", "#d9822b"), marker="h",
                   linewidths=0)
    axs[0].set_title("origin (blue lower, orange upper) at %.2f um of sliding" % (dist * 1e6))
    col = np.array(["#bbbbbb"] * sel.sum(), dtype=object)
    pal = plt.get_cmap("tab20")
    ps = piece[sel]
    for k, pid in enumerate(sorted(set(ps) - bodies)):
        col[ps == pid] = matplotlib.colors.to_hex(pal(k % 20))
    axs[1].scatter(xs, ys, s=size, c=list(col), marker="h", linewidths=0)
    axs[1].set_title("bonded pieces: bodies grey, third-body fragments coloured")
    sc = axs[2].scatter(xs, ys, s=size, c=eps[sel], cmap="inferno", vmin=0,
                        vmax=max(0.05, np.percentile(eps[sel], 99)), marker="h", linewidths=0)
    axs[2].set_title("equivalent plastic strain")
    fig.colorbar(sc, ax=axs[2], orientation="horizontal", fraction=0.08, pad=0.25)
    bands = []
    if summary and "overlap_height_m" in summary:
        # coupled: the overlap bands (FE beyond them)
        h = summary["overlap_height_m"]
        lo, up = summary["lower_band_dem_end_m"], summary["upper_band_dem_end_m"]
        bands = [(lo - h, lo, "overlap band, FE below", 0.12), (up, up + h, "overlap band, FE above", 0.12)]
        # the absorbing layer beyond each band (Coupling/Fine damping layer, in h = d sqrt(3);
        # it acts only with the filtered damping: CoupledSlideParameters::absorbing_layer)
        layer = summary.get("fine_damping_layer_h", 0) * np.sqrt(3.0) * summary.get("element_size_m", 0)
        if layer > 0 and summary.get("fine_damping_width_h", 0) > 0 and summary.get("fine_damping_per_s", 0) > 0:
            bands += [(lo, lo + layer, "absorbing layer", 0.05), (up - layer, up, "absorbing layer", 0.05)]
    for ax in axs:
        ax.set_aspect("equal")
        ax.set_ylabel("y (um)")
        for b0, b1, what, alpha in bands:
            if b1 > ymin and b0 < ymax:
                ax.axhspan(b0 * 1e6, b1 * 1e6, color="k", alpha=alpha, lw=0)
                ax.text(x.max() * 1e6, 0.5 * (b0 + b1) * 1e6, " " + what,
                        fontsize=7, va="center", ha="left")
    axs[2].set_xlabel("x (um)")
    fig.tight_layout()
    base = os.path.basename(h5file).replace("snapshot_", "zone_").replace(".h5", ".png")
    if window:
        base = base.replace(".png", "_x%g-%g.png" % (window[0], window[1]))
    save(fig, os.path.join(out, base))


def main():
    args = sys.argv[1:]
    window = None
    if "--x-window" in args:
        i = args.index("--x-window")
        try:
            window = (float(args[i + 1]), float(args[i + 2]))
        except (IndexError, ValueError):
            sys.exit("slide_pictures.py: --x-window needs two numbers X0 X1 (um)")
        if not window[0] < window[1]:
            sys.exit("slide_pictures.py: --x-window X0 X1 needs X0 < X1 (um)")
        del args[i:i + 3]
    if len(args) != 1 or args[0].startswith("-"):
        sys.exit(__doc__)
    out = args[0]
    if not os.path.isfile(os.path.join(out, "timeseries.csv")):
        sys.exit("slide_pictures.py: no timeseries.csv in %s (the run's Output/Directory)" % out)
    cof_picture(out)
    summary = load_summary(out)
    d = summary.get("element_size_m")
    for h5 in sorted(glob.glob(os.path.join(out, "snapshot_*.h5"))):
        zone_picture(out, h5, d, summary, window)


if __name__ == "__main__":
    main()
