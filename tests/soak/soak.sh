#!/usr/bin/env bash
# A soak: a headless rehearsal for MINUTES on a private JACK server (dummy backend): the demo
# session, its player looping the melody, the arm simulated, the meter on, the take recorded. While
# it plays, duet's resident memory is sampled; afterwards the server's log, duet's report and the
# take give the figures, written to OUT_DIR/soak.md:
#   - late cycles caused by Duet's clients: process callbacks that overran their period by their
#     own work (their thread's CPU time), or that overran it and blocked (gave up the CPU on their
#     own: a lock, I/O, a page brought in). The cycles jackd reports late, and the clients it
#     lists as unfinished in them, are reported beside: those include every client the machine
#     did not run in time (jackd names each client after a late one; the dummy backend's own
#     timer wakes late). On a virtual machine a stalled virtual CPU's time is charged to the
#     thread it stalled, as if it were work, so with STALL_PROBE (duet_stall_probe: a thread per
#     CPU above JACK's priority, waking every millisecond) each late callback is set beside the
#     machine's stalls: one that a stall of at least STALL_MS overlaps was the machine's, and
#     the goal counts the others;
#   - resident memory after the first minute and at most after it (flat: within 5 %);
#   - notes still sounding once the player has stopped and the last chord is over (stuck notes);
#   - the bars the meter measured against the bars both played: every bar the human played but
#     the first of each playback, which has no chord (the accompanist's chord for a bar comes
#     from the bar before it, and a playback comes in after a bar's rest). Each bar it did not
#     measure is set beside the cycles duet's clients skipped there (duet's "skip:" lines): MIDI
#     that reached the robot or the meter only in a cycle the server did not run it in never
#     came to it, so such a bar was lost by the machine, and the goal counts the others.
# Exits 1 when a goal is missed, 2 on a usage error.
#
# usage: soak.sh DUET_EXECUTABLE MINUTES OUT_DIR [STALL_PROBE]
set -euo pipefail

