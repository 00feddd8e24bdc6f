# stride_platform: what stride needs of the machine and of its build — starting programs without
# a shell (process.hpp), the version, commit and build type (build_info.hpp, build_record.hpp),
# output folders (output_folder.hpp), solve timings without compile time (stopwatch.hpp). The
# bottom layer: it includes nothing else of stride.
find_package(nlohmann_json 3.11 REQUIRED)
set(commit_header ${PROJECT_BINARY_DIR}/generated/platform/commit.hpp)
add_custom_target(stride_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${commit_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_commit.cmake
  BYPRODUCTS ${commit_header}
  COMMENT "stride: recording the git commit")
add_library(stride_platform STATIC process.cpp build_info.cpp output_folder.cpp stopwatch.cpp resources.cpp)
add_dependencies(stride_platform stride_commit)
target_include_directories(stride_platform PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(stride_platform PUBLIC nlohmann_json::nlohmann_json)  # build_record.hpp
if(STRIDE_NATIVE)  # every layer links stride_platform: a consumer compiles as the library did
  target_compile_options(stride_platform INTERFACE -march=native)
endif()
set(build_type ${CMAKE_BUILD_TYPE})
if(NOT build_type)
  set(build_type "none")
endif()
string(TOUPPER "${build_type}" build_type_upper)
get_directory_property(compile_options COMPILE_OPTIONS)
list(JOIN compile_options " " compile_options)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} ${compile_options}" cxx_flags)
target_compile_definitions(stride_platform PRIVATE
  STRIDE_VERSION="${PROJECT_VERSION}" STRIDE_BUILD_TYPE="${build_type}"
  STRIDE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" STRIDE_CXX_FLAGS="${cxx_flags}"
  STRIDE_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}" STRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # resources.cpp
