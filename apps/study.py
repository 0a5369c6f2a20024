#!/usr/bin/env python3
"""study: run a parameter study of one app and collect its results (issue 7).

usage: study.py [--build DIR] [--output DIR] [--dry-run] STUDY.prm

A study file is in deal.II ParameterHandler syntax:

    subsection Study
      set App              = coupled_slide          # coupled_slide | specimen_test | wave_test
      set Base             = ../slide_quick.prm     # the base scene (relative to this file)
      set Output directory = output/studies/NAME    # relative to the current directory
      set Combine          = cross                  # cross (every combination) | zip
      set Fixed            = Run/Sliding distance=4e-6; Output/Picture=false
    end
    subsection Sweep 1
      set Entry  = Coupling/DEM layer thickness
      set Values = 8e-6, 16e-6
    end
    subsection Sweep 2                               # more sweeps: Sweep 2, 3, ...
      ...
    end
    subsection Chart
      set X = dem_layer_thickness_m                  # a summary.json key or a sweep entry
      set Y = wall_s, mean_cof_last_third            # one panel per key
      set Type = lines                               # lines | map (stable / unstable over X, Y)
                                                     # | pareto (error of Y[0] against X)
      set Reference = v000                           # the reference variant: adds
                                                     #   <Y>_rel_error columns and the curve
                                                     #   distance (below)
      set Curve = timeseries.csv: sliding_distance_m, cof_window_mean
                                                     # with a Reference: each variant's curve
                                                     #   (FILE in its directory: X, Y columns)
                                                     #   against the reference's, as
                                                     #   curve_rms_distance (RMS of the Y
                                                     #   difference over the reference's X in
                                                     #   the common range, the variant linearly
                                                     #   interpolated) and curve_rms_distance_rel
                                                     #   (over the reference's RMS Y); default
                                                     #   per app: coupled_slide the COF window
                                                     #   mean over sliding distance,
                                                     #   specimen_test stress over strain
      set Log y = false                              # lines: logarithmic Y axis
      set Noise floor = v001, v002                   # pareto: variants that repeat the
                                                     #   reference with a perturbation that
                                                     #   should not matter (e.g. dt x 0.995):
                                                     #   their largest error is drawn as a
                                                     #   band; errors inside it are not
                                                     #   resolved
    end

Every variant runs as `APP --set Output/Directory=OUT/vNNN --set Entry=value ... BASE`
and keeps its directory. A variant whose directory holds a summary.json written for the
same settings and the same app binary (variant.json, with its SHA-256) is skipped, so an
interrupted study resumes, and a rebuilt app runs the study again. A run that
fails with a summary.json (the instability detector: "stable": false) counts as a
result; one that fails without is reported and left to rerun. Writes OUT/study.csv (one
row per variant: the sweep values, the status and every scalar of summary.json) and
OUT/study.png, each first under a temporary name.
"""
import argparse
import csv
import itertools
import json
import os
import re
import subprocess
import sys
import time


def parse_prm(path):
    """{subsection path: {entry: value}} of a ParameterHandler file (nested subsections
    joined with '/'); comments (#) stripped."""
    sections, stack = {}, []
    with open(path) as f:
        for n, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            m = re.match(r"subsection\s+(.+)$", line)
            if m:
                stack.append(m.group(1).strip())
                continue
            if line == "end":
                if not stack:
                    sys.exit(f"{path}:{n}: 'end' without a subsection")
                stack.pop()
                continue
            m = re.match(r"set\s+([^=]+?)\s*=\s*(.*)$", line)
            if not m:
                sys.exit(f"{path}:{n}: cannot read '{line}' (expected 'set Name = value')")
            sections.setdefault("/".join(stack), {})[m.group(1)] = m.group(2).strip()
    if stack:
        sys.exit(f"{path}: subsection {'/'.join(stack)} is not closed")
    return sections


def need(sec, name, key, path):
    if key not in sec:
        sys.exit(f"{path}: {name}/{key} is missing")
    return sec[key]


