#!/usr/bin/env bash
# Installs whirlbench: the Debian packages it needs (scripts/setup.sh), the release build, then
# `cmake --install` (default prefix /usr/local): the `whirlbench` executable, the engine plugins,
# the libraries and headers, and the Python package for Debian's /usr/bin/python3 (into its
# dist-packages under the prefix, e.g. /usr/local/lib/python3.11/dist-packages/whirlbench).
# Usage: scripts/install.sh [cmake --install options...]   e.g. --prefix /opt/whirlbench
# Afterwards: /usr/bin/python3 -c "import whirlbench"
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
cmake --install build/release "$@"
