#!/usr/bin/env bash
# Builds the 3D viewer page of a run (docs/viewer.md) and opens it in the browser where a display
# exists, else prints its path. The page is one self-contained HTML file that works offline.
set -euo pipefail
usage() {
  cat <<'USAGE'
usage: scripts/view.sh RUN_DIR [--method NAME] [--out FILE.html] [--package NAME=DIR]... [--no-open]
  RUN_DIR           folder with run.json or run_<method>.json (the reproduction programs
                    write run_<method>.json next to their CSV files); a run file itself works too
  --method NAME     play RUN_DIR/run_NAME.json (default: run.json, else run_eac_recommended.json,
                    else the first run_*.json)
  --out FILE.html   where to write the page (default RUN_DIR/viewer/<run file name>.html)
  --package N=DIR   where package://N/ meshes of the URDF are (else ROS_PACKAGE_PATH, then the
                    URDF's ancestor folders)
  --no-open         only build and print the page's path
USAGE
}
repo="$(cd "$(dirname "$0")/.." && pwd)"
run_dir=""
method=""
out=""
open_page=1
build_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --method) method=${2:?--method needs a name}; shift 2 ;;
    --out) out=${2:?--out needs a file}; shift 2 ;;
    --package) build_args+=(--package "${2:?--package needs NAME=DIR}"); shift 2 ;;
    --no-open) open_page=0; shift ;;
    -*) echo "view.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) [ -z "$run_dir" ] || { usage >&2; exit 2; }; run_dir=$1; shift ;;
  esac
done
[ -n "$run_dir" ] || { usage >&2; exit 2; }

if [ -f "$run_dir" ]; then
  run_json=$run_dir
  run_dir=$(dirname "$run_dir")
elif [ -n "$method" ]; then
  run_json="$run_dir/run_$method.json"
elif [ -f "$run_dir/run.json" ]; then
  run_json="$run_dir/run.json"
elif [ -f "$run_dir/run_eac_recommended.json" ]; then
  run_json="$run_dir/run_eac_recommended.json"
else
  run_json=$(ls "$run_dir"/run_*.json 2>/dev/null | head -n 1 || true)
fi
if [ -z "$run_json" ] || [ ! -f "$run_json" ]; then
  echo "view.sh: no run file ${run_json:-run.json or run_<method>.json} in $run_dir" >&2
  exit 1
fi
others=$(cd "$(dirname "$run_json")" && ls run_*.json 2>/dev/null | sed 's/^run_//; s/\.json$//' | tr '\n' ' ' || true)
[ -z "$others" ] || echo "view.sh: methods in $run_dir: $others(choose with --method)"

if ! command -v node >/dev/null 2>&1 || [ ! -d "$repo/viewer/node_modules/esbuild" ]; then
  echo "view.sh: the viewer needs node and its npm packages: run scripts/setup.sh" >&2
  exit 1
fi
name=$(basename "$run_json" .json)
[ -n "$out" ] || out="$run_dir/viewer/$name.html"
page=$(node "$repo/viewer/build.mjs" "$run_json" "$out" "${build_args[@]}")
if [ "$open_page" = 1 ] && [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && command -v xdg-open >/dev/null 2>&1; then
  echo "view.sh: opening $page"
  xdg-open "$page" >/dev/null 2>&1 &
else
  echo "$page"
fi
