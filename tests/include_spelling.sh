#!/bin/sh
# include_spelling.sh SOURCE_DIR: passes iff every include of a stride header is spelled
# <stride/FOLDER/…> (issue 15: nothing of stride may shadow a consumer's own models/ or solvers/),
# except the commit header generated into the build tree (platform/build_info.cpp) and the user
# projects of the package tests (tests/consumer, tests/subproject), whose own models/ is the point.
cd "$1" || exit 1
folders='apps|codegen|integrators|models|ocp|platform|solvers|transcription|walking|walking3d'
found=$(find apps benchmarks codegen integrators models ocp platform solvers tests transcription walking walking3d \
          -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.c' |
        xargs grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"($folders)/" |
        grep -v '^platform/build_info.cpp:[0-9]*:#include "platform/commit.hpp"' | grep -v '^tests/consumer/')
if [ -n "$found" ]; then
  echo "includes of stride headers must read <stride/FOLDER/...>:"; echo "$found"; exit 1
fi
echo "every include of a stride header reads <stride/...>"
