# The soak's own tool, built in every tree (./run soak uses the release tree, which has no tests).
find_package(Threads REQUIRED)
add_executable(duet_stall_probe stall_probe.cpp)
target_link_libraries(duet_stall_probe PRIVATE Threads::Threads duet_warnings)
set_target_properties(duet_stall_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(DUET_BUILD_TESTS)
    # The soak's count of late callbacks in the machine's stalls, on logs worked by hand: of four
    # late callbacks, the accompanist's lies in a 10 ms stall and the meter's ends inside a 3 ms
    # one; the player's meets none, the robot's ends 14 ms before one.
    add_test(NAME soak.late_in_stalls
             COMMAND awk -f "${CMAKE_CURRENT_SOURCE_DIR}/duet_log.awk"
                     -f "${CMAKE_CURRENT_SOURCE_DIR}/late_in_stalls.awk"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stalls.log"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/duet.log")
    set_tests_properties(soak.late_in_stalls PROPERTIES PASS_REGULAR_EXPRESSION "^2\n$" LABELS soak)
    # The soak's bars not measured beside the cycles skipped, on logs worked by hand (the
    # listeners the meter and the robot, 0.08 s either side of each bar's downbeat): bar 12's
    # window holds a skip of the meter and one of the chords' recorder; bar 40's only the
    # synth's, the meter's ending 15 ms before it; bar 77's a skip of the robot beginning 5 ms
    # before its end; bar 5 comes before the meter's oldest skip kept (duet kept 2 of its 4), so
    # it cannot be judged and counts as lost: three bars.
    add_test(NAME soak.unheard_bars
             COMMAND awk -v "listeners=Duet Meter,Duet Robot"
                     -f "${CMAKE_CURRENT_SOURCE_DIR}/duet_log.awk"
                     -f "${CMAKE_CURRENT_SOURCE_DIR}/unheard_bars.awk"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/unmeasured_bars.txt"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/duet.log")
    set_tests_properties(soak.unheard_bars PROPERTIES LABELS soak PASS_REGULAR_EXPRESSION
        "^bar 5 at 10.000 s: no client skipped a cycle there; not judged, before the oldest skip kept\nbar 12 at 30.000 s: skipped: Duet Meter at 29.950 s \\(11 ms\\); Duet Take Chords at 30.010 s \\(5 ms\\)\nbar 40 at 95.500 s: skipped: Duet Synth at 95.550 s \\(5 ms\\)\nbar 77 at 180.250 s: skipped: Duet Robot at 180.325 s \\(5 ms\\)\n3\n$")
    add_test(NAME soak.stall_probe
             COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/stall_probe_test.sh" $<TARGET_FILE:duet_stall_probe>)
    set_tests_properties(soak.stall_probe PROPERTIES LABELS soak TIMEOUT 30)
endif()
