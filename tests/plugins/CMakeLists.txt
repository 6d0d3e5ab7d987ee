# Tests of the LV2 plugins: their bundles under lv2_validate, the binaries' exported symbols, the
# meter, the accompanist and the robot in the product's host (host::Instance), and under jalv
# against a private jackd.
pkg_check_modules(LILV REQUIRED IMPORTED_TARGET lilv-0)
pkg_check_modules(LV2 REQUIRED IMPORTED_TARGET lv2)
find_program(LV2_VALIDATE lv2_validate REQUIRED)
set(DUET_SYSTEM_LV2_DIR "/usr/lib/lv2" CACHE PATH "The LV2 specification bundles lv2_validate checks against")

# duet_test_lv2_bundle(<name>): lv2_validate and the exported-symbols check for bundle <name>.
function(duet_test_lv2_bundle name)
    get_target_property(bundle_dir duet_lv2_${name} DUET_LV2_BUNDLE_DIR)
    add_test(NAME lv2_validate_${name}
             COMMAND ${CMAKE_COMMAND} -DLV2_VALIDATE=${LV2_VALIDATE} -DBUNDLE=${bundle_dir}
                     -DSYSTEM_LV2_DIR=${DUET_SYSTEM_LV2_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/validate_bundle.cmake)
    add_test(NAME lv2_exports_${name}
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DMODULE=$<TARGET_FILE:duet_lv2_${name}>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols.cmake)
    set_tests_properties(lv2_validate_${name} lv2_exports_${name} PROPERTIES LABELS "plugins")
endfunction()

duet_test_lv2_bundle(meter)
duet_test_lv2_bundle(accompanist)
duet_test_lv2_bundle(robot)

# The validation check must be able to fail: a deliberately broken bundle has to be reported.
add_test(NAME lv2_validate_reports_a_broken_bundle
         COMMAND ${CMAKE_COMMAND} -DLV2_VALIDATE=${LV2_VALIDATE}
                 -DBUNDLE=${CMAKE_CURRENT_SOURCE_DIR}/broken.lv2
                 -DSYSTEM_LV2_DIR=${DUET_SYSTEM_LV2_DIR}
                 "-DEXPECT_PROBLEM=Use of undefined property"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/validate_bundle.cmake)
set_tests_properties(lv2_validate_reports_a_broken_bundle PROPERTIES LABELS "plugins")

# Shared by the host tests: the test host (a backend of the product's host::Instance), plain lilv
# instances for feature checks, the meter's notify decoder.
add_library(duet_test_lv2_host STATIC lv2_test_host.cpp queued_port_io.cpp plain_instance.cpp
            meter_messages.cpp)
target_include_directories(duet_test_lv2_host PUBLIC
    "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/plugins/meter.lv2")
target_link_libraries(duet_test_lv2_host PUBLIC duet_host duet_test_support PkgConfig::LILV
                      PkgConfig::LV2 PRIVATE duet_warnings)

# The meter in the test host (host::Instance), counting the plugin's allocations.
add_executable(duet_test_plugins_meter meter_lilv_test.cpp)
target_link_libraries(duet_test_plugins_meter PRIVATE duet_test_lv2_host duet_allocation_counter
                      duet_warnings GTest::gtest_main)
add_dependencies(duet_test_plugins_meter duet_lv2_meter)
gtest_discover_tests(duet_test_plugins_meter DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "plugins" ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")

# The accompanist in the test host, counting the plugin's allocations; it runs accompany::Engine
# directly too, to compare.
add_executable(duet_test_plugins_accompanist accompanist_lilv_test.cpp)
target_include_directories(duet_test_plugins_accompanist PRIVATE
    "${PROJECT_SOURCE_DIR}/plugins/accompanist.lv2")
target_link_libraries(duet_test_plugins_accompanist PRIVATE duet_test_lv2_host
                      duet_allocation_counter duet_warnings GTest::gtest_main)
add_dependencies(duet_test_plugins_accompanist duet_lv2_accompanist)
gtest_discover_tests(duet_test_plugins_accompanist DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "plugins" ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")

# The robot in the test host, in real time (a controller keeps the wall clock; the simulated arm the
# host's): the simulated arm, the emulator in process, and an emulated controller on loopback that
# the test kills.
add_executable(duet_test_plugins_robot robot_lilv_test.cpp)
target_include_directories(duet_test_plugins_robot PRIVATE "${PROJECT_SOURCE_DIR}/plugins/robot.lv2")
target_link_libraries(duet_test_plugins_robot PRIVATE duet_test_lv2_host duet_core
                      duet_allocation_counter duet_warnings GTest::gtest_main GTest::gmock)
add_dependencies(duet_test_plugins_robot duet_lv2_robot)
gtest_discover_tests(duet_test_plugins_robot DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "plugins" ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")

# The meter under jalv against a private jackd. With sanitizers the plugin needs their runtime,
# which the uninstrumented jalv lacks: the test preloads gcc's libasan into it.
# JALV: found at the top (the tests are built only with it).
set(jalv_preload "")
set(jalv_can_load_the_plugin TRUE)
if(DUET_SANITIZERS)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                        OUTPUT_VARIABLE jalv_preload OUTPUT_STRIP_TRAILING_WHITESPACE)
    endif()
    if(NOT IS_ABSOLUTE "${jalv_preload}" OR NOT EXISTS "${jalv_preload}")
        message(STATUS "No shared ASan runtime for ${CMAKE_CXX_COMPILER_ID} to preload into jalv: "
                       "the jalv test is left out of this sanitizer build")
        set(jalv_can_load_the_plugin FALSE)
    endif()
endif()
if(jalv_can_load_the_plugin)
    add_executable(duet_test_plugins_jalv meter_jalv_test.cpp jalv_process.cpp)
    target_include_directories(duet_test_plugins_jalv PRIVATE
        "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/plugins/meter.lv2")
    target_compile_definitions(duet_test_plugins_jalv PRIVATE
        DUET_JALV_PROGRAM="${JALV}" DUET_JALV_PRELOAD="${jalv_preload}")
    target_link_libraries(duet_test_plugins_jalv PRIVATE duet_jack duet_test_support util
                          duet_warnings GTest::gtest_main)
    add_dependencies(duet_test_plugins_jalv duet_lv2_meter)
    # One ctest test for the executable: gtest_discover_tests (CMake 3.25) flattens a list of
    # labels into separate property arguments.
    add_test(NAME meter_under_jalv COMMAND duet_test_plugins_jalv)
    set_tests_properties(meter_under_jalv PROPERTIES LABELS "integration;plugins;jack" TIMEOUT 120
                                                      RESOURCE_LOCK ${DUET_JACK_TAKES})

    # The accompanist under jalv, played and recorded through JACK.
    add_executable(duet_test_plugins_accompanist_jalv accompanist_jalv_test.cpp jalv_process.cpp)
    target_include_directories(duet_test_plugins_accompanist_jalv PRIVATE
        "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/plugins/accompanist.lv2")
    target_compile_definitions(duet_test_plugins_accompanist_jalv PRIVATE
        DUET_JALV_PROGRAM="${JALV}" DUET_JALV_PRELOAD="${jalv_preload}")
    target_link_libraries(duet_test_plugins_accompanist_jalv PRIVATE duet_jack duet_test_support
                          util duet_warnings GTest::gtest_main)
    add_dependencies(duet_test_plugins_accompanist_jalv duet_lv2_accompanist)
    # A ctest test per case: the four melodies play in real time, each on its own server, side
    # by side with the other tests but one at a time (DUET_JACK_TAKES: they compare a take frame
    # for frame with the offline engine, and play it again when it had an xrun).
    add_test(NAME accompanist_under_jalv
             COMMAND duet_test_plugins_accompanist_jalv "--gtest_filter=AccompanistUnderJalv.*")
    set(jalv_cases accompanist_under_jalv)
    foreach(index RANGE 3)
        add_test(NAME accompanist_under_jalv_melody_${index}
                 COMMAND duet_test_plugins_accompanist_jalv
                         "--gtest_filter=BundledMelodies/HumanMelodyUnderJalv.*/${index}")
        list(APPEND jalv_cases accompanist_under_jalv_melody_${index})
    endforeach()
    set_tests_properties(${jalv_cases} PROPERTIES LABELS "integration;plugins;jack" TIMEOUT 300
                                                  COST 60 RESOURCE_LOCK ${DUET_JACK_TAKES})
    # A rehearsal under two jalvs: the accompanist's cues drive the robot on the emulator.
    add_executable(duet_test_plugins_robot_jalv robot_jalv_test.cpp jalv_process.cpp)
    target_include_directories(duet_test_plugins_robot_jalv PRIVATE
        "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/plugins/accompanist.lv2"
        "${PROJECT_SOURCE_DIR}/plugins/robot.lv2")
    target_compile_definitions(duet_test_plugins_robot_jalv PRIVATE
        DUET_JALV_PROGRAM="${JALV}" DUET_JALV_PRELOAD="${jalv_preload}")
    target_link_libraries(duet_test_plugins_robot_jalv PRIVATE duet_jack duet_test_support util
                          duet_warnings GTest::gtest_main)
    add_dependencies(duet_test_plugins_robot_jalv duet_lv2_accompanist duet_lv2_robot)
    add_test(NAME robot_under_jalv COMMAND duet_test_plugins_robot_jalv)
    set_tests_properties(robot_under_jalv PROPERTIES LABELS "integration;plugins;jack" TIMEOUT 240
                                                      COST 40 RESOURCE_LOCK ${DUET_JACK_TAKES})
endif()