[ $# -eq 3 ] || [ $# -eq 4 ] ||
    { echo "usage: $0 DUET_EXECUTABLE MINUTES OUT_DIR [STALL_PROBE]" >&2; exit 2; }
duet=$1
minutes=$2
out=$3
probe=${4:-}
stall_ms=2 # a wake-up this late is a stall of the machine (the probe wakes every millisecond)
[[ "$minutes" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: MINUTES must be a number" >&2; exit 2; }
seconds=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')
[ "$seconds" -ge 30 ] || { echo "soak: at least half a minute" >&2; exit 2; }

say() { printf '==> %s\n' "$*" >&2; }
mkdir -p "$out"
rm -f "$out"/{jackd.log,duet.log,rss.tsv,soak.md,stalls.log,unmeasured.txt}

name="duet-soak-$$"
jack_pid=""
duet_pid=""
probe_pid=""
cleanup() {
    [ -n "$duet_pid" ] && kill "$duet_pid" 2>/dev/null || true
    [ -n "$probe_pid" ] && kill "$probe_pid" 2>/dev/null || true
    if [ -n "$jack_pid" ]; then
        kill "$jack_pid" 2>/dev/null || true
        wait "$jack_pid" 2>/dev/null || true
    fi
}
trap cleanup EXIT

say "private JACK server $name (dummy, 48 kHz, 256 frames)"
JACK_NO_AUDIO_RESERVATION=1 DBUS_SESSION_BUS_ADDRESS=disabled: \
    jackd -n "$name" -d dummy -r 48000 -p 256 >"$out/jackd.log" 2>&1 &
jack_pid=$!
jack_wait -w -s "$name" -t 20 >/dev/null ||
    { cat "$out/jackd.log" >&2; echo "soak: jackd did not come up" >&2; exit 1; }

if [ -n "$probe" ]; then
    say "the machine's stalls: $probe $stall_ms"
    "$probe" "$stall_ms" >"$out/stalls.log" 2>&1 &
    probe_pid=$!
fi

say "duet plays the demo session in a loop for $seconds s"
"$duet" --headless --demo --loop --seconds "$seconds" --server "$name" --no-start-server \
    --take "$out/take" >"$out/duet.log" 2>&1 &
duet_pid=$!
began=$(date +%s)
printf 'seconds\trss_kib\tlocked_kib\n' >"$out/rss.tsv"
# Samples while the melody plays; writing the take afterwards is not the rehearsal.
while kill -0 "$duet_pid" 2>/dev/null; do
    now=$(($(date +%s) - began))
    [ "$now" -ge "$seconds" ] && break
    read -r rss locked < <(awk '/^VmRSS:/ { r = $2 } /^VmLck:/ { l = $2 } END { print r, l + 0 }' \
        "/proc/$duet_pid/status" 2>/dev/null) || rss=""
    [ -n "$rss" ] && printf '%s\t%s\t%s\n' "$now" "$rss" "$locked" >>"$out/rss.tsv"
    sleep 5
done
status=0
wait "$duet_pid" || status=$?
duet_pid=""
if [ -n "$probe_pid" ]; then
    kill "$probe_pid" 2>/dev/null || true
    wait "$probe_pid" 2>/dev/null || true
    probe_pid=""
fi
grep -v '^skip: ' "$out/duet.log" >&2 || true
[ "$status" -eq 0 ] || { echo "soak: duet exited with status $status" >&2; exit 1; }

# The figures.
# jackd writes one "Process error" per cycle that missed its deadline, and one XRun line for each
# client that had not finished in it (every client after a late one in the graph).
late_cycles=$(grep -c 'ProcessGraphAsyncMaster: Process error' "$out/jackd.log" || true)
client_xruns=$(grep -cE 'JackEngine::XRun: client (= )?Duet' "$out/jackd.log" || true)
blamed=$(grep -E 'JackEngine::XRun: client (= )?Duet' "$out/jackd.log" |
    sed -E 's/.*client (= )?(Duet [A-Za-z ]+) (was not finished|finished after).*/\2/' |
    sort | uniq -c | sort -rn | awk '{ n = $1; $1 = ""; printf "%s%s %d", sep, substr($0, 2), n; sep = ", " }')
other_client_xruns=$(grep -E 'JackEngine::XRun: client' "$out/jackd.log" | grep -vcE 'client (= )?Duet' || true)
driver_xruns=$(grep -c 'JackTimedDriver::Process XRun' "$out/jackd.log" || true)
# The first sample after a minute (or after a tenth of a shorter run) is the reference.
warm=$((seconds / 10 < 60 ? seconds / 10 : 60))
read -r rss_ref rss_max rss_last < <(awk -v warm="$warm" 'NR > 1 && $1 >= warm {
        if (ref == "") ref = $2; if ($2 > max) max = $2; last = $2 }
    END { print ref, max, last }' "$out/rss.tsv")
growth=$(awk -v r="$rss_ref" -v m="$rss_max" 'BEGIN { printf "%.2f", 100 * (m - r) / r }')
field() { sed -nE "s/^$1 = ([0-9.eE+-]+)$/\\1/p" "$out/duet.log" | tail -1; }
locked_max=$(awk 'NR > 1 && $3 > m { m = $3 } END { print m + 0 }' "$out/rss.tsv")
memory_locked=$([ "$locked_max" -gt 0 ] &&
    echo "yes: mappings of $((locked_max / 1024)) MiB, each page locked as it is touched" ||
    echo "no: $(sed -nE 's/^duet: memory not locked in RAM: //p' "$out/duet.log")")
bars_measured=$(field 'meter: bars_measured')
sounding=$(sed -nE 's/^take: .*, ([0-9]+) still sounding at the end$/\1/p' "$out/duet.log")
playbacks=$(sed -nE 's/^player: ([0-9]+) playbacks.*/\1/p' "$out/duet.log")
bars_played=$(sed -nE 's/^player: .* ([0-9]+) bars played.*/\1/p' "$out/duet.log")
# duet's "process:" lines: NAME: N periods; work mean X ms, longest Y ms, O over; B blocked;
# wall mean X ms, longest Y ms, O over; L late by itself
process_re='^process: (.*): ([0-9]+) periods; work mean ([0-9.]+) ms, longest ([0-9.]+) ms, ([0-9]+) over; ([0-9]+) blocked; wall mean ([0-9.]+) ms, longest ([0-9.]+) ms, ([0-9]+) over; ([0-9]+) late by itself$'
process_fields() { PROCESS_RE="$process_re" perl -ne 'print join("\t", @{^CAPTURE}), "\n" if /$ENV{PROCESS_RE}/' "$out/duet.log"; }
duet_overruns=$(process_fields | awk -F '\t' '{ n += $10 } END { print n + 0 }')
clients_timed=$(grep -cE "$process_re" "$out/duet.log" || true)
# Each late callback duet kept ("late: NAME: at T s, work X ms, wall Y ms") beside the probe's
# stalls ("stall: cpu N at T s, L ms late"): in a stall when one overlaps it (1 ms either side).
stalls_seen=""
in_stalls=""
if [ -n "$probe" ] && grep -q '^probe: cpu' "$out/stalls.log"; then
    stalls_seen=$(grep -c '^stall:' "$out/stalls.log" || true)
    in_stalls=$(awk -f "$(dirname "$0")/duet_log.awk" -f "$(dirname "$0")/late_in_stalls.awk" \
        "$out/stalls.log" "$out/duet.log")
fi
late_kept=$(grep -c '^late: ' "$out/duet.log" || true)
# The goal's count: every late callback, less those a stall of the machine overlapped.
duet_caused=$duet_overruns
[ -n "$in_stalls" ] && duet_caused=$((duet_overruns - in_stalls))

problems=()
[ "$clients_timed" -gt 0 ] || problems+=("duet reported no process timing")
[ "$duet_caused" -eq 0 ] ||
    problems+=("$duet_caused of Duet's process callbacks overran their period by their own work, or blocked and overran it${in_stalls:+, with no stall of the machine beside them}")
awk -v g="$growth" 'BEGIN { exit !(g <= 5.0) }' || problems+=("resident memory grew $growth %")
[ "${sounding:-1}" -eq 0 ] || problems+=("${sounding:-?} notes still sounding at the end")
bars_together=""
[ -n "$bars_played" ] && [ -n "$playbacks" ] && bars_together=$((bars_played - playbacks))
# Each bar both played that the meter did not measure (a chord struck for it, the human's downbeat
# recorded), at the human's downbeat on the take's clock, beside the cycles duet's clients skipped
# there; those in a cycle skipped by a client on the partner's way to the meter (the robot, which
# the cues reach, or the meter itself) were lost by the machine.
take_json="$out/take/take.json"
listeners="Duet Robot,Duet Meter"
window=0.08 # s either side of a bar's downbeat where a listener's skip explains it
jq -r '(.accompanist_bars | map(select(.strokes >= 1 and .chord != null) | .number)) as $struck
    | (.analysis.per_bar | map({key: (.number | tostring), value: .human_beat}) | from_entries)
        as $human
    | .meter_bars[] | select(.time_gap == null) | .number as $n
    | select(any($struck[]; . == $n) and $human[$n | tostring] != null)
    | "bar \($n) at \($human[$n | tostring])"' "$take_json" >"$out/unmeasured.txt" ||
    problems+=("cannot read the take $take_json")
rate=$(jq -r .sample_rate "$take_json" 2>/dev/null || true)
[[ "$rate" =~ ^[1-9][0-9]*([.][0-9]+)?$ ]] || { problems+=("the take names no sample rate"); rate=48000; }
unmeasured_report=$(awk -v listeners="$listeners" -v rate="$rate" -v window="$window" \
    -f "$(dirname "$0")/duet_log.awk" -f "$(dirname "$0")/unheard_bars.awk" \
    "$out/unmeasured.txt" "$out/duet.log") ||
    problems+=("cannot set the bars not measured beside the skipped cycles")
lost_in_skips=$(tail -1 <<<"$unmeasured_report")
[[ "$lost_in_skips" =~ ^[0-9]+$ ]] || lost_in_skips=0
unmeasured=$(grep -c '^bar ' "$out/unmeasured.txt" || true)
[ $((unmeasured - lost_in_skips)) -eq 0 ] ||
    problems+=("$((unmeasured - lost_in_skips)) bars both played went unmeasured outside the cycles the robot and the meter skipped")
skips_of() { sed -nE "s/^skipped: $1: ([0-9]+) times.*/\\1/p" "$out/duet.log"; }
[ -n "$bars_measured" ] && [ -n "$bars_together" ] &&
    awk -v m="$bars_measured" -v l="$lost_in_skips" -v p="$bars_together" \
        'BEGIN { exit !(m + l >= p) }' ||
    problems+=("the meter measured ${bars_measured:-?} of the ${bars_together:-?} bars both played, and the cycles skipped explain ${lost_in_skips:-?} of the others")

{
    echo "# Soak: $minutes minutes"
    echo
    echo "\`./run soak $minutes\` on $(nproc) cores, $(date -u +%Y-%m-%d): the demo session (player"
    echo "looping, arm simulated, meter on) on a private jackd (dummy, 48 kHz, 256 frames)."
    echo
    echo "| figure | value | goal |"
    echo "| --- | ---: | --- |"
    echo "| Duet's callbacks late by themselves: over the period by their own work (the thread's CPU time), or blocked and over it | $duet_overruns | |"
    if [ -n "$in_stalls" ]; then
        echo "| of those kept with their time, in a stall of the machine (the probe's wake-up ≥ $stall_ms ms late on a CPU, overlapping) | $in_stalls of $late_kept | |"
        echo "| stalls of the machine the probe saw (wake-ups ≥ $stall_ms ms late) | $stalls_seen | |"
        echo "| the probe, per CPU | $(sed -nE 's/^probe: cpu ([0-9]+): (.*)$/cpu \1: \2/p' "$out/stalls.log" | paste -sd ';' | sed 's/;/; /g') | |"
    fi
    echo "| late cycles Duet caused: late by themselves${in_stalls:+, outside the stalls of the machine} | $duet_caused | 0 |"
    echo "| cycles that missed their deadline (jackd's \"Process error\") | $late_cycles | |"
    echo "| clients jackd lists unfinished in them, Duet's | $client_xruns | |"
    echo "| by client | ${blamed:-none} | |"
    echo "| xruns blamed on other clients | $other_client_xruns | |"
    echo "| driver xruns (the machine: the dummy timer woke late) | $driver_xruns | |"
    echo "| resident memory after $warm s | $((rss_ref / 1024)) MiB | |"
    echo "| resident memory, most after that | $((rss_max / 1024)) MiB (+$growth %) | ≤ +5 % |"
    echo "| resident memory at the end | $((rss_last / 1024)) MiB | |"
    echo "| memory locked in RAM (duet's mlockall; VmLck) | $memory_locked | |"
    echo "| playbacks of the melody | ${playbacks:-?} | |"
    echo "| bars the human played / both played (all but each playback's first) | ${bars_played:-?} / ${bars_together:-?} | |"
    echo "| bars measured by the meter | ${bars_measured:-?} | |"
    skipped_by=""
    IFS=, read -ra listener_names <<<"$listeners"
    for listener in "${listener_names[@]}"; do
        skipped_by+="${skipped_by:+, }$listener $(skips_of "$listener" || true)"
    done
    echo "| cycles the robot and the meter skipped (the server ran them late, or not at all, in a stall) | $skipped_by | |"
    echo "| bars both played (a chord struck, the human's downbeat recorded) the meter did not measure | $unmeasured | |"
    echo "| of those, in a cycle the robot or the meter skipped | ${lost_in_skips:-?} | all of them; with those measured, all that both played |"
    echo "| notes still sounding at the end | ${sounding:-?} | 0 |"
    echo
    echo "Each client's process callbacks (duet's \"process:\" lines): their work by the thread's CPU"
    echo "clock, and their length by the wall clock (waiting for the machine included); \"over\":"
    echo "callbacks longer than their period."
    echo
    echo "| client | periods | work: mean | longest | over | blocked | wall: mean | longest | over | late by itself |"
    echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    process_fields | awk -F '\t' '{ printf "| %s | %s | %s ms | %s ms | %s | %s | %s ms | %s ms | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10 }'
    echo
    echo "The bars both played that the meter did not measure, at the human's downbeat on the take's"
    echo "clock, and the cycles duet's clients skipped within $window s of it (duet's \"skip:\" lines):"
    echo
    sed '$d' <<<"$unmeasured_report" | sed 's/^/- /'
    [ "$(wc -l <<<"$unmeasured_report")" -gt 1 ] || echo "- none"
} >"$out/soak.md"
cat "$out/soak.md"
if [ ${#problems[@]} -gt 0 ]; then
    printf 'soak: %s\n' "${problems[@]}" >&2
    exit 1
fi
say "soak passed; figures in $out/soak.md"
