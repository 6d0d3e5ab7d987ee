# The rehearsal engine (app/engine): session files without JACK; the synth client, the server,
# the rehearsal and the headless `duet` on a private jackd with the project's plugins.
find_package(nlohmann_json 3 REQUIRED)

add_executable(duet_test_session session_test.cpp)
target_link_libraries(duet_test_session PRIVATE duet_session duet_test_support duet_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(duet_test_session DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "engine")

add_executable(duet_test_engine_jack synth_client_test.cpp server_test.cpp rehearsal_test.cpp
               arm_link_test.cpp headless_test.cpp supervisor_test.cpp transport_test.cpp)
target_link_libraries(duet_test_engine_jack PRIVATE duet_engine duet_test_support duet_warnings
                      nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_include_directories(duet_test_engine_jack PRIVATE "${PROJECT_SOURCE_DIR}/plugins") # symbols
target_compile_definitions(duet_test_engine_jack PRIVATE DUET_EXE="$<TARGET_FILE:duet>")
add_dependencies(duet_test_engine_jack duet duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
# One label: gtest_discover_tests (CMake 3.25) flattens a list of labels into separate property
# arguments.
gtest_discover_tests(duet_test_engine_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration" TIMEOUT 300
                                ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")
