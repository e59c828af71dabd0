#!/usr/bin/env bash
# Installs the test suite's glTF validator (npm's gltf-validator, the Khronos Group's reference
# validator, Apache-2.0) at the exact version tests/tools/package-lock.json pins, with `npm ci`, into
#   ${XDG_CACHE_HOME:-$HOME/.cache}/facecap/gltf-validator-2.0.0-dev.3.10/
# and prints that folder. The program never runs it; tests/fusion/session_build_test.cpp checks a
# built model's basefaces.glb with it (docs/development.md, "Test tools").
# Idempotent: when the folder holds the install of this very lock file it touches no network.
# Exit 77 (a test's "skipped") when npm is not installed; 1 when the install fails.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tools="$here/../tests/tools"
version=2.0.0-dev.3.10
cache="${XDG_CACHE_HOME:-$HOME/.cache}/facecap/gltf-validator-${version}"

if ! command -v npm >/dev/null 2>&1; then
  echo "setup: npm is not installed: the glTF validator the tests run is not installed" >&2
  exit 77
fi

installed_ok() {
  [[ -f "$cache/node_modules/gltf-validator/package.json" ]] &&
    cmp -s "$cache/package-lock.json" "$tools/package-lock.json" &&
    [[ -f "$cache/.installed" ]]
}

if ! installed_ok; then
  echo "setup: installing gltf-validator@$version (test tool) from the npm registry" >&2
  mkdir -p "$cache"
  rm -f "$cache/.installed"
  cp "$tools/package.json" "$tools/package-lock.json" "$cache/"
  # npm ci installs exactly the lock file (with its integrity hashes) and fails if it disagrees
  # with package.json; no install scripts run.
  npm ci --prefix "$cache" --ignore-scripts --no-audit --no-fund --loglevel=error >&2 ||
    { echo "setup: gltf-validator: npm ci failed (offline?); run scripts/setup.sh again with network access" >&2; exit 1; }
  touch "$cache/.installed"
fi
echo "$cache"
