# Installation and the Debian package (CPack).
#
#   cmake --build build/release && (cd build/release && cpack -G DEB)
#
# makes two packages. duet_<version>_<arch>.deb (component `duet`, everything installed without a
# COMPONENT) holds, under /usr:
#   bin/duet, bin/duet-cli, bin/duet-ursim      the programs
#   lib/lv2/{accompanist,meter,robot}.lv2/     the LV2 bundles (plugins/CMakeLists.txt installs them)
#   share/duet/{melodies,models,robot,icons}/  the resources, found through duet::paths
#   share/applications/duet.desktop, share/icons/hicolor/scalable/apps/duet.svg
#   share/doc/duet/copyright
# and does not depend on LibTorch. duet-train_<version>_<arch>.deb (component `train`, only with
# DUET_BUILD_TRAINING) holds bin/duet-train, the chord model's training, which does.
#
# The programs find their resources and their own bundles relative to their own location
# (app/paths), so the same files work from the build tree, from /usr, or from any other prefix.
# Included last from the top-level CMakeLists.txt, once every target exists.

# Installing never builds: `cpack` and `ninja install` package what the last build made (build
# first, as above), so the packaging test does not rebuild the whole tree under ctest.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE PARENT_SCOPE)

foreach(program IN ITEMS duet duet-cli duet-ursim duet-train)
    if(TARGET ${program})
        # Nothing installed may point into the build tree: no run path at all (the programs link
        # only system libraries and the project's static ones).
        set_target_properties(${program} PROPERTIES INSTALL_RPATH "")
        set(component duet)
        if(program STREQUAL "duet-train")
            set(component train)
        endif()
        install(TARGETS ${program} RUNTIME DESTINATION bin COMPONENT ${component})
    endif()
endforeach()
install(FILES copyright DESTINATION share/doc/duet-train COMPONENT train)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/resources/melodies" "${PROJECT_SOURCE_DIR}/resources/models"
                  "${PROJECT_SOURCE_DIR}/resources/robot" "${PROJECT_SOURCE_DIR}/resources/icons"
        DESTINATION share/duet)
install(FILES duet.desktop DESTINATION share/applications)
install(FILES "${PROJECT_SOURCE_DIR}/resources/icons/duet.svg"
        DESTINATION share/icons/hicolor/scalable/apps)
install(FILES copyright DESTINATION share/doc/duet)

# The packages: one per component.
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING IGNORE)
set(CPACK_COMPONENTS_ALL duet)
if(TARGET duet-train)
    list(APPEND CPACK_COMPONENTS_ALL train)
endif()
set(CPACK_PACKAGE_NAME duet)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "Duet developers")
set(CPACK_PACKAGE_CONTACT "Duet developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES TRUE)

set(CPACK_DEBIAN_DUET_PACKAGE_NAME duet)
set(CPACK_DEBIAN_TRAIN_PACKAGE_NAME duet-train)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "Duet developers")
set(CPACK_DEBIAN_PACKAGE_SECTION sound)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The summary (CPACK_PACKAGE_DESCRIPTION_SUMMARY) becomes the first line; CPack indents the rest.
set(CPACK_DEBIAN_DUET_DESCRIPTION
    "Duet lets a pianist rehearse with a robot co-player. The pianist plays the
melody on a MIDI keyboard; Duet predicts a chord for every bar from what was
just played and plays it in time, through a UR5 arm with a chord-shaped hand
when one is there, or through a soft synth.

The package holds the rehearsal application (duet, also headless), the
offline tools (duet-cli), the UR controller emulator (duet-ursim), and Duet's
LV2 plugins (accompanist, robot, meter), which any LV2 host can load.")
set(CPACK_DEBIAN_TRAIN_DESCRIPTION
    "Duet lets a pianist rehearse with a robot co-player. This package holds
duet-train, which trains Duet's chord model (an LSTM) on the POP909 data set
with LibTorch and writes it in the model file format that the accompanist
plugin loads. The duet package ships a trained model and does not need it.")
# The shared libraries' packages come from dpkg-shlibdeps; the JACK server and the General MIDI
# soundfont are needed at run time without being linked.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DUET_PACKAGE_DEPENDS "jackd2")
set(CPACK_DEBIAN_DUET_PACKAGE_RECOMMENDS "fluid-soundfont-gm")
set(CPACK_DEBIAN_TRAIN_PACKAGE_SUGGESTS "duet")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)

include(CPack)
