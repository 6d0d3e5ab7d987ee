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
             COMMAND awk -f "${CMAKE_CURRENT_SOURCE_DIR}/late_in_stalls.awk"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stalls.log"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/duet.log")
    set_tests_properties(soak.late_in_stalls PROPERTIES PASS_REGULAR_EXPRESSION "^2\n$" LABELS soak)
    # The soak's bars not measured beside the cycles skipped, on logs worked by hand: bar 12's
    # window (0.15 s either side of 30 s) holds a skip of the meter and one of the chords'
    # recorder, bar 40's only the synth's (the meter's ends 45 ms before it), and bar 77's a skip
    # of the meter beginning 5 ms before its end: two bars lost in the meter's skipped cycles.
    add_test(NAME soak.unheard_bars
             COMMAND awk -v "listener=Duet Meter" -f "${CMAKE_CURRENT_SOURCE_DIR}/unheard_bars.awk"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/unmeasured_bars.txt"
                     "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/duet.log")
    set_tests_properties(soak.unheard_bars PROPERTIES LABELS soak PASS_REGULAR_EXPRESSION
        "^bar 12 at 30.000 s: skipped: Duet Meter at 29.900 s \\(11 ms\\); Duet Take Chords at 30.010 s \\(5 ms\\)\nbar 40 at 95.500 s: skipped: Duet Synth at 95.600 s \\(5 ms\\)\nbar 77 at 180.250 s: skipped: Duet Meter at 180.395 s \\(5 ms\\)\n2\n$")
    add_test(NAME soak.stall_probe
             COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/stall_probe_test.sh" $<TARGET_FILE:duet_stall_probe>)
    set_tests_properties(soak.stall_probe PROPERTIES LABELS soak TIMEOUT 30)
endif()
