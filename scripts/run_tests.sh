#!/usr/bin/env bash
# Installs, configures, builds and runs every test (see README).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j 2 "$@"
