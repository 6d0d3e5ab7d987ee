# duet_ui_widgets: the rehearsal window's widgets (rack strips, chord lane, robot panel, meters).
# They see each plugin through ControlSurface, an interface the application implements over its
# plugin host; nothing here knows of JACK or LV2. The arm is drawn through core/robot's
# kinematics.

add_library(duet_ui_widgets STATIC
    arm_view.cpp
    calibration_editor.cpp
    chord_lane.cpp
    control_kind.cpp
    control_surface.cpp
    emergency_stop_button.cpp
    meter_panel.cpp
    piano_roll_view.cpp
    plugin_strip.cpp
    plugin_strip_parameters.cpp
    robot_panel.cpp
    value_text.cpp)
duet_unity_build(duet_ui_widgets)
set_target_properties(duet_ui_widgets PROPERTIES AUTOMOC ON)
target_include_directories(duet_ui_widgets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_ui_widgets PUBLIC duet_ui_plots duet_core Qt6::Widgets Qt6::Charts
                      PRIVATE duet_plugin_vocabulary duet_warnings)
