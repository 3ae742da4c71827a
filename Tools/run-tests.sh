#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (installing what is missing), builds JanssenDPM in Release
# mode with warnings as errors, and runs every test with CTest; then builds the unit tests with
# ThreadSanitizer and runs the threaded ones again under it (about four minutes on 2 cores), so a
# data race between the threads fails the run. This is the README's second quick-start command
# and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."

bash Tools/install-dependencies.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
ctest --preset release

# ThreadSanitizer maps its shadow memory at fixed addresses, which some kernels' address-space
# randomisation gets in the way of; the build runs the test binary too (to list its tests).
without_randomisation=()
if setarch "$(uname -m)" -R true 2>/dev/null; then
    without_randomisation=(setarch "$(uname -m)" -R)
fi
cmake --preset tsan
"${without_randomisation[@]}" cmake --build --preset tsan -j "$(nproc)"
"${without_randomisation[@]}" ctest --preset tsan
