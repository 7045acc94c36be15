#!/usr/bin/env bash
# Builds the SCIP 2.0 frame-parser fuzzer with AddressSanitizer and UndefinedBehaviorSanitizer in a
# scratch directory (never the package's own build) and runs it: 10^6 inputs by default.
#
#   bash bench/scip_fuzz_sanitized.sh [INPUTS [SEED]]      BUILD_DIR=/tmp/x to choose the scratch dir
# (not executable on purpose: catkin would have to install it, and it is no part of the package)
#
# The fuzzer and the parser use only the C++ standard library, so the three sources compile on
# their own; any sanitizer report aborts the run (-fno-sanitize-recover=all) with a non-zero exit.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$(mktemp -d /tmp/scip_fuzz.XXXXXX)}"
mkdir -p "$build"
g++ -std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all \
  -Wall -Wextra -Wpedantic -I"$here/include" \
  "$here/bench/scip_fuzz.cpp" "$here/src/core/drivers/scip_fuzz.cpp" "$here/src/core/drivers/scip.cpp" \
  -o "$build/scip_fuzz"
echo "built $build/scip_fuzz (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$build/scip_fuzz" "${1:-1000000}" "${2:-1}"