def read_study(path):
    s = parse_prm(path)
    if "Study" not in s:
        sys.exit(f"{path}: no 'subsection Study'")
    st = s["Study"]
    app = need(st, "Study", "App", path)
    if app not in ("coupled_slide", "specimen_test", "wave_test"):
        sys.exit(f"{path}: Study/App = {app} is not one of coupled_slide, specimen_test, wave_test")
    here = os.path.dirname(os.path.abspath(path))
    base = os.path.normpath(os.path.join(here, need(st, "Study", "Base", path)))
    if not os.path.isfile(base):
        sys.exit(f"{path}: Study/Base = {st['Base']}: no such file ({base})")
    combine = st.get("Combine", "cross")
    if combine not in ("cross", "zip"):
        sys.exit(f"{path}: Study/Combine = {combine} must be cross or zip")
    fixed = [f.strip() for f in st.get("Fixed", "").split(";") if f.strip()]
    for f in fixed:
        if "=" not in f or "/" not in f.split("=", 1)[0]:
            sys.exit(f"{path}: Study/Fixed entry '{f}' must read Subsection/Name=value")
    sweeps = []
    k = 1
    while f"Sweep {k}" in s:
        sw = s[f"Sweep {k}"]
        entry = need(sw, f"Sweep {k}", "Entry", path)
        values = [v.strip() for v in need(sw, f"Sweep {k}", "Values", path).split(",") if v.strip()]
        if "/" not in entry or not values:
            sys.exit(f"{path}: Sweep {k} needs Entry = Subsection/Name and at least one value")
        sweeps.append((entry, values))
        k += 1
    if not sweeps:
        sys.exit(f"{path}: no 'subsection Sweep 1'")
    if combine == "zip" and len({len(v) for _, v in sweeps}) != 1:
        sys.exit(f"{path}: Study/Combine = zip needs sweeps of equal length")
    chart = s.get("Chart", {})
    return {
        "app": app,
        "base": base,
        "out": st.get("Output directory", os.path.join("output", "studies",
                                                       os.path.splitext(os.path.basename(path))[0])),
        "combine": combine,
        "fixed": fixed,
        "sweeps": sweeps,
        "x": chart.get("X", sweeps[0][0]),
        "y": [y.strip() for y in chart.get("Y", "wall_s").split(",") if y.strip()],
        "type": chart.get("Type", "lines"),
        "reference": chart.get("Reference", ""),
        "curve": parse_curve(chart.get("Curve", DEFAULT_CURVES.get(app, "")), path),
        "log_y": chart.get("Log y", "false") == "true",
        "noise": [v.strip() for v in chart.get("Noise floor", "").split(",") if v.strip()],
    }


DEFAULT_CURVES = {
    "coupled_slide": "timeseries.csv: sliding_distance_m, cof_window_mean",
    "specimen_test": "stress_strain.csv: strain, stress_Pa",
}


def parse_curve(text, path):
    """'FILE: X, Y' -> (FILE, X, Y), or None for an empty text."""
    if not text.strip():
        return None
    m = re.match(r"\s*([^:]+?)\s*:\s*([^,]+?)\s*,\s*(\S+)\s*$", text)
    if not m:
        sys.exit(f"{path}: Chart/Curve must read FILE: X column, Y column (got '{text}')")
    return m.group(1), m.group(2), m.group(3)


def read_curve(directory, curve):
    """[(x, y)] of a variant's curve file, sorted by x, one point per x; None if missing."""
    f, xc, yc = curve
    path = os.path.join(directory, f)
    if not os.path.isfile(path):
        return None
    with open(path) as fh:
        rd = csv.DictReader(fh)
        if xc not in (rd.fieldnames or []) or yc not in (rd.fieldnames or []):
            sys.exit(f"{path}: no column '{xc}' or '{yc}' (Chart/Curve)")
        pts = [(number(r[xc]), number(r[yc])) for r in rd]
    last = {}  # one point per x: the last written (a run's first rows may share x = 0)
    for x, y in pts:
        if x is not None and y is not None:
            last[x] = y
    return sorted(last.items())


def curve_distance(ref, cur):
    """(RMS of cur - ref over ref's x within the common range, RMS of ref there), cur
    interpolated linearly; None if fewer than two common points."""
    if not ref or not cur or len(cur) < 2:
        return None
    lo, hi = max(ref[0][0], cur[0][0]), min(ref[-1][0], cur[-1][0])
    xs = [c[0] for c in cur]
    import bisect
    d2 = r2 = 0.0
    n = 0
    for x, yr in ref:
        if x < lo or x > hi:
            continue
        j = min(max(bisect.bisect_left(xs, x), 1), len(cur) - 1)
        (x0, y0), (x1, y1) = cur[j - 1], cur[j]
        y = y1 if x == x1 else (y0 if x == x0 or x1 == x0 else y0 + (y1 - y0) * (x - x0) / (x1 - x0))
        d2 += (y - yr) ** 2
        r2 += yr ** 2
        n += 1
    if n < 2:
        return None
    return (d2 / n) ** 0.5, (r2 / n) ** 0.5


