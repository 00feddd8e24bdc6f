# Command-line, generated-code and compile-time checks, run by ctest.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)

add_test(NAME cli.codegen_list COMMAND ${expect} 0 "cart_pole.*" $<TARGET_FILE:stride> codegen --list)
add_test(NAME cli.unknown_model
  COMMAND ${expect} 2 "unknown model 'no_such_model'.*known models: jerk_point_mass"
          $<TARGET_FILE:stride> codegen --model no_such_model --out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
add_test(NAME cli.unwritable_out
  COMMAND ${expect} 1 "cannot create output folder /proc/stride"
          $<TARGET_FILE:stride> codegen --model cart_pole --out /proc/stride/out)
# Usage errors exit 2, whatever CLI11's own code for them (104–106).
add_test(NAME cli.no_subcommand COMMAND ${expect} 2 "subcommand" $<TARGET_FILE:stride>)
add_test(NAME cli.codegen_without_out
  COMMAND ${expect} 2 "--out DIR is required" $<TARGET_FILE:stride> codegen --model cart_pole)
add_test(NAME cli.version
  COMMAND ${expect} 0 "^stride [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ([0-9a-f]{7,}(-dirty)?|unknown), [A-Za-z]+\\)$"
          $<TARGET_FILE:stride> --version)
add_test(NAME cli.help_exits_0 COMMAND ${expect} 0 "Exit status: 0 done" $<TARGET_FILE:stride> --help)
add_test(NAME cli.not_a_number
  COMMAND ${expect} 2 "--sqp-iterations.*abc" $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --sqp-iterations abc)
add_test(NAME cli.negative_sqp_iterations
  COMMAND ${expect} 2 "--sqp-iterations.*-1" $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --sqp-iterations -1)
add_test(NAME cli.negative_max_iterations
  COMMAND ${expect} 2 "--max-iterations.*-5" $<TARGET_FILE:stride> solve cart_pole --max-iterations -5)
add_test(NAME cli.zero_rti_iterations
  COMMAND ${expect} 2 "--rti-iterations" $<TARGET_FILE:stride> solve cart_pole --solver rti --closed-loop 5 --rti-iterations 0)
add_test(NAME cli.rti_iterations_without_rti
  COMMAND ${expect} 2 "--rti-iterations: applies to --solver rti with --closed-loop N only"
          $<TARGET_FILE:stride> solve cart_pole --solver sqp --rti-iterations 3)
add_test(NAME cli.hessian_with_ipopt
  COMMAND ${expect} 2 "--hessian: applies to sqp and rti" $<TARGET_FILE:stride> solve cart_pole --solver ipopt --hessian exact)
add_test(NAME cli.push_envelope_on_3d
  COMMAND ${expect} 2 "--push-envelope is for the chapter-2 walking scenarios"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --push-envelope --no-plots)

# Every generated file compiles alone as strict C99.
foreach(model IN LISTS STRIDE_SHIPPED_MODELS)
  add_test(NAME generated_c99.${model}
    COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic -Wall -Wextra -Werror -c
            ${STRIDE_GENERATED_DIR}/${model}.c -o ${CMAKE_CURRENT_BINARY_DIR}/${model}.o)
endforeach()
# A long body is split into parts (compile time); CodegenModel/hanging_chain_8 checks their values.
add_test(NAME generated_c_split_into_parts
  COMMAND grep -q "stride_hanging_chain_8_rk4_step_jacobian_part1(arg, res, w);" ${STRIDE_GENERATED_DIR}/hanging_chain_8.c)

# The model concept's compile-time messages name what is missing.
get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(case missing_dynamics:dynamics double_only_residual:stage_residual)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 what)
  add_test(NAME model_concept.${file}
    COMMAND ${expect} 1 "stride model: missing `template <class T> void ${what}"
            ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${STRIDE_INCLUDE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${file}.cpp)
endforeach()

add_test(NAME model_concept.branch_on_traced_value
  COMMAND ${expect} 1 "a branch on a traced value .* cannot be recorded; write if_else\\(condition, if_true, if_false\\)"
          ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${STRIDE_INCLUDE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/branch_on_traced_value.cpp)

# `stride codegen --model NAME --out DIR` writes C that compiles alone.
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-codegen)
add_test(NAME cli.codegen_writes_model
  COMMAND ${expect} 0 "wrote .*/point_mass_3d.c" $<TARGET_FILE:stride> codegen --model point_mass_3d --out ${cli_out})
add_test(NAME cli.codegen_output_compiles
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -Wextra -Werror -c ${cli_out}/point_mass_3d.c -o ${cli_out}/point_mass_3d.o)
set_tests_properties(cli.codegen_output_compiles PROPERTIES DEPENDS cli.codegen_writes_model)
# --erk/--substeps add the integrator's step map, Jacobian and adjoint; the C compiles alone.
add_test(NAME cli.codegen_erk
  COMMAND ${expect} 0 "wrote .*/cart_pole.c and .h \\(with erk_step, erk_step_jacobian, erk_step_adjoint: heun × 3\\)"
          $<TARGET_FILE:stride> codegen --model cart_pole --erk heun --substeps 3 --out ${cli_out}/erk)
add_test(NAME cli.codegen_erk_compiles
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -Wextra -Werror -c ${cli_out}/erk/cart_pole.c -o ${cli_out}/erk/cart_pole.o)
set_tests_properties(cli.codegen_erk_compiles PROPERTIES DEPENDS cli.codegen_erk)
add_test(NAME cli.codegen_erk_unknown_table
  COMMAND ${expect} 2 "--erk: .*rk5.* not in" $<TARGET_FILE:stride> codegen --model cart_pole --erk rk5 --out ${cli_out}/erk)

# stride qp solve: one CSV row per QP, statuses in the rows, malformed files are errors.
set(qp_data ${CMAKE_CURRENT_SOURCE_DIR}/data/qp)
add_test(NAME cli.qp_solve
  COMMAND ${expect} 0 "box_2d,solved,-7,"
          $<TARGET_FILE:stride> qp solve ${qp_data}/box_2d.json)
add_test(NAME cli.qp_solve_infeasible
  COMMAND ${expect} 0 "infeasible,infeasible,"
          $<TARGET_FILE:stride> qp solve ${qp_data}/infeasible.json)
add_test(NAME cli.qp_solve_warm_sequence_to_folder
  COMMAND ${expect} 0 "wrote .*/qp_results.csv \\(2 QPs solved, 0 unreadable\\)"
          $<TARGET_FILE:stride> qp solve --warm-sequence ${qp_data}/box_2d.json ${qp_data}/box_2d_shifted.json
          --out ${CMAKE_CURRENT_BINARY_DIR}/qp-out)
add_test(NAME cli.qp_solve_malformed
  COMMAND ${expect} 1 "malformed_row.json: \"H\" row 1 must have 2 entries"
          $<TARGET_FILE:stride> qp solve ${qp_data}/malformed_row.json)
# The reproducers of issue 14 (tests/data/qp/repro/): statuses that mean what they say.
set(qp_repro ${qp_data}/repro)
foreach(case
    "qp_illcond_wrong_objective|s0271,solved,12\\.00626834327"
    "qp_psd_solved_residual7|p76,not convex,"
    "qp_feasible_reported_infeasible|s1359,solved,"
    "qp_tiny_row_violated|r0575,solved,"
    "qp_big_g_objective0|g1e16,solved,-10000000000000000,"
    "qp_huge_g_nan|cannot be represented in double"
    "qp_denormal_H_nan|qp_denormal_H_nan,invalid input,"
    "qp_huge_bounds_inf|qp_huge_bounds_inf,invalid input,")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 file)
  list(GET parts 1 regex)
  add_test(NAME cli.qp_repro_${file}
    COMMAND ${expect} 0 "${regex}" $<TARGET_FILE:stride> qp solve ${qp_repro}/${file}.json)
