#!/usr/bin/env bash
# Wall time of three virtual-rig sessions built by `facecap batch submit --local --jobs 2` against
# three `facecap build` runs one after the other (docs/cluster.md). Usage:
#   bench/batch_local.sh [BUILD_DIR] [SIZE]     (defaults: build, 320x256)
# The sessions (the quick plan's takes) are rendered once into a temporary folder first, and not
# timed. Wall time: run it on an idle machine (it prints the load average before and after).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
facecap=$(realpath "${1:-$root/build}")/facecap
size=${2:-320x256}
work=$(mktemp -d "${TMPDIR:-/tmp}/facecap-batch-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

for seed in 1 2 3; do
  "$facecap" -q sim session --out "$work/sessions/vr$seed" --size "$size" --seed "$seed" \
    --takes neutral,brow_raise,mouth_open_wide,eyes_close >/dev/null
  echo "$work/sessions/vr$seed" >> "$work/sessions.txt"
done

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$EPOCHREALTIME
for seed in 1 2 3; do
  "$facecap" -q build --session "$work/sessions/vr$seed" --out "$work/sequential/vr$seed" >/dev/null
done
sequential=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN {print b - a}')

start=$EPOCHREALTIME
"$facecap" -q batch submit --local --jobs 2 --sessions "$work/sessions.txt" --out "$work/batch" >/dev/null
batch=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN {print b - a}')
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

printf 'three sessions at %s: sequential facecap build %.1f s, batch --local --jobs 2 %.1f s, ratio %.2f\n' \
  "$size" "$sequential" "$batch" "$(awk -v a="$batch" -v b="$sequential" 'BEGIN {print a / b}')"
