#!/usr/bin/env bash
# csv_close.sh A.csv B.csv TOL: the two tables have the same rows, and every
# number of B is within TOL x (the largest |value| of its column in A) of A's.
# Prints the largest difference found; exit 1 if a table is short or a number is off.
set -euo pipefail
awk -F, -v tol="$3" '
  FNR == 1 { next }
  NR == FNR { for (i = 1; i <= NF; ++i) { a[FNR, i] = $i; v = ($i < 0 ? -$i : $i) + 0; if (v > m[i]) m[i] = v }
              n = FNR; next }
  { rows++
    for (i = 1; i <= NF; ++i) {
      if ($i !~ /^[-+0-9.eE]+$/) { if ($i != a[FNR, i]) { bad = 1 }; continue }
      d = a[FNR, i] - $i; if (d < 0) d = -d
      r = (m[i] > 0 ? d / m[i] : d); if (r > worst) { worst = r; col = i; row = FNR }
    } }
  END { printf "%d rows, largest difference %.3g of its column'"'"'s largest value (column %d, row %d)\n", rows, worst, col, row
        if (rows != n - 1 || worst > tol || bad) exit 1 }' "$1" "$2"
