#!/usr/bin/env bash
# Writes the reference part of docs/cli.md from the executable's own --help texts, so that the page
# and the program cannot drift apart: run it after changing a command or a flag.
# Usage: scripts/cli-doc.sh [build/facecap] > /tmp/reference.md, then paste below docs/cli.md's
# "Reference" heading (the text above it is written by hand).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=${1:-$root/build/facecap}

# Every command path, top-level commands first; a command with subcommands is listed with each.
commands=()
while read -r name; do
  subs=$("$exe" "$name" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && /^  [a-z]/ {print $1}')
  if [[ -z $subs ]]; then
    commands+=("$name")
  else
    for sub in $subs; do commands+=("$name $sub"); done
  fi
done < <("$exe" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && /^  [a-z]/ {print $1}')

echo '### `facecap`'
echo
echo '```'
"$exe" --help
echo '```'
for c in "${commands[@]}"; do
  echo
  echo "### \`facecap $c\`"
  echo
  echo '```'
  # shellcheck disable=SC2086 # $c is "command subcommand" on purpose
  "$exe" $c --help
  echo '```'
done
