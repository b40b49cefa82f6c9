#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test; then
# the same suite again on an AddressSanitizer + UndefinedBehaviorSanitizer
# build (float-cast-overflow included), where any finding fails the test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"

echo "test: the sanitizer build (ASan + UBSan)"
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRICTIONLAB_SANITIZE=ON \
  -DFRICTIONLAB_BUILD_BENCH=OFF >/dev/null
cmake --build build-sanitize -j "$(nproc)" >/dev/null
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)"

# A bounded libFuzzer run (clang, ASan + UBSan) over a run's options, parameters
# and config files, from the corpus in fuzz/corpus: any crash, sanitizer report
# or unexpected exception fails the test, and the input that caused it is kept.
echo "test: 60 s of libFuzzer over the run options and config files"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRICTIONLAB_FUZZ=ON \
  -DFRICTIONLAB_BUILD_TESTS=OFF -DFRICTIONLAB_BUILD_BENCH=OFF -DFRICTIONLAB_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_run_options >/dev/null
fuzz_work=$(mktemp -d)
trap 'rm -rf "$fuzz_work"' EXIT
if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    build-fuzz/fuzz_run_options -max_total_time=60 -timeout=20 -rss_limit_mb=2048 \
    -artifact_prefix=build-fuzz/ "$fuzz_work" fuzz/corpus >build-fuzz/fuzz.log 2>&1; then
  tail -40 build-fuzz/fuzz.log
  echo "test: the fuzzer found a failing input (kept in build-fuzz/)"
  exit 1
fi
tail -1 build-fuzz/fuzz.log
