find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(stride_tests ${test_sources} user_models.cpp)
target_link_libraries(stride_tests PRIVATE stride_platform stride_models stride_catalogue stride_generated stride_integrators stride_transcription stride_solvers stride_sqp stride_standard_problems stride_robot stride_walking stride_walking3d stride_bench GTest::gtest_main)
# stride_add_model_codegen in the tree (test_catalogue.cpp): the cart-pole's C as "test_cart_pole".
stride_add_model_codegen(TARGET stride_tests HEADER ${PROJECT_SOURCE_DIR}/models/cart_pole.hpp
                         MODEL stride::models::CartPole NAME test_cart_pole)
target_compile_definitions(stride_tests PRIVATE
  STRIDE_GENERATED_DIR="${STRIDE_GENERATED_DIR}"
  STRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stride_tests
  PROPERTIES ENVIRONMENT "STRIDE_JIT_CACHE=${PROJECT_BINARY_DIR}/jit-cache"
  DISCOVERY_TIMEOUT 600)  # listing the tests at build time; generous for a loaded machine

include(cli_tests.cmake)

# The QP families of issue 14, each answer checked independently (tests/qp_families.hpp); the
# long run is `qp_family_check --per-family 1500`.
add_executable(qp_family_check qp_family_check.cpp)
target_link_libraries(qp_family_check PRIVATE stride_solvers)
add_test(NAME qp.families COMMAND qp_family_check --per-family 40)
