#!/usr/bin/env bash
# The main job on the built-in default scene (see README): the quick sliding scene
# (parameters/slide_quick.prm), coupled (DEM layers on FE blocks), plane stress.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/setup.sh"
cd "$here"
exec build/apps/coupled_slide --set "Output/Directory=output/default" parameters/slide_quick.prm
