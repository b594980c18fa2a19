#!/usr/bin/env bash
# Installs the Debian 12 packages Artisan needs to build, test and run its main job.
# Only packages that are missing are installed; run as root (or with sudo available).
# With --peers it also installs the peer libraries the comparison scripts run beside Artisan
# (Open3D, for scripts/run-bunny-register.sh).
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git
  libeigen3-dev        # linear algebra at every API boundary
  libopenmesh-dev      # the Mesh type (half-edge connectivity)
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # isotropic remeshing, sharp-edge detection, Hausdorff
  libassimp-dev        # CAD import (STL, OBJ, PLY, OFF, glTF 2, Collada, 3DS, ...)
  assimp-testmodels    # the invalid-file corpus that import tests must reject cleanly
  libopenvdb-dev libboost-iostreams-dev  # the volumetric merge's sparse grid and mesher
                       # (OpenVDB's CMake module needs Boost.Iostreams' CMake files)
  libsqlite3-dev       # the model database
  libssl-dev           # SHA-256 of imported files (OpenSSL libcrypto)
  libflann-dev liblz4-dev  # kd-tree search (FLANN's headers need lz4)
  libcli11-dev         # command line parsing
  nlohmann-json3-dev   # --json output
  libfmt-dev           # formatting of messages and tables
  libtbb-dev           # parallel loops
  libpng-dev           # spin-image and scan pictures
  liblzf-dev           # PCD binary_compressed (LZF)
  libgtest-dev libgmock-dev  # unit tests
  libbenchmark-dev     # benchmarks/
  python3              # scripts/run-bunny-eval.sh's table of pose errors (standard library only)
  libcpp-httplib-dev   # artisan serve's HTTP server (tools/serve/)
  chromium             # the browser tests of artisan serve, driven by Playwright (tests/web/)
)
# Node.js and npm: the build vendors three.js for the serve page, and the tests install Playwright
# and the Khronos glTF validator, from the npm registry (versions pinned by package-lock.json).
# A Node.js already installed (with its own npm) is used as it is.
command -v npm > /dev/null 2>&1 || PKGS+=(nodejs npm)
if [ "${1:-}" = "--peers" ]; then
  PKGS+=(python3-open3d python3-numpy)  # benchmarks/peers/open3d_register_merge.py
fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#PKGS[@]} packages present"
fi
