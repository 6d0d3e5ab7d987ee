# The rehearsal engine (app/engine): session files without JACK; the synth client, the server,
# the rehearsal and the headless `duet` on a private jackd with the project's plugins.
find_package(nlohmann_json 3 REQUIRED)

add_executable(duet_test_session session_test.cpp)
target_link_libraries(duet_test_session PRIVATE duet_session duet_test_support duet_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(duet_test_session DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "engine")

# A session played by the offline backend, with the project's plugins (no JACK).
add_executable(duet_test_engine_offline offline_rehearsal_test.cpp)
target_link_libraries(duet_test_engine_offline PRIVATE duet_engine duet_test_support duet_warnings
                      GTest::gtest_main)
add_dependencies(duet_test_engine_offline duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
gtest_discover_tests(duet_test_engine_offline DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "engine")

add_executable(duet_test_engine_jack synth_client_test.cpp server_test.cpp rehearsal_test.cpp
               arm_link_test.cpp headless_test.cpp supervisor_test.cpp transport_test.cpp
               offline_matches_jack_test.cpp session_document_test.cpp)
target_link_libraries(duet_test_engine_jack PRIVATE duet_engine duet_test_support duet_warnings
                      nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_link_libraries(duet_test_engine_jack PRIVATE duet_plugin_vocabulary) # symbols
target_compile_definitions(duet_test_engine_jack PRIVATE DUET_EXE="$<TARGET_FILE:duet>")
add_dependencies(duet_test_engine_jack duet duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
# One label: gtest_discover_tests (CMake 3.25) flattens a list of labels into separate property
# arguments.
gtest_discover_tests(duet_test_engine_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration" TIMEOUT 300
                                ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")
