#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (installing what is missing), builds JanssenDPM and runs the
# main job. This is the README's first quick-start command.
set -euo pipefail
cd "$(dirname "$0")/.."

bash Tools/install-dependencies.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target PouredColumn
mkdir -p output/main-job
./build/release/Drivers/PouredColumn "$@"
