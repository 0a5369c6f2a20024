#!/usr/bin/env bash
# coupled_slide on 2 MPI ranks (issue 6: nothing may assume one rank): the FE
# blocks distributed, the DEM replicated. On a small coupled scene:
#  - the 2-rank run follows the serial one: every number of timeseries.csv
#    within 1e-7 of its column's largest value (the two differ only in the order of the FE additions
#    at nodes shared by the ranks, ~1e-16 a step; over this slide, with its
#    contacts, welds and fractures, that grew to ~1e-9 on the quick scene);
#  - stopped by a 0.5 s wall-time limit and continued with --restart on 2 ranks,
#    it writes tables identical, byte for byte, to the 2-rank run that never
#    stopped (each rank has its own checkpoint file);
#  - a restart of its checkpoints on one rank is refused, naming the ranks;
#  - a damaged checkpoint of one rank ends the job with that rank's error.
#                                       mpi_slide.sh MPIRUN APP PRM OUT_DIR
set -euo pipefail
mpirun=$1 app=$2 prm=$3 out=$4
source "$(dirname "$0")/stop_and_continue.sh"
rm -rf "$out"; mkdir -p "$out"
small=(--set "Scene/Length=60e-6" --set "Scene/Height=80e-6" --set "Coupling/DEM layer thickness=8e-6"
       --set "Coupling/Fine damping layer=0"
       --set "Run/Sliding distance=3e-6" --set "Output/Output interval=0.1e-6"
       --set "Output/Snapshots=0" --set "Output/Picture=false")
two=("$mpirun" --allow-run-as-root --oversubscribe -np 2)
"$app" "$prm" "${small[@]}" --set "Output/Directory=$out/serial" > "$out/serial.log"
"${two[@]}" "$app" "$prm" "${small[@]}" --set "Output/Directory=$out/two" > "$out/two.log"
grep -q "on 2 MPI ranks" "$out/two.log" || { echo "the 2-rank run does not say it runs on 2 ranks"; exit 1; }
[ "$(grep -c 'coupled_slide: Model' "$out/two.log")" -eq 1 ] || { echo "more than one rank printed"; exit 1; }
echo -n "2 ranks against 1: "
bash "$(dirname "$0")/csv_close.sh" "$out/serial/timeseries.csv" "$out/two/timeseries.csv" 1e-7
stop_and_continue "$out/cut.log" "${two[@]}" "$app" -- "$prm" "${small[@]}" --set "Output/Directory=$out/cut"
[ $rc -eq 0 ] || { echo "the continued 2-rank run failed (exit $rc)"; tail -5 "$out/cut.log"; exit 1; }
[ $stops -ge 1 ] || { echo "the wall-time limit never stopped the 2-rank run"; exit 1; }
[ -f "$out/cut/checkpoint.bin" ] && [ -f "$out/cut/checkpoint.bin.rank1" ] ||
  { echo "expected one checkpoint file per rank"; ls "$out/cut"; exit 1; }
for f in timeseries.csv fragments.csv; do
  cmp "$out/two/$f" "$out/cut/$f" || { echo "2 ranks: $f differs after $stops restarts"; exit 1; }
done
echo "2 ranks: $stops stops and restarts, tables identical to the 2-rank run that never stopped"
set +e
msg=$("$app" --restart "$prm" "${small[@]}" --set "Output/Directory=$out/cut" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && grep -q "MPI ranks = 2" <<<"$msg" ||
  { echo "a 1-rank restart of 2-rank checkpoints was not refused as expected (exit $rc): $msg"; exit 1; }
echo "a 1-rank restart of the 2-rank checkpoints is refused: ${msg##*error: }"
# one rank's damaged checkpoint: that rank names it and the job ends (exit 1),
# instead of the other rank waiting for it in the next collective
cp -r "$out/cut" "$out/damaged"
truncate -s 1000 "$out/damaged/checkpoint.bin.rank1"
set +e
msg=$(timeout 300 "${two[@]}" "$app" --restart "$prm" "${small[@]}" --set "Output/Directory=$out/damaged" 2>&1); rc=$?
set -e
[ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q "(MPI rank 1): error: .*checkpoint.bin.rank1" <<<"$msg" ||
  { echo "a damaged rank-1 checkpoint: expected that rank's error and a failed job (exit $rc): $msg"; exit 1; }
echo "a damaged rank-1 checkpoint ends the job: $(grep -o 'coupled_slide (MPI rank 1): error: .*' <<<"$msg")"
