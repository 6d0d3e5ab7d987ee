# duet_engine: the rehearsal engine under the `duet` application (no Qt here): the JACK server it
# starts or joins, the built-in synth client, sessions, the rehearsal that opens them over
# duet_host, takes, the transport, and the headless mode. duet_session is the session file alone (JSON, no
# JACK), so the fuzz target can link it without the engine.
find_package(nlohmann_json 3 REQUIRED)

add_library(duet_session STATIC session.cpp)
target_include_directories(duet_session PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_session PRIVATE nlohmann_json::nlohmann_json duet_warnings)

add_library(duet_engine STATIC server.cpp synth_client.cpp rehearsal.cpp arm_link.cpp take.cpp
            demo.cpp supervisor.cpp transport.cpp performance.cpp session_plugins.cpp
            offline_rehearsal.cpp session_document.cpp)
duet_unity_build(duet_engine)
target_include_directories(duet_engine PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_engine PUBLIC duet_session duet_host duet_synth duet_jack duet_core
                      duet_plugin_vocabulary
                      PRIVATE nlohmann_json::nlohmann_json duet_warnings)
target_link_libraries(duet_engine PRIVATE duet_paths)

