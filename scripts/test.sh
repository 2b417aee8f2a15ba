#!/usr/bin/env bash
# The test command of the README's quick start: installs what is missing, builds, runs every suite.
# Usage: scripts/test.sh [ctest options...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
ctest --preset release -j "$(nproc)" "$@"
