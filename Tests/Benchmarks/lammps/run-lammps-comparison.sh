#!/usr/bin/env bash
# Runs the settled-bed scene in Debian's LAMMPS and in JanssenDPM on this machine, alternating,
# and prints both particle-timesteps per second and their ratio for each round. Not part of CI (it
# installs lammps).
#     bash Tests/Benchmarks/lammps/run-lammps-comparison.sh [steps] [rounds]
# Both programs run pinned to the same core (CPU, default 0; `CPU=1 bash ...` for another): on a
# shared machine the cores differ in speed, and unpinned the two may land on different ones.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../../.."
steps="${1:-2000}"
rounds="${2:-3}"
cpu="${CPU:-0}"
if ! command -v lmp >/dev/null 2>&1; then
    apt-get install -y -qq lammps > /dev/null
fi
benchmark="$root/build/release/Tests/Benchmarks/settled-bed-benchmark"
work="${WORK:-$root/build/lammps-comparison}"
mkdir -p "$work"
cd "$work"
# The bed in the benchmark's order (renumbered by cell, as the benchmark times it).
"$benchmark" --export-lammps bed.data > /dev/null

# The contact law of the benchmark: tc = 1e-4 s, e = 0.8, d = 5 mm, rho = 2500.
read -r kn gamman knw <<< "$(/usr/bin/python3 -c "
import math
tc, e, d, rho = 1e-4, 0.8, 5e-3, 2500.0
m = rho * math.pi / 6 * d**3
k_per_mass = (math.pi**2 + math.log(e)**2) / tc**2
print(0.5 * m * k_per_mass, -2 * math.log(e) / tc, m * k_per_mass)")"
kt=$(/usr/bin/python3 -c "print(2/7*$kn)")
ktw=$(/usr/bin/python3 -c "print(2/7*$knw)")
echo "pinned to CPU $cpu, $steps steps per LAMMPS run, JanssenDPM median of 3 x $steps steps"
for round in $(seq "$rounds"); do
    OMP_NUM_THREADS=1 taskset -c "$cpu" lmp -in "$here/settled-bed.in" -log none -screen lammps.out \
        -var kn "$kn" -var kt "$kt" -var knw "$knw" -var ktw "$ktw" -var gamman "$gamman" -var gammat "$gamman" \
        -var dt 2e-6 -var steps "$steps" -var width 0.025 -var skin 5e-4 > /dev/null
    loop=$(grep "Loop time" lammps.out)
    ours=$(taskset -c "$cpu" "$benchmark" --steps "$steps" --repeats 3 | tail -1 | awk '{print $2}')
    /usr/bin/python3 -c "
import re
m = re.search(r'Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms', '''$loop''')
seconds, steps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3))
lammps = steps * atoms / seconds
print(f'round $round: LAMMPS {lammps:.4g}, JanssenDPM {$ours:.4g} particle-timesteps/s, ratio {$ours / lammps:.3f}')"
done
