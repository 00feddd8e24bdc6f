#!/bin/sh
# consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR: installs the stride built in BUILD_DIR into
# WORK_DIR/prefix, then configures, builds and runs tests/consumer against it with nothing but
# CMAKE_PREFIX_PATH. Passes iff every step succeeds and the consumer's checks hold.
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { cat "$work/install.log"; exit 1; }
cmake -S "$source/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release || exit 1
cmake --build "$work/build" || exit 1
"$work/build/consumer"
