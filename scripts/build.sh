#!/usr/bin/env bash
# Configures and builds facecap. Usage: scripts/build.sh [--sanitize]
#   (default)    build/        RelWithDebInfo, the executable at build/facecap
#   --sanitize   build-asan/   AddressSanitizer + UndefinedBehaviorSanitizer, no benchmarks
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=build
# Line tables only (-g1): enough for backtraces and sanitizer reports, and a quarter less compile
# and link time than full debug info; build by hand (docs/development.md) for a debugger's -g.
release=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")
flags=("${release[@]}")
if [[ ${1:-} == --sanitize ]]; then
  dir=build-asan
  # Optimised: the suite renders and solves, and -O0 under ASan would take CI too long.
  flags=("${release[@]}" -DFACECAP_SANITIZE=ON -DFACECAP_BUILD_BENCHMARKS=OFF)
fi
bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$root/$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$root/$dir" --parallel "$(nproc)"
