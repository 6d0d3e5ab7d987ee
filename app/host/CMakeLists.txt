# duet_host: the LV2 host engine (lilv) under the future GUI, each plugin instance its own JACK
# client. No Qt here. Everything a process callback touches is preallocated; other threads reach
# it through lock-free rings and atomics.
pkg_check_modules(LILV REQUIRED IMPORTED_TARGET lilv-0)
pkg_check_modules(LV2 REQUIRED IMPORTED_TARGET lv2)
find_package(Threads REQUIRED)

file(GLOB host_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(duet_host STATIC ${host_sources})
duet_unity_build(duet_host)
target_include_directories(duet_host PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_host PUBLIC duet_jack PkgConfig::LILV PkgConfig::LV2 Threads::Threads
                      PRIVATE duet_warnings)
