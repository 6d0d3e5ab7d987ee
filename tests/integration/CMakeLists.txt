# Integration tests against real components (a private jackd on the dummy backend, jalv, lilv).

# Duet's JACK clients and the private-server fixture, against jackd's dummy backend.
add_executable(duet_test_integration_jack
    jack_server_test.cpp
    jack_client_test.cpp
    jack_midi_timing_test.cpp)
target_link_libraries(duet_test_integration_jack PRIVATE duet_jack duet_test_support duet_warnings
                      GTest::gtest_main GTest::gmock)
gtest_discover_tests(duet_test_integration_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration;jack" RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE})

# jack::lock_memory, built without the sanitizers: AddressSanitizer makes mlockall a no-op, so
# the lock could not be seen in the sanitizer tree.
add_executable(duet_test_memory_lock memory_lock_test.cpp
                                     "${PROJECT_SOURCE_DIR}/app/jack/memory_lock.cpp")
target_include_directories(duet_test_memory_lock PRIVATE "${PROJECT_SOURCE_DIR}/app")
target_compile_options(duet_test_memory_lock PRIVATE -fno-sanitize=all)
target_link_options(duet_test_memory_lock PRIVATE -fno-sanitize=all)
target_link_libraries(duet_test_memory_lock PRIVATE duet_warnings GTest::gtest_main)
gtest_discover_tests(duet_test_memory_lock DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "integration")
