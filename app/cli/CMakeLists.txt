# duet-cli: offline tools over the same core the live path uses. One file per command.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# Training needs LibTorch: it is its own program, duet-train, so duet-cli (and the duet package) do
# not depend on LibTorch. Both programs share the entry point and the argument parser.
list(REMOVE_ITEM cli_sources "${CMAKE_CURRENT_SOURCE_DIR}/train_command.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/args.cpp")
add_library(duet_cli_shell OBJECT main.cpp args.cpp)
target_link_libraries(duet_cli_shell PRIVATE duet_warnings)
add_executable(duet-cli ${cli_sources} $<TARGET_OBJECTS:duet_cli_shell>)
target_link_libraries(duet-cli PRIVATE duet_core duet_synth duet_engine duet_warnings)
target_link_libraries(duet-cli PRIVATE duet_paths)
target_link_libraries(duet-cli PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(duet-cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
# `render` plays its sessions through the plugins, found in the build tree as installed.
add_dependencies(duet-cli duet_lv2_accompanist duet_lv2_meter duet_lv2_robot)
if(DUET_BUILD_TRAINING)
    add_executable(duet-train train_command.cpp $<TARGET_OBJECTS:duet_cli_shell>)
    target_link_libraries(duet-train PRIVATE duet_core duet_train duet_warnings)
    set_target_properties(duet-train PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()
if(DUET_BUILD_GUI)
    target_link_libraries(duet-cli PRIVATE duet_ui_plots)
    target_compile_definitions(duet-cli PRIVATE DUET_HAVE_PLOTS)
endif()
