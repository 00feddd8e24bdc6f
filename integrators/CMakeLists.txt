# stride_integrators: discrete maps x+ = F(x, u, p; h) and their sensitivities.
add_library(stride_integrators STATIC integrator.cpp continuous_dynamics.cpp)
target_include_directories(stride_integrators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stride_integrators PUBLIC stride_ocp)
