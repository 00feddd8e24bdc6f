#!/bin/sh
# scripts_test_reports.sh ROOT: scripts/test runs and reports both suites when the first fails,
# and exits non-zero (builds and ctest replaced by stand-ins, so nothing is built or run).
# Stand-ins for scripts/install-deps, scripts/build and ctest; STRIDE_SKIP_SANITIZE unset.
run() { env -u STRIDE_SKIP_SANITIZE STRIDE_INSTALL_DEPS=true STRIDE_BUILD=true STRIDE_CTEST="$1" "$root/scripts/test" 2>&1; }
root=$1
out=$(run false); got=$?
if [ $got -eq 0 ]; then echo "exit 0 although both suites failed:"; echo "$out"; exit 1; fi
for line in "release suite: FAILED (tests)" "sanitizer suite: FAILED (tests)"; do
  printf '%s\n' "$out" | grep -qF "$line" || { echo "missing \"$line\":"; echo "$out"; exit 1; }
done
out=$(run true) || { echo "failed although both passed:"; echo "$out"; exit 1; }
printf '%s\n' "$out" | grep -qF "sanitizer suite: passed" || { echo "sanitizer suite not reported:"; echo "$out"; exit 1; }
echo "ok: both suites reported, exit $got when they fail"
