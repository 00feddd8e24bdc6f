# stride_catalogue: the models by name (shipped and registered) and the C code generator's entry.
add_library(stride_catalogue STATIC registry.cpp)
target_include_directories(stride_catalogue PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_catalogue PUBLIC stride_models stride_integrators)

# Build-time code generation: stride-modelgen writes every shipped model's C into the build
# tree, compiled into stride_generated. Keep this list equal to catalogue/registry.cpp (the
# generator checks).
set(STRIDE_SHIPPED_MODELS jerk_point_mass lipm_walking point_mass_3d contact_force_edges contact_force_edges_2
    multi_particle multi_particle_2 point_mass_acceleration_3d cart_pole
    hanging_chain_1 hanging_chain_2 hanging_chain_3 hanging_chain_4
    hanging_chain_5 hanging_chain_6 hanging_chain_7 hanging_chain_8)
add_executable(stride-modelgen generate_main.cpp)
target_link_libraries(stride-modelgen PRIVATE stride_catalogue)
set_target_properties(stride-modelgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)

set(generated_dir ${PROJECT_BINARY_DIR}/generated)
set(generated_sources ${generated_dir}/registry.c)
foreach(model IN LISTS STRIDE_SHIPPED_MODELS)
  list(APPEND generated_sources ${generated_dir}/${model}.c)
endforeach()
add_custom_command(
  OUTPUT ${generated_sources}
  COMMAND stride-modelgen ${generated_dir} ${STRIDE_SHIPPED_MODELS}
  DEPENDS stride-modelgen
  COMMENT "Generating the C code of the shipped models")
add_library(stride_generated STATIC ${generated_sources} generated.cpp)
target_include_directories(stride_generated PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>
  PRIVATE ${generated_dir})
target_link_libraries(stride_generated PUBLIC stride_codegen m)
set_source_files_properties(${generated_sources} PROPERTIES COMPILE_OPTIONS "-O2")
set(STRIDE_GENERATED_DIR ${generated_dir} PARENT_SCOPE)
set(STRIDE_SHIPPED_MODELS ${STRIDE_SHIPPED_MODELS} PARENT_SCOPE)

# standard_problems.*: cart-pole and the hanging chain as OCPs (data/chain_acados.json), and
# the problems a program registers.
find_package(nlohmann_json 3.11 REQUIRED)
add_library(stride_standard_problems STATIC standard_problems.cpp)
target_link_libraries(stride_standard_problems PUBLIC stride_transcription stride_models PRIVATE nlohmann_json::nlohmann_json)
