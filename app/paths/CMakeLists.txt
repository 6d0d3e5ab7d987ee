# duet_paths: where every Duet program finds its resources and its own LV2 bundles, in the build
# tree, in an installed prefix, or where the environment says. No Qt, no JACK, no lilv.
add_library(duet_paths STATIC paths.cpp)
target_include_directories(duet_paths PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_paths PRIVATE duet_warnings)

# lilv's default search path as Debian builds it (LILV_DEFAULT_LV2_PATH): the user's folder, the
# multiarch libdir, then /usr/lib and /usr/local/lib.
set(duet_lv2_default_path "~/.lv2")
if(CMAKE_LIBRARY_ARCHITECTURE)
    string(APPEND duet_lv2_default_path ":/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/lv2")
endif()
string(APPEND duet_lv2_default_path ":/usr/lib/lv2:/usr/local/lib/lv2")

# The LV2 folder of the build tree and of an installed prefix, each relative to the folder that
# holds the executables (bin/). An absolute DUET_LV2_INSTALL_DIR is used as it is.
file(RELATIVE_PATH duet_lv2_build_relative "${PROJECT_BINARY_DIR}/bin" "${DUET_LV2_BUILD_DIR}")
if(IS_ABSOLUTE "${DUET_LV2_INSTALL_DIR}")
    set(duet_lv2_installed "${DUET_LV2_INSTALL_DIR}")
else()
    set(duet_lv2_installed "../${DUET_LV2_INSTALL_DIR}")
endif()

target_compile_definitions(duet_paths PRIVATE
    DUET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DUET_LV2_DEFAULT_PATH="${duet_lv2_default_path}"
    DUET_LV2_BUILD_RELATIVE="${duet_lv2_build_relative}"
    DUET_LV2_INSTALLED_RELATIVE="${duet_lv2_installed}")
