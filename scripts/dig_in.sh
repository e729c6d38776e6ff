#!/bin/bash
# Reproduces the numbers of docs/dig_in.md (the RCP's "dig-in" state on the
# k_phi = 820 kN/m^3 soils). Needs build/release/bin/rover_sim (and, for part 4,
# the engine libraries of build/release) and jq. Writes into a temporary
# directory only; about a minute of CPU.
#   scripts/dig_in.sh [part ...]   parts: dynamic qs band fromqs wheel (default: all)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SIM=$ROOT/build/release/bin/rover_sim
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
RCP=$ROOT/data/rovers/rcp.toml
CASE1=$ROOT/data/soils/table4_4_case1.toml   # Table 4.4 case 1: soil A with k_phi 820, on 9 deg
parts=${*:-dynamic qs band fromqs wheel}

# One dynamic run of case 1 (5 s, like bogie_torque_slopes' case1_T0): rover
# slip and, per starboard wheel (front, middle, rear), slip / sinkage / F_n.
dyn() {
  local tag=$1; shift
  "$SIM" --rover "${ROVER:-$RCP}" --soil "${SOIL:-$CASE1}" --terrain "${TERRAIN:-slope:9}" --duration "${DUR:-5}" \
    "$@" --out "$TMP/$tag" >/dev/null 2>&1
  jq -r --arg t "$tag" '[$t, (.slip|tostring), (.steady_state.reached|tostring)] + [.wheels[] | select(.name|test("starboard")) |
      "\(.name|split("_")[1]) \(.slip*1e4|round/1e4) \(.sinkage_m*1e4|round/10)mm \(.normal_force_N|round)N \(.motor_torque_Nm*10|round/10)Nm pass \(.pass)"] | join("  ")' \
    "$TMP/$tag/summary.json"
}

if [[ $parts == *dynamic* ]]; then
  echo "== dynamic runs, case 1 (tag, rover slip, steady, per wheel: slip sinkage F_n motor torque pass)"
  dyn base
  dyn start_qs --start quasi-static
  dyn step_0.5ms --step 5e-4
  dyn step_2ms --step 2e-3
  dyn settle_1s --settle 1.0
  dyn c_z_3000 --damping 3000
  for e in 2e-4 5e-4 2e-3 5e-3; do dyn "v_eps_$e" --speed-regularization $e; done
  cp "$CASE1" "$TMP/no_multipass.toml"
  printf '\n[multipass]\nk1 = 0.1178\nk2 = 0.0\nk3 = 0.0\n' >>"$TMP/no_multipass.toml"
  SOIL=$TMP/no_multipass.toml dyn no_multipass
  # The wheel rate ramped from 0 to 0.4 rad/s over 1 s instead of stepped at
  # t = 0 (a copy of rcp.toml next to a link to data/soils, for its soil path).
  mkdir -p "$TMP/data/rovers" && ln -s "$ROOT/data/soils" "$TMP/data/soils"
  sed 's|^omega = 0.4 .*|omega = 0.4\nshape = { type = "ramp", t0 = 0.0, t1 = 1.0 }|' "$RCP" >"$TMP/data/rovers/rcp_ramp.toml"
  ROVER=$TMP/data/rovers/rcp_ramp.toml DUR=8 dyn motor_ramp_1s
  echo "== kphi_effect slope 3 (8.7 deg, k_phi 820), payload at x = 0.1 m, no bogie torque, 4 s"
  SOIL=$ROOT/data/soils/table4_8_slope3.toml TERRAIN=slope:8.7 DUR=4 dyn kphi_s3_x0.1 --set payload_x_m=0.1
  SOIL=$ROOT/data/soils/table4_8_slope3.toml TERRAIN=slope:8.7 DUR=6 ROVER=$TMP/data/rovers/rcp_ramp.toml \
    dyn kphi_s3_x0.1_ramp --set payload_x_m=0.1
fi

if [[ $parts == *qs* ]]; then
  echo "== quasi-static, case 1: free V (the solver's root), then the net force along the travel at prescribed V"
  "$SIM" --rover "$RCP" --soil "$CASE1" --terrain slope:9 --quasi-static --out "$TMP/qs" >/dev/null
  jq -r '"free: slip \(.slip)  V \(.quasi_static.body_speed_m_s) m/s"' "$TMP/qs/summary.json"
  echo "V_m_s slip push_needed_N (> 0: the rover cannot hold V) | drawbar pull front middle rear [N] | sinkage front middle rear [mm]"
  for V in 0.06 0.05 0.0472 0.045 0.04 0.035 0.03 0.025 0.0206 0.02 0.015 0.01 0.005 0.002 0.001 0.0009 0.00081 0.0008 0.0007 0.0005; do
    "$SIM" --rover "$RCP" --soil "$CASE1" --terrain slope:9 --quasi-static --body-velocity $V ${QSX:-} --out "$TMP/qsv" >/dev/null 2>&1 || { echo "$V no solution"; continue; }
    jq -r --arg V $V '"\($V) \(.slip*1e4|round/1e4) \(-.drawbar_pull_N*100|round/100) | \([.wheels[0,1,4].drawbar_pull_N*10|round/10]|join(" ")) | \([.wheels[0,1,4].sinkage_m*1e4|round/10]|join(" "))"' "$TMP/qsv/summary.json"
  done
fi

if [[ $parts == *band* ]]; then
  echo "== the stall root moves with v_eps: push needed at V / v_eps = 1.0, 0.9, 0.8, 0.7"
  for e in 5e-4 2e-3 5e-3; do
    line="v_eps $e:"
    for f in 1.0 0.9 0.8 0.7; do
      V=$(awk -v e=$e -v f=$f 'BEGIN{printf "%.6g", e*f}')
      "$SIM" --rover "$RCP" --soil "$CASE1" --terrain slope:9 --quasi-static --body-velocity $V --speed-regularization $e --out "$TMP/qsb" >/dev/null 2>&1
      line+=" $(jq -r '(-.drawbar_pull_N*10|round/10)' "$TMP/qsb/summary.json")"
    done
    echo "$line"
  done
fi

# The diagnostic that starts a run from a quasi-static state (not in the CMake build).
build_from_qs() {
  local L=$ROOT/build/release/engine
  g++ -std=c++20 -O2 -I"$ROOT/engine/include" -I/usr/include/eigen3 "$ROOT/scripts/dig_in_from_qs.cpp" -o "$TMP/from_qs" \
    "$L/librover_rovers.a" "$L/librover_wheelsoil.a" "$L/librover_multibody.a" "$L/librover_terramechanics.a" \
    "$L/librover_terrain.a" "$L/librover_core.a" -ltomlplusplus -fopenmp
}

if [[ $parts == *fromqs* ]]; then
  echo "== dynamic runs started from quasi-static states (scripts/dig_in_from_qs.cpp)"
  build_from_qs
  for V in 0 0.022 0.019 0.000807; do
    echo "-- case 1, V_pose $V"
    "$TMP/from_qs" "$RCP" "$CASE1" 9 $V 6 | awk 'NR <= 3 || NR % 8 == 2'
  done
fi

if [[ $parts == *wheel* ]]; then
  echo "== one wheel in the low-speed band (case 1 soil, sinkage 64 mm: a middle wheel at the stall)"
  build_from_qs
  "$TMP/from_qs" --wheel "$CASE1" 0.064
fi
