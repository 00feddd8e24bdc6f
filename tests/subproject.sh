#!/bin/sh
# subproject.sh SOURCE_DIR WORK_DIR: configures tests/subproject (a parent project that
# add_subdirectory's stride). Passes iff the configure succeeds (its own checks) and the parent
# has no tests of stride's.
source=$1 work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
cmake -S "$source/tests/subproject" -B "$work" -DSTRIDE_SOURCE="$source" > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
tests=$(ctest --test-dir "$work" -N | sed -n 's/^Total Tests: //p')
[ "$tests" = 0 ] || { echo "stride registered $tests tests in its parent"; exit 1; }
echo "stride as a subproject: parent settings untouched, 0 tests registered"
