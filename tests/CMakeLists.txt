find_package(GTest REQUIRED)
include(GoogleTest)

# With the sanitizers, the tests' own sources (fixtures, assertions) at -O0: they only call the code
# under test, which keeps its -O1; this halves their compile time again.
if(DUET_SANITIZERS)
    add_compile_options(-O0)
endif()

# Shared test support (the private JACK server fixture and helpers).
add_subdirectory(support)

# The test executables build as unity builds too (eight files to a unit): the files of one
# executable instantiate the same GoogleTest, Eigen, Qt and JSON templates, which a unit compiles
# once. Test files keep their file-local helpers in a namespace named after the file, or give them
# names of their own, so that no two files of one executable define the same name.
if(DUET_UNITY_BUILD)
    set(CMAKE_UNITY_BUILD ON)
    set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

# One precompiled header for the core modules' test executables (GoogleTest, GoogleMock, Eigen and
# the standard headers they all include), compiled once and reused by each. A reused header needs
# the same flags and definitions: the core modules' tests all link duet_core and nothing that adds
# its own (Qt's -fPIC, LibTorch's ABI definition).
# The header's own target is an executable (compiled as position-independent executable code, as the
# tests are: a header precompiled for a library would not match them).
add_executable(duet_test_pch pch/precompiled.cpp)
target_link_libraries(duet_test_pch PRIVATE duet_core GTest::gtest GTest::gmock duet_warnings)
target_precompile_headers(duet_test_pch PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/pch/precompiled.hpp")

# Modules with code for real-time threads: their tests count allocations.
set(DUET_REAL_TIME_MODULES model metrics accompany robot rtde)

# How the tests share the machine. `./run test` runs ctest with twice as many jobs as cores: most
# tests that take long wait in real time (a melody played on a private JACK server), so they run
# side by side, each on its own server. A test that keeps a core busy throughout (POP909, the
# planner's and the safety's property tests, training) takes two of those jobs (PROCESSORS 2), so
# such tests never run more than one per core. The arm's tests run alone (RUN_SERIAL).
set(DUET_CPU_BOUND_MODULES data model judge robot)
# One lock, DUET_JACK_EXCLUSIVE, for the JACK tests that cannot share the machine with each other:
# - those that open Duet's plugins under their default client names ("Duet Accompanist", ...):
#   JACK 2 names a client's socket after the client and the user, not the server, so two clients
#   of one name opening at the same moment on two private servers trip over each other (the
#   others name every client uniquely: JackServer::client_name, a suffix);
# - those that need a take without an xrun (frame-exact comparisons, played again when a take
#   had one): four private servers' takes at once on two cores left every take of some with one.
# They run one at a time, beside the tests that do neither.
set(DUET_JACK_EXCLUSIVE duet-jack-exclusive)
# A second lock, DUET_JACK_TAKES, for the takes compared frame for frame that name every client
# uniquely (the plugins under jalv): one at a time among themselves, beside the others, the
# first lock's included. Each plays its take again when it overlapped an xrun. Two locks, not
# one: the two groups' tests are each about four minutes in a row.
set(DUET_JACK_TAKES duet-jack-takes)
# The longest tests carry a COST (about their seconds) so that ctest starts them first, also on a
# fresh clone that has no timings of its own yet, rather than leaving them for a tail at the end.

# One test executable per core module, from the files in tests/core/<module>/.
foreach(module IN LISTS DUET_CORE_MODULES)
    file(GLOB module_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/${module}/*.cpp")
    if(module_tests)
        add_executable(duet_test_${module} ${module_tests})
        target_link_libraries(duet_test_${module} PRIVATE duet_core duet_test_support duet_warnings
                              GTest::gtest_main GTest::gmock)
        # The arm's tests run its control thread against real-time emulated controllers: alone.
        set(serial FALSE)
        if(module STREQUAL "arm")
            set(serial TRUE)
        endif()
        set(processors 1)
        if(module IN_LIST DUET_CPU_BOUND_MODULES)
            set(processors 2)
        endif()
        target_precompile_headers(duet_test_${module} REUSE_FROM duet_test_pch)
        gtest_discover_tests(duet_test_${module} DISCOVERY_TIMEOUT 30
                             PROPERTIES LABELS ${module} RUN_SERIAL ${serial}
                                        PROCESSORS ${processors})
        if(module IN_LIST DUET_REAL_TIME_MODULES)
            target_link_libraries(duet_test_${module} PRIVATE duet_allocation_counter)
        endif()
    endif()
endforeach()

add_subdirectory(integration)
add_subdirectory(host)
if(DUET_BUILD_TRAINING)
    add_subdirectory(train)
endif()

# The bundled resources (melodies, later the model and the robot description).
file(GLOB resource_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/resources/*.cpp")
add_executable(duet_test_resources ${resource_tests})
target_link_libraries(duet_test_resources PRIVATE duet_core duet_test_support duet_warnings
                      GTest::gtest_main)
gtest_discover_tests(duet_test_resources DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "resources")
add_subdirectory(app)
if(DUET_BUILD_GUI)
    add_subdirectory(ui)
    add_subdirectory(ui_widgets)
    add_subdirectory(window)
endif()
add_subdirectory(plugins)
add_subdirectory(engine)
add_subdirectory(nsm)
add_subdirectory(paths)
add_subdirectory(packaging)

