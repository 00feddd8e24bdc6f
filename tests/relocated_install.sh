#!/bin/sh
# relocated_install.sh BUILD_DIR WORK_DIR: installs the stride built in BUILD_DIR, moves the
# prefix elsewhere, and runs the moved tool: it must find its resources in the moved prefix (not
# in the source tree it was built from), plot a walk and solve a problem that reads data/.
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
cmake --install "$build" --prefix "$work/first" > "$work/install.log" || { cat "$work/install.log"; exit 1; }
mv "$work/first" "$work/moved" || exit 1
stride="$work/moved/bin/stride"
"$stride" --version | grep -qx "resources: $work/moved/share/stride" ||
  { echo "the moved tool looks elsewhere:"; "$stride" --version; exit 1; }
"$stride" run "$work/moved/share/stride/scenarios/turning.yaml" --out "$work/out" > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; exit 1; }
for f in trajectory.csv summary.json top_view.png velocity.png; do
  [ -s "$work/out/$f" ] || { echo "$f missing"; cat "$work/run.log"; exit 1; }
done
"$stride" solve hanging_chain_1 --solver sqp > "$work/solve.log" 2>&1 || { cat "$work/solve.log"; exit 1; }
echo "the moved prefix works: resources in $work/moved/share/stride"