endforeach()
add_test(NAME cli.qp_solve_quotes_names  # the name "a,b<newline>c", quoted as one field
  COMMAND ${expect} --whole 0 "solve_us.\"a,b.c\",solved,-0\\.5,"
          $<TARGET_FILE:stride> qp solve ${qp_repro}/qp_name_csv_injection.json)
add_test(NAME cli.qp_solve_long_name_keeps_its_row
  COMMAND ${expect} 0 "^x{600},solved,-0\\.5,([^,]*,){5}[0-9.]+$"
          $<TARGET_FILE:stride> qp solve ${qp_repro}/qp_name_600_csv_truncated.json)
add_test(NAME cli.qp_solve_overflow_names_the_file
  COMMAND ${expect} 1 "qp_overflow_no_filename.json: not valid JSON: .*number overflow"
          $<TARGET_FILE:stride> qp solve ${qp_repro}/qp_overflow_no_filename.json)
add_test(NAME cli.qp_solve_refuses_what_it_cannot_read  # issue 14: n = 0, versions 1.5 and "1"
  COMMAND ${expect} --whole 1 "qp_n0.json: .H. is empty: a QP needs at least one variable.*qp_version_1_5_accepted.json: unsupported .version..*qp_version_string_no_filename.json: unsupported .version..*3 of 3 QP files could not be read"
          $<TARGET_FILE:stride> qp solve ${qp_repro}/qp_n0.json ${qp_repro}/qp_version_1_5_accepted.json
          ${qp_repro}/qp_version_string_no_filename.json)
add_test(NAME cli.qp_solve_missing_file
  COMMAND ${expect} 2 "File does not exist"
          $<TARGET_FILE:stride> qp solve ${qp_data}/no_such_file.json)

# stride solve: the standard problems by SQP, RTI (open and closed loop) and Ipopt; bad options.
set(solve_out ${CMAKE_CURRENT_BINARY_DIR}/solve-out)
add_test(NAME cli.solve_list COMMAND ${expect} 0 "hanging_chain_8 .*nx = 48" $<TARGET_FILE:stride> solve --list)
add_test(NAME cli.solve_unknown_problem
  COMMAND ${expect} 2 "unknown problem 'no_such_problem'; known: cart_pole, hanging_chain_1"
          $<TARGET_FILE:stride> solve no_such_problem --out ${solve_out}/unknown-problem)
add_test(NAME cli.solve_unknown_solver
  COMMAND ${expect} 2 "--solver 'simplex' is not one of: ipopt, sqp, rti"
          $<TARGET_FILE:stride> solve cart_pole --solver simplex)
add_test(NAME cli.solve_dump_qps_with_ipopt
  COMMAND ${expect} 2 "ipopt solves no QPs" $<TARGET_FILE:stride> solve cart_pole --solver ipopt --dump-qps ${solve_out}/qps)
