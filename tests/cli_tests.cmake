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

# stride qp solve: one CSV row per QP, statuses in the rows, malformed files are errors.
set(qp_data ${CMAKE_CURRENT_SOURCE_DIR}/data/qp)
add_test(NAME cli.qp_solve
  COMMAND ${expect} 0 "box_2d,solved,-7,"
          $<TARGET_FILE:stride> qp solve ${qp_data}/box_2d.json)
add_test(NAME cli.qp_solve_infeasible
  COMMAND ${expect} 0 "infeasible,infeasible,"
          $<TARGET_FILE:stride> qp solve ${qp_data}/infeasible.json)
add_test(NAME cli.qp_solve_warm_sequence_to_folder
  COMMAND ${expect} 0 "wrote .*/qp_results.csv \\(2 QPs\\)"
          $<TARGET_FILE:stride> qp solve --warm-sequence ${qp_data}/box_2d.json ${qp_data}/box_2d_shifted.json
          --out ${CMAKE_CURRENT_BINARY_DIR}/qp-out)
add_test(NAME cli.qp_solve_malformed
  COMMAND ${expect} 1 "malformed_row.json: \"H\" row 1 must have 2 entries"
          $<TARGET_FILE:stride> qp solve ${qp_data}/malformed_row.json)
add_test(NAME cli.qp_solve_missing_file
  COMMAND ${expect} 105 "File does not exist"
          $<TARGET_FILE:stride> qp solve ${qp_data}/no_such_file.json)
