#!/bin/sh
# expect_exit.sh [--whole] STATUS REGEX COMMAND...: passes iff COMMAND exits with STATUS and its
# combined output matches the extended regular expression REGEX on one of its lines; with
# --whole, REGEX is matched against the whole output as one text (grep -z: `.` matches a
# newline too, ^ and $ are its start and end).
whole=0
if [ "$1" = --whole ]; then whole=1; shift; fi
status=$1; regex=$2; shift 2
output=$("$@" 2>&1); got=$?
if [ "$got" -ne "$status" ]; then
  echo "expected exit status $status, got $got; output:"; echo "$output"; exit 1
fi
if [ $whole -eq 1 ]; then
  printf '%s' "$output" | grep -Ezq -- "$regex"
else
  printf '%s\n' "$output" | grep -Eq -- "$regex"
fi || { echo "output does not match /$regex/:"; echo "$output"; exit 1; }
echo "ok: exit $got, output matches /$regex/"