def add_curve_distances(study, rows, out):
    """Chart/Curve with a Reference: curve_rms_distance(_rel) per variant."""
    if not study["curve"]:
        return
    ref = read_curve(os.path.join(out, study["reference"]), study["curve"])
    if ref is None:
        print(f"  (no curve distance: {study['reference']} has no {study['curve'][0]})")
        return
    for r in rows:
        dist = curve_distance(ref, read_curve(os.path.join(out, r["variant"]), study["curve"]))
        if dist is not None:
            r["curve_rms_distance"] = dist[0]
            r["curve_rms_distance_rel"] = dist[0] / dist[1] if dist[1] > 0 else float("nan")


def variants(study):
    names = [e for e, _ in study["sweeps"]]
    lists = [v for _, v in study["sweeps"]]
    combos = itertools.product(*lists) if study["combine"] == "cross" else zip(*lists)
    return [dict(zip(names, c)) for c in combos]


def write_atomic(path, text):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def stability_map(study, rows, plt):
    """Chart/Type = map: X against the first Y (both sweep entries or keys), a panel per
    value of the other sweeps; green o stable, red x unstable."""
    xkey, ykey = study["x"], study["y"][0]
    others = [e for e, _ in study["sweeps"] if e not in (xkey, ykey)]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(o, "") for o in others), []).append(r)
    fig, axes = plt.subplots(1, len(groups), figsize=(4.5 * len(groups), 3.8), squeeze=False)
    for ax, (g, rs) in zip(axes[0], sorted(groups.items())):
        for r in rs:
            xv, yv = number(r.get(xkey)), number(r.get(ykey))
            if xv is None or yv is None:
                continue
            ok = r["status"] == "stable"
            ax.plot([xv], [yv], "o" if ok else "x", color="tab:green" if ok else "tab:red", ms=9)
        ax.set_xlabel(xkey)
        ax.set_ylabel(ykey)
        ax.grid(alpha=0.3)
        ax.set_title(", ".join(f"{o.split('/')[-1]} = {v}" for o, v in zip(others, g)), fontsize=9)
    fig.suptitle(f"{study['app']} stability map: green o stable, red x unstable "
                 "(the run's instability detector)", fontsize=10)
    return fig


def add_errors(study, rows):
    """Chart/Reference = vNNN: for every Y key, its relative error against that
    variant, as column <key>_rel_error."""
    ref = next((r for r in rows if r["variant"] == study["reference"]), None)
    if ref is None:
        return
    for ykey in study["y"]:
        yr = number(ref.get(ykey))
        for r in rows:
            yv = number(r.get(ykey))
            if yr not in (None, 0.0) and yv is not None:
                r[f"{ykey}_rel_error"] = abs(yv / yr - 1)


def place_labels(ax, fig, items, fontsize=7):
    """Annotates (x, y, text) points, each at the first of eight offsets whose
    box (estimated from the text length) overlaps no label placed before and
    stays inside the axes."""
    fig.canvas.draw()
    to_px = ax.transData.transform
    box_ax = ax.get_window_extent()
    scale = fig.dpi / 72.0
    w_char, h = 0.55 * fontsize * scale, 1.3 * fontsize * scale
    taken = []
    offsets = [(6, 5), (6, -13), (-6, 5), (-6, -13), (6, 16), (6, -24), (-6, 16), (-6, -24)]
    for x, y, text in sorted(items, key=lambda it: it[0]):
        px, py = to_px((x, y))
        w = w_char * len(text)
        choice = None
        for dx, dy in offsets:
            x0 = px + dx * scale if dx > 0 else px + dx * scale - w
            y0 = py + dy * scale
            b = (x0, y0, x0 + w, y0 + h)
            inside = b[0] >= box_ax.x0 and b[2] <= box_ax.x1 and b[1] >= box_ax.y0 and b[3] <= box_ax.y1
            free = all(b[2] < t[0] or b[0] > t[2] or b[3] < t[1] or b[1] > t[3] for t in taken)
            if inside and free:
                choice = (dx, dy, b)
                break
        if choice is None:
            dx, dy = offsets[0]
            x0 = px + dx * scale
            choice = (dx, dy, (x0, py + dy * scale, x0 + w, py + dy * scale + h))
        dx, dy, b = choice
        taken.append(b)
        ax.annotate(text, (x, y), fontsize=fontsize, xytext=(dx, dy), textcoords="offset points",
                    ha="left" if dx > 0 else "right")


