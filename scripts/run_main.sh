#!/usr/bin/env bash
# The main job on the built-in default scene (see README).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/setup.sh"
cd "$here"
exec build/apps/specimen_test --set "Output/Directory=output/default" parameters/specimen_tension.prm
