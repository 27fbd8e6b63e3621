#!/usr/bin/env bash
# The whole web in MuJoCo beside webdyn's two solvers, in one run (issue 19, item 7;
# docs/benchmarks.md, "The whole web"):
#
#   benches/peers/network.sh [S] [SPAN]     S segments per thread of the default orb web
#                                           (default 16: 10,496 segments), SPAN seconds
#                                           (default 1e-3)
#
# Installs the pinned Python peers (benches/peers/requirements.txt), runs
# examples/network_scale.rs (statics, webdyn's reference and engine at their default steps
# and the reference at half its step, the bead system exported), then
# benches/peers/network.py (MuJoCo's Euler at its stability limit and finer, implicitfast,
# discrete; every spider error against the fine reference). The table is written to
# target/peers-network/S<S>/table.md. Not run by CI (minutes on a shared machine).
set -euo pipefail
cd "$(dirname "$0")/../.."
segments="${1:-16}"
span="${2:-1e-3}"
work="target/peers-network/S$segments"
mkdir -p "$work"
python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
  -r benches/peers/requirements.txt
cargo run --release --example network_scale -- "$segments" --no-modes --span "$span" \
  --fine 2 --export "$work"
python3 benches/peers/network.py --work "$work" --out "$work/table.md"
