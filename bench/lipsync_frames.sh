#!/usr/bin/env bash
# The talking face's frame rate on the model `facecap speak` renders: a model `facecap build` made
# from the virtual rig's default session (27 takes, the fifteen visemes among them), then
# bench_lipsync's frame benchmarks on it and on the ground-truth model. Goal: at least 60 frames/s
# at 512x512 on one core (the benchmark pins OpenCV to one thread). Not a test: nothing is asserted.
#   bench/lipsync_frames.sh [MODEL_DIR]
# MODEL_DIR is built once when it holds no model (a 640x512 session: about 3 minutes on 2 cores)
# and reused. Timings mean something only on an otherwise idle machine; uptime is printed with them.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
facecap="$root/build/facecap"
bench="$root/build/bench/bench_lipsync"
model=${1:-"$root/build/bench-speech-model"}
for tool in "$facecap" "$bench"; do
  [[ -x $tool ]] || { echo "$tool is not built (scripts/build.sh)" >&2; exit 2; }
done
if [[ ! -f $model/model.json ]]; then
  session=$(mktemp -d)
  trap 'rm -rf "$session"' EXIT
  echo "building a model from a 640x512 virtual-rig session into $model" >&2
  "$facecap" sim session --out "$session/session" --size 640x512 >&2
  "$facecap" build --session "$session/session" --out "$model" >&2
fi
echo "uptime: $(uptime)"
FACECAP_BENCH_MODEL="$model" "$bench" --benchmark_filter='Frame' --benchmark_min_time=3
