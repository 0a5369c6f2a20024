"""Files written under a temporary name first and renamed (nothing half-written):
shared by the study scripts (boundary_effects.py, equivalence.py, absorber_scene.py)."""
import csv
import os


def write_csv(path, rows):
    """rows: a list of dicts with the same keys (their order: the columns)."""
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def save_png(fig, path, dpi=80):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
    fig.savefig(tmp, dpi=dpi, format="png")
    os.replace(tmp, path)
