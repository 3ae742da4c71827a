#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (installing what is missing), builds JanssenDPM and runs the
# main job: a dynamic Janssen run (Drivers/Janssen/configs/main-job.ini) that pours the paper's bed,
# moves the side wall out, and ends with its CSV, VTK series and a plot of F_base(W), all in
# output/main-job/. Extra arguments go to the driver (e.g. --set wall.velocity=0.05).
set -euo pipefail
cd "$(dirname "$0")/.."

bash Tools/install-dependencies.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target MovingWall
output=output/main-job
mkdir -p "$output"
./build/release/Drivers/Janssen/MovingWall --config Drivers/Janssen/configs/main-job.ini --output "$output" "$@"
/usr/bin/python3 Tools/plot-janssen.py "$output/main-job.csv" -o "$output/main-job_F_base.png"
/usr/bin/python3 Tools/janssen_fit.py "$output" --no-joint --csv "$output/main-job_fits.csv"
echo "main job done: $output/main-job.csv, $output/main-job.pvd (ParaView), $output/main-job_F_base.png, $output/main-job_fits.csv"
