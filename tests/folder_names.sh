#!/bin/sh
# folder_names.sh STRIDE SCENARIO WORKDIR: `stride run` into output folders whose names a shell
# would interpret. Passes iff each run exits 0, writes its plots into exactly that folder, and
# nothing else happens (no file INJECTED appears).
stride=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
for out in "runs/a'; touch INJECTED; echo '" "runs/it's here" 'runs/$(touch INJECTED) `touch INJECTED`'; do
  output=$("$stride" run "$scenario" --out "$out" 2>&1); got=$?
  if [ $got -ne 0 ]; then echo "--out \"$out\": exit $got; output:"; echo "$output"; exit 1; fi
  for f in trajectory.csv summary.json top_view.png velocity.png; do
    if [ ! -s "$out/$f" ]; then echo "--out \"$out\": $f missing; output:"; echo "$output"; exit 1; fi
  done
  if [ -e INJECTED ] || [ -e runs/INJECTED ]; then echo "--out \"$out\": a shell ran part of the folder name"; exit 1; fi
  echo "ok: --out \"$out\""
done
