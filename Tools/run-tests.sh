#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (installing what is missing), builds JanssenDPM in Release
# mode with warnings as errors, and runs every test with CTest. This is the README's second
# quick-start command and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."

bash Tools/install-dependencies.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
ctest --preset release
