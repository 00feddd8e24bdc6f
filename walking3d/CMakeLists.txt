# stride_walking3d: the 3D walking of chapter 4 — scenarios with footsteps on stairs, the NMPC
# closed loop over the 3D point-mass models, trajectory.csv and summary.json.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB walking3d_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stride_walking3d STATIC ${walking3d_sources})
target_include_directories(stride_walking3d PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_walking3d PUBLIC stride_platform stride_models stride_transcription stride_sqp stride_walking
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
