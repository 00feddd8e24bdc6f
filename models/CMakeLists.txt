# stride_models: the shipped models, headers that include only the model concept (ocp/model.hpp).
add_library(stride_models INTERFACE)
target_include_directories(stride_models INTERFACE $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_models INTERFACE stride_ocp)
