#!/usr/bin/env bash
# Compiler launcher that logs the CPU time of every compile and link (issue 18):
#   cmake -S . -B build/timing -DCMAKE_BUILD_TYPE=Release \
#     -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/scripts/compile_time_launcher.sh \
#     -DCMAKE_CXX_LINKER_LAUNCHER=$PWD/scripts/compile_time_launcher.sh
#   CCACHE_DISABLE=1 cmake --build build/timing -j2
#   sort -rn build/timing/compile_times.log | head -15
# Each line: "<user+sys CPU s> <wall s> <output file>". CPU time, because on a
# shared machine wall time mostly measures the other jobs.
set -u
out=""
prev=""
for a in "$@"; do
  if [ "$prev" = "-o" ]; then out="$a"; fi
  prev="$a"
done
log=${ROVER_COMPILE_TIME_LOG:-$(dirname "$0")/../build/timing/compile_times.log}
t=$(mktemp)
/usr/bin/time -f "%U %S %e" -o "$t" "$@"
rc=$?
read -r u s e < <(tail -n 1 "$t")
rm -f "$t"
mkdir -p "$(dirname "$log")"
echo "$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }') $e $PWD/$out" >> "$log"
exit $rc
