#!/usr/bin/env bash
# README command 1: set up, build (Release) and run the headline studies on the
# shipped default data, writing under results/ and printing a short summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh >/dev/null
BIN=build/release/bin
mkdir -p results/single_wheel

echo "== Single-wheel test bed (Section 4.3.1): RCP wheel r = 0.175 m, b = 0.15 m, Wong-Reece rear region"
for soil in A B; do
  $BIN/single_wheel --soil data/soils/$soil.toml --radius 0.175 --width 0.15 \
    --slip 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9 --load 50,100,150,200,250,300,350,400,450,500,550,600 \
    --out results/single_wheel/$soil.csv
  awk -F, -v soil=$soil 'NR > 1 {
      if ($2 == 0.5 && $3 == 300) { fd = $6; z = $4 }
      if ($6 > best) { best = $6; bs = $2; bl = $3 } }
    END { printf "   soil %s: F_D = %.1f N, sinkage %.1f mm at 300 N / 50%% slip; largest F_D %.1f N (slip %s, load %s N)\n",
          soil, fd, 1000 * z, best, bs, bl }' results/single_wheel/$soil.csv
done
echo "   curves: results/single_wheel/{A,B}.csv"