def pareto(study, rows, plt):
    """Chart/Type = pareto: relative error of the first Y key against the reference
    variant over X (wall time), the Pareto front marked, each point labelled."""
    ykey = study["y"][0] + "_rel_error"
    pts = [(number(r.get(study["x"])), number(r.get(ykey)), r) for r in rows
           if number(r.get(study["x"])) is not None and number(r.get(ykey)) is not None
           and r["variant"] != study["reference"]]
    fig, ax = plt.subplots(figsize=(9, 5.5))
    front, best = [], float("inf")
    for xv, yv, r in sorted(pts, key=lambda p: (p[0], p[1])):
        if r["variant"] in study["noise"]:
            continue # repeats of the reference: the noise floor, not a configuration
        if yv < best:
            front.append((xv, yv))
            best = yv
    ref = next((r for r in rows if r["variant"] == study["reference"]), None)
    def label(r):
        # only what differs from the reference (the sweeps' last name parts)
        if ref is None:
            return f"{r['variant']}: " + ", ".join(str(r.get(e)) for e, _ in study["sweeps"])
        diff = [(e.split("/")[-1], r.get(e)) for e, _ in study["sweeps"] if r.get(e) != ref.get(e)]
        model = [v for n, v in diff if n == "Model"]
        rest = ", ".join(f"{n} {v}" for n, v in diff if n != "Model")
        return r["variant"] + "".join(" " + m for m in model) + (": " + rest if rest else "")

    for xv, yv, r in pts:
        noisy = r["variant"] in study["noise"]
        ax.plot([xv], [max(yv, 1e-4)], "s" if noisy else "o", color="0.5" if noisy else "tab:blue")

    bad = [label(r) for r in rows if r["status"] != "stable"]
    if bad:
        ax.text(0.99, 0.02, "not stable (no point):\n" + "\n".join(bad), transform=ax.transAxes,
                fontsize=7, ha="right", va="bottom", color="tab:red")
    if ref is not None:
        fig.text(0.01, 0.01, f"labels: what differs from the reference {study['reference']} ("
                 + ", ".join(f"{e.split('/')[-1]} {ref.get(e)}" for e, _ in study["sweeps"]) + ")",
                 fontsize=6.5, va="bottom", wrap=True)
    if front:
        ax.plot([p[0] for p in front], [max(p[1], 1e-4) for p in front], "--", color="tab:orange",
                label="Pareto front")
    noise = [yv for _, yv, r in pts if r["variant"] in study["noise"]]
    if noise:
        lo = min(max(yv, 1e-4) for _, yv, _ in pts) / 2
        ax.axhspan(lo, max(noise), color="0.88", zorder=0,
                   label=f"noise floor ({', '.join(study['noise'])}): {max(noise):.3g}")
        ax.set_ylim(bottom=lo)
    if ref is not None and number(ref.get(study["x"])) is not None:
        ax.axvline(number(ref.get(study["x"])), color="k", lw=0.8, ls=":",
                   label=f"reference {study['reference']} ({study['x']} = {number(ref.get(study['x'])):.3g})")
    ax.set_xlabel(study["x"])
    ax.set_ylabel(f"|{study['y'][0]} / reference - 1|")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.set_xlim(min(p[0] for p in pts) * 0.8 if pts else None, None)
    place_labels(ax, fig, [(xv, max(yv, 1e-4), label(r)) for xv, yv, r in pts])
    ax.legend(fontsize=7.5, loc="best", framealpha=0.85)
    fig.suptitle(f"{study['app']} study: error against cost", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig


def chart(study, rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (no chart: matplotlib is missing; scripts/setup.sh installs python3-matplotlib)")
        return False
    ys = study["y"]
    if study["type"] in ("map", "pareto"):
        fig = stability_map(study, rows, plt) if study["type"] == "map" else pareto(study, rows, plt)
        fig.tight_layout()
        tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
        fig.savefig(tmp, dpi=80, format="png")
        os.replace(tmp, path)
        return True
    fig, axes = plt.subplots(1, len(ys), figsize=(max(7.5, 5 * len(ys)), 4.5), squeeze=False)
    xkey = study["x"]
    others = [e for e, _ in study["sweeps"] if e != xkey]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(o, "") for o in others), []).append(r)
    for ax, ykey in zip(axes[0], ys):
        for g, rs in groups.items():
            pts = sorted((number(r.get(xkey)), number(r.get(ykey)), r["status"]) for r in rs
                         if number(r.get(xkey)) is not None and number(r.get(ykey)) is not None)
            if not pts:
                continue
            label = ", ".join(f"{o.split('/')[-1]} = {v}" for o, v in zip(others, g)) or None
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
            for xv, yv, stt in pts:
                if stt != "stable":
                    ax.plot([xv], [yv], "rx", ms=10)
        ax.set_xlabel(xkey)
        ax.set_ylabel(ykey)
        if study["log_y"]:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        if len(groups) > 1:
            ax.legend(fontsize=7)
    fig.suptitle(f"{study['app']} study: {os.path.basename(study['out'])} (x: not stable)")
    fig.tight_layout()
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
    fig.savefig(tmp, dpi=80, format="png")
    os.replace(tmp, path)
    return True


