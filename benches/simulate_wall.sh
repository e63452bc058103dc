#!/bin/sh
# Wall time of one `sta simulate --l 10 --d 2 --tf 6 --format json` (the paper's Fig. 3 move,
# process start to exit): BLOCKS blocks of N runs each, every block timed as a whole (a run is
# a few milliseconds, below the 10 ms resolution of /usr/bin/time); prints the per-run time of
# the best and the median block.
# Run: sh benches/simulate_wall.sh [BINARY] [N] [BLOCKS]
set -eu
bin=${1:-target/release/sta}
n=${2:-100}
blocks=${3:-7}
out=$(mktemp)
b=0
while [ "$b" -lt "$blocks" ]; do
    t0=$(date +%s%N)
    i=0
    while [ "$i" -lt "$n" ]; do
        "$bin" simulate --l 10 --d 2 --tf 6 --format json >/dev/null
        i=$((i + 1))
    done
    t1=$(date +%s%N)
    echo "$(( (t1 - t0) / n ))" >>"$out"
    b=$((b + 1))
done
sort -n "$out" | awk -v n="$n" '{a[NR]=$1} END {printf "%d blocks of %d runs: per run best %.2f ms, median %.2f ms, worst %.2f ms\n", NR, n, a[1]/1e6, a[int((NR+1)/2)]/1e6, a[NR]/1e6}'
rm -f "$out"
