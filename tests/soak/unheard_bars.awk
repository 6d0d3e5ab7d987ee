# Sets each bar the meter did not measure beside the cycles duet's clients skipped there.
#   awk -v listener=CLIENT -f unheard_bars.awk BARS DUET_LOG
# BARS: "bar N at T" lines, one per bar both played that the meter did not measure, T the
# human's downbeat on the take's clock (s), where the partner's stroke was due. DUET_LOG: duet's
# "skip: NAME: at F s of the take, K frames, noticed at S s" lines (F the first frame not run,
# on the take's clock; K frames from there at the take's rate, 48 kHz unless -v rate=...). A
# bar is lost in a skipped cycle when one of `listener`'s (the meter) overlaps the window of
# `window` s (0.15 unless set) either side of T: a note that reached it only in that cycle
# never came to it. Prints a line per bar, naming every client that skipped a cycle in its
# window, then the count of bars lost in a skipped cycle of the listener.
BEGIN {
    if (rate == "") rate = 48000
    if (window == "") window = 0.15
}
FNR == NR {
    if ($1 == "bar") {
        bar[++bars] = $2
        at[bars] = $4
    }
    next
}
/^skip: / {
    line = $0
    sub(/^skip: /, "", line)
    split(line, part, ": at ")
    split(part[2], f, " ")
    name[++skips] = part[1]
    from[skips] = f[1]
    to[skips] = f[1] + f[6] / rate
}
END {
    for (b = 1; b <= bars; ++b) {
        seen = ""
        lost = 0
        for (s = 1; s <= skips; ++s)
            if (from[s] <= at[b] + window && to[s] >= at[b] - window) {
                seen = seen sprintf("%s%s at %.3f s (%d ms)", seen == "" ? "" : "; ", name[s],
                                    from[s], (to[s] - from[s]) * 1000 + 0.5)
                if (name[s] == listener)
                    lost = 1
            }
        printf "bar %d at %.3f s: %s\n", bar[b], at[b],
               seen == "" ? "no client skipped a cycle there" : "skipped: " seen
        inside += lost
    }
    print inside + 0
}
