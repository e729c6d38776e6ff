#!/usr/bin/env bash
# README command 1: set up, build (Release) and run the headline studies on the
# shipped default data, writing under results/ and printing a short summary.
# About half a minute on two cores once built.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh >/dev/null
BIN=build/release/bin
OUT=results
mkdir -p "$OUT"

section() { printf '\n== %s\n' "$1"; }
# Runs a study quietly and keeps its own summary lines (printed by the study).
study() { "$BIN/$1" --out "$OUT/$1" "${@:2}"; }

section "Single-wheel test bed (Section 4.3.1): RCP wheel r = 0.175 m, b = 0.15 m, Wong-Reece rear region"
mkdir -p "$OUT/single_wheel"
for soil in A B; do
  "$BIN/single_wheel" --soil "data/soils/$soil.toml" --radius 0.175 --width 0.15 \
    --slip 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9 --load 50,100,150,200,250,300,350,400,450,500,550,600 \
    --out "$OUT/single_wheel/$soil.csv"
  awk -F, -v soil=$soil 'NR > 1 {
      if ($2 == 0.5 && $3 == 300) { fd = $6; z = $4 }
      if ($6 > best) { best = $6; bs = $2; bl = $3 } }
    END { printf "   soil %s: F_D = %.1f N and sinkage %.1f mm at 300 N / 50%% slip; largest F_D %.1f N (slip %s, %s N)\n",
          soil, fd, 1000 * z, best, bs, bl }' "$OUT/single_wheel/$soil.csv"
done

section "F_D vs F_n curves, soils A and B (Figs. 4.3, 4.4)"
study fd_vs_fn --quiet
echo "   plots: $OUT/fd_vs_fn/fd_vs_fn_A.png, fd_vs_fn_B.png"

section "Multipass effect on a single wheel, dynamic test bed (Fig. 4.47)"
study multipass_fig447 --quiet
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  $col["slip"] == 0.5 { printf "   %-20s F_D = %6.1f N, sinkage %.1f mm at 50%% slip (quasi-static: %.1f N)\n",
    $col["case"], $col["drawbar_pull_N"], 1000 * $col["sinkage_m"], $col["quasi_static_drawbar_pull_N"] }' \
  "$OUT/multipass_fig447/results.csv"

section "Optimum load distribution with multipass (Section 4.12, Tables 4.12-4.13, Figs. 4.48-4.49)"
study multipass_optimum 2>/dev/null | grep -v "points (" | sed "s/^/   /" || true

section "Soil identification from drawbar-pull data (Appendix A; synthetic data from Table A.1)"
"$BIN/identify_soil" --csv data/experiments/synthetic_tableA1_rcp.csv --prior data/soils/B.toml \
  --fit k_phi,K --out "$OUT/identify_soil" | sed 's/^/   /'

section "Observative vs predictive models (Chapter 3): Spearman rank correlation per soil"
for s in alpha_sweep radius_sweep com_sweep; do
  study $s --quiet
  awk -F, -v s=$s 'NR > 1 { key = $2; n[key]++; if (!(key in lo) || $6 < lo[key]) lo[key] = $6; if (!(key in hi) || $6 > hi[key]) hi[key] = $6 }
    END { for (k in n) printf "   %-13s %-45s %6.3f .. %6.3f over %d soils\n", s, k, lo[k], hi[k], n[k] }' \
    "$OUT/$s/trend_agreement.csv" | sort
done
study juno_configurations --quiet
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  NR == 2 { printf "   Juno (Section 3.5): front-rear normal-force difference A %.1f N, B %.1f N: the observative model ranks %s\n",
    $col["normal_difference_A_N"], $col["normal_difference_B_N"], $col["observative_ranks_B_above_A"] == 1 ? "B above A (as measured: ~290 vs ~340 N)" : "A above B" }
  { total++; b += $col["predictive_ranks_B_above_A"] }
  END { printf "   predictive drawbar pull ranks B above A in %d of %d (soil, slip) cases\n", b, total }' \
  "$OUT/juno_configurations/ranking.csv"
for s in alpha_optimum com_optimum; do study $s --quiet; done
echo "   NLopt optima: $OUT/alpha_optimum/results.csv, $OUT/com_optimum/results.csv"

section "Bogie actuators: sub-mechanism and 0.3 m step climb (Section 4.6.5, Figs. 4.21-4.26, Tables 4.2-4.3)"
study actuator_design 2>/dev/null | sed "s/^/   /"

