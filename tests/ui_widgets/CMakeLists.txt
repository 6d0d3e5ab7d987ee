# ui/widgets: the rehearsal window's widgets on the offscreen platform. duet_test_ui_widgets drives
# them through fake surfaces over the plugins' real port descriptions (lilv, no JACK);
# duet_test_ui_widgets_jack through real plugin instances on a private jackd. The test main picks
# the offscreen platform; ENVIRONMENT holds one variable (gtest_discover_tests in CMake 3.25 splits
# a list of them into separate property arguments).
set(ui_widgets_lv2_path "${DUET_LV2_BUILD_DIR}")
set(ui_widgets_plugins duet_lv2_accompanist duet_lv2_robot duet_lv2_meter)

add_executable(duet_test_ui_widgets main.cpp plugin_strip_test.cpp chord_lane_test.cpp
               meter_panel_test.cpp robot_panel_test.cpp piano_roll_view_test.cpp
               calibration_editor_test.cpp)
target_include_directories(duet_test_ui_widgets PRIVATE "${PROJECT_SOURCE_DIR}/plugins/robot.lv2")
target_link_libraries(duet_test_ui_widgets PRIVATE duet_window_surfaces duet_test_support
                      duet_warnings Qt6::Test GTest::gtest)
add_dependencies(duet_test_ui_widgets ${ui_widgets_plugins})
gtest_discover_tests(duet_test_ui_widgets DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "ui"
                     ENVIRONMENT "LV2_PATH=${ui_widgets_lv2_path}")

add_executable(duet_test_ui_widgets_jack main.cpp instance_widgets_test.cpp)
target_include_directories(duet_test_ui_widgets_jack PRIVATE "${PROJECT_SOURCE_DIR}/tests/host"
                           "${PROJECT_SOURCE_DIR}/plugins/robot.lv2")
target_link_libraries(duet_test_ui_widgets_jack PRIVATE duet_window_surfaces duet_test_support
                      duet_warnings Qt6::Test GTest::gtest)
add_dependencies(duet_test_ui_widgets_jack ${ui_widgets_plugins})
gtest_discover_tests(duet_test_ui_widgets_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration" TIMEOUT 300
                                RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE}
                                ENVIRONMENT "LV2_PATH=${ui_widgets_lv2_path}")
