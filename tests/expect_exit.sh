#!/bin/sh
# expect_exit.sh STATUS REGEX COMMAND...: passes iff COMMAND exits with STATUS and its
# combined output matches the extended regular expression REGEX: on one line, or across lines
# (the whole output as one text, where . matches a newline too).
status=$1; regex=$2; shift 2
output=$("$@" 2>&1); got=$?
if [ "$got" -ne "$status" ]; then
  echo "expected exit status $status, got $got; output:"; echo "$output"; exit 1
fi
if ! printf '%s\n' "$output" | grep -Eq -- "$regex" && ! printf '%s' "$output" | grep -Ezq -- "$regex"; then
  echo "output does not match /$regex/:"; echo "$output"; exit 1
fi
echo "ok: exit $got, output matches /$regex/"
