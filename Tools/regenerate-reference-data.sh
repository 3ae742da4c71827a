#!/usr/bin/env bash
# Regenerates the regression reference data in Tests/Regression/data from the project's own
# drivers. Run it (and commit the result) after a change that is meant to change the physics or
# the numbers; explain the change in the commit message.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake --preset release > /dev/null
cmake --build --preset release --target MovingWall > /dev/null
work=$(mktemp -d)
./build/release/Drivers/Janssen/MovingWall --config Tests/Regression/data/moving-wall-small.ini --output "$work" > /dev/null
cp "$work/moving-wall-small.csv" Tests/Regression/data/moving-wall-small.csv
rm -rf "$work"
echo "wrote Tests/Regression/data/moving-wall-small.csv"
