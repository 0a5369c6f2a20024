#!/usr/bin/env bash
# Issue 6, "boundary effects": the quick sliding scene (parameters/slide_quick.prm)
# coupled and pure DEM, plane stress and plane strain; COF curves, fragment counts
# and wall times side by side (docs/boundary_effects.png, docs/boundary_effects.csv).
#   bash scripts/boundary_effects.sh [BUILD_DIR] [extra --set arguments...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
shift || true
out=$here/output/boundary_effects
mkdir -p "$out"
run() { # model plane_state tag [--set ...]
  local m=$1 ps=$2 tag=$3
  shift 3
  "$build/apps/coupled_slide" --set "Model/Model=$m" --set "DEM/Plane state=$ps" \
    --set "Output/Picture=false" --set "Output/Directory=$out/$tag" "$@" \
    "$here/parameters/slide_quick.prm" > "$out/$tag.log" 2>&1
}
# two at a time (2 cores)
run coupled "plane stress" coupled_plane_stress "$@" & run "pure DEM" "plane stress" pure_dem_plane_stress "$@" & wait
run coupled "plane strain" coupled_plane_strain "$@" & run "pure DEM" "plane strain" pure_dem_plane_strain "$@" & wait
/usr/bin/python3 "$here/scripts/boundary_effects.py" "$out" "$here/docs"