add_test(NAME cli.solve_chain_sqp
  COMMAND ${expect} 0 "hanging_chain_2 by sqp: solved, objective 0\\.[0-9]+, [0-9]+ iterations"
          $<TARGET_FILE:stride> solve hanging_chain_2 --solver sqp --backend interpreter --out ${solve_out}/sqp)
add_test(NAME cli.solve_cart_pole_ipopt
  COMMAND ${expect} 0 "cart_pole by ipopt: solved, objective 44847"
          $<TARGET_FILE:stride> solve cart_pole --solver ipopt --backend interpreter --out ${solve_out}/ipopt)
add_test(NAME cli.solve_cart_pole_nlopt
  COMMAND ${expect} 0 "cart_pole by nlopt: solved, objective 44847"
          $<TARGET_FILE:stride> solve cart_pole --solver nlopt --backend interpreter --out ${solve_out}/nlopt)
add_test(NAME cli.solve_nlopt_unknown_option
  COMMAND ${expect} 2 "unknown NLopt option 'ftol' \\(expected one of: algorithm, ftol_rel"
          $<TARGET_FILE:stride> solve cart_pole --solver nlopt --nlopt ftol=1e-3 --out ${solve_out}/nlopt-bad)
add_test(NAME cli.solve_nlopt_closed_loop_refused
  COMMAND ${expect} 2 "--closed-loop: nlopt solves open loop only"
          $<TARGET_FILE:stride> solve cart_pole --solver nlopt --closed-loop 3 --out ${solve_out}/nlopt-loop)
add_test(NAME cli.solve_chain_rti_closed_loop
  COMMAND ${expect} 0 "hanging_chain_1 closed loop by rti: 20 samples, 0 failed"
          $<TARGET_FILE:stride> solve hanging_chain_1 --solver rti --closed-loop 20 --backend interpreter
          --dump-qps ${solve_out}/qps --out ${solve_out}/rti)
add_test(NAME cli.solve_dumped_qp_solves
  COMMAND ${expect} 0 "sample_00019_iteration_000,solved,"
          $<TARGET_FILE:stride> qp solve ${solve_out}/qps/sample_00019_iteration_000.json)
set_tests_properties(cli.solve_dumped_qp_solves PROPERTIES DEPENDS cli.solve_chain_rti_closed_loop)
add_test(NAME cli.solve_outputs_written
  COMMAND sh -c "grep -q '\"kkt_inf\"' ${solve_out}/sqp/summary.json && grep -q '^stage,t,x0' ${solve_out}/sqp/solution.csv && grep -q '\"feedback_us\"' ${solve_out}/rti/summary.json")
set_tests_properties(cli.solve_outputs_written PROPERTIES DEPENDS "cli.solve_chain_sqp;cli.solve_chain_rti_closed_loop")
# A bad Ipopt option is a usage error found before anything is compiled (a fresh JIT cache stays
# unused) or created.
add_test(NAME cli.solve_ipopt_unknown_option
  COMMAND ${expect} --whole 2 "^stride: unknown Ipopt option \"no_such_option\"$"
          env STRIDE_JIT_CACHE=${CMAKE_CURRENT_BINARY_DIR}/unused-jit-cache
          $<TARGET_FILE:stride> solve hanging_chain_3 --solver ipopt --ipopt no_such_option=1 --out ${solve_out}/ipopt-bad)
add_test(NAME cli.solve_usage_errors_create_nothing
  COMMAND sh -c "rm -rf \"$1\" \"$2\" \"$3\"
                 STRIDE_JIT_CACHE=\"$3\" \"$0\" solve hanging_chain_3 --solver ipopt --ipopt no_such_option=1 --out \"$1\"
                 \"$0\" solve no_such_problem --out \"$2\"
                 test ! -e \"$1\" && test ! -e \"$2\" && test ! -e \"$3\""
          $<TARGET_FILE:stride> ${solve_out}/usage-error-1 ${solve_out}/usage-error-2 ${CMAKE_CURRENT_BINARY_DIR}/unused-jit-cache-2)
add_test(NAME cli.solve_exact_hessian_without_one
  COMMAND ${expect} 2 "hessian_approximation = \"exact\", but the Nlp has no exact Hessian"
          $<TARGET_FILE:stride> solve cart_pole --solver ipopt --integrator cvodes --ipopt hessian_approximation=exact)
add_test(NAME cli.solve_ipopt_options_file
  COMMAND ${expect} 1 "cart_pole by ipopt: iteration_limit, objective [0-9.]+, 3 iterations"
          $<TARGET_FILE:stride> solve cart_pole --solver ipopt --backend interpreter
          --ipopt-file ${PROJECT_SOURCE_DIR}/tests/data/ipopt/three_iterations.yaml --out ${solve_out}/ipopt-file)
add_test(NAME cli.solve_ipopt_options_file_malformed
  COMMAND ${expect} 2 "nested.yaml:3:1: linear_solver: needs a single value"
          $<TARGET_FILE:stride> solve cart_pole --solver ipopt --backend interpreter
          --ipopt-file ${PROJECT_SOURCE_DIR}/tests/data/ipopt/nested.yaml --out ${solve_out}/ipopt-nested)

# stride run: the walking scenarios.
set(scenarios ${PROJECT_SOURCE_DIR}/scenarios)
add_test(NAME cli.run_herdt2010
  COMMAND ${expect} 0 "23 steps, min CoP margin (30|29\\.9999[0-9]*)( mm|[0-9]* mm), infeasible samples 0"
          $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/run-herdt2010)
