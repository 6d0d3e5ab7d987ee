# duet: the rehearsal application. The window (app/window) when the GUI is built; the headless
# mode always.
add_executable(duet main.cpp arguments.cpp headless.cpp memory.cpp)
target_link_libraries(duet PRIVATE duet_engine duet_paths duet_warnings)
if(DUET_BUILD_GUI)
    target_sources(duet PRIVATE window_app.cpp)
    target_link_libraries(duet PRIVATE duet_window)
    target_compile_definitions(duet PRIVATE DUET_WITH_WINDOW)
endif()
set_target_properties(duet PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
# duet hosts the project's plugins: building it builds them (into <build>/lv2, where it looks).
add_dependencies(duet duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
