#!/bin/sh
# examples.sh BUILD_DIR SOURCE_DIR WORK_DIR: installs the stride built in BUILD_DIR into
# WORK_DIR/prefix, then configures, builds and runs each project of examples/ against it with
# nothing but CMAKE_PREFIX_PATH, as a user would. Passes iff every step succeeds and every
# example's own checks hold; the quadrotor's tool (the tool library with a user problem and
# model registered) is run through solve --list, an RTI closed loop, codegen and the benchmark
# suites (its problem a cell of ocp and nmpc, solved by every solver).
build=$1 source=$2 work=$3
fail() { echo "examples.sh: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { cat "$work/install.log"; exit 1; }
for example in quadrotor custom_scenario; do
  cmake -S "$source/examples/$example" -B "$work/$example" -DCMAKE_PREFIX_PATH="$work/prefix" \
    -DCMAKE_BUILD_TYPE=Release > "$work/$example.configure.log" || { cat "$work/$example.configure.log"; fail "$example: configure failed"; }
  cmake --build "$work/$example" > "$work/$example.build.log" 2>&1 || { cat "$work/$example.build.log"; fail "$example: build failed"; }
done

q="$work/quadrotor"
"$q/quadrotor" "$work/quadrotor_results" || fail "quadrotor: its checks failed"
[ -s "$work/quadrotor_results/closed_loop.png" ] || fail "quadrotor: no plot"
grep -q 'arg\[2\] p: 2 doubles' "$q/stride_codegen/quadrotor/quadrotor.h" ||
  fail "quadrotor: the generated header does not name its arguments"

"$q/quadrotor_tool" solve --list > "$work/list.txt" || fail "quadrotor_tool solve --list failed"
grep -q '^quadrotor ' "$work/list.txt" || fail "quadrotor_tool solve --list does not list the quadrotor"
grep -q '^cart_pole ' "$work/list.txt" || fail "quadrotor_tool solve --list lost the shipped problems"
"$q/quadrotor_tool" solve quadrotor --solver rti --closed-loop 60 --out "$work/tool_rti" || fail "quadrotor_tool solve quadrotor failed"
grep -q '"failed_samples": 0' "$work/tool_rti/summary.json" || fail "quadrotor_tool: RTI samples failed"
"$q/quadrotor_tool" solve quadrotor --solver sqp --out "$work/tool_sqp" || fail "quadrotor_tool solve quadrotor --solver sqp failed"
"$q/quadrotor_tool" codegen --model quadrotor --out "$work/tool_gen" || fail "quadrotor_tool codegen failed"
grep -q 'stride_quadrotor_rk4_step_jacobian' "$work/tool_gen/quadrotor.h" || fail "quadrotor_tool codegen wrote no RK4 Jacobian"
"$q/quadrotor_tool" bench --suite ocp,nmpc --problems quadrotor --quick --no-plots --out "$work/tool_bench" > "$work/bench.log" 2>&1 ||
  { cat "$work/bench.log"; fail "quadrotor_tool bench failed"; }
/usr/bin/python3 - "$work/tool_bench/results.json" <<'PY' || fail "quadrotor_tool bench: the quadrotor's cells are missing or unsolved"
import json, sys
cells = [c for c in json.load(open(sys.argv[1]))["cells"] if c["problem"] == "quadrotor"]
solvers = {c["suite"] + "/" + c["solver"] for c in cells if c["status"] == "solved"}
sys.exit(0 if {"ocp/ipopt", "ocp/sqp_gn", "nmpc/rti"} <= solvers else 1)
PY
"$q/quadrotor_tool" solve no_such_problem > "$work/unknown.txt" 2>&1
[ $? -eq 2 ] && grep -q "known: cart_pole.*quadrotor" "$work/unknown.txt" || fail "an unknown problem is not a usage error naming the quadrotor"

c="$work/custom_scenario"
"$c/custom_scenario" "$source/examples/custom_scenario/my_walk.yaml" "$work/custom_results" || fail "custom_scenario: its checks failed"
[ -s "$work/custom_results/trajectory.csv" ] && [ -s "$work/custom_results/summary.json" ] || fail "custom_scenario wrote no results"
printf 'duration: [1\n' > "$work/broken.yaml"
"$c/custom_scenario" "$work/broken.yaml" "$work/broken_results" > "$work/broken.txt" 2>&1
[ $? -eq 2 ] && grep -q "broken.yaml" "$work/broken.txt" || { cat "$work/broken.txt"; fail "a malformed scenario is not a usage error naming the file"; }
echo "every example builds against the installed stride and passes its checks"
