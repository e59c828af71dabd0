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
# Also prints each one's median CPU time (user + system), which a busy machine stretches less.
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

python3 - "$facecap" "$opencv" "$capture" "$out" "$runs" <<'PY'
import json, resource, statistics, subprocess, sys, time

facecap, opencv, capture, out, runs = sys.argv[1:5] + [int(sys.argv[5])]
commands = {
    "facecap": [facecap, "--json", "decode", "--patterns", capture, "--projector", "1024x768", "--out", f"{out}/maps"],
    "opencv": [opencv, capture, "1024", "768"],
}

def run(side):
    """Wall and CPU (user + system) seconds of one run, and its standard output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(commands[side], stdout=subprocess.PIPE, check=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, done.stdout

def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])

print(f"decode_vs_opencv: {capture}, {runs} rounds; load average before {load()}", file=sys.stderr)
walls, cpus, stdout = {"facecap": [], "opencv": []}, {"facecap": [], "opencv": []}, {}
for round in range(runs):
    # The order flips every round, so that a drift of the machine's speed weighs on both alike.
    for side in ("facecap", "opencv") if round % 2 == 0 else ("opencv", "facecap"):
        wall, cpu, stdout[side] = run(side)
        walls[side].append(wall)
        cpus[side].append(cpu)
print(f"decode_vs_opencv: load average after {load()}", file=sys.stderr)

pixels = {"facecap": json.loads(stdout["facecap"])["decoded_pixels"], "opencv": int(stdout["opencv"])}
names = {"facecap": "facecap decode", "opencv": "OpenCV imread + getProjPixel"}
for side in ("facecap", "opencv"):
    runs_text = ", ".join(f"{t:.3f}" for t in walls[side])
    print(f"{names[side]:<29} median wall {statistics.median(walls[side]):.3f} s ({runs_text}), "
          f"CPU {statistics.median(cpus[side]):.3f} s; {pixels[side]} pixels decoded")
ratio = statistics.median(walls["facecap"]) / statistics.median(walls["opencv"])
print(f"ratio facecap / OpenCV, median wall times: {ratio:.3f} (goal <= 0.5)")
PY
