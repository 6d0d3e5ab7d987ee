# duet_paths: the resource and LV2 lookups over scratch layouts, and over this process.
add_executable(duet_test_paths paths_test.cpp)
target_link_libraries(duet_test_paths PRIVATE duet_paths duet_test_support duet_warnings
                      GTest::gtest_main)
target_compile_definitions(duet_test_paths PRIVATE
    DUET_TEST_EXE_DIR="$<TARGET_FILE_DIR:duet_test_paths>"
    DUET_TEST_LV2_INSTALL_DIR="${DUET_LV2_INSTALL_DIR}")
gtest_discover_tests(duet_test_paths DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "paths")
