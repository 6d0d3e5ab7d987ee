# The host engine (app/host): the lilv world, ports, presets and errors without JACK; the plugin
# instances as JACK clients against a private jackd, with the project's accompanist.

# A test bundle beside the project's: two plugins that cannot run (one whose binary has no
# descriptor for it, one requiring a feature no host has) and a preset for the accompanist.
set(host_test_lv2_dir "${CMAKE_CURRENT_BINARY_DIR}/lv2")
get_target_property(accompanist_bundle duet_lv2_accompanist DUET_LV2_BUNDLE_DIR)
set(DUET_TEST_FOREIGN_BINARY "file://${accompanist_bundle}/accompanist${CMAKE_SHARED_MODULE_SUFFIX}")
configure_file(duet-host-test.lv2/manifest.ttl.in
               "${host_test_lv2_dir}/duet-host-test.lv2/manifest.ttl" @ONLY)
configure_file(duet-host-test.lv2/presets.ttl
               "${host_test_lv2_dir}/duet-host-test.lv2/presets.ttl" COPYONLY)
set(host_test_lv2_path "${DUET_LV2_BUILD_DIR}:${host_test_lv2_dir}")

add_executable(duet_test_host world_test.cpp ports_test.cpp urid_map_test.cpp byte_ring_test.cpp
               plugin_log_test.cpp midi_bridge_test.cpp)
target_link_libraries(duet_test_host PRIVATE duet_host duet_test_support duet_warnings
                      GTest::gtest_main)
add_dependencies(duet_test_host duet_lv2_accompanist duet_lv2_meter)
# The offline backend: the project's plugins connected and run from a simulated clock.
add_executable(duet_test_host_offline offline_graph_test.cpp parameters_test.cpp)
target_include_directories(duet_test_host_offline PRIVATE "${PROJECT_SOURCE_DIR}/tests/plugins"
                           "${PROJECT_SOURCE_DIR}/plugins/meter.lv2")
target_link_libraries(duet_test_host_offline PRIVATE duet_host duet_test_support duet_warnings
                      GTest::gmock GTest::gtest_main)
add_dependencies(duet_test_host_offline duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
gtest_discover_tests(duet_test_host_offline DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "host" ENVIRONMENT "LV2_PATH=${host_test_lv2_path}")
gtest_discover_tests(duet_test_host DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "host" ENVIRONMENT "LV2_PATH=${host_test_lv2_path}")

add_executable(duet_test_host_jack instance_ports_test.cpp instance_play_test.cpp
               instance_state_test.cpp instance_errors_test.cpp)
target_include_directories(duet_test_host_jack PRIVATE "${PROJECT_SOURCE_DIR}/tests/plugins"
                           "${PROJECT_SOURCE_DIR}/plugins/accompanist.lv2")
target_link_libraries(duet_test_host_jack PRIVATE duet_host duet_test_support duet_warnings
                      GTest::gtest_main)
add_dependencies(duet_test_host_jack duet_lv2_accompanist duet_lv2_meter)
# One label: gtest_discover_tests (CMake 3.25) flattens a list of labels into separate property
# arguments.
gtest_discover_tests(duet_test_host_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration" TIMEOUT 300
                                RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE}
                                ENVIRONMENT "LV2_PATH=${host_test_lv2_path}")
