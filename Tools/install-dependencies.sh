#!/usr/bin/env bash
# Installs, with apt-get, every Debian 12 package JanssenDPM needs to build, test and plot.
# Idempotent: packages already present are skipped, and nothing is downloaded when all are there.
#
#   bash Tools/install-dependencies.sh            build, test, plot and API-documentation packages
#   bash Tools/install-dependencies.sh --render   also python3-vtk9 and xvfb for Tools/render-bed.py
set -euo pipefail

packages=(
    build-essential cmake ninja-build git
    libeigen3-dev libboost-dev libboost-program-options-dev
    libvtk9-dev libgtest-dev libgmock-dev libbenchmark-dev
    clang-format doxygen
    python3 python3-numpy python3-matplotlib python3-scipy python3-pytest
)

# Optional: offscreen VTK rendering of the bed (Tools/render-bed.py).
render_packages=(python3-vtk9 xvfb xauth)
for argument in "$@"; do
    case "$argument" in
    --render) packages+=("${render_packages[@]}") ;;
    *)
        echo "install-dependencies: unknown option $argument (known: --render)" >&2
        exit 2
        ;;
    esac
done

missing=()
for package in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$package")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-dependencies: all ${#packages[@]} packages present"
    exit 0
fi

echo "install-dependencies: installing ${missing[*]}"
sudo_prefix=()
if [ "$(id -u)" -ne 0 ]; then
    sudo_prefix=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_prefix[@]}" apt-get update -qq
"${sudo_prefix[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
