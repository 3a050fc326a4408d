#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang in a build folder of their own and
# runs each for a bounded time over its corpus: the seed inputs in tests/fuzz/corpus/NAME, the
# case files of cases/ (for the case reader), and what earlier runs found (BUILD/corpus/NAME).
# Fails on a crash, a sanitizer report or an exception other than InputError; the input that
# caused it is left as BUILD/crash-* (turn it into a unit test, see docs/reliability.md).
# Prints per harness the executions run and the corpus size.
# Usage: run.sh SECONDS_PER_HARNESS BUILD_DIR
# Exit 77 (CTest: skipped) when clang++-14 or libFuzzer is not installed.
set -euo pipefail
seconds=${1:?seconds per harness} build=${2:?build folder}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
HARNESSES=(case_toml gis_raster gis_vector) # fuzz_<name>.cpp; corpus/<name>/

cxx=$(command -v clang++-14 || command -v clang++ || true)
if [ -z "$cxx" ] || ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: clang++-14 with libFuzzer (Debian: clang-14 libclang-rt-14-dev) not found: skipped"
  exit 77
fi

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null

status=0
for name in "${HARNESSES[@]}"; do
  corpus=$build/corpus/$name seeds=$build/seeds/$name
  mkdir -p "$corpus" "$seeds"
  if [ "$name" = case_toml ]; then # every case file of the project is a seed
    find "$root/cases" -name '*.toml' | while read -r f; do
      cp "$f" "$seeds/$(echo "${f#"$root"/}" | tr / _)"
    done
  fi
  dict=()
  [ -f "$here/$name.dict" ] && dict=(-dict="$here/$name.dict")
  log=$build/$name.log
  # ASan's leak check stays on; UBSan aborts on the first report (-fno-sanitize-recover).
  if (cd "$build" && ASAN_OPTIONS=detect_leaks=1 "$build/fuzz_$name" -max_total_time="$seconds" \
        -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${dict[@]}" \
        "$corpus" "$seeds" "$here/corpus/$name") >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz $name: $runs executions in ${seconds} s, no crash; corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "fuzz $name: FAILED (see $log):"
    grep -E 'ERROR|runtime error|terminate|Test unit written' "$log" | head -5
    status=1
  fi
done
exit $status
