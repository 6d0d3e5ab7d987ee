# The executables, run as a user runs them.
find_package(nlohmann_json 3 REQUIRED)
add_executable(duet_test_app render_command_test.cpp eval_command_test.cpp analyze_command_test.cpp
               anticipation_command_test.cpp robot_plan_command_test.cpp judge_command_test.cpp)
target_link_libraries(duet_test_app PRIVATE duet_core duet_test_support duet_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(duet_test_app PRIVATE DUET_CLI="$<TARGET_FILE:duet-cli>")
add_dependencies(duet_test_app duet-cli)
if(DUET_BUILD_TRAINING)
    target_sources(duet_test_app PRIVATE train_command_test.cpp)
    target_compile_definitions(duet_test_app PRIVATE DUET_TRAIN="$<TARGET_FILE:duet-train>")
    add_dependencies(duet_test_app duet-train)
endif()
if(DUET_BUILD_GUI)
    # The analyze tests read the PNGs back (QImage) and know the plots' colours.
    target_link_libraries(duet_test_app PRIVATE duet_ui_plots)
    target_compile_definitions(duet_test_app PRIVATE DUET_HAVE_PLOTS)
endif()
gtest_discover_tests(duet_test_app DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "app" PROCESSORS 2 COST 30)

# duet-ursim launched as a process, reached by the RTDE client over loopback.
add_executable(duet_test_ursim ursim_test.cpp)
target_link_libraries(duet_test_ursim PRIVATE duet_core duet_test_support duet_warnings
                      GTest::gtest_main GTest::gmock)
target_compile_definitions(duet_test_ursim PRIVATE DUET_URSIM="$<TARGET_FILE:duet-ursim>")
add_dependencies(duet_test_ursim duet-ursim)
gtest_discover_tests(duet_test_ursim DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "app")