section "The RCP in 3-D on soft soil (Sections 4.5-4.6): slip vs NFD, max slope vs NFD, design optimum"
study nfd_slope_slip --quiet
study max_slope_vs_nfd --quiet
# Bogie torque during the motion (Sections 4.7-4.9), shortened: full runs at the defaults take 3-16 s CPU.
study bogie_torque_slopes --quiet --set duration=5 --set stage_starts=0,1.5,3 --set ramp=0.5 \
  --set constant_duration=2.5 --set history_interval=0.1
study online_actuation --quiet --set duration=6 --set stage_starts=0,2,4 --set ramp=0.5 --set history_interval=0.1
study dbp_experiments --quiet --set duration=6 --set step_times=2,4 --set history_interval=0.1
study rcp_design_optimum --quiet --set dynamic_slope_tolerance_deg=0.6
echo "   rcp_design_optimum: $(grep -o '"max_slope_deg": [0-9.]*' "$OUT/rcp_design_optimum/best.json" | head -1) (quasi-static; thesis CoM forward + 60 N m: 14.5 deg)"
# Issue 16: the Chapter 3 one-variable studies on the RCP (3 models, trend agreement), fast grids.
study rcp_com_sweep --quiet --set values=-0.525,-0.2,0,0.1 --set dynamic_points=2
study rcp_radius_sweep --quiet --set values=0.16,0.2,0.25,0.3 --set dynamic_points=2
study rcp_alpha_sweep --quiet --set values=1,1.26,1.587,2 --set dynamic_points=2
for s in rcp_com_sweep rcp_radius_sweep rcp_alpha_sweep; do
  echo "   $s: $(awk -F, 'NR > 1 && $5 != "" { n++; if ($7 == 1) a++ } END { printf "%d of %d trend pairs with the expected sign", a, n }' "$OUT/$s/trend_agreement.csv")"
done
# Section 4.10 (Figs. 4.35, 4.36) and Section 4.12.2 on the rover (Fig. 4.49a), quasi-static variants (about a
# second each); the dynamic reference runs: each study at its defaults (README, "Chapter 4 reproduced").
study kphi_effect --quiet --set model=quasi_static
study payload_effect --quiet --set model=quasi_static
study multipass_rover --quiet --set dynamic=0
echo "   kphi_effect, payload_effect, multipass_rover: quasi-static variants (dynamic: run each at its defaults)"
echo "   (calibrate_rcp, 25 min, is not part of the main job: build/release/bin/calibrate_rcp)"
study step_climbing --quiet --set bogie_torques=0,15,30 --set dynamic_required=1 --set required_tolerance=2
echo "   step_climbing (Section 4.11, quasi-static and dynamic 3-D, rigid step with the corner pin; T_g 0, 15, 30 N m, front-climb T_max only: defaults for all): $OUT/step_climbing/t_max_vs_tg.png"

section "Beyond the thesis (issue 17): the multipass optimum as a design; Fig. 4.20 under the identified soil's uncertainty"
study multipass_realized 2>/dev/null | grep -v "points (" | sed "s/^/   /" || true
# The soils of the fit above (its covariance matrix), 16 of them, the two Fig. 4.20 designs only.
study uncertain_design --set fit="$OUT/identify_soil" --set samples=16 --set candidates=0 2>/dev/null |
  grep -v "points (" | sed "s/^/   /" || true

section "Chapter 4 reproduced: every thesis_comparison.csv in one table"
# The main job leaves the source tree alone: the table goes to the results;
# scripts/update_chapter4_table.sh results README.md puts it into the README.
"$BIN/chapter4_table" "$OUT" > "$OUT/chapter4_table.md.tmp" && mv "$OUT/chapter4_table.md.tmp" "$OUT/chapter4_table.md"
echo "   $OUT/chapter4_table.md ($(($(wc -l < "$OUT/chapter4_table.md") - 2)) rows); the soft-soil RCP rows:"
grep -E '^\| `(nfd_slope_slip|max_slope_vs_nfd|kphi_effect|payload_effect|multipass_rover|rcp_design_optimum)`' "$OUT/chapter4_table.md" | cut -d'|' -f2-7 | sed 's/^/   /' || true

section "Browsable report"
"$BIN/studies" report "$OUT" | sed 's/^/   /'

printf '\nAll results under %s/ (results.csv, meta.json and plots per study); open %s/index.html in a browser.\n' "$OUT" "$OUT"
