# Reads one of duet's report lines, "PREFIX NAME SEP REST" (as "late: Duet Meter: at 1.5 s, ..."):
# returns NAME and splits REST on blanks into `fields`. Loaded before the soak's other awk
# programs (awk -f duet_log.awk -f ...).
function report_entry(prefix, sep, fields,    line, part) {
    line = $0
    sub("^" prefix, "", line)
    split(line, part, sep)
    split(part[2], fields, " ")
    return part[1]
}
