#!/bin/sh
# sweep.sh STRIDE SOURCE_DIR WORK_DIR: `stride sweep sweeps/quick.yaml` on one thread, on two, and
# under `mpirun -n 2` (Debian's OpenMPI; as root it needs OMPI_ALLOW_RUN_AS_ROOT*) gives the same
# results.csv apart from the timing columns, and the same trajectory of every run apart from its
# timing columns; the figures are written. Passes iff all of that holds.
stride=$1 source=$2 work=$3
fail() { echo "sweep.sh: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
sweep="$source/sweeps/quick.yaml"
"$stride" sweep "$sweep" --jobs 1 --out "$work/one" > "$work/one.log" 2>&1 || { cat "$work/one.log"; fail "one thread failed"; }
"$stride" sweep "$sweep" --jobs 2 --out "$work/two" --no-plots > "$work/two.log" 2>&1 || { cat "$work/two.log"; fail "two threads failed"; }
# Under the sanitizer build the ranks do not check for leaks: OpenMPI's components (dlopen'ed,
# unloaded by MPI_Finalize) keep allocations LeakSanitizer cannot even name; the two local runs
# above keep the check.
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  mpirun -n 2 --oversubscribe -x ASAN_OPTIONS "$stride" sweep "$sweep" --out "$work/mpi" --no-plots > "$work/mpi.log" 2>&1 ||
  { cat "$work/mpi.log"; fail "mpirun -n 2 failed"; }
grep -q "on 2 ranks" "$work/mpi.log" || { cat "$work/mpi.log"; fail "mpirun -n 2 did not run on 2 ranks"; }
[ -s "$work/one/velocity.png" ] && [ -s "$work/one/trajectories.png" ] && [ -s "$work/one/energy.png" ] || fail "no figures"
grep -q '^| 0.6 | ' "$work/one/energy.md" || fail "energy.md has no row for the reference 0.6"
# The multibody truth judged every run: (3.24) is a number in every row that walked.
torque=$(head -1 "$work/one/results.csv" | tr ',' '\n' | grep -n '^torque_squared$' | cut -d: -f1)
[ -n "$torque" ] || fail "results.csv has no torque_squared column"
cut -d, -f"$torque" "$work/one/results.csv" | tail -n +2 | grep -qv '^[0-9]' && fail "a run without (3.24)"

# The columns up to unsupported_samples are the machine-independent ones (walking/sweep.hpp).
columns() { head -1 "$1/results.csv" | tr ',' '\n' | grep -n '^unsupported_samples$' | cut -d: -f1; }
last=$(columns "$work/one")
[ -n "$last" ] || fail "results.csv has no unsupported_samples column"
[ "$(wc -l < "$work/one/results.csv")" -eq 5 ] || fail "quick.yaml has 4 runs, results.csv $(($(wc -l < "$work/one/results.csv") - 1)) rows"
for other in two mpi; do
  cut -d, -f1-"$last" "$work/one/results.csv" > "$work/one.cut"
  cut -d, -f1-"$last" "$work/$other/results.csv" > "$work/$other.cut"
  cmp -s "$work/one.cut" "$work/$other.cut" || { diff "$work/one.cut" "$work/$other.cut"; fail "$other: results differ from one thread"; }
  for run in "$work/one/runs/"*.csv; do
    name=$(basename "$run")
    # Drop qp_us and solve_us (columns 29, 30 of trajectory.csv): they are timings.
    cut -d, -f1-28,31- "$run" > "$work/a.csv"
    cut -d, -f1-28,31- "$work/$other/runs/$name" > "$work/b.csv" || fail "$other: no $name"
    cmp -s "$work/a.csv" "$work/b.csv" || fail "$other: $name differs from one thread"
  done
done
grep -q '"sweep": "quick"' "$work/one/results.json" || fail "results.json does not name the sweep"
echo "one thread, two threads and two MPI ranks give the same results"
