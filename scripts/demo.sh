#!/usr/bin/env bash
# Sets everything up, builds, and runs `facecap demo`. Usage: scripts/demo.sh [--out DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
if [[ $# -eq 0 ]]; then set -- --out "$root/demo-out"; fi
exec "$root/build/facecap" demo "$@"
