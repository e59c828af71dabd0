#!/usr/bin/env bash
# Times `facecap build` on the default 27-take session of the virtual rig at 1280x1024 (the size
# of the lab's rig), with the time of each stage from its report. Not a test: nothing is asserted.
#   bench/build_session.sh [SESSION_DIR] [ROUNDS]
# SESSION_DIR is rendered once when it holds no session (about 5.5 minutes on 2 cores) and reused.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
facecap="$root/build/facecap"
session=${1:-"$root/build/bench-session-1280"}
rounds=${2:-3}
[[ -x $facecap ]] || { echo "build/facecap is not built (scripts/build.sh)" >&2; exit 2; }
if [[ ! -f $session/session.json ]]; then
  echo "rendering the default session at 1280x1024 into $session" >&2
  "$facecap" sim session --out "$session" --size 1280x1024 >&2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "uptime: $(uptime)"
for ((r = 1; r <= rounds; ++r)); do
  start=$(date +%s.%N)
  "$facecap" build --session "$session" --out "$out/model" --json > "$out/build.json"
  end=$(date +%s.%N)
  python3 - "$out/build.json" "$start" "$end" "$r" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
stages = ", ".join(f"{s['stage']} {s['seconds']:.1f} s" for s in report["stages"])
print(f"round {sys.argv[4]}: {len(report['takes'])} takes in {wall:.1f} s wall ({stages})")
PY
done