def main():
    # the charts need matplotlib: Debian's interpreter has it (scripts/setup.sh); a
    # python3 earlier on PATH may not
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        deb = "/usr/bin/python3"
        if os.path.realpath(sys.executable) != os.path.realpath(deb) and os.access(deb, os.X_OK):
            os.execv(deb, [deb, os.path.abspath(__file__)] + sys.argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("--build", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                    "..", "build"))
    ap.add_argument("--dry-run", action="store_true", help="list the variants, run nothing")
    ap.add_argument("--output", help="output directory (instead of Study/Output directory)")
    a = ap.parse_args()
    study = read_study(a.study)
    if a.output:
        study["out"] = a.output
    app = os.path.join(a.build, "apps", study["app"])
    # a variant is complete for these settings and this binary: after a rebuild that
    # changes the app, the study runs again (results of older code are not reused)
    app_hash = ""
    if os.path.isfile(app):
        import hashlib
        with open(app, "rb") as f:
            app_hash = hashlib.sha256(f.read()).hexdigest()
    if not a.dry_run and not os.access(app, os.X_OK):
        sys.exit(f"study: {app} is not built (bash scripts/run_tests.sh builds it)")
    out = study["out"]
    os.makedirs(out, exist_ok=True)
    vs = variants(study)
    print(f"study {a.study}: {study['app']} on {study['base']}, {len(vs)} variants "
          f"({study['combine']}), output {out}")
    rows, ran, skipped, failed = [], 0, 0, 0
    t0 = time.time()
    for n, v in enumerate(vs):
        d = os.path.join(out, f"v{n:03d}")
        settings = {"app": study["app"], "app_sha256": app_hash, "base": study["base"],
                    "fixed": study["fixed"], "sweep": v}
        summary = os.path.join(d, "summary.json")
        done = False
        if os.path.isfile(summary) and os.path.isfile(os.path.join(d, "variant.json")):
            with open(os.path.join(d, "variant.json")) as f:
                done = json.load(f) == settings
        desc = ", ".join(f"{k.split('/')[-1]} = {x}" for k, x in v.items())
        if done:
            skipped += 1
            print(f"  [{n + 1}/{len(vs)}] {desc}: complete, skipped")
        elif a.dry_run:
            print(f"  [{n + 1}/{len(vs)}] {desc}: would run")
            continue
        else:
            os.makedirs(d, exist_ok=True)
            if os.path.exists(summary):
                os.remove(summary)
            cmd = [app, "--set", f"Output/Directory={d}"]
            for f in study["fixed"]:
                cmd += ["--set", f]
            for k, x in v.items():
                cmd += ["--set", f"{k}={x}"]
            cmd.append(study["base"])
            t = time.time()
            with open(os.path.join(d, "run.log"), "w") as log:
                rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
            ran += 1
            if not os.path.isfile(summary):
                failed += 1
                print(f"  [{n + 1}/{len(vs)}] {desc}: FAILED (exit {rc}, no summary.json; see {d}/run.log)")
                continue
            write_atomic(os.path.join(d, "variant.json"), json.dumps(settings, indent=1))
            print(f"  [{n + 1}/{len(vs)}] {desc}: exit {rc}, {time.time() - t:.1f} s")
        with open(summary) as f:
            s = json.load(f)
        row = {"variant": f"v{n:03d}"}
        row.update(v)
        row["status"] = "stable" if s.get("stable", True) else "unstable"
        for k, x in s.items():
            if isinstance(x, (int, float, str, bool)):
                row[k] = x
        rows.append(row)
    if a.dry_run:
        return 0
    if study["reference"]:
        add_errors(study, rows)
        add_curve_distances(study, rows, out)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    if rows:
        lines = []
        w = csv.DictWriter(_Collect(lines), fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
        write_atomic(os.path.join(out, "study.csv"), "".join(lines))
        drew = chart(study, rows, os.path.join(out, "study.png"))
    print(f"study: {ran} run, {skipped} skipped, {failed} failed in {time.time() - t0:.1f} s; "
          f"{os.path.join(out, 'study.csv')}" + (f", {os.path.join(out, 'study.png')}" if rows and drew else ""))
    return 1 if failed else 0


class _Collect:
    def __init__(self, lines):
        self.lines = lines

    def write(self, s):
        self.lines.append(s)


if __name__ == "__main__":
    sys.exit(main())
