#!/usr/bin/env bash
# Regenerates the README's "Chapter 4 reproduced" table: the block between the
# lines `<!-- chapter4-table -->` and `<!-- /chapter4-table -->` is replaced by
# what `chapter4_table RESULTS_DIR` prints (one Markdown table from every
# RESULTS_DIR/<study>/thesis_comparison.csv). The two marker lines stay.
#
#   scripts/update_chapter4_table.sh [RESULTS_DIR [README]]
#     RESULTS_DIR  default results/ of the source tree
#     README       default README.md of the source tree
#     CHAPTER4_TABLE (environment) the tool, default build/release/bin/chapter4_table
#
# Atomic: the new README is written to a temporary file beside it and renamed
# over it; on any error (tool missing or failing, markers missing, repeated or
# in the wrong order) the README is left as it was and the exit status is 2
# (1 when the tool itself fails on a computation), with one line on stderr.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
results="${1:-$root/results}"
readme="${2:-$root/README.md}"
tool="${CHAPTER4_TABLE:-$root/build/release/bin/chapter4_table}"
begin='<!-- chapter4-table -->'
end='<!-- /chapter4-table -->'

fail() { echo "update_chapter4_table: error: $*" >&2; exit 2; }
[ -f "$readme" ] || fail "$readme: no such file"
[ -x "$tool" ] || fail "$tool: not built (cmake --build --preset release --target chapter4_table)"
nb=$(grep -c -x -F -- "$begin" "$readme" || true)
ne=$(grep -c -x -F -- "$end" "$readme" || true)
[ "$nb" = 1 ] && [ "$ne" = 1 ] || fail "$readme: needs exactly one line '$begin' and one '$end' (found $nb and $ne)"
lb=$(grep -n -x -F -- "$begin" "$readme" | cut -d: -f1)
le=$(grep -n -x -F -- "$end" "$readme" | cut -d: -f1)
[ "$lb" -lt "$le" ] || fail "$readme: '$end' comes before '$begin'"

dir="$(dirname "$readme")"
table="$(mktemp "$dir/.chapter4-table.XXXXXX")"
tmp="$(mktemp "$dir/.README.chapter4.XXXXXX")"
trap 'rm -f "$table" "$tmp"' EXIT
status=0
"$tool" "$results" >"$table" || status=$?
[ "$status" = 0 ] || exit "$status"   # the tool printed its one line
awk -v begin="$begin" -v end="$end" -v table="$table" '
  $0 == begin { print; while ((getline line < table) > 0) print line; skip = 1; next }
  $0 == end   { skip = 0 }
  !skip       { print }' "$readme" >"$tmp"
chmod --reference="$readme" "$tmp"
mv -f "$tmp" "$readme"
