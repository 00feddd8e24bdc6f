# stride_walking: the walking layer — scenarios, gait schedule, the linear walking MPC of
# chapter 2 on the generic OCP path, closed-loop simulation and metrics.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)  # tuning.cpp
file(GLOB walking_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stride_walking STATIC ${walking_sources})
target_include_directories(stride_walking PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_walking PUBLIC stride_platform stride_models stride_transcription stride_sqp stride_robot
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json NLopt::nlopt_cxx)