add_test(NAME cli.run_outputs
  COMMAND sh -c "test -s $0/trajectory.csv && test -s $0/summary.json && test -s $0/top_view.png && test -s $0/velocity.png && head -1 $0/trajectory.csv | grep -q '^t,support,com_x,com_y,com_z,com_vx,com_vy,com_ax,com_ay,cop_x,cop_y,foot_l_x,foot_l_y,foot_l_z,foot_l_yaw,foot_r_x,foot_r_y,foot_r_z,foot_r_yaw,ref_vx,ref_vy,ref_wz' && grep -q min_cop_margin_m $0/summary.json"
          ${CMAKE_CURRENT_BINARY_DIR}/run-herdt2010)
set_tests_properties(cli.run_outputs PROPERTIES DEPENDS cli.run_herdt2010)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_scenario.yaml "duration: 20\nrobot:\n  com_hieght: 0.8\n")
add_test(NAME cli.run_bad_scenario
  COMMAND ${expect} 2 "bad_scenario.yaml:3:3: robot.com_hieght: unknown key"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/bad_scenario.yaml --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-bad)
add_test(NAME cli.run_missing_scenario
  COMMAND ${expect} 2 "no_such.yaml.*cannot read"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/no_such.yaml --no-plots)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/big_push.yaml "duration: 6\nreferences: [{start: 0}, {start: 0.8, vx: 0.3}]\npushes: [{time: 2.4, dvy: 1.0}]\n")
add_test(NAME cli.run_fall
  COMMAND ${expect} 1 "the robot fell at t = "
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/big_push.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-fall)
add_test(NAME cli.run_push_envelope
  COMMAND ${expect} 0 "push envelope 0\\.2[0-9]* m/s survived"
          $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml --push-envelope --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-envelope)

# stride run on 3D scenarios (issue 6): the solver and integrator options, and bad input.
set(w3d_data ${CMAKE_CURRENT_SOURCE_DIR}/data/walking3d)
set(w3d_out ${CMAKE_CURRENT_BINARY_DIR}/cli-walking3d)
add_test(NAME cli.run_3d_sqp_cvodes
  COMMAND ${expect} 0 "stairs \\(sqp, cvodes\\): 70 samples, completed"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --solver sqp --sqp-iterations 2
          --integrator cvodes --no-plots --out ${w3d_out}/sqp_cvodes)
add_test(NAME cli.run_3d_unreachable_stair
  COMMAND ${expect} 2 "unreachable_stair.yaml:4:26: step_heights\\[2\\]: footstep 2 .* is out of the leg's reach"
          $<TARGET_FILE:stride> run ${w3d_data}/unreachable_stair.yaml --no-plots --out ${w3d_out}/unreachable)
add_test(NAME cli.run_3d_no_support
  COMMAND ${expect} 2 "no_support.yaml:4:10: gait.steps: the contact schedule has no support"
          $<TARGET_FILE:stride> run ${w3d_data}/no_support.yaml --no-plots --out ${w3d_out}/no_support)
add_test(NAME cli.run_3d_solver_failure
  COMMAND ${expect} 1 "solver_failed at t = 0.9 s: the solver failed 10 samples in a row.*Maximum_Iterations_Exceeded"
          $<TARGET_FILE:stride> run ${w3d_data}/solver_failure.yaml --no-plots --out ${w3d_out}/solver_failure)
add_test(NAME cli.run_3d_solver_failure_summary
  COMMAND grep -q "\"status\": \"solver_failed\"" ${w3d_out}/solver_failure/summary.json)
set_tests_properties(cli.run_3d_solver_failure_summary PROPERTIES DEPENDS cli.run_3d_solver_failure)
add_test(NAME cli.run_3d_bad_solver
  COMMAND ${expect} 2 "--solver: expected ipopt, sqp or rti, got 'newton'"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --solver newton --no-plots)
add_test(NAME cli.run_3d_iterations_with_ipopt
  COMMAND ${expect} 2 "--sqp-iterations: needs --solver sqp or rti"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --solver ipopt --sqp-iterations 2 --no-plots)
add_test(NAME cli.run_2d_rejects_solver_option
  COMMAND ${expect} 2 "--solver, --sqp-iterations, --integrator and --model are for 3D scenarios"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/herdt2010.yaml --solver ipopt --no-plots)
add_test(NAME cli.run_3d_solver_failure_mid_run
  COMMAND ${expect} 1 "warning: 10 of 49 samples failed .*first at t = 3\\.9 s: SQP: 3 iterations"
          $<TARGET_FILE:stride> run ${w3d_data}/solver_failure_mid_run.yaml --no-plots --out ${w3d_out}/solver_failure_mid_run)
add_test(NAME cli.run_3d_solver_failure_mid_run_summary
  COMMAND grep -Pzq "\"iteration_limit\": 10(.|\\n)*\"status\": \"solver_failed\"" ${w3d_out}/solver_failure_mid_run/summary.json)
set_tests_properties(cli.run_3d_solver_failure_mid_run_summary PROPERTIES DEPENDS cli.run_3d_solver_failure_mid_run)
add_test(NAME cli.run_3d_bad_integrator
  COMMAND ${expect} 2 "--integrator: expected erk or cvodes, got 'rk45'"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --integrator rk45 --no-plots)
