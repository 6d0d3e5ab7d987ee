# duet_nsm: the client side of the NSM (Non/New Session Manager) OSC protocol over liblo, no Qt or
# JACK: announce, open/save/session_is_loaded, dirtiness, status messages and progress. The caller
# polls it from its own thread (the GUI timer), so the handlers run there.
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)

add_library(duet_nsm STATIC nsm_client.cpp manager_socket.cpp server_url.cpp capabilities.cpp session_file.cpp)
target_include_directories(duet_nsm PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_nsm PRIVATE PkgConfig::LIBLO duet_warnings)
