# What wires the rehearsal window to the host engine: the widgets' interfaces (ui/widgets)
# implemented over the plugin host (app/host), and the main window over the rehearsal engine
# (app/engine). The duet executable (app/duet) opens it.
add_library(duet_window_surfaces STATIC control_ports.cpp instance_surface.cpp)
target_include_directories(duet_window_surfaces PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_window_surfaces PUBLIC duet_ui_widgets duet_host PRIVATE duet_warnings)

add_library(duet_window STATIC main_window.cpp nsm_link.cpp player_dialog.cpp
            recent_sessions.cpp)
duet_unity_build(duet_window)
set_target_properties(duet_window PROPERTIES AUTOMOC ON)
target_include_directories(duet_window PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_window PRIVATE duet_plugin_vocabulary)
target_link_libraries(duet_window PUBLIC duet_window_surfaces duet_engine duet_nsm Qt6::Widgets
                      PRIVATE duet_warnings)