add_test(NAME cli.run_3d_rti_without_iterations
  COMMAND ${expect} 2 "--sqp-iterations: rti needs at least 1 iteration per sample"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --sqp-iterations 0 --no-plots)

# Issue 13: the command line keeps its word.
# qp solve: unknown fields and size mismatches name the field; a malformed file is a row of its
# own while the other files are still solved (exit 1 at the end); format/version may be omitted.
add_test(NAME cli.qp_solve_unknown_field
  COMMAND ${expect} 1 "unknown_key.json: unknown field \"ubx\""
          $<TARGET_FILE:stride> qp solve ${qp_data}/unknown_key.json)
add_test(NAME cli.qp_solve_size_mismatch_names_g
  COMMAND ${expect} 1 "g_too_short.json: \"g\" has 1 entries, expected 2 \\(n, the size of H\\)"
          $<TARGET_FILE:stride> qp solve ${qp_data}/g_too_short.json)
add_test(NAME cli.qp_solve_without_format_and_version
  COMMAND ${expect} 0 "no_format,solved,-7\\.125,"
          $<TARGET_FILE:stride> qp solve ${qp_data}/no_format.json)
add_test(NAME cli.qp_solve_malformed_among_good
  COMMAND ${expect} --whole 1 "box_2d,solved,-7,.*malformed_row,unreadable,,,,,,.*box_2d_shifted,solved,.*1 of 3 QP files could not be read"
          $<TARGET_FILE:stride> qp solve ${qp_data}/box_2d.json ${qp_data}/malformed_row.json ${qp_data}/box_2d_shifted.json)

# Sizes the machine cannot hold are refused before allocation, naming the key.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/huge_duration.yaml "duration: 1e9\n")
add_test(NAME cli.run_huge_duration
  COMMAND ${expect} 2 "huge_duration.yaml:1:11: duration: 1e\\+09 s is 1e\\+10 samples .* more than stride's limit of 1e\\+06"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/huge_duration.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-huge)
foreach(samples 2000 100000)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/horizon_${samples}.yaml "horizon: {samples: ${samples}}\n")
  add_test(NAME cli.run_horizon_${samples}
    COMMAND ${expect} 2 "horizon_${samples}.yaml:1:20: horizon.samples: ${samples} is more than stride's limit of 500"
            $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/horizon_${samples}.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-horizon)
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stairs_long_horizon.yaml "model: point_mass_3d\nhorizon: 100000\n")
add_test(NAME cli.run_3d_huge_horizon
  COMMAND ${expect} 2 "stairs_long_horizon.yaml:2:10: horizon: 100000 stages is more than stride's limit of 500"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/stairs_long_horizon.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-3d-horizon)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stairs_many_steps.yaml "model: point_mass_3d\ngait: {steps: 100000000}\n")
add_test(NAME cli.run_3d_too_many_rows
  COMMAND ${expect} 2 "stairs_many_steps.yaml:2:15: gait.steps: 100000000 footsteps .* more than stride's limit of 1e\\+06"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/stairs_many_steps.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-3d-rows)

# An empty scenario file runs the default scenario, with a warning.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty.yaml "# nothing but a comment\n")
add_test(NAME cli.run_empty_scenario_warns
  COMMAND ${expect} 0 "warning: .*empty.yaml: the file is empty: running the default scenario"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/empty.yaml --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-empty)

# The output folder is checked before the run, not after it: the message comes after the
# loader's warnings only, no progress or result line.
set(one_line "[^[:cntrl:]]*")
add_test(NAME cli.run_unwritable_out_before_the_run
  COMMAND ${expect} --whole 1 "^(stride run: warning: ${one_line}[[:cntrl:]])*stride: cannot write to output folder /proc/stride-run: ${one_line}$"
          $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml --no-plots --out /proc/stride-run)
add_test(NAME cli.run_3d_unwritable_out_before_the_run
  COMMAND ${expect} --whole 1 "^stride: cannot write to output folder /proc/stride-run: ${one_line}$"
          $<TARGET_FILE:stride> run ${scenarios}/stairs.yaml --no-plots --out /proc/stride-run)
add_test(NAME cli.run_out_is_a_file
  COMMAND ${expect} 1 "cannot write to output folder .*herdt2010.yaml"
          $<TARGET_FILE:stride> run ${scenarios}/stairs.yaml --no-plots --out ${scenarios}/herdt2010.yaml)
add_test(NAME cli.solve_unwritable_out_before_the_solve
  COMMAND ${expect} --whole 1 "^stride: cannot write to output folder /proc/stride-solve: ${one_line}$"
          $<TARGET_FILE:stride> solve cart_pole --backend interpreter --out /proc/stride-solve)

# No shell between stride and its plot scripts: folder names a shell would interpret.
add_test(NAME cli.run_folder_names_reach_no_shell
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/folder_names.sh $<TARGET_FILE:stride> ${scenarios}/herdt2010.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/folder-names)
# A plot announced as written exists: a "python" that writes nothing is a plot failure.
add_test(NAME cli.run_missing_plot_is_a_failure
  COMMAND ${expect} 1 "plotting failed: tools/plot_walk.py did not write .*top_view.png"
          env STRIDE_PYTHON=true $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/run-no-plots)
add_test(NAME cli.run_plotter_missing
  COMMAND ${expect} 1 "plotting failed: cannot start /nonexistent/python3 .*plot_walk.py .*: posix_spawnp: No such file or directory"
          env STRIDE_PYTHON=/nonexistent/python3 $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/run-no-python)

