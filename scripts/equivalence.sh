#!/usr/bin/env bash
# Issue 6, "equivalence": the quick scene pressed (no sliding), pure DEM and coupled
# with DEM layers of several thicknesses; the same boundary conditions in both
# (bottom held, pressure on the top with v_x held), mass damping 1e7 1/s and pair
# damping 0.3 (the FE blocks get the same) so that the pressed state is static,
# welding and fracture off. Writes
# docs/equivalence.csv and docs/equivalence.png (difference against layer thickness).
#   bash scripts/equivalence.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
out=$here/output/equivalence
mkdir -p "$out"
press() { # tag [--set ...]
  local tag=$1
  shift
  "$build/apps/coupled_slide" --set "Run/Press hold time=1e-6" --set "Loading/Pressure ramp=5e-7" \
    --set "Loading/Top boundary=pressure" --set "DEM/Mass damping=1e7" --set "DEM/Damping ratio=0.3" \
    --set "Cold welding/Enable=false" --set "Fracture/Enable=false" --set "Output/Picture=false" \
    --set "Output/Snapshots=0" --set "Output/Directory=$out/$tag" "$@" \
    --set "Scene/Height=100e-6" --set "Coupling/Fine damping layer=0" \
    "$here/parameters/slide_quick.prm" > "$out/$tag.log" 2>&1
}
layers="0 2e-6 4e-6 8e-6 16e-6 32e-6"
press pure_dem --set "Model/Model=pure DEM" &
n=1
for l in $layers; do
  press "coupled_$l" --set "Model/Model=coupled" --set "Coupling/DEM layer thickness=$l" &
  n=$((n + 1))
  if (( n % 2 == 0 )); then wait; fi
done
wait
/usr/bin/python3 "$here/scripts/equivalence.py" "$out" "$here/docs" $layers
