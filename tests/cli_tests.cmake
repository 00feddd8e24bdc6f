# Command-line, generated-code and compile-time checks, run by ctest.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)

add_test(NAME cli.codegen_list COMMAND ${expect} 0 "cart_pole.*" $<TARGET_FILE:stride> codegen --list)
add_test(NAME cli.unknown_model
  COMMAND ${expect} 2 "unknown model 'no_such_model'.*shipped models: jerk_point_mass"
          $<TARGET_FILE:stride> codegen --model no_such_model --out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
add_test(NAME cli.unwritable_out
  COMMAND ${expect} 1 "cannot create output folder /proc/stride"
          $<TARGET_FILE:stride> codegen --model cart_pole --out /proc/stride/out)
add_test(NAME cli.no_subcommand COMMAND ${expect} 106 "subcommand" $<TARGET_FILE:stride>)
add_test(NAME cli.codegen_without_out
  COMMAND ${expect} 105 "--out DIR is required" $<TARGET_FILE:stride> codegen --model cart_pole)

# Every generated file compiles alone as strict C99.
foreach(model IN LISTS STRIDE_SHIPPED_MODELS)
  add_test(NAME generated_c99.${model}
    COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic -Wall -Wextra -Werror -c
            ${STRIDE_GENERATED_DIR}/${model}.c -o ${CMAKE_CURRENT_BINARY_DIR}/${model}.o)
endforeach()

# The model concept's compile-time messages name what is missing.
get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(case missing_dynamics:dynamics double_only_residual:stage_residual)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 what)
  add_test(NAME model_concept.${file}
    COMMAND ${expect} 1 "stride model: missing `template <class T> void ${what}"
            ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${file}.cpp)
endforeach()

# `stride codegen --model NAME --out DIR` writes C that compiles alone.
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-codegen)
add_test(NAME cli.codegen_writes_model
  COMMAND ${expect} 0 "wrote .*/point_mass_3d.c" $<TARGET_FILE:stride> codegen --model point_mass_3d --out ${cli_out})
add_test(NAME cli.codegen_output_compiles
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -Wextra -Werror -c ${cli_out}/point_mass_3d.c -o ${cli_out}/point_mass_3d.o)
set_tests_properties(cli.codegen_output_compiles PROPERTIES DEPENDS cli.codegen_writes_model)