# Progress in a log: lines of their own, no '\r'.
add_test(NAME cli.run_progress_in_a_log
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/progress_in_log.sh $<TARGET_FILE:stride> run ${scenarios}/herdt2010.yaml
          --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-progress)
# A long run flushes its trajectory as it goes: killed, it keeps its rows.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/long_walk.yaml "duration: 20000\n")
add_test(NAME cli.run_interrupted_keeps_rows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupted_run.sh $<TARGET_FILE:stride> ${CMAKE_CURRENT_BINARY_DIR}/long_walk.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/run-interrupted)

# summary.json records stride's version, commit, build type and the date.
add_test(NAME cli.summaries_record_the_build
  COMMAND sh -c "for f in \"$@\"; do grep -Pzq '\"build_type\": \"[A-Za-z]+\",\\s*\"commit\": \"[0-9a-z-]+\",\\s*\"version\": \"[0-9.]+\"' $f && grep -Eq '\"date\": \"[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z\"' $f || { echo \"no build record in $f\"; exit 1; }; done"
          _ ${CMAKE_CURRENT_BINARY_DIR}/run-herdt2010/summary.json ${w3d_out}/sqp_cvodes/summary.json ${solve_out}/sqp/summary.json)
set_tests_properties(cli.summaries_record_the_build PROPERTIES DEPENDS "cli.run_herdt2010;cli.run_3d_sqp_cvodes;cli.solve_chain_sqp")

# The JIT says what it compiles, where it caches it and how long it took; its time is reported
# apart (compile_ms), not in time_ms. A fresh cache, so that it compiles.
set(jit_cache ${CMAKE_CURRENT_BINARY_DIR}/cli-jit-cache)
add_test(NAME cli.solve_jit_reports_its_compile
  COMMAND sh -c "rm -rf \"$0\" && STRIDE_JIT_CACHE=\"$0\" exec \"$@\"" ${jit_cache}
          ${expect} --whole 0 "stride: JIT: compiling [0-9]+ functions \\(.*lines of C\\) with .* into .*cli-jit-cache \\(cached for later runs\\).*stride: JIT: compiled .*cli-jit-cache/stride_[0-9a-f]+\\.so in [0-9.]+ s.*cart_pole by ipopt: solved.* ms \\(and [0-9.e+]+ ms of JIT compilation\\)"
          $<TARGET_FILE:stride> solve cart_pole --solver ipopt --out ${solve_out}/jit)
add_test(NAME cli.solve_jit_compile_ms_in_summary
  COMMAND grep -Eq "\"compile_ms\": [1-9]" ${solve_out}/jit/summary.json)
set_tests_properties(cli.solve_jit_compile_ms_in_summary PROPERTIES DEPENDS cli.solve_jit_reports_its_compile)

# scripts/test reports both suites even when the first fails, and fails then.
add_test(NAME scripts.test_reports_both_suites COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts_test_reports.sh ${PROJECT_SOURCE_DIR})

# A run that ends while the robot is falling says so and exits 1: a standing robot pushed in
# its last sample, its capture point 94 mm outside the soles.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/push_at_the_end.yaml "duration: 3\npushes: [{time: 2.95, dvx: 0.6}]\n")
add_test(NAME cli.run_ending_mid_fall_exits_1
  COMMAND ${expect} 1 "push_at_the_end: the run ended while the robot was falling: its capture point is [0-9.]+ mm outside the support"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_BINARY_DIR}/push_at_the_end.yaml --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-out/mid-fall)
# Issue 14's reproducers of a robot falling while it stands after a stop (at 22.4 s and 15.6 s,
# and mid-fall at 22 s): now they stand to the end.
foreach(standing sc_falling_but_exit0_22s sc_fall_after_stop_23s sc_turning_40s)
  add_test(NAME cli.run_${standing}_stands
    COMMAND ${expect} 0 "min CoP margin (30|29\\.9999[0-9]*)( mm|[0-9]* mm), infeasible samples 0"
            $<TARGET_FILE:stride> run ${CMAKE_CURRENT_SOURCE_DIR}/data/walking/${standing}.yaml --no-plots
            --out ${CMAKE_CURRENT_BINARY_DIR}/run-out/${standing})
endforeach()
# Scales the MPC cannot sample (issue 14): com_height 1e12 ran with 175 of 200 samples
# infeasible and exit 0; gravity 1e-300 failed with "every control is fixed by equal bounds".
add_test(NAME cli.run_com_height_1e12_is_refused
  COMMAND ${expect} 2 "sc_com_height_1e12_exit0.yaml:11:15: robot.com_height: the pendulum's time constant sqrt\\(robot.com_height / robot.gravity\\) = sqrt\\(1e\\+12 / 9.81\\) = 319275 s must lie within"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_SOURCE_DIR}/data/walking/sc_com_height_1e12_exit0.yaml --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-out/com-height-1e12)
add_test(NAME cli.run_gravity_1e-300_is_refused
  COMMAND ${expect} 2 "stairs_g_tiny.yaml:12:12: robot.gravity: the pendulum's time constant sqrt\\(robot.leg_length / robot.gravity\\) = sqrt\\(1 / 1e-300\\) = 1e\\+150 s must lie within \\[T/100, 100 T\\]"
          $<TARGET_FILE:stride> run ${CMAKE_CURRENT_SOURCE_DIR}/data/walking3d/stairs_g_tiny.yaml --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-out/gravity-1e-300)

