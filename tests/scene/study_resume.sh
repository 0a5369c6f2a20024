#!/usr/bin/env bash
# The study runner (apps/study.py, issue 7): a two-variant study runs, writes
# study.csv and study.png, and after one variant's output is deleted, a rerun runs
# only that one.   study_resume.sh SOURCE_DIR BUILD_DIR OUT_DIR
set -euo pipefail
src=$1 build=$2 out=$3
py=/usr/bin/python3
[ -x $py ] || py=python3
rm -rf "$out"
run() { $py "$src/apps/study.py" --build "$build" --output "$out" "$src/parameters/studies/two_variants.prm"; }
expect() { # log pattern
  grep -q "$2" <<<"$1" || { echo "expected '$2' in:"; echo "$1"; exit 1; }
}
log=$(run); echo "$log"
expect "$log" "study: 2 run, 0 skipped, 0 failed"
[ -s "$out/study.csv" ] && [ -s "$out/study.png" ] || { echo "study.csv or study.png missing"; exit 1; }
[ "$(wc -l < "$out/study.csv")" -eq 3 ] || { echo "study.csv should hold a header and 2 rows"; exit 1; }
grep -q "Coupling/Overlap cells" "$out/study.csv"
# the COF curve's distance to the reference: 0 for the reference itself, > 0 for the other
$py - "$out/study.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
d = [float(r["curve_rms_distance"]) for r in rows]
assert d[0] == 0.0 and d[1] > 0.0, d
print("curve_rms_distance:", d, "rel:", [r["curve_rms_distance_rel"] for r in rows])
PY
rm "$out/v001/summary.json"
log=$(run); echo "$log"
expect "$log" "\[1/2\].*complete, skipped"
expect "$log" "study: 1 run, 1 skipped, 0 failed"
log=$(run); echo "$log"
expect "$log" "study: 0 run, 2 skipped, 0 failed"
echo "study runner: runs, resumes, skips"
