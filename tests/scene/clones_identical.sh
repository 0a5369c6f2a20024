#!/usr/bin/env bash
# clones_identical.sh BENCH BENCH_NOCLONES: a small plastic lattice (48 x 48, 30 steps,
# plane stress and plane strain) stepped by the DEM with its vectorized loops'
# AVX-512 / AVX2 clones (the one this CPU dispatches to) and by the plain x86-64 build
# must end in the same state, bit for bit (the benchmark's FNV hash of positions,
# velocities, stresses, side values and plastic work). On a CPU without AVX2 both
# run the same code and the test says so.
set -euo pipefail
a=$("$1" 48 30)
b=$("$2" 48 30)
echo "with clones:    $a"
echo "without clones: $b"
flags=$(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null || true)
case " $flags " in
  *" avx512f "*) echo "this CPU runs the avx512f clones" ;;
  *" avx2 "*) echo "this CPU runs the avx2 clones" ;;
  *) echo "this CPU has no AVX2: both runs use the plain x86-64 code (nothing compared)" ;;
esac
ha=$(echo "$a" | sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p')
hb=$(echo "$b" | sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p')
if [ "$(echo "$ha" | wc -l)" -ne 2 ] || [ "$ha" != "$hb" ]; then
  echo "FAIL: the state hashes differ (or are missing)"
  exit 1
fi
echo "the same state hashes: $(echo $ha)"
