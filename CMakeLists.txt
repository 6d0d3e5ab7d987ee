cmake_minimum_required(VERSION 3.25)
project(Duet VERSION 0.1.0 DESCRIPTION "Rehearse with a robot co-player" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(PkgConfig REQUIRED)
find_package(Qt6 QUIET COMPONENTS Widgets Charts Test)

include(CMakeDependentOption)
# The tests need GoogleTest and jalv, which `./run test` installs and `./run demo` does not: a
# machine that has GoogleTest but not jalv (a new Debian machine with its C++ tools) builds the
# demo without the tests.
find_package(GTest QUIET)
find_program(JALV jalv)
cmake_dependent_option(DUET_BUILD_TESTS "Build the tests" ON "GTest_FOUND;JALV" OFF)
option(DUET_BUILD_BENCHMARKS "Build the benchmarks" ON)
cmake_dependent_option(DUET_BUILD_GUI "Build the Qt user interface" ON "Qt6_FOUND" OFF)
find_package(Torch QUIET GLOBAL)
cmake_dependent_option(DUET_BUILD_TRAINING "Build the LibTorch training library (app/train)" ON "Torch_FOUND" OFF)
option(DUET_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets need clang; with another compiler the fuzz targets build as corpus replayers
# that the tests run over the seed corpus.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    option(DUET_FUZZERS "Build libFuzzer targets" ON)
else()
    set(DUET_FUZZERS OFF CACHE BOOL "Build libFuzzer targets (needs clang)" FORCE)
endif()
set(DUET_POP909_DIR "" CACHE PATH "POP909 data set (folder holding POP909/); tests that need it skip when empty")

# Unity builds (CMake's UNITY_BUILD, eight sources to a translation unit) for the largest libraries,
# whose sources are written to share one (no file-local name is used twice): duet_core compiles in
# about half the time. duet_unity_build(target) opts a library in; -DDUET_UNITY_BUILD=OFF builds
# file by file (the fuzz tree does, which also checks that every file includes what it uses).
option(DUET_UNITY_BUILD "Build the largest libraries as unity builds" ON)
function(duet_unity_build target)
    if(DUET_UNITY_BUILD)
        set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
endfunction()

# Warnings for the project's own code (not for third-party headers).
add_library(duet_warnings INTERFACE)
target_compile_options(duet_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

if(DUET_SANITIZERS)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
    # Whatever the build type: -O1, AddressSanitizer's usual level, and line tables only (its
    # reports keep file:line). About half the compile time of -O2 -g with ASan on this code
    # (docs/benchmarks.md, "Build and test"); tests/ builds its own sources at -O0.
    add_compile_options(-O1 -g1)
endif()
# The release tree's build type (./run build, demo, bench, soak) is Release at -O2, the level the
# benchmarks were measured at, without debug information: it costs 25-45 % of the compile time of
# the heaviest units here (docs/benchmarks.md, "Build and test"). RelWithDebInfo (-O2 -g) is for a
# profiler or a debugger: DUET_BUILD_TYPE=RelWithDebInfo ./run build.
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
if(DUET_FUZZERS)
    # Instrument everything for coverage; only the fuzz executables link the fuzzer main.
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

if(DUET_BUILD_TESTS)
    enable_testing()
endif()

# Everything installed belongs to the `duet` package unless it names its component (packaging/).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME duet)

add_subdirectory(core)
add_subdirectory(plugins)
if(DUET_BUILD_GUI)
    add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(fuzz)
add_subdirectory(tests/soak) # the soak's stall probe
if(DUET_BUILD_TESTS)
    add_subdirectory(tests)
endif()
if(DUET_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
add_subdirectory(packaging)