# Issue 14's scenario reproducers (tests/data/repro/, copied from the issue): each now an error
# naming file, line, column and key, or a run that behaves as the issue asks.
foreach(case
    "dur_2005|2|dur_2005.yaml:8:11: duration: 20.05 s is not a whole number of samples"
    "meanvel_16|2|meanvel_16.yaml:40:18: weights.mean_velocity: the two-step mean velocity \\(2.29\\) needs a horizon longer"
    "sc2d_int_overflow_4_samples|2|sc2d_int_overflow_4_samples.yaml:8:11: duration: .* more than stride's limit"
    "sc3d_int_overflow_0_samples|2|sc3d_int_overflow_0_samples.yaml:26:10: gait.steps: .* more than stride's limit"
    "sc3d_ipopt_bogus_option|2|sc3d_ipopt_bogus_option.yaml:48:10: solver.ipopt: unknown Ipopt option \"bogus_option\""
    "sc3d_plant_substeps_1e6|2|sc3d_plant_substeps_1e6.yaml:26:10: gait.steps: 10 footsteps of 7 samples × 1000000 plant_substeps"
    "sc_binary|2|sc_binary.yaml:1:1: expected a map of sections .*, got binary data \\([0-9]+ bytes, not text\\)$"
    "sc_name_absolute|2|sc_name_absolute.yaml:7:7: name: '/an/absolute/name' must be a plain name"
    "sc_name_traversal|2|sc_name_traversal.yaml:7:7: name: '../../../escaped_by_name' must be a plain name"
    "sc_octal_010|2|sc_octal_010.yaml:47:22: controller.max_qp_iterations: 010 has a leading zero"
    "sc_octal_samples_010|2|sc_octal_samples_010.yaml:34:12: horizon.samples: 010 has a leading zero"
    "sc_samples_intmax|2|sc_samples_intmax.yaml:34:12: horizon.samples: 2147483647 is more than stride's limit of 500"
    "sc_second_document_ignored|2|sc_second_document_ignored.yaml:65:1: YAML syntax error"
    "sc_push_at_t0_ignored|1|the robot fell at t = 2.2 s"
    "sc_push_at_t005_falls|1|the robot fell at t = ")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 file)
  list(GET parts 1 status)
  list(GET parts 2 regex)
  add_test(NAME cli.run_repro_${file}
    COMMAND ${expect} ${status} "${regex}" $<TARGET_FILE:stride> run ${CMAKE_CURRENT_SOURCE_DIR}/data/repro/${file}.yaml
            --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/run-out/repro-${file})
endforeach()

# Every include of a stride header reads <stride/FOLDER/…> (issue 15).
add_test(NAME layout.include_spelling COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_spelling.sh ${PROJECT_SOURCE_DIR})

# stride as a package (issue 15): installed into a temporary prefix, a user's project (its own
# models/ folder, a model in its own namespace) builds against it with nothing but
# CMAKE_PREFIX_PATH and runs. Not in the sanitizer build: the exported targets do not carry
# its -fsanitize flags.
if(NOT STRIDE_SANITIZE)
  add_test(NAME package.consumer_builds_against_the_install
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/consumer)
endif()
add_test(NAME package.subproject_leaves_the_parent_alone
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/subproject.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/subproject)
add_test(NAME package.relocated_prefix_finds_its_resources
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/relocated_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/relocated)
# `cmake --install` writes install_manifest.txt into the build tree: one install at a time.
set_tests_properties(package.relocated_prefix_finds_its_resources PROPERTIES RESOURCE_LOCK stride_install)
if(NOT STRIDE_SANITIZE)
  set_tests_properties(package.consumer_builds_against_the_install PROPERTIES RESOURCE_LOCK stride_install)
  # examples/ as users build them (tests/examples.sh): against the installed package, then run;
  # the quadrotor's tool covers the tool library with a registered problem and model.
  add_test(NAME package.examples_build_against_the_install
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/examples)
  set_tests_properties(package.examples_build_against_the_install PROPERTIES RESOURCE_LOCK stride_install)
endif()
# Every folder imports only the layers below it; model headers only the model concept (issue 15).
add_test(NAME layout.imports_point_down COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_SOURCE_DIR})

# stride sweep (issue 16, §3.4): threads and MPI ranks give the same results (tests/sweep.sh);
# bad sweep files are usage errors naming the file, line and key.
add_test(NAME cli.sweep_threads_and_mpi_ranks_agree
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep.sh $<TARGET_FILE:stride> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep)
add_test(NAME cli.sweep_bad_axis
  COMMAND ${expect} 2 "bad_axis.yaml:5:3: grid: run 0 \\(references\\[1\\].vx=0.3, robot.com_heigth=0.8\\): .*robot.com_heigth: unknown key 'com_heigth'"
          $<TARGET_FILE:stride> sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweeps/bad_axis.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-bad)
add_test(NAME cli.sweep_bad_figure
  COMMAND ${expect} 2 "bad_figure.yaml:6:.*figures.velocity.x: 'robot.com_height' is not a grid axis"
          $<TARGET_FILE:stride> sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweeps/bad_figure.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-bad)
