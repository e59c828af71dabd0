#!/bin/bash
# A stand-in for facecap's build stages (docs/formats.md, "Build stages") in the batch tests that
# test the job graph, the schedulers and the faults without building models: the same command line,
# exit codes and stage results, from a session folder that holds only
#   takes.txt     the neutral's name, then one take a line
#   fail-TAKE     (optional) that take's stage fails like a bad photo: exit 3, one line naming it
#   sleep         (optional) seconds each stage takes
# Every run of a stage appends a line to MODEL/runs-STAGE, so a test sees what ran how often.
set -euo pipefail
[[ ${1:-} == --json ]] && shift
[[ ${1:-} == build ]] || { echo "facecap: error: the stand-in knows only build" >&2; exit 2; }
shift
session='' out='' stage='' take='' list=''
while [[ $# -gt 0 ]]; do
  case $1 in
    --session) session=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --stage) stage=$2; shift 2 ;;
    --take) take=$2; shift 2 ;;
    --list-stages) list=1; shift ;;
    *) echo "facecap: error: $1: unknown flag" >&2; exit 2 ;;
  esac
done
[[ -f $session/takes.txt ]] || { echo "facecap: error: $session: no such session folder" >&2; exit 3; }
mapfile -t names < "$session/takes.txt"
neutral=${names[0]}
takes=("${names[@]:1}")

if [[ -n $list ]]; then
  quoted=$(printf '"%s",' "${takes[@]}")
  printf '{"format":"facecap-build-stages","version":1,"session":"%s","neutral":"%s","takes":[%s],"skipped":[],"ok":true}\n' \
    "$session" "$neutral" "${quoted%,}"
  exit 0
fi

record() {
  case $1 in
    take) echo "$out/stages/takes/$2/stage.json" ;;
    assemble) echo "$out/stages/assemble.json" ;;
    *) echo "$out/stages/$1/stage.json" ;;
  esac
}
done_already() { [[ -f $(record "$@") ]]; }
write_result() {
  local file; file=$(record "$@")
  mkdir -p "$(dirname "$file")"
  echo '{"format":"facecap-build-stage"}' > "$file.tmp"
  mv "$file.tmp" "$file"
}

case $stage in
  neutral) ;;
  take) done_already neutral || { echo "facecap: error: $session: take $take: the neutral is not built" >&2; exit 3; } ;;
  assemble)
    for t in "${takes[@]}"; do
      done_already take "$t" || { echo "facecap: error: $session: take $t is not built" >&2; exit 3; }
    done ;;
  *) echo "facecap: error: --stage: '$stage' is not a stage" >&2; exit 2 ;;
esac
done_already "$stage" "$take" && exit 0
mkdir -p "$out"
echo run >> "$out/runs-$stage${take:+-$take}"
[[ -f $session/sleep ]] && sleep "$(cat "$session/sleep")"
if [[ $stage == take && -f $session/fail-$take ]]; then
  echo "facecap: error: $session/takes/$take/photo.png: not a PNG image (take $take)" >&2
  exit 3
fi
write_result "$stage" "$take"
