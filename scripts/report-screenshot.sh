#!/usr/bin/env bash
# The README's picture of the report: the top of DIR/report.html (default: results/, the main
# job's output) in headless Chromium at 1280 x 1400 pixels, written to docs/report.png.
# Usage: scripts/report-screenshot.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-results}"
[ -f "$dir/report.html" ] || { echo "report-screenshot: no $dir/report.html (run scripts/run.sh first)" >&2; exit 2; }
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --window-size=1280,1400 \
  --screenshot="$PWD/docs/report.png" "file://$(realpath "$dir/report.html")" 2>/dev/null
echo "report-screenshot: docs/report.png from $dir/report.html"
