# Sourced by the scripts that install a test tool from the npm registry (fetch-gltf-validator.sh,
# fetch-playwright.sh): `npm ci` of a pinned lock file into a cache folder, at once when that folder
# already holds the install of this very lock file (docs/development.md, "Test tools").
#
#   install_npm_test_tool LABEL LOCK_DIR CACHE_DIR CHECK_FILE
#
# LOCK_DIR holds package.json and package-lock.json; CHECK_FILE (relative to CACHE_DIR) exists once
# installed. Exits 77 (a test's "skipped") when npm is not installed, 1 when the install fails.
install_npm_test_tool() {
  local label=$1 lock_dir=$2 cache=$3 check=$4
  if ! command -v npm >/dev/null 2>&1; then
    echo "setup: npm is not installed: $label (a test tool) is not installed" >&2
    exit 77
  fi
  if [[ -f "$cache/$check" ]] && cmp -s "$cache/package-lock.json" "$lock_dir/package-lock.json" &&
     [[ -f "$cache/.installed" ]]; then
    return 0
  fi
  echo "setup: installing $label (test tool) from the npm registry" >&2
  mkdir -p "$cache"
  rm -f "$cache/.installed"
  cp "$lock_dir/package.json" "$lock_dir/package-lock.json" "$cache/"
  # npm ci installs exactly the lock file (with its integrity hashes) and fails if it disagrees
  # with package.json; no install scripts run.
  npm ci --prefix "$cache" --ignore-scripts --no-audit --no-fund --loglevel=error >&2 ||
    { echo "setup: $label: npm ci failed (offline?); run scripts/setup.sh again with network access" >&2; exit 1; }
  touch "$cache/.installed"
}
