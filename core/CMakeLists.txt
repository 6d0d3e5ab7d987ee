# libduet_core: MIDI files, music, model, accompaniment, metrics, data, robot, RTDE.
# No Qt, no JACK, no LV2 here. Each module is a folder and a namespace duet::<module>.

set(DUET_CORE_MODULES midi music audio score rt accompany metrics data model robot rtde arm judge)
set(DUET_CORE_MODULES ${DUET_CORE_MODULES} PARENT_SCOPE) # tests/ mirrors these
set(duet_core_sources)
foreach(module IN LISTS DUET_CORE_MODULES)
    file(GLOB module_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp")
    list(APPEND duet_core_sources ${module_sources})
endforeach()

add_library(duet_core STATIC ${duet_core_sources})
duet_unity_build(duet_core)
target_include_directories(duet_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(duet_core PRIVATE duet_warnings)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
target_link_libraries(duet_core PUBLIC Eigen3::Eigen) # model/ headers use Eigen types

# robot/: the UR5 from its URDF (urdfdom), kinematics (orocos-kdl), QP (ALGLIB), keyboard (JSON).
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(duet_core PRIVATE urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES} alglib
                      nlohmann_json::nlohmann_json)
# Under AddressSanitizer Eigen switches to its own aligned allocator, unlike the Debian build of
# orocos-kdl: blocks one allocates the other then frees (a bad free in KDL's IK). glibc's and the
# sanitizer's malloc both align to 16 bytes, so tell Eigen so in every target that links the core.
if(DUET_SANITIZERS OR DUET_FUZZERS)
    target_compile_definitions(duet_core PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
