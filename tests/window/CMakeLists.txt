# The rehearsal window (app/window) on a private jackd with the project's plugins: offscreen, and
# once under Xvfb for a screenshot of the real window (build/tests/window/screenshots/). The test
# main (shared with the widgets' tests) picks the offscreen platform unless one is set.
find_package(nlohmann_json 3 REQUIRED)

pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)

# The session-manager test talks to the NSM client tests' fake server.
add_executable(duet_test_window "${PROJECT_SOURCE_DIR}/tests/ui_widgets/main.cpp"
               main_window_test.cpp server_loss_test.cpp nsm_link_test.cpp
               duet_window_command_test.cpp player_dialog_test.cpp
               "${PROJECT_SOURCE_DIR}/tests/nsm/fake_nsm_server.cpp")
target_include_directories(duet_test_window PRIVATE "${PROJECT_SOURCE_DIR}/tests/engine"
                           "${PROJECT_SOURCE_DIR}/tests/nsm")
target_link_libraries(duet_test_window PRIVATE duet_window duet_test_support duet_warnings
                      nlohmann_json::nlohmann_json PkgConfig::LIBLO Qt6::Test GTest::gtest)
target_compile_definitions(duet_test_window PRIVATE DUET_EXE="$<TARGET_FILE:duet>")
add_dependencies(duet_test_window duet duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
gtest_discover_tests(duet_test_window DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration" TIMEOUT 300 COST 20
                                RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE}
                                ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR}")

# The window on a real X server (Xvfb): the run that plays the melody, saving
# screenshots/main-window-xcb.png for people to look at.
find_program(DUET_XVFB_RUN xvfb-run)
if(DUET_XVFB_RUN)
    add_test(NAME window_under_xvfb
             COMMAND "${DUET_XVFB_RUN}" -a -s "-screen 0 1600x1000x24"
                     "$<TARGET_FILE:duet_test_window>"
                     "--gtest_filter=MainWindowTest.AMelodyPlayedMovesTheChordLaneTheMetersAndThePianoRoll")
    set_tests_properties(window_under_xvfb PROPERTIES LABELS "integration"
                         RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE}
                         TIMEOUT 300
                         ENVIRONMENT "LV2_PATH=${DUET_LV2_BUILD_DIR};QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/xcb.supp")
endif()
