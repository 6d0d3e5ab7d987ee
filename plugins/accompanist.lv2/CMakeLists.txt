# The Duet Accompanist: follows the human's melody and plays a chord per bar, on time.
duet_add_lv2_bundle(
    NAME accompanist
    SOURCES
        lv2_entry.cpp
        accompanist.cpp
        bar_reports.cpp
        controls.cpp
        ../common/midi_input.cpp
        ../common/midi_output.cpp
        state.cpp
    TTL
        manifest.ttl.in
        accompanist.ttl)

# The trained chord model travels in the bundle (instantiate() loads it from the bundle path),
# copied whenever it changes and installed with the rest.
get_target_property(accompanist_bundle duet_lv2_accompanist DUET_LV2_BUNDLE_DIR)
set(accompanist_model_source "${PROJECT_SOURCE_DIR}/resources/models/chord-lstm.duetlstm")
set(accompanist_model "${accompanist_bundle}/chord-lstm.duetlstm")
add_custom_command(
    OUTPUT "${accompanist_model}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${accompanist_model_source}" "${accompanist_model}"
    DEPENDS "${accompanist_model_source}"
    COMMENT "Copying the chord model into accompanist.lv2")
add_custom_target(duet_lv2_accompanist_model DEPENDS "${accompanist_model}")
add_dependencies(duet_lv2_accompanist duet_lv2_accompanist_model)
install(FILES "${accompanist_model}" DESTINATION "${DUET_LV2_INSTALL_DIR}/accompanist.lv2")
