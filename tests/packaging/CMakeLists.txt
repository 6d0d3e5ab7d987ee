# The Debian package: cpack builds it from this build tree; the test checks its control fields and
# contents, unpacks it into a scratch root and runs the unpacked duet's headless demo on a private
# jackd, with no LV2_PATH and no DUET_RESOURCES, so that duet finds its plugins and resources
# through its own lookup (app/paths). Build first: installing does not build (packaging/).
add_test(NAME packaging.deb
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh" "${CMAKE_CPACK_COMMAND}"
                 "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/deb" "${PROJECT_VERSION}"
                 "${DUET_LV2_INSTALL_DIR}")
set_tests_properties(packaging.deb PROPERTIES LABELS "packaging" PROCESSORS 2 COST 100 TIMEOUT 600
                     RESOURCE_LOCK ${DUET_JACK_EXCLUSIVE})
