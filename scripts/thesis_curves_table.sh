#!/usr/bin/env bash
# Prints, as a Markdown table, our single-wheel drawbar pull beside the
# thesis's fitted F_D-vs-F_n polynomials (data/curves/: soil B at 50 % slip
# under Table 4.12, soil A at 60 % slip in Section 4.12.2), passes 1-3, at
# F_n = 100..500 N, for three readings of the model:
#   rear    - Wong-Reece rear region, moduli follow density (the default)
#   literal - Eq. 3.11 as printed (no rear region)
#   c,K     - rear region, multipass compaction of c and K only
# Needs a built tree (scripts/build.sh). Reproduces the table of the README.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/release/bin
[ -x "$BIN/single_wheel" ] || { echo "thesis_curves_table: $BIN/single_wheel not found; run scripts/build.sh first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for soil in A B; do
  cp "data/soils/$soil.toml" "$tmp/$soil.toml"
  { cat "data/soils/$soil.toml"; printf '\n[multipass]\nmoduli_follow_density = false\n'; } > "$tmp/${soil}_cK.toml"
done
run() {  # soil slip model soilfile tag
  "$BIN/single_wheel" --soil "$4" --radius 0.175 --width 0.15 --slip "$2" \
    --load 100,200,300,400,500 --passes 3 --model "$3" | awk -F, -v tag="$5" -v soil="$1" \
    'NR > 1 { printf "%s,%s,%s,%s,%s\n", soil, tag, $1, $3, $6 }'
}
{
  for case in "B 0.5 thesis_soilB_slip50" "A 0.6 thesis_soilA_slip60"; do
    set -- $case
    run "$1" "$2" wong-reece "$tmp/$1.toml" rear
    run "$1" "$2" literal "$tmp/$1.toml" literal
    run "$1" "$2" wong-reece "$tmp/$1_cK.toml" cK
    grep -v '^#' "data/curves/$3.csv" | awk -F, -v soil="$1" 'NR > 1 {
      for (w = 100; w <= 500; w += 100) printf "%s,thesis,%d,%d,%.6f\n", soil, NR - 1, w, $3 + $4 * w + $5 * w * w }'
  done
} > "$tmp/all.csv"
awk -F, '
  { v[$1 "," $2 "," $3 "," $4] = $5; soils[$1] = 1 }
  END {
    print "| soil, slip | pass | F_n [N] | thesis F_D [N] | rear (default) | literal | c,K only |"
    print "|---|---|---|---|---|---|---|"
    n = split("B A", order, " ")
    for (s = 1; s <= n; ++s) for (p = 1; p <= 3; ++p) for (w = 100; w <= 500; w += 100) {
      k = order[s] "," "%s" "," p "," w
      t = v[sprintf(k, "thesis")]
      printf "| %s | %d | %d | %.1f |", order[s] == "B" ? "B, 50 %" : "A, 60 %", p, w, t
      split("rear literal cK", m, " ")
      for (j = 1; j <= 3; ++j) { x = v[sprintf(k, m[j])]; printf " %.1f (%+.1f%%) |", x, 100 * (x - t) / t }
      printf "\n"
      for (j = 1; j <= 3; ++j) { d = v[sprintf(k, m[j])] - t; if (d < 0) d = -d; if (d > worst[j]) worst[j] = d }
    }
    printf "\nworst |difference|: rear %.2f N, literal %.2f N, c,K only %.2f N\n", worst[1], worst[2], worst[3]
  }' "$tmp/all.csv"
