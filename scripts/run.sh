#!/usr/bin/env bash
# The main job of the README's quick start: installs what is missing, builds, runs the default
# validation suite on every engine found and writes the report.
# Usage: scripts/run.sh [whirlbench run options...]   (default output folder: results/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
exec build/release/bench/whirlbench run --out results "$@"
