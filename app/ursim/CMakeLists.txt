# duet-ursim: the controller emulator (RTDE on 30004, Duet's control program on 30002/30003).
add_executable(duet-ursim main.cpp ../cli/args.cpp)
target_include_directories(duet-ursim PRIVATE ../cli)
target_link_libraries(duet-ursim PRIVATE duet_core duet_warnings)
target_link_libraries(duet-ursim PRIVATE duet_paths)
set_target_properties(duet-ursim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
