#!/usr/bin/env bash
# ctest's viewer_browser: builds the viewer page of RUN_JSON into OUT_DIR and checks it in headless
# Chromium (browser_test.mjs). Exit code 77 (skipped) when node, Chromium or the viewer's npm
# packages are missing.
# usage: run_browser_test.sh RUN_JSON OUT_DIR
set -euo pipefail
run_json=$1
out_dir=$2
viewer_dir="$(cd "$(dirname "$0")/.." && pwd)"
if ! command -v node >/dev/null 2>&1; then
  echo "viewer_browser: skipped: node is not installed (scripts/setup.sh installs it)"
  exit 77
fi
if [ ! -d "$viewer_dir/node_modules/esbuild" ] || [ ! -d "$viewer_dir/node_modules/puppeteer-core" ]; then
  echo "viewer_browser: skipped: the viewer's npm packages are not installed (scripts/setup.sh)"
  exit 77
fi
mkdir -p "$out_dir"
node "$viewer_dir/build.mjs" "$run_json" "$out_dir/page.html"
exec node "$viewer_dir/test/browser_test.mjs" "$out_dir/page.html" "$out_dir"
