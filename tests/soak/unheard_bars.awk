# Sets each bar the meter did not measure beside the cycles duet's clients skipped there.
#   awk -v listeners=CLIENT[,CLIENT...] -f duet_log.awk -f unheard_bars.awk BARS DUET_LOG
# BARS: "bar N at T" lines, one per bar both played that the meter did not measure, T the
# human's downbeat on the take's clock (s), about where the partner's stroke was due. DUET_LOG:
# duet's "skip: NAME: at F s of the take, K frames, noticed at S s" lines (F the first frame not
# run, on the take's clock; K frames from there at the take's rate, 48 kHz unless -v rate=...)
# and "skipped: NAME: C times, ..." (all of a client's skips; duet keeps only the latest). A bar
# is lost in a skipped cycle when a skip of one of `listeners` (the clients on the partner's way
# to the meter, the meter among them: MIDI that reached one only in a cycle it skipped never came
# to it) overlaps the `window` s (0.08 unless set) either side of T. A bar before the oldest skip
# kept of a listener that skipped more than duet kept cannot be judged: it is counted as lost,
# and its line says so. Prints a line per bar, naming every client that skipped a cycle in its
# window, then the count of bars lost in a listener's skipped cycle.
BEGIN {
    if (rate == "") rate = 48000
    if (window == "") window = 0.08
    n_listeners = split(listeners, listed, ",")
    for (i = 1; i <= n_listeners; ++i)
        listening[listed[i]] = 1
}
FILENAME == ARGV[1] {
    if ($1 == "bar") {
        bar[++bars] = $2
        at[bars] = $4
    }
    next
}
/^skipped: / {
    total[report_entry("skipped: ", ": ", f)] = f[1]
    next
}
/^skip: / {
    client = report_entry("skip: ", ": at ", f)
    name[++skips] = client
    from[skips] = f[1]
    to[skips] = f[1] + f[6] / rate
    ++kept[client]
    if (!(client in oldest) || f[1] < oldest[client])
        oldest[client] = f[1]
}
END {
    # Before this time a listener's skips are not all kept.
    judged_from = -1e300
    for (client in listening)
        if (total[client] > kept[client] && oldest[client] > judged_from)
            judged_from = oldest[client]
    for (b = 1; b <= bars; ++b) {
        seen = ""
        lost = 0
        for (s = 1; s <= skips; ++s)
            if (from[s] <= at[b] + window && to[s] >= at[b] - window) {
                seen = seen sprintf("%s%s at %.3f s (%d ms)", seen == "" ? "" : "; ", name[s],
                                    from[s], (to[s] - from[s]) * 1000 + 0.5)
                if (name[s] in listening)
                    lost = 1
            }
        text = seen == "" ? "no client skipped a cycle there" : "skipped: " seen
        if (at[b] < judged_from && !lost) {
            lost = 1
            text = text "; not judged, before the oldest skip kept"
        }
        printf "bar %d at %.3f s: %s\n", bar[b], at[b], text
        inside += lost
    }
    print inside + 0
}
