#!/usr/bin/env bash
# Installs every Debian package the project needs (only what is missing; apt-get update once)
# and builds the project into build/ (Release, ccache, -j2). Safe to run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  cmake make g++ pkg-config ccache git
  libfastrtps-dev libfastcdr-dev fastddsgen libtinyxml2-dev
  libeigen3-dev libopencv-dev liboctomap-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev libzstd-dev liblz4-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libwebsocketpp-dev libasio-dev libcpp-httplib-dev
  chromium
)

missing=()
# Node.js runs the test-only clients from the npm registry (an independent MCAP reader): the
# machine's own Node.js when it has one (Debian's otherwise).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build_type="${MAV_BUILD_TYPE:-Release}"
log="$(mktemp)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE="$build_type" > "$log" 2>&1 || { cat "$log"; exit 1; }
rm -f "$log"
cmake --build "$root/build" -j "${MAV_JOBS:-2}"
echo "setup: built into $root/build (executables in build/bin)"

# The test-only independent MCAP reader (@mcap/core from the npm registry, exact versions in
# the lock file): installed once, skipped when it is already there.
sh "$root/tests/interop/mcap/install.sh" > /dev/null
# The test-only Foxglove WebSocket client (@foxglove/ws-protocol from the npm registry) that
# checks what the viewer serves; the page test uses Debian's chromium (above) headless.
sh "$root/tests/interop/foxglove/install.sh" > /dev/null

# The sample sequence the README's first command plays (10 s of synthetic EuRoC, seeded).
if [ ! -f "$root/build/data/euroc_synthetic/mav0/cam0/data.csv" ]; then
  "$root/build/bin/mav" dataset synth-euroc --out "$root/build/data/euroc_synthetic" --frames 200 --seed 1
fi
