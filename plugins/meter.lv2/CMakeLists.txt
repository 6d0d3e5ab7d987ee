# The Duet Meter: time gaps, phase locking and keystroke deviations between two players, live.
duet_add_lv2_bundle(
    NAME meter
    SOURCES
        lv2_entry.cpp
        meter.cpp
        note_ons.cpp
        bar_messages.cpp
        settings.cpp
        ../common/host_clock.cpp
    TTL
        manifest.ttl.in
        meter.ttl)
