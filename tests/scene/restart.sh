#!/usr/bin/env bash
# Restart (coupled_slide --restart, Run/Wall time limit, Output/Checkpoint
# interval): for the coupled and the pure-DEM model, a run stopped by a 0.5 s
# wall-time limit (exit 3, a checkpoint) and continued with --restart until it
# ends writes timeseries.csv and fragments.csv identical, byte for byte, to the
# run that never stopped; a restart with another physical parameter, or with no
# checkpoint, is refused naming the cause.   restart.sh APP PRM OUT_DIR
set -euo pipefail
app=$1 prm=$2 out=$3
source "$(dirname "$0")/stop_and_continue.sh"
rm -rf "$out"; mkdir -p "$out"
small=(--set "Scene/Length=60e-6" --set "Scene/Height=80e-6" --set "Coupling/DEM layer thickness=8e-6"
       --set "Coupling/Fine damping layer=0"
       --set "Run/Sliding distance=6e-6" --set "Output/Output interval=0.1e-6"
       --set "Output/Snapshots=0" --set "Output/Picture=false")
for model in coupled "pure DEM"; do
  tag=${model// /_}
  "$app" "$prm" "${small[@]}" --set "Model/Model=$model" --set "Output/Directory=$out/straight_$tag" > "$out/straight_$tag.log"
  stop_and_continue "$out/cut_$tag.log" "$app" -- "$prm" "${small[@]}" --set "Model/Model=$model" \
    --set "Output/Directory=$out/cut_$tag"
  [ $rc -eq 0 ] || { echo "$model: the continued run failed (exit $rc)"; tail -5 "$out/cut_$tag.log"; exit 1; }
  [ $stops -ge 1 ] || { echo "$model: the wall-time limit never stopped the run"; exit 1; }
  grep -q "restarted from" "$out/cut_$tag.log"
  for f in timeseries.csv fragments.csv; do
    cmp "$out/straight_$tag/$f" "$out/cut_$tag/$f" || { echo "$model: $f differs after $stops restarts"; exit 1; }
  done
  echo "$model: $stops stops and restarts, timeseries.csv ($(wc -l < "$out/cut_$tag/timeseries.csv") lines) and fragments.csv identical to the run that never stopped"
done
# SIGTERM (a batch queue's warning): the run stops at the next output row with a
# checkpoint and exit 3; continued, it ends as the run that never stopped
set +e
"$app" "$prm" "${small[@]}" --set "Model/Model=pure DEM" --set "Output/Directory=$out/term" > "$out/term.log" 2>&1 &
pid=$!
# the signal goes as soon as the time loop runs (its first progress line, 0 %): a
# fixed sleep raced the run, which takes under 2 s here since 2026-12-13
for _ in $(seq 600); do
  grep -q "^ *0.0 %" "$out/term.log" 2>/dev/null && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
rc=$?
set -e
[ $rc -eq 3 ] && grep -q "stopped at SIGTERM" "$out/term.log" ||
  { echo "SIGTERM: expected exit 3 and a checkpoint (exit $rc)"; tail -3 "$out/term.log"; exit 1; }
"$app" --restart "$prm" "${small[@]}" --set "Model/Model=pure DEM" --set "Output/Directory=$out/term" >> "$out/term.log"
cmp "$out/straight_pure_DEM/timeseries.csv" "$out/term/timeseries.csv" ||
  { echo "SIGTERM: timeseries.csv differs after the restart"; exit 1; }
echo "SIGTERM: stopped with a checkpoint, continued to the same tables"
# a restart from the checkpoint at the end of a finished run (Output/Checkpoint
# interval > 0) writes the same summary.json (but the wall-time keys)
"$app" "$prm" "${small[@]}" --set "Model/Model=pure DEM" --set "Run/Sliding distance=3e-6" \
  --set "Output/Checkpoint interval=1e-6" --set "Output/Directory=$out/ended" > "$out/ended.log"
cp "$out/ended/summary.json" "$out/ended_summary.json"
"$app" --restart "$prm" "${small[@]}" --set "Model/Model=pure DEM" --set "Run/Sliding distance=3e-6" \
  --set "Output/Checkpoint interval=1e-6" --set "Output/Directory=$out/ended" >> "$out/ended.log"
strip() { grep -vE '"(wall_s|element_steps_per_s|time_share_[a-z]*)"' "$1"; }
diff <(strip "$out/ended_summary.json") <(strip "$out/ended/summary.json") ||
  { echo "the summary after a restart from the end differs"; exit 1; }
[ "$(grep -c 'checkpoint at' "$out/ended.log")" -eq 3 ] ||
  { echo "expected 3 checkpoints (1, 2, 3 um) and none after the restart:"; grep 'checkpoint at' "$out/ended.log"; exit 1; }
echo "restart from the end of a run: the same summary.json, no extra checkpoint"
# refused: another physical parameter; no checkpoint
set +e
msg=$("$app" --restart "$prm" "${small[@]}" --set "Model/Model=pure DEM" --set "DEM/Time step factor=0.19" \
  --set "Output/Directory=$out/cut_pure_DEM" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && grep -q "DEM/Time step factor = 0.2', this run 'DEM/Time step factor = 0.19" <<<"$msg" ||
  { echo "a restart with another time step was not refused as expected (exit $rc): $msg"; exit 1; }
set +e
msg=$("$app" --restart "$prm" "${small[@]}" --set "Output/Directory=$out/none" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && grep -q "no checkpoint" <<<"$msg" || { echo "no checkpoint: not refused (exit $rc): $msg"; exit 1; }
echo "restart: refused with another time step and without a checkpoint"
