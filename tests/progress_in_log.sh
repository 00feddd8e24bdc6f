#!/bin/sh
# progress_in_log.sh COMMAND...: with standard error not a terminal, COMMAND's progress comes as
# lines of their own (at each tenth of the run), never as '\r' updates.
output=$("$@" 2>&1 </dev/null); got=$?
cr=$(printf '\r')
if [ $got -ne 0 ]; then echo "exit $got; output:"; echo "$output"; exit 1; fi
case $output in *"$cr"*) echo "a '\\r' in the log:"; printf '%s\n' "$output" | od -c | head -20; exit 1 ;; esac
# A line may end with the elapsed time and an estimate of what is left (a run over a second).
lines=$(printf '%s\n' "$output" | grep -Ec ' t = [0-9.]+ / [0-9.]+ s(, [0-9]+ s elapsed, about [0-9]+ s left)?$')
if [ "$lines" -lt 5 ]; then echo "expected progress lines (one per tenth of the run), got $lines:"; echo "$output"; exit 1; fi
echo "ok: $lines progress lines, no '\\r'"
