#!/usr/bin/env bash
# `facecap decode` against OpenCV's own Gray-code decoding, as whole processes, on the real
# procam-graycode capture_0 (docs/development.md, "Benchmarks"; figures in docs/accuracy.md).
#
#   bench/decode_vs_opencv.sh [BUILD_DIR]
#
# Runs BUILD_DIR/facecap decode (reading the 42 frames, decoding, writing its three maps) and
# BUILD_DIR/bench/opencv_graycode_decode (cv::imread of the frames, then getProjPixel per lit
# pixel) alternating, the order flipped every round so that a drift of the machine's speed weighs
# on both alike, and prints each one's median wall time and the ratio facecap / OpenCV (goal at
# most 0.5). Build both first: ninja -C BUILD_DIR facecap opencv_graycode_decode.
#
# Environment: DECODE_BENCH_RUNS (rounds, default 5), FACECAP_SHARED_DATA (the shared data folder;
# default: the one BUILD_DIR was configured with, else ../shared/data beside the source tree).
# Wall times mean something only on an idle machine: the load average is printed before and after.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
runs=${DECODE_BENCH_RUNS:-5}
shared=${FACECAP_SHARED_DATA:-$(cmake -L -N "$build" 2>/dev/null | sed -n 's/^FACECAP_SHARED_DATA:PATH=//p' || true)}
[[ -n "$shared" ]] || shared=$root/../shared/data
capture=$shared/structured_light/procam-graycode/capture_0
facecap=$build/facecap
opencv=$build/bench/opencv_graycode_decode

for program in "$facecap" "$opencv"; do
  [[ -x "$program" ]] || { echo "decode_vs_opencv: $program: not built (ninja -C $build facecap opencv_graycode_decode)" >&2; exit 2; }
done
[[ -d "$capture" ]] || { echo "decode_vs_opencv: $capture: no such folder (the shared data)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/facecap-decode-bench.XXXXXX")
trap 'rm -rf "$out"' EXIT

# Wall nanoseconds of one run of a command; its standard output goes to $out/SIDE.txt.
wall() {
  local side=$1
  shift
  local start
  start=$(date +%s%N)
  "$@" >"$out/$side.txt"
  echo $(($(date +%s%N) - start))
}

echo "decode_vs_opencv: $capture, $runs rounds; load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
facecap_times=() opencv_times=()
for ((round = 1; round <= runs; ++round)); do
  order=(facecap opencv)
  ((round % 2 == 1)) || order=(opencv facecap)
  for side in "${order[@]}"; do
    if [[ $side == facecap ]]; then
      facecap_times+=("$(wall facecap "$facecap" --json decode --patterns "$capture" --projector 1024x768 --out "$out/maps")")
    else
      opencv_times+=("$(wall opencv "$opencv" "$capture" 1024 768)")
    fi
  done
done
echo "decode_vs_opencv: load average after $(cut -d' ' -f1-3 /proc/loadavg)" >&2

python3 - "$out" "${facecap_times[*]}" "${opencv_times[*]}" <<'PY'
import json, statistics, sys

out = sys.argv[1]
ours, theirs = ([int(t) / 1e9 for t in arg.split()] for arg in sys.argv[2:4])
facecap_pixels = json.load(open(f"{out}/facecap.txt"))["decoded_pixels"]
opencv_pixels = int(open(f"{out}/opencv.txt").read())
f, o = statistics.median(ours), statistics.median(theirs)
print(f"facecap decode           median {f:.3f} s of {len(ours)} runs ({', '.join(f'{t:.3f}' for t in ours)}); {facecap_pixels} pixels decoded")
print(f"OpenCV imread+getProjPixel median {o:.3f} s of {len(theirs)} runs ({', '.join(f'{t:.3f}' for t in theirs)}); {opencv_pixels} pixels decoded")
print(f"ratio facecap / OpenCV   {f / o:.3f} (goal <= 0.5)")
PY
