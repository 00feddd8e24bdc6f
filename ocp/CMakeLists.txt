# stride_ocp: the model concept, problem description and model-to-function tracing.
add_library(stride_ocp STATIC problem.cpp ocp_functions.cpp)
target_include_directories(stride_ocp PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_ocp PUBLIC stride_codegen Eigen3::Eigen)

