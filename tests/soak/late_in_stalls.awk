# Counts the late callbacks of duet's report that a stall of the machine overlapped.
#   awk -f duet_log.awk -f late_in_stalls.awk STALLS_LOG DUET_LOG
# STALLS_LOG: duet_stall_probe's "stall: cpu N at T s, L ms late" lines (T the intended wake-up,
# L how late it came: the CPU was the machine's from T to T + L). DUET_LOG: duet's "late: NAME:
# at B s, work X ms, wall Y ms" lines (B when the callback began, Y how long it took). A callback
# is in a stall when one overlaps [B, B + Y], a millisecond either side (the probe wakes every
# millisecond). Prints the count.
FILENAME == ARGV[1] {
    if ($1 == "stall:") {
        start[++n] = $5
        end[n] = $5 + $7 / 1000
    }
    next
}
/^late: / {
    report_entry("late: ", ": at ", f)
    began = f[1]
    wall = f[7] / 1000
    for (i = 1; i <= n; ++i)
        if (start[i] <= began + wall + 0.001 && end[i] >= began - 0.001) {
            ++inside
            break
        }
}
END { print inside + 0 }
