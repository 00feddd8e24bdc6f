# stride_integrators: discrete maps x+ = F(x, u, p; h) and their sensitivities.
add_library(stride_integrators STATIC integrator.cpp continuous_dynamics.cpp butcher_table.cpp erk.cpp
  exact_lti.cpp)
target_include_directories(stride_integrators PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_integrators PUBLIC stride_ocp)

# cvodes.*: SUNDIALS CVODES (Debian 12: libsundials-dev 6.4.1).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvodes)
target_sources(stride_integrators PRIVATE cvodes.cpp)
target_link_libraries(stride_integrators PRIVATE SUNDIALS::cvodes)
