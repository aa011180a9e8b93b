#!/usr/bin/env bash
# Installs the Debian packages the project needs (only those missing), then configures and builds.
# Used by run.sh, test.sh and fuzz.sh; safe to run again. Usage: scripts/setup.sh [preset]
# (default: default)
set -euo pipefail
cd "$(dirname "$0")/.."

# What each package is for (platform-notes: Debian bookworm, Qt 6.4).
packages=(
  cmake ninja-build g++            # build
  qt6-base-dev                     # QtCore, QtGui, QtWidgets, QtOpenGL (console, CLI, JSON)
  qt6-charts-dev                   # live charts
  libqt6opengl6-dev                # QOpenGLWidget for the 3D view
  qt6-serialbus-dev                # QCanBusDevice: socketcan and virtualcan
  qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools  # Qt Linguist (translations)
  libeigen3-dev                    # linear algebra
  appstream desktop-file-utils     # validating the installed desktop entry and metainfo (tests/install_check.sh)
  help2man man-db                  # the man pages, from each program's --help (cmake --install)
  lintian                          # the Debian package checked (tests/package_check.sh)
  libsdl2-dev                      # gamepads for steering (SDL2's game-controller API)
  libmujoco-dev                    # physics of the simulated arm (MuJoCo 2.2.2)
  libassimp-dev libfcl-dev         # environments: meshes (Assimp), clearance every cycle (FCL)
  qt6-multimedia-dev               # a real tip camera (--camera): Qt Multimedia, its GStreamer backend
  gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-gl gstreamer1.0-x  # decoding, cameras (v4l2)
  gstreamer1.0-tools               # gst-launch-1.0: the tip-camera test makes its test video with it
  liburdfdom-tools                 # check_urdf: the test of cdhm export-urdf
  libzstd-dev                      # MCAP recordings: chunks compressed with zstd
  qt6-websockets-dev               # the live monitor (Foxglove WebSocket protocol)
  openssl                          # the monitor's TLS test makes its certificate with it
  nodejs                           # the tests' independent MCAP reader (@mcap/core, tests/node)
  libgtest-dev libgmock-dev        # tests
  slurm-wlm munge                  # cdhm sweep --engine slurm: the one-node cluster of its test (tests/slurm_check.sh)
  libbenchmark-dev                 # cdhm-bench
  xvfb xauth libgl-dev             # OpenGL tests and screenshots under Xvfb
  fonts-wqy-microhei               # the console in 中文 (a fresh machine has no CJK font)
  can-utils                        # canplayer, to replay the CAN logs
  universal-ctags                  # scripts/check-sizes.sh (the sizes.* test)
  graphviz                         # scripts/dependency-graph.sh (docs/images/targets.svg, its test)
)
preset="${1:-default}"
# The fuzz preset (scripts/fuzz.sh) builds with clang and links libFuzzer, which Debian ships in
# libclang-rt-14-dev; llvm-14 has the llvm-symbolizer that names the lines of a sanitizer report.
if [ "$preset" = fuzz ]; then
  packages+=(clang libclang-rt-14-dev llvm-14)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: packages installed"
fi

# npm comes with the nodejs of NodeSource (this machine kind's); Debian's own nodejs has it apart.
if [ "$preset" != fuzz ] && ! command -v npm >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends npm >/dev/null
fi
# The tests' independent readers and clients from the npm registry (tests/node/package-lock.json).
# (again when package-lock.json is newer than what was installed).
if [ "$preset" != fuzz ] && { [ ! -f tests/node/node_modules/.package-lock.json ] ||
                              [ tests/node/package-lock.json -nt tests/node/node_modules/.package-lock.json ]; }; then
  echo "setup: installing tests/node's npm packages"
  npm ci --prefix tests/node --no-audit --no-fund --loglevel=error
fi

cmake --preset "$preset" >/dev/null
# A fresh build's ctest starts with the longest tests (ctest runs them in descending order of the
# cost it has measured): tests/costs/<preset>.txt is what each test over 2 s took on the 2-core
# development machine (lines as ctest writes them: name, runs, seconds). Without it ctest knows
# nothing yet and a 100 s test may start last while the other core idles.
costs="build/$preset/Testing/Temporary/CTestCostData.txt"
if [ -f "tests/costs/$preset.txt" ] && [ ! -f "$costs" ]; then
  mkdir -p "$(dirname "$costs")" && cp "tests/costs/$preset.txt" "$costs"
fi
# CDHM_JOBS=N builds with N jobs (default: one per core).
cmake --build --preset "$preset" -j "${CDHM_JOBS:-$(nproc)}"
