#!/usr/bin/env bash
# Side by side on this machine: one exact simulation of the paper's Fig. 3 case
# (l = 10 m, d = 2 m, tf = 6 s) with our simulator and with scipy's
# solve_ivp(method="DOP853") at the same tolerances, and the ratio; then the 12 x 10 map of
# the least fictitious angle (d = 1..12 m, l = 2..20 m, optimal tf per cell to 1e-6 s).
#
# Usage: benches/scipy_compare.sh [rtol] [atol] [--scipy-map]
#   --scipy-map also runs the straightforward scipy map (about a minute or more).
# scipy is installed with pip into a venv under target/ when it is not importable already.
set -euo pipefail
cd "$(dirname "$0")/.."

RTOL=${1:-1e-10}
ATOL=${2:-1e-12}
SCIPY_MAP=nomap
[[ "${3:-}" == "--scipy-map" ]] && SCIPY_MAP=map

PY=python3
if ! "$PY" -c "import scipy, numpy" 2>/dev/null; then
    VENV=target/scipy-venv
    if [[ ! -x "$VENV/bin/python" ]]; then
        "$PY" -m venv "$VENV"
    fi
    "$VENV/bin/python" -m pip install --quiet scipy numpy
    PY="$VENV/bin/python"
fi

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "scipy $("$PY" -c 'import scipy; print(scipy.__version__)'), numpy $("$PY" -c 'import numpy; print(numpy.__version__)'), $("$PY" --version)"

cargo build --release --quiet --example bench_simulate
OURS=$(target/release/examples/bench_simulate "$RTOL" "$ATOL" 2000 map)
THEIRS=$("$PY" benches/scipy_compare.py "$RTOL" "$ATOL" 20 "$SCIPY_MAP")
echo "sta:   $OURS"
echo "scipy: $THEIRS"

"$PY" - "$OURS" "$THEIRS" <<'PYEOF'
import json, sys
ours = [json.loads(l) for l in sys.argv[1].splitlines() if l.strip()]
theirs = [json.loads(l) for l in sys.argv[2].splitlines() if l.strip()]
o = {r["case"]: r for r in ours}
t = {r["case"]: r for r in theirs}
a, b = o["fig3"], t["fig3"]
print(f"Fig. 3 case at rtol {a['rtol']:g}, atol {a['atol']:g}:")
print(f"  sta   {a['seconds_per_run']*1e6:10.2f} us/run  ({a['rhs_evaluations']} rhs evaluations, Theta = {a['fictitious_angle_deg']:.10f} deg)")
print(f"  scipy {b['seconds_per_run']*1e6:10.2f} us/run  ({b['rhs_evaluations']} rhs evaluations, Theta = {b['fictitious_angle_deg']:.10f} deg)")
print(f"  ratio scipy/sta = {b['seconds_per_run']/a['seconds_per_run']:.0f}x  (target >= 300x)")
m = o["map12x10"]
print(f"12 x 10 map (optimal tf per cell to 1e-6 s): sta {m['seconds_best']:.3f} s best, "
      f"{m['seconds_median']:.3f} s median of 3 on {m['threads']} threads, {m['simulations']} simulations, "
      f"{m['valid_cells']}/{m['cells']} cells with a valid tf (target < 0.5 s)")
if "map12x10" in t:
    s = t["map12x10"]
    print(f"  scipy (one thread, same search): {s['seconds_best']:.1f} s, {s['simulations']} simulations, "
          f"{s['valid_cells']}/{s['cells']} valid cells; ratio {s['seconds_best']/m['seconds_best']:.0f}x")
PYEOF
