#!/usr/bin/env bash
# The README's test command: installs what is missing, builds (Release, into
# build/, the build the main job uses), and runs the whole suite once. The
# sanitizer build and the fuzzers are scripts/test-deep.sh, which CI runs too.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
