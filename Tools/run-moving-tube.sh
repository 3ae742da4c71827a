#!/usr/bin/env bash
# The MovingTube tutorial (Documentation/WritingADriver.md) from start to finish: builds the driver,
# pours and settles one bed, runs the side walls at six velocities from it, and plots the apparent
# mass against time with the Janssen predictions and a fitted kappa per run.
#     bash Tools/run-moving-tube.sh [OUTPUT_DIR]          (default: output/moving-tube)
# Environment: BUILD_DIR (default build/release), VELOCITIES (default "1e-4 1e-3 1e-2 -1e-4 -1e-3
# -1e-2", m/s, positive = up), JOBS (runs at a time, default 2), PLOT (default
# Documentation/figures/moving-tube.png). A bed already in OUTPUT_DIR/bed is reused, not poured again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build/release}"
output="${1:-$root/output/moving-tube}"
velocities="${VELOCITIES:-1e-4 1e-3 1e-2 -1e-4 -1e-3 -1e-2}"
jobs="${JOBS:-2}"
plot="${PLOT:-$root/Documentation/figures/moving-tube.png}"

if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake --preset release -B "$build"
fi
cmake --build "$build" --target MovingTube
driver="$build/Drivers/Tutorials/MovingTube"
mkdir -p "$output"

# Each run's output and its times (wall, user and system CPU seconds) go to <folder>/log.txt.
TIMEFORMAT='time: %R s wall, %U s user CPU, %S s system CPU'
run() {
    local folder="$1"
    shift
    { time "$driver" --output "$output/$folder" --set output.progress=false "$@"; } > "$output/$folder.log" 2>&1 \
        || { cat "$output/$folder.log"; return 1; }
    mv "$output/$folder.log" "$output/$folder/log.txt"
    echo "== $folder"
    grep -E "settled at|end at|time:" "$output/$folder/log.txt"
}

bed="$output/bed/MovingTube_bed.restart"
if [[ -f "$bed" ]]; then
    echo "== bed: reusing $bed"
else
    run bed
fi
for v in $velocities; do
    while (($(jobs -rp | wc -l) >= jobs)); do
        wait -n
    done
    run "v$v" --set tube.bed_file="$bed" --set tube.wall_velocity="$v" &
done
while (($(jobs -rp | wc -l) > 0)); do
    wait -n || { echo "a run failed" >&2; exit 1; }
done
/usr/bin/python3 "$root/Tools/moving_tube_analysis.py" "$output" -o "$plot" --csv "$output/moving-tube.csv"
