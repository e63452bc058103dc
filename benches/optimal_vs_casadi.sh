#!/usr/bin/env bash
# Side by side on this machine, one run each: the exact optimal control of `sta` (--ansatz
# optimal:free, min-time --ansatz optimal) and CasADi + IPOPT on the same problems
# (benches/casadi_optimal.py: same model, objective, constraints, a fine grid), with the
# objective, the solve's wall time and the end-state error of both inputs re-simulated by a
# real integrator (`sta simulate` for ours, scipy's DOP853 at rtol 1e-12 for CasADi's).
#
# Usage: benches/optimal_vs_casadi.sh [N]   (N: CasADi's intervals, default 200)
# CasADi, scipy and numpy are installed with pip into a venv under target/ when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-200}

PY=python3
if ! "$PY" -c "import casadi, scipy, numpy" 2>/dev/null; then
    VENV=target/casadi-venv
    if [[ ! -x "$VENV/bin/python" ]]; then
        "$PY" -m venv "$VENV"
    fi
    "$VENV/bin/python" -c "import casadi, scipy, numpy" 2>/dev/null ||
        "$VENV/bin/python" -m pip install --quiet casadi scipy numpy
    PY="$VENV/bin/python"
fi
STA=${STA:-target/release/sta}
[[ -x "$STA" ]] || cargo build --release --quiet --bin sta

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "casadi $("$PY" -c 'import casadi; print(casadi.__version__)'), scipy $("$PY" -c 'import scipy; print(scipy.__version__)'), $("$PY" --version)"
echo

# name | sta arguments | casadi case
CASES=(
  "hanging double l=2,1 d=1 tf=4|--l 2,1 --m 1,1 --system hanging --d 1 --tf 4 --ansatz optimal:free|energy:hanging:2,1:1,1:1:4:free:$N"
  "inverted double l=1,1 d=0.5 tf=2|--l 1,1 --m 1,1 --d 0.5 --tf 2 --ansatz optimal:free|energy:inverted:1,1:1,1:0.5:2:free:$N"
  "hanging triple l=1,1,1 d=1 tf=4|--l 1,1,1 --m 1,1,1 --system hanging --d 1 --tf 4 --ansatz optimal:free|energy:hanging:1,1,1:1,1,1:1:4:free:$N"
  "min-time inverted l=10 d=2 a<=1|MINTIME --l 10 --d 2 --a-max 1 --ansatz optimal:free|mintime:inverted:10:1:2:1:free:$N"
  "min-time, zero end accelerations|MINTIME --l 10 --d 2 --a-max 1 --ansatz optimal|mintime:inverted:10:1:2:1:zero:$N"
  "swing-up, 1 kg cart, F<=20 N, tf=2|--system inverted --l 0.5 --m 0.3 --cart-mass 1 --d 1 --tf 2 --start-theta-deg 180 --ansatz optimal --objective force-energy --f-max 20 --end-accel free|swingup:0.5:0.3:1:1:2:20:$N"
  "swing-up, kinematic cart, tf=2|--system inverted --l 0.5 --m 0.3 --d 1 --tf 2 --start-theta-deg 180 --ansatz optimal --end-accel free|swingchain:0.5:0.3:kin:1:2:-:$N"
  "double swing-up, kinematic, tf=3|--system inverted --l 0.5,0.5 --m 0.3,0.3 --d 1 --tf 3 --start-theta-deg 180,180 --ansatz optimal --end-accel free|swingchain:0.5,0.5:0.3,0.3:kin:1:3:-:$N"
)

# the CPU seconds (user + system) beside the wall time: under load the wall time counts the other
# jobs' share of the cores, and the two processes meet different loads
CPU=$(mktemp)
trap 'rm -f "$CPU"' EXIT
# runs a command, its stdout passed on; its wall and CPU seconds (user + system) into $CPU
cpu_of() {
  "$PY" -c '
import resource, subprocess, sys, time
t0 = time.perf_counter()
out = subprocess.run(sys.argv[2:], stdout=subprocess.PIPE, check=True).stdout
wall = time.perf_counter() - t0
r = resource.getrusage(resource.RUSAGE_CHILDREN)
open(sys.argv[1], "w").write(f"{wall:.4f} {r.ru_utime + r.ru_stime:.4f}\n")
sys.stdout.buffer.write(out)' "$CPU" "$@"
}
printf '%-34s | %-12s %-12s %-9s %-9s | %-12s %-12s %-9s %-9s | %-9s %-7s %-7s\n' case "sta J" "sta end" "sta s" "sta cpu" "casadi J" "casadi end" "casadi s" "cas. cpu" "rel diff" speedup "cpu x"
for c in "${CASES[@]}"; do
  IFS='|' read -r name args case <<<"$c"
  if [[ "$args" == MINTIME* ]]; then
    a=${args#MINTIME }
    # shellcheck disable=SC2086
    json=$(cpu_of "$STA" min-time $a --format json)
    read -r J tf <<<"$("$PY" -c 'import json,sys; r=json.loads(sys.argv[1]); print(r["tf_s"], r["tf_s"])' "$json")"
    # shellcheck disable=SC2086
    sim=$("$STA" simulate ${a/--a-max 1 /} --tf "$tf" --format json 2>/dev/null || true)
  else
    # shellcheck disable=SC2086
    json=$(cpu_of "$STA" design $args --format json)
    J=$("$PY" -c 'import json,sys; print(json.loads(sys.argv[1])["objective_value"])' "$json")
    # shellcheck disable=SC2086
    sim=$("$STA" simulate $args --format json)
  fi
  read -r ours_s ours_cpu <"$CPU"
  ours_end=$("$PY" -c '
import json, sys
try:
    r = json.loads(sys.argv[1])
except Exception:
    print("-"); sys.exit()
links = r.get("links") or []
v = max([abs(l.get("theta_final_rad", 0.0)) for l in links] + [abs(l.get("theta_dot_final_rad_s", 0.0)) for l in links] or [float("nan")])
print(f"{v:.2e}")' "$sim")
  theirs=$("$PY" benches/casadi_optimal.py "$case")
  "$PY" - "$name" "$J" "$ours_end" "$ours_s" "$ours_cpu" "$theirs" <<'PYEOF'
import json, sys
name, J, end, secs, cpu, theirs = sys.argv[1], float(sys.argv[2]), sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), json.loads(sys.argv[6])
cj, cs, cc = theirs["objective"], theirs["seconds"], theirs["cpu_seconds"]
ratio = f'{cc / cpu:.1f}'
print(f'{name:<34} | {J:<12.6g} {end:<12} {secs:<9.3f} {cpu:<9.4f} | {cj:<12.6g} {theirs["end_state_error"]:<12.2e} {cs:<9.3f} {cc:<9.3f} | {abs(J - cj) / abs(cj):<9.2e} {cs / secs:<7.1f} {ratio:<7}  ({theirs["status"]})')
PYEOF
done
