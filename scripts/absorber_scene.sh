#!/usr/bin/env bash
# Issue 6: does the absorbing layer's quality matter to the sliding scene? The quick
# scene (parameters/slide_quick.prm, 160 um high so that a thicker layer fits),
# coupled, with three absorbers of very different high-frequency return (wave_test,
# docs/coupling.md): none (Fine damping layer = 0: the 1.5 h bursts return up to
# 0.30), the scenes' 4 h linear layer (1 h bursts up to 0.12, 1.5 h <= 1.4e-2) and
# an 8 h graded layer (t^3, rotations damped: 1 h <= 4.0e-2, 1.5 h <= 2.7e-2),
# the DEM layer thickened by the extra 4 h so that the same depth stays undamped.
# Each at time-step factors 0.2 and 0.199: the spread of the chaotic scene itself.
# Plane stress and plane strain; 12 runs, two at a time (~17 min on 2 cores).
#   bash scripts/absorber_scene.sh [BUILD_DIR] [extra --set arguments...]
# -> docs/absorber_scene.csv, docs/absorber_scene.png
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
shift || true
out=$here/output/absorber_scene
mkdir -p "$out"
run() { # tag plane_state dt_factor variant [--set ...]
  local tag=$1 ps=$2 dtf=$3 v=$4
  shift 4
  local a=()
  rm -rf "$out/$tag" # a failed run must not leave an older study's results
  case $v in
    none) a=(--set "Coupling/Fine damping layer=0") ;;
    linear4) a=() ;;
    graded8) a=(--set "Coupling/DEM layer thickness=43.9e-6" --set "Coupling/Fine damping layer=8"
                --set "Coupling/Fine damping ramp power=3" --set "Coupling/Fine damping rotations=true") ;;
  esac
  "$build/apps/coupled_slide" --set "Model/Model=coupled" --set "Scene/Height=160e-6" \
    --set "DEM/Plane state=$ps" --set "DEM/Time step factor=$dtf" \
    --set "Output/Picture=false" --set "Output/Directory=$out/$tag" ${a[@]+"${a[@]}"} "$@" \
    "$here/parameters/slide_quick.prm" > "$out/$tag.log" 2>&1
}
for ps in "plane stress" "plane strain"; do
  p=${ps// /_}
  for v in none linear4 graded8; do
    run "${v}_${p}_0.2" "$ps" 0.2 $v "$@" & p1=$!
    run "${v}_${p}_0.199" "$ps" 0.199 $v "$@" & p2=$!
    wait $p1 || { echo "run ${v}_${p}_0.2 failed: $out/${v}_${p}_0.2.log" >&2; exit 1; }
    wait $p2 || { echo "run ${v}_${p}_0.199 failed: $out/${v}_${p}_0.199.log" >&2; exit 1; }
  done
done
/usr/bin/python3 "$here/scripts/absorber_scene.py" "$out" "$here/docs"
