# The NSM client (app/nsm) against a fake NSM server in the test, over real OSC on UDP loopback.
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)

add_executable(duet_test_nsm nsm_client_test.cpp malformed_input_test.cpp foreign_sender_test.cpp
               server_url_test.cpp
               fake_nsm_server.cpp)
# eventually.hpp is header-only; the include path avoids linking the whole test support library.
target_include_directories(duet_test_nsm PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(duet_test_nsm PRIVATE duet_nsm PkgConfig::LIBLO duet_warnings
                      GTest::gtest_main)
gtest_discover_tests(duet_test_nsm DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "nsm")
