#!/usr/bin/env bash
# A/B benchmark comparison of a base revision against the working tree (docs/development.md,
# "Benchmarks").
#
#   bench/compare.sh BASE_REV [BENCH[=FILTER]...]
#
# Builds the named benchmark programs of BASE_REV (a detached git worktree under a temporary
# folder) and of the working tree, both RelWithDebInfo through the same ccache, then runs each
# program of the two builds alternating, five runs each (the order flips every round, so a drift of
# the machine's speed weighs on both sides alike), and prints per benchmark the median real time of
# each side and the ratio new/base. FILTER is a Google Benchmark regex (--benchmark_filter) that
# keeps a heavy program short. Default programs: bench_structured_light bench_blend bench_sim.
#
# Environment: COMPARE_RUNS (default 5), COMPARE_JOBS (ninja -j, default 2), COMPARE_NEW_BUILD (the
# working tree's build folder, default build/), COMPARE_TMPDIR (where the base worktree goes,
# default $TMPDIR or /tmp; a folder under ccache's base_dir lets the base build share the cache
# with other checkouts), COMPARE_KEEP=1 keeps the base worktree and the raw JSON.
set -euo pipefail

usage() {
  sed -n '4,5p' "$0" | sed 's/^# \{0,3\}//' >&2
  exit 2
}
[[ $# -ge 1 && "$1" != -* ]] || usage
base_rev=$1
shift
specs=("$@")
[[ ${#specs[@]} -gt 0 ]] || specs=(bench_structured_light bench_blend bench_sim)

root=$(git rev-parse --show-toplevel)
base_commit=$(git -C "$root" rev-parse --verify "$base_rev^{commit}") || {
  echo "compare: $base_rev: not a commit" >&2
  exit 2
}
runs=${COMPARE_RUNS:-5}
jobs=${COMPARE_JOBS:-2}
new_build=${COMPARE_NEW_BUILD:-$root/build}
tmp=$(mktemp -d "${COMPARE_TMPDIR:-${TMPDIR:-/tmp}}/facecap-compare.XXXXXX")
base_src=$tmp/base
base_build=$tmp/base/build

cleanup() {
  if [[ "${COMPARE_KEEP:-0}" == 1 ]]; then
    echo "compare: kept $tmp" >&2
    return
  fi
  git -C "$root" worktree remove --force "$base_src" >/dev/null 2>&1 || true
  rm -rf "$tmp"
}
trap cleanup EXIT

names=()
filters=()
for spec in "${specs[@]}"; do
  names+=("${spec%%=*}")
  if [[ "$spec" == *=* ]]; then filters+=("${spec#*=}"); else filters+=(""); fi
done

# The same shared data for both builds: the base worktree has no ../shared beside it.
shared=$(cmake -L -N "$new_build" 2>/dev/null | sed -n 's/^FACECAP_SHARED_DATA:PATH=//p' || true)
[[ -n "$shared" ]] || shared=$(cd "$root/.." && pwd)/shared/data

echo "compare: base $base_rev ($base_commit) in $base_src" >&2
git -C "$root" worktree add --detach "$base_src" "$base_commit" >/dev/null
for side in base new; do
  if [[ $side == base ]]; then src=$base_src dir=$base_build; else src=$root dir=$new_build; fi
  cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFACECAP_BUILD_BENCHMARKS=ON \
    -DFACECAP_SHARED_DATA="$shared" >/dev/null
  echo "compare: building ${names[*]} ($side)" >&2
  ninja -C "$dir" -j"$jobs" "${names[@]}" >/dev/null
done

# One run of one program into a JSON file.
run_one() {
  local dir=$1 name=$2 filter=$3 out=$4
  local args=(--benchmark_format=json --benchmark_out_format=json --benchmark_out="$out")
  [[ -z "$filter" ]] || args+=(--benchmark_filter="$filter")
  (cd "$dir" && "bench/$name" "${args[@]}" >/dev/null)
  if [[ ! -s "$out" ]]; then
    echo "compare: $name: no benchmark ran${filter:+ (filter '$filter'; names carry suffixes such as /min_time:1.000)}" >&2
    exit 1
  fi
}

for ((round = 1; round <= runs; ++round)); do
  echo "compare: round $round of $runs" >&2
  for i in "${!names[@]}"; do
    order=(base new)
    ((round % 2 == 1)) || order=(new base)
    for side in "${order[@]}"; do
      if [[ $side == base ]]; then dir=$base_build; else dir=$new_build; fi
      run_one "$dir" "${names[$i]}" "${filters[$i]}" "$tmp/${names[$i]}.$side.$round.json"
    done
  done
done

python3 - "$tmp" "$runs" "${names[@]}" <<'EOF'
import json, statistics, sys

tmp, runs, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]

def times(name, side):
    """Benchmark name -> (real times over the runs, unit); aggregates left out."""
    out = {}
    for r in range(1, runs + 1):
        with open(f"{tmp}/{name}.{side}.{r}.json") as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("run_type", "iteration") != "iteration":
                    continue
                out.setdefault(b["name"], ([], b.get("time_unit", "ns")))[0].append(b["real_time"])
    return out

for name in names:
    base, new = times(name, "base"), times(name, "new")
    print(f"{name} (median real time of {runs} runs each)")
    print(f"  {'benchmark':<44} {'base':>12} {'new':>12} {'new/base':>9}")
    for bench in base:
        if bench not in new:
            print(f"  {bench:<44} only in the base")
            continue
        b, n = statistics.median(base[bench][0]), statistics.median(new[bench][0])
        unit = base[bench][1]
        ratio = f"{n / b:.3f}" if b > 0 else "-"
        print(f"  {bench:<44} {b:>9.3f} {unit:<2} {n:>9.3f} {unit:<2} {ratio:>9}")
    for bench in new:
        if bench not in base:
            print(f"  {bench:<44} only in the working tree")
EOF
