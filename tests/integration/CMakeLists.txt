# Integration tests against real components (a private jackd on the dummy backend, jalv, lilv).

# Duet's JACK clients and the private-server fixture, against jackd's dummy backend.
add_executable(duet_test_integration_jack
    jack_server_test.cpp
    jack_client_test.cpp
    jack_midi_timing_test.cpp
    memory_lock_test.cpp)
target_link_libraries(duet_test_integration_jack PRIVATE duet_jack duet_test_support duet_warnings
                      GTest::gtest_main GTest::gmock)
gtest_discover_tests(duet_test_integration_jack DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS "integration;jack" RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE})
