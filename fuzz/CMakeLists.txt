# Fuzz targets: each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput. With DUET_FUZZERS (clang) they
# link libFuzzer; otherwise they link replay_main.cpp and ctest replays fuzz/seeds/<name>/ through them.
add_custom_target(duet_fuzzers)
file(GLOB fuzz_targets CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(source IN LISTS fuzz_targets)
    get_filename_component(target ${source} NAME_WE)
    string(REGEX REPLACE "^fuzz_" "" seeds ${target})
    if(DUET_FUZZERS)
        add_executable(${target} ${source})
        target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    else()
        add_executable(${target} ${source} replay_main.cpp)
        if(DUET_BUILD_TESTS)
            add_test(NAME fuzz_replay.${seeds}
                     COMMAND ${target} "${CMAKE_CURRENT_SOURCE_DIR}/seeds/${seeds}")
            set_tests_properties(fuzz_replay.${seeds} PROPERTIES LABELS "fuzz")
        endif()
    endif()
    target_link_libraries(${target} PRIVATE duet_core duet_warnings)
    add_dependencies(duet_fuzzers ${target})
endforeach()
# The session parser lives in app/engine (duet_session, no JACK).
target_link_libraries(fuzz_session PRIVATE duet_session)
# The NSM client (app/nsm, liblo).
target_link_libraries(fuzz_nsm PRIVATE duet_nsm)
