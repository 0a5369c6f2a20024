# Sourced by the restart tests. stop_and_continue LOG LAUNCH... -- ARGS...:
# runs "LAUNCH ARGS" under a 0.5 s wall-time limit (exit 3: stopped with a
# checkpoint), then "LAUNCH --restart ARGS" until the run ends (at most 100
# times); all output goes to LOG. Sets rc (the last exit code) and stops (the
# number of restarts).
stop_and_continue() {
  local log=$1; shift
  local launch=()
  while [ "$1" != "--" ]; do launch+=("$1"); shift; done
  shift
  set +e
  "${launch[@]}" "$@" --set "Run/Wall time limit=0.5" > "$log"
  rc=$?
  stops=0
  while [ $rc -eq 3 ] && [ $stops -lt 100 ]; do
    stops=$((stops + 1))
    "${launch[@]}" --restart "$@" --set "Run/Wall time limit=0.5" >> "$log"
    rc=$?
  done
  set -e
}
