#!/usr/bin/env bash
# One command for docs/benchmarks.md: webdyn's ODE and engine timed beside scipy's
# solve_ivp and MuJoCo, in one run, every solver's error measured against the webdyn ODE
# reference.
#
#   benches/peers/run.sh            the full table, written to docs/benchmarks.md (~10 min)
#   benches/peers/run.sh --smoke    Figure 4b only, each solver once, written under target/
#                                   (what CI runs: a check that the pipeline works)
#
# Installs the pinned Python peers (benches/peers/requirements.txt) with pip, runs
# `cargo bench --bench peers` (criterion medians, CSVs of every webdyn trajectory), then
# benches/peers/peers.py (the peers, the errors, the table).
set -euo pipefail
cd "$(dirname "$0")/../.."

smoke=""
out="docs/benchmarks.md"
for arg in "$@"; do
  case "$arg" in
    --smoke) smoke="--smoke"; out="target/peers-smoke/benchmarks.md" ;;
    *) echo "benches/peers/run.sh: unknown argument '$arg' (only --smoke)" >&2; exit 2 ;;
  esac
done
work="target/peers${smoke:+-smoke}"
mkdir -p "$work"

python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
  -r benches/peers/requirements.txt
cargo bench --bench peers -- --work "$work" $smoke
python3 benches/peers/peers.py --work "$work" --out "$out" \
  --command "benches/peers/run.sh${smoke:+ $smoke}" $smoke
