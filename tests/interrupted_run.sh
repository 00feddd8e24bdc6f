#!/bin/sh
# interrupted_run.sh STRIDE SCENARIO DIR: a long run killed (SIGTERM) after it has written 100
# rows keeps them: trajectory.csv is written as the run goes, one whole row at a time.
stride=$1 scenario=$2 dir=$3
rm -rf "$dir"
"$stride" run "$scenario" --no-plots --out "$dir" >/dev/null 2>&1 &
pid=$!
rows() { [ -f "$dir/trajectory.csv" ] && wc -l <"$dir/trajectory.csv" || echo 0; }
# Wait for the rows, not for a time (the run needs 200,000 samples to end by itself): tail
# follows the file until head has 101 lines, or until the run ends.
tail --pid=$pid -F -n +1 "$dir/trajectory.csv" 2>/dev/null | head -n 101 >/dev/null
kill -TERM $pid 2>/dev/null
wait $pid; got=$?
n=$(rows)
if [ "$n" -le 100 ]; then echo "only $n lines in $dir/trajectory.csv (exit $got)"; exit 1; fi
columns=$(head -1 "$dir/trajectory.csv" | awk -F, '{print NF}')
bad=$(awk -F, -v c="$columns" 'NF != c' "$dir/trajectory.csv" | wc -l)
if [ "$bad" -ne 0 ]; then echo "$bad rows of $n are incomplete"; exit 1; fi
echo "ok: the interrupted run (exit $got) kept $n complete lines"
