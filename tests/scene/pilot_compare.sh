#!/usr/bin/env bash
# coupled_slide --pilot (issue 7): the recommended DEM layer of a scene whose damage
# is shallow (10 MPa) is thinner than of one whose damage is deep (150 MPa).
#   pilot_compare.sh APP PRM OUT_DIR
set -euo pipefail
app=$1 prm=$2 out=$3
rm -rf "$out"
for p in 10e6 150e6; do
  "$app" --pilot --set "Scene/Length=60e-6" --set "Scene/Height=80e-6" --set "Run/Sliding distance=20e-6" \
    --set "Coupling/DEM layer thickness=16e-6" --set "Coupling/Fine damping layer=0" \
    --set "Output/Snapshots=0" --set "Loading/Pressure=$p" --set "Output/Picture=false" \
    --set "Output/Directory=$out/p$p" "$prm" > "$out.$p.log" 2>&1 || { cat "$out.$p.log"; exit 1; }
  grep -q "^pilot (pure DEM" "$out.$p.log" || { echo "no pilot report"; cat "$out.$p.log"; exit 1; }
done
rec() { sed -n 's/.*"recommended_dem_layer_m": \([-0-9.e+]*\).*/\1/p' "$out/p$1/pilot/summary.json"; }
shallow=$(rec 10e6) deep=$(rec 150e6)
echo "recommended layer: shallow damage $shallow m, deep damage $deep m"
awk -v a="$shallow" -v b="$deep" 'BEGIN { exit !(a + 0 < b + 0) }' || { echo "not thinner"; exit 1; }
grep -q '"predicted_full_wall_coupled_s"' "$out/p10e6/pilot/summary.json"
