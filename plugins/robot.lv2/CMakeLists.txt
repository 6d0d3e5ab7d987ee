# The Duet Robot: the accompanist's cues become the arm's strokes (simulated, emulated or a UR5 over
# RTDE); the keys the hand strikes come back as MIDI.
duet_add_lv2_bundle(
    NAME robot
    SOURCES
        lv2_entry.cpp
        robot_output.cpp
        cue_chords.cpp
        state.cpp
        ../common/midi_input.cpp
        ../common/midi_output.cpp
        ../common/host_clock.cpp
    TTL
        manifest.ttl.in
        robot.ttl)

# The arm's description travels in the bundle (instantiate() reads it from the bundle path).
get_target_property(robot_bundle duet_lv2_robot DUET_LV2_BUNDLE_DIR)
set(robot_urdf_source "${PROJECT_SOURCE_DIR}/resources/robot/ur5.urdf")
set(robot_urdf "${robot_bundle}/ur5.urdf")
add_custom_command(
    OUTPUT "${robot_urdf}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${robot_urdf_source}" "${robot_urdf}"
    DEPENDS "${robot_urdf_source}"
    COMMENT "Copying the UR5 description into robot.lv2")
add_custom_target(duet_lv2_robot_urdf DEPENDS "${robot_urdf}")
add_dependencies(duet_lv2_robot duet_lv2_robot_urdf)
install(FILES "${robot_urdf}" DESTINATION "${DUET_LV2_INSTALL_DIR}/robot.lv2")
