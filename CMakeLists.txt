cmake_minimum_required(VERSION 3.25)
project(stride VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Nonlinear MPC for legged locomotion")

# As a subproject (add_subdirectory) stride leaves the parent's settings alone and registers no
# tests or benchmarks unless asked to.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRIDE_BUILD_TESTS "Build and register the tests" ${PROJECT_IS_TOP_LEVEL})
option(STRIDE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
# The examples are projects of their own, built against the installed package by the tests
# (tests/examples.sh); this builds them inside the tree as well.
option(STRIDE_BUILD_EXAMPLES "Build examples/ inside the tree" OFF)
# For the machine it is built on only: AVX2/AVX-512 and FMA for Eigen's products (the
# condensing, the dense QP). The installed package passes -march=native on to consumers, whose
# code must see Eigen with the same alignment as the library's.
option(STRIDE_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)

add_compile_options(-Wall -Wextra)
if(STRIDE_NATIVE)
  add_compile_options(-march=native)
  # GCC 12 warns inside its own AVX-512 intrinsics once Eigen's packets are inlined (the
  # _mm512_undefined_pd idiom, and packet loads on paths Eigen's size checks never take);
  # GCC 13 no longer does.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized -Wno-array-bounds)
  endif()
endif()
if(STRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Eigen then asserts on any heap allocation while tests forbid it (test_allocations.cpp):
  # Eigen allocates with malloc, which the tests' counting operator new does not see.
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# Every include reads <stride/FOLDER/…>, in the tree as installed: the build tree's include
# folder holds a link stride/FOLDER to each source folder, and no target puts the source root on
# an include path, so nothing of stride can shadow a consumer's own models/ or solvers/.
set(STRIDE_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
set(STRIDE_HEADER_FOLDERS platform codegen ocp integrators transcription solvers models catalogue robot walking walking3d bench apps)
file(MAKE_DIRECTORY ${STRIDE_INCLUDE_DIR}/stride)
foreach(folder IN LISTS STRIDE_HEADER_FOLDERS)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${STRIDE_INCLUDE_DIR}/stride/${folder} SYMBOLIC)
endforeach()

# The executable lands at build/stride.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_subdirectory(platform)
add_subdirectory(codegen)
add_subdirectory(ocp)
add_subdirectory(integrators)
add_subdirectory(transcription)
add_subdirectory(solvers)
add_subdirectory(models)
add_subdirectory(catalogue)
add_subdirectory(robot)
add_subdirectory(walking)
add_subdirectory(walking3d)
add_subdirectory(bench)
add_subdirectory(apps)

# ---- Install: headers, libraries, the stride tool, and a CMake package (cmake/) --------------
# A consumer: find_package(stride 0.1 REQUIRED) and target_link_libraries(app PRIVATE
# stride::stride), or one layer such as stride::solvers. Each library is exported as
# stride::<its name without "stride_">.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(STRIDE_LIBRARIES stride_platform stride_codegen stride_ocp stride_integrators stride_transcription
    stride_solvers stride_sqp stride_models stride_catalogue stride_generated stride_standard_problems stride_robot
    stride_walking stride_walking3d stride_bench stride_tool)
add_library(stride_all INTERFACE)
target_link_libraries(stride_all INTERFACE ${STRIDE_LIBRARIES})
set_target_properties(stride_all PROPERTIES EXPORT_NAME stride)
add_library(stride::stride ALIAS stride_all)
foreach(library IN LISTS STRIDE_LIBRARIES)
  string(REPLACE "stride_" "" short ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${short})
  add_library(stride::${short} ALIAS ${library})
endforeach()
install(TARGETS ${STRIDE_LIBRARIES} stride_all EXPORT strideTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(folder IN LISTS STRIDE_HEADER_FOLDERS)
  install(DIRECTORY ${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stride/${folder}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
endforeach()
install(TARGETS stride RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/stride)
# The tool's resources (platform/resources.hpp): plot scripts, data, the shipped scenarios and sweeps.
install(DIRECTORY tools/ DESTINATION share/stride/tools FILES_MATCHING PATTERN "*.py")
install(DIRECTORY data/ DESTINATION share/stride/data)
install(DIRECTORY scenarios/ DESTINATION share/stride/scenarios)
install(DIRECTORY sweeps/ DESTINATION share/stride/sweeps)
set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/stride)
install(EXPORT strideTargets NAMESPACE stride:: DESTINATION ${package_dir})
configure_package_config_file(cmake/strideConfig.cmake.in ${PROJECT_BINARY_DIR}/strideConfig.cmake
                              INSTALL_DESTINATION ${package_dir})
# 0.x: a minor version may break the API (semantic versioning), so only the same 0.MINOR fits.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/strideConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/strideConfig.cmake ${PROJECT_BINARY_DIR}/strideConfigVersion.cmake
        cmake/strideCodegen.cmake DESTINATION ${package_dir})
include(cmake/strideCodegen.cmake)

if(STRIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRIDE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(STRIDE_BUILD_EXAMPLES)
  add_subdirectory(examples/quadrotor)
  add_subdirectory(examples/custom_scenario)
endif()