add_test(NAME cli.sweep_bad_energy_baseline
  COMMAND ${expect} 2 "bad_energy_baseline.yaml:6:.*figures.energy.baseline: 'foot_polygon' is not a value of figures.energy.series"
          $<TARGET_FILE:stride> sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweeps/bad_energy_baseline.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-bad)
add_test(NAME cli.sweep_bad_index
  COMMAND ${expect} 2 "override references\\[5\\].vx=0.3: the file has no item \\[5\\] there \\(2 items\\)"
          $<TARGET_FILE:stride> sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweeps/bad_index.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep-bad)
add_test(NAME cli.sweep_missing_file
  COMMAND ${expect} 2 "no_such_sweep.yaml" $<TARGET_FILE:stride> sweep no_such_sweep.yaml)

# stride biped identify (issue 17): appendix C's masses fitted over two short walks, a held-out
# one compared; the table is written; a scenario without a second reference segment is named.
add_test(NAME cli.biped_identify
  COMMAND ${expect} 0 "^\\| 0\\.30 \\| [0-9.]+ \\| held out \\|"
          $<TARGET_FILE:stride> biped identify --fit 0.2,0.4 --held-out 0.3 --duration 4
          --out ${CMAKE_CURRENT_BINARY_DIR}/identify)
add_test(NAME cli.biped_identify_no_reference_segment
  COMMAND ${expect} 2 "references\\[1\\].vx.*no item \\[1\\]"
          $<TARGET_FILE:stride> biped identify --scenario ${CMAKE_CURRENT_SOURCE_DIR}/data/walking/standing_only.yaml
          --duration 2 --out ${CMAKE_CURRENT_BINARY_DIR}/identify-bad)

# stride run --multibody (issue 17): the walk replayed on the biped, multibody.csv and the
# summary's multibody section written; for a 3D run of the biped's size, the model's force and
# CoP against the biped's.
add_test(NAME cli.run_multibody
  COMMAND ${expect} --whole 0 "multibody: \\(3.24\\) [0-9.e+]+ N²m²s, \\(3.25\\) [0-9.e+]+ J.*wrote .*multibody.csv"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/herdt2010.yaml --multibody --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-multibody)
add_test(NAME cli.run_multibody_3d
  COMMAND ${expect} --whole 0 "multibody: force error mean [0-9.e+]+ N .*legs out of reach in 0 of [0-9]+ samples.*wrote .*multibody.csv"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs_biped.yaml --multibody --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-multibody-3d)
add_test(NAME cli.run_bad_3d_model
  COMMAND ${expect} 2 "--model: expected point_mass_3d, contact_force_edges, point_mass_acceleration_3d or multi_particle, got 'pointmass'"
          $<TARGET_FILE:stride> run ${PROJECT_SOURCE_DIR}/scenarios/stairs.yaml --model pointmass --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/run-bad-3d-model)

# tools/npz_to_qp.py (issue 18): the self-made QPs of tests/data/qp/npz, in the qpsolvers
# benchmarks' .npz form, converted and solved to their known optima; malformed files named.
add_test(NAME tools.npz_to_qp
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools_npz_to_qp.py $<TARGET_FILE:stride> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/npz-to-qp)

# stride tune (issue 18): a few walks of BOBYQA write the tuning's files; bad parameters are named.
add_test(NAME cli.tune
  COMMAND ${expect} --whole 0 "lateral_velocity_error by bobyqa: [0-9.e+-]+ as given, best [0-9.e+-]+ .*wrote .*best.yaml"
          $<TARGET_FILE:stride> tune ${PROJECT_SOURCE_DIR}/scenarios/herdt2010.yaml --set horizon.samples=32
          --param weights.velocity=0.01:1:log --param weights.mean_velocity=0.01:10:log
          --metric lateral_velocity_error --budget 6 --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/tune)
add_test(NAME cli.tune_bad_param
  COMMAND ${expect} 2 "--param 'weights.jerk=1e-6': no LO:HI"
          $<TARGET_FILE:stride> tune ${PROJECT_SOURCE_DIR}/scenarios/herdt2010.yaml --param weights.jerk=1e-6 --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/tune-bad)
add_test(NAME cli.tune_bad_metric
  COMMAND ${expect} 2 "--metric 'speed': expected velocity_error, lateral_velocity_error, cop_margin or solve_time"
          $<TARGET_FILE:stride> tune ${PROJECT_SOURCE_DIR}/scenarios/herdt2010.yaml --param weights.jerk=1e-8:1e-4:log
          --metric speed --algorithm sbplx --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/tune-bad-metric)

# stride bench --quick (issue 18): every suite in the release build (a smoke run of the whole
# suite, its results.json validated and its claims checked: tests/bench_quick.py); the QP and
# walking suites alone under the sanitizers (the NLP suites' solves are minutes there).
# The sanitizer runtime replaces malloc, so the tool counts no allocations there.
if(STRIDE_SANITIZE)
  set(bench_suites qp,walking)
  set(bench_counting uncounted)
else()
  set(bench_suites qp,integrators,ocp,nmpc,walking,codegen)
  set(bench_counting counted)
endif()
add_test(NAME cli.bench_quick
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/bench_quick.py $<TARGET_FILE:stride> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bench-quick ${bench_suites} ${bench_counting})
set_tests_properties(cli.bench_quick PROPERTIES
  ENVIRONMENT "STRIDE_JIT_CACHE=${PROJECT_BINARY_DIR}/jit-cache;STRIDE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
