# The Debian package: cpack builds it from this build tree; packaging.deb checks its control fields
# and contents and unpacks it into a scratch root, and packaging.deb_plays runs the unpacked duet's
# headless demo on a private jackd, with no LV2_PATH and no DUET_RESOURCES, so that duet finds its
# plugins and resources through its own lookup (app/paths). Build first: installing does not build
# (packaging/). Only the second holds the JACK lock (tests/CMakeLists.txt): cpack's minute of
# compression runs beside the JACK tests.
set(deb_test_args "${CMAKE_CPACK_COMMAND}" "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/deb"
                  "${PROJECT_VERSION}" "${DUET_LV2_INSTALL_DIR}")
add_test(NAME packaging.deb COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh" package ${deb_test_args})
set_tests_properties(packaging.deb PROPERTIES LABELS "packaging" PROCESSORS 2 COST 70 TIMEOUT 600
                     FIXTURES_SETUP duet_deb)
add_test(NAME packaging.deb_plays COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh" play
                                          ${deb_test_args})
set_tests_properties(packaging.deb_plays PROPERTIES LABELS "packaging" COST 30 TIMEOUT 300
                     FIXTURES_REQUIRED duet_deb RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE})
