#!/usr/bin/env bash
# Installs what the console's browser test drives Debian's chromium with (npm's playwright-core,
# Microsoft, Apache-2.0) at the exact version tests/tools/browser/package-lock.json pins, into
#   ${XDG_CACHE_HOME:-$HOME/.cache}/facecap/playwright-core-1.66.1/
# and prints that folder. The program never runs it; tests/console/console_browser_test.sh does
# (docs/development.md, "Test tools"). No browser is downloaded: the test uses /usr/bin/chromium.
# Exit 77 when npm is not installed; 1 when the install fails.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
version=1.66.1
cache="${XDG_CACHE_HOME:-$HOME/.cache}/facecap/playwright-core-${version}"
# shellcheck source=npm-test-tool.sh
source "$here/npm-test-tool.sh"
install_npm_test_tool "playwright-core@$version" "$here/../tests/tools/browser" "$cache" \
  node_modules/playwright-core/package.json
echo "$cache"
