#!/usr/bin/env bash
# duet_stall_probe runs a thread per CPU, stops on SIGTERM with a line per CPU, and refuses a bad
# threshold. usage: stall_probe_test.sh PROBE
set -euo pipefail
probe=$1
out=$(mktemp)
trap 'rm -f "$out"' EXIT

# A bad threshold is a usage error (2).
status=0
"$probe" nothing >/dev/null 2>&1 || status=$?
[ "$status" -eq 2 ] || { echo "a bad threshold gave status $status, not 2" >&2; exit 1; }

"$probe" 50 >"$out" 2>&1 &
pid=$!
sleep 1
kill -TERM "$pid"
wait "$pid"
cat "$out"
cpus=$(nproc)
grep -q "^probe: $cpus CPUs, every 1.0 ms" "$out" || { echo "no first line for $cpus CPUs" >&2; exit 1; }
[ "$(grep -c '^probe: cpu [0-9]*: ' "$out")" -eq "$cpus" ] || { echo "not a line per CPU" >&2; exit 1; }
# About a thousand wake-ups a CPU in the second (at least half, on a loaded machine).
awk '/^probe: cpu [0-9]+: / { if ($4 + 0 < 500) bad = 1 } END { exit bad }' "$out" ||
    { echo "too few wake-ups" >&2; exit 1; }
