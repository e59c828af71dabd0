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
version=2.0.0-dev.3.10
cache="${XDG_CACHE_HOME:-$HOME/.cache}/facecap/gltf-validator-${version}"
# shellcheck source=npm-test-tool.sh
source "$here/npm-test-tool.sh"
install_npm_test_tool "gltf-validator@$version" "$here/../tests/tools" "$cache" \
  node_modules/gltf-validator/package.json
echo "$cache"
