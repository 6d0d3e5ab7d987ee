# The LibTorch training library: Eigen/LibTorch equivalence, training on a synthetic task, export.
# One ctest entry for the whole executable rather than one per test: each process spends seconds
# loading LibTorch under AddressSanitizer (its static initialisers make many intercepted
# allocations), which would be paid a dozen times. The sanitizers report nothing in LibTorch, so
# the executable keeps them like every other test.
file(GLOB train_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(duet_test_train ${train_tests})
# LibTorch's headers take about 28 s to parse under the sanitizers: the test files are one unit.
duet_unity_build(duet_test_train)
target_link_libraries(duet_test_train PRIVATE duet_train duet_test_support duet_warnings
                      GTest::gtest_main GTest::gmock)
add_test(NAME train COMMAND duet_test_train)
set_tests_properties(train PROPERTIES LABELS "train" PROCESSORS 2 COST 60)
