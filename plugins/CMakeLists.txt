# LV2 bundles, each a folder <name>.lv2/ with its sources and TTL, built on its own over duet_core,
# and common/ with the code they share.
#
# Plugin URIs: every Duet plugin is http://duet-music.org/plugins/<name> (DUET_LV2_URI_BASE + the
# bundle name), and the URIs of its own vocabulary (atom object types, properties) hang off it as
# fragments, http://duet-music.org/plugins/<name>#<Term>. These URIs are names, not addresses: they
# must never change once released, whatever the project's web site.
#
# Bundle layout: the build tree holds every bundle under ${DUET_LV2_BUILD_DIR}
# (${PROJECT_BINARY_DIR}/lv2), ready for LV2_PATH=${PROJECT_BINARY_DIR}/lv2 (tests, jalv); `install`
# puts them under ${CMAKE_INSTALL_PREFIX}/${DUET_LV2_INSTALL_DIR}. Debian keeps LV2 bundles in
# /usr/lib/lv2, not in the multiarch libdir (lv2-dev's own spec bundles and lv2_validate live there,
# and so do the plugins of Debian's LV2 packages); lilv searches both.
pkg_check_modules(LV2 REQUIRED IMPORTED_TARGET lv2>=1.18) # LV2_SYMBOL_EXPORT says extern "C"

set(DUET_LV2_URI_BASE "http://duet-music.org/plugins/")
set(DUET_LV2_BUILD_DIR "${PROJECT_BINARY_DIR}/lv2" CACHE INTERNAL "Where the LV2 bundles are laid out in the build tree")
set(DUET_LV2_INSTALL_DIR "lib/lv2" CACHE STRING "Where LV2 bundles are installed, relative to the prefix")

# duet_add_lv2_bundle(NAME <name> SOURCES <source>... TTL <file>...)
#
# Builds the LV2 bundle <name>.lv2 from the calling folder (plugins/<name>.lv2/):
#   - target duet_lv2_<name>: a MODULE library <name>.so (no "lib" prefix) from SOURCES, linked with
#     duet_core (statically) and the LV2 headers (pkg-config lv2) and nothing else; compiled with
#     hidden visibility and linked with a version script, so its only exported symbol is
#     lv2_descriptor (mark it LV2_SYMBOL_EXPORT). The sources get DUET_LV2_URI, the plugin's URI, as
#     a string macro.
#   - the bundle folder ${DUET_LV2_BUILD_DIR}/<name>.lv2/ with the binary and the TTL files. A TTL
#     file ending in .in is a template, configured with @ONLY into the bundle without its .in; it may
#     use @DUET_LV2_URI@ (the plugin's URI) and @DUET_LV2_BINARY@ (the binary's file name, for
#     lv2:binary in manifest.ttl.in). Other TTL files are copied unchanged.
#   - install rules for the same folder under ${DUET_LV2_INSTALL_DIR}/<name>.lv2/.
# Sets DUET_LV2_BUNDLE_DIR (the bundle folder in the build tree) and DUET_LV2_URI on the target.
function(duet_add_lv2_bundle)
    cmake_parse_arguments(PARSE_ARGV 0 bundle "" "NAME" "SOURCES;TTL")
    if(NOT bundle_NAME OR NOT bundle_SOURCES OR NOT bundle_TTL)
        message(FATAL_ERROR "duet_add_lv2_bundle: NAME, SOURCES and TTL are all required")
    endif()
    if(bundle_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "duet_add_lv2_bundle(${bundle_NAME}): unknown arguments ${bundle_UNPARSED_ARGUMENTS}")
    endif()

    set(target duet_lv2_${bundle_NAME})
    set(bundle_dir "${DUET_LV2_BUILD_DIR}/${bundle_NAME}.lv2")
    set(DUET_LV2_URI "${DUET_LV2_URI_BASE}${bundle_NAME}")
    set(DUET_LV2_BINARY "${bundle_NAME}${CMAKE_SHARED_MODULE_SUFFIX}")

    add_library(${target} MODULE ${bundle_SOURCES})
    set_target_properties(${target} PROPERTIES
        PREFIX ""
        OUTPUT_NAME "${bundle_NAME}"
        LIBRARY_OUTPUT_DIRECTORY "${bundle_dir}"
        CXX_VISIBILITY_PRESET hidden
        C_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON
        DUET_LV2_BUNDLE_DIR "${bundle_dir}"
        DUET_LV2_URI "${DUET_LV2_URI}")
    target_compile_definitions(${target} PRIVATE DUET_LV2_URI="${DUET_LV2_URI}")
    # plugins/common/: what several plugins share (MIDI in and out of atom sequences), compiled
    # into each (list its sources in SOURCES as ../common/<file>.cpp).
    target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/plugins")
    target_link_libraries(${target} PRIVATE duet_core PkgConfig::LV2 duet_warnings)

    # duet_core's own objects are compiled with default visibility; the version script keeps them
    # (and everything else) out of the dynamic symbol table, so plugins never interpose each other.
    set(version_script "${CMAKE_CURRENT_BINARY_DIR}/${bundle_NAME}.version")
    file(WRITE "${version_script}" "{\n  global: lv2_descriptor;\n  local: *;\n};\n")
    target_link_options(${target} PRIVATE
        "LINKER:--version-script=${version_script}"
        "LINKER:--as-needed")
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS "${version_script}")
    # Every symbol must resolve at link time, except under sanitizers whose runtime the loading
    # executable provides (clang does not link it into shared objects).
    if(NOT DUET_SANITIZERS AND NOT DUET_FUZZERS)
        target_link_options(${target} PRIVATE "LINKER:--no-undefined")
    endif()

    set(installed_ttl)
    foreach(ttl IN LISTS bundle_TTL)
        get_filename_component(ttl_name "${ttl}" NAME)
        if(ttl_name MATCHES "^(.+)\\.in$")
            set(output "${bundle_dir}/${CMAKE_MATCH_1}")
            configure_file("${ttl}" "${output}" @ONLY)
        else()
            set(output "${bundle_dir}/${ttl_name}")
            configure_file("${ttl}" "${output}" COPYONLY)
        endif()
        list(APPEND installed_ttl "${output}")
    endforeach()

    install(TARGETS ${target} LIBRARY DESTINATION "${DUET_LV2_INSTALL_DIR}/${bundle_NAME}.lv2")
    install(FILES ${installed_ttl} DESTINATION "${DUET_LV2_INSTALL_DIR}/${bundle_NAME}.lv2")
endfunction()

# duet_plugin_vocabulary: what a host needs to talk to the plugins, and nothing of their code: each
# plugin's URIs, port symbols and values (<name>.lv2/<name>_uris.hpp), port indices (ports.hpp)
# and message readers (meter.lv2/bar_message_reader.hpp), included as "<name>.lv2/<file>".
# Interface only; app/ and ui/ use it rather than the plugins' folders.
add_library(duet_plugin_vocabulary INTERFACE)
target_include_directories(duet_plugin_vocabulary INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(duet_plugin_vocabulary INTERFACE PkgConfig::LV2)

add_subdirectory(accompanist.lv2)
add_subdirectory(meter.lv2)
add_subdirectory(robot.lv2)
