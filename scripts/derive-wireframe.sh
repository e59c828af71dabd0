#!/usr/bin/env bash
# Derives the standard wireframe (assets/wireframe/, docs/formats.md "Standard wireframe") from
# MediaPipe's canonical face mesh; the same input gives the same bytes.
# Usage: scripts/derive-wireframe.sh SOURCE_DIR [--preview DIR]
#   SOURCE_DIR holds canonical_face_model.obj and ibug68_to_mediapipe468.json
#   (../shared/data/face/mediapipe-canonical); needs a configured build/ (scripts/build.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cmake --build "$root/build" --target facecap_derive_wireframe >/dev/null
"$root/build/facecap_derive_wireframe" --source "${1:?usage: scripts/derive-wireframe.sh SOURCE_DIR [--preview DIR]}" \
  --out "$root/assets/wireframe" "${@:2}"
