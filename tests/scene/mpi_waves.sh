#!/usr/bin/env bash
# wave_test on 2 MPI ranks (issue 6: nothing may assume one rank): the coupled
# column's FE block distributed, its DEM and the reference models on every rank.
# P and S at 4 h, normal and 30 deg, both directions: every number of waves.csv
# within 1e-6 of its column's largest value of the serial run (measured 1.4e-9:
# the FE additions at the nodes the ranks share come in another order), and
# only rank 0 prints.                        mpi_waves.sh MPIRUN APP PRM OUT_DIR
set -euo pipefail
mpirun=$1 app=$2 prm=$3 out=$4
rm -rf "$out"; mkdir -p "$out"
cases=(--set "Waves/Wavelengths over h=4" --set "Waves/Incidence angles=0, 30" --set "Output/Picture=false")
"$app" "$prm" "${cases[@]}" --set "Output/Directory=$out/serial" > "$out/serial.log"
"$mpirun" --allow-run-as-root --oversubscribe -np 2 "$app" "$prm" "${cases[@]}" \
  --set "Output/Directory=$out/two" > "$out/two.log"
[ "$(grep -c '^wave_test:' "$out/two.log")" -eq 1 ] || { echo "more than one rank printed"; exit 1; }
echo -n "wave_test, 2 ranks against 1: "
bash "$(dirname "$0")/csv_close.sh" "$out/serial/waves.csv" "$out/two/waves.csv" 1e-6
