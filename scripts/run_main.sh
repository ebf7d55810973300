#!/usr/bin/env bash
# Installs what is missing, builds (Release) and runs the main job: the paper's Section 4
# simulation on the 22-DOF model (Table 1 to the terminal, CSVs to results/paper_simulation/),
# then the Section 4 figures (results/figures/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$jobs" --target paper_simulation
build/examples/paper_simulation --out results/paper_simulation
# Debian's matplotlib lives under /usr/bin/python3, which may not be the first python3 on PATH.
/usr/bin/python3 scripts/plot_results.py
