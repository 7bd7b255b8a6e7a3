#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan), seeds each with a corpus made from the
# repository's test data, meshes and scenes, and runs each for SECONDS (default 600). -max_len
# is 128 KiB: past every depth limit (a 61.6 KB dotted key once overflowed toml++'s stack).
#   tools/fuzz.sh [SECONDS] [TARGET...]      e.g.  tools/fuzz.sh 20    (what CI runs)
# A crash, hang or sanitizer report stops that target, leaves the input in
# build/fuzz/artifacts/TARGET/, and makes the script exit non-zero.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_obj fuzz_ply fuzz_scene fuzz_points fuzz_vtp fuzz_set fuzz_summary fuzz_run_json fuzz_http)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${targets[@]}"

corpus_from() {  # target, then source files
  local dir=build/fuzz/corpus/$1
  shift
  mkdir -p "$dir"
  for f in "$@"; do
    [ -f "$f" ] || continue
    # Seeds above 128 KiB are cut: libFuzzer's -max_len below.
    head -c 131072 "$f" > "$dir/$(basename "$f")"
  done
}
corpus_from fuzz_obj tests/data/*.obj tests/fuzz/seeds/*.obj data/meshes/goblet.obj
corpus_from fuzz_ply tests/data/*.ply tests/fuzz/seeds/*.ply
corpus_from fuzz_scene data/scenes/*.toml tests/data/*.toml tests/fuzz/seeds/*.toml
corpus_from fuzz_points tests/data/*.csv tests/fuzz/seeds/*.csv
corpus_from fuzz_vtp tests/fuzz/seeds/*.vtp tests/fuzz/seeds/*.pvd
corpus_from fuzz_set tests/fuzz/seeds/*.set
corpus_from fuzz_summary tests/fuzz/seeds/*summary*.csv
corpus_from fuzz_run_json tests/fuzz/seeds/run.json
corpus_from fuzz_http tests/fuzz/seeds/*.http

status=0
for t in "${targets[@]}"; do
  mkdir -p "build/fuzz/artifacts/$t"
  echo "== $t for ${seconds}s"
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "build/fuzz/tests/fuzz/$t" -max_total_time="$seconds" -max_len=131072 -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/$t/" "build/fuzz/corpus/$t" \
      2> "build/fuzz/$t.log"; then
    echo "$t: FAILED, see build/fuzz/$t.log and build/fuzz/artifacts/$t/"
    tail -30 "build/fuzz/$t.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build/fuzz/$t.log" | tr '\n' ' '
    echo
  fi
done
exit $status
