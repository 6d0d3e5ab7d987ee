# duet_train: trains the chord network with LibTorch and exports it to the model file format.
# Optional (DUET_BUILD_TRAINING); core stays free of LibTorch.
add_library(duet_train STATIC chord_net.cpp weight_transfer.cpp trainer.cpp)
duet_unity_build(duet_train)
target_include_directories(duet_train PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(duet_train PUBLIC duet_core torch PRIVATE duet_warnings)
