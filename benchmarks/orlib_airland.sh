#!/usr/bin/env bash
# OR-Library aircraft-landing benchmark (Beasley's OR-Library airland1..13), weighted-deviation objective,
# 1, 2 and 3 pads; exact solver cost, proven bound, gap and time beside the published values.
# Writes benchmarks/results/orlib_airland.md.
#   benchmarks/orlib_airland.sh [DIR] [extra orlib_bench options, e.g. --instances 1,2,3 --time-limit-small 30]
#   DIR: a directory with the OR-Library files airland1.txt .. airland13.txt (the repository carries
#   airland1, 4, 5 and 8 in src/uam_scheduler/test/data/); give it explicitly.
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
[[ $# -gt 0 ]] || { echo "usage: benchmarks/orlib_airland.sh DIR [orlib_bench options] (DIR: the OR-Library airland1..13 files)" >&2; exit 2; }
dir="$1"
shift
source "$here/find_binary.sh"
bin="$(find_binary uam_scheduler orlib_bench "${ORLIB_BENCH_BIN:-}")" || exit 1
mkdir -p "$here/results"
"$bin" "$dir" --published "$here/orlib_airland_published.csv" --out "$here/results/orlib_airland.md" \
  --time-limit-small 60 --time-limit-large 10 "$@"
echo "wrote $here/results/orlib_airland.md"
