#!/bin/sh
# layers.sh SOURCE_DIR: passes iff every folder imports only the folders below it (issue 15):
#   platform < codegen < ocp < integrators < transcription < solvers < models < catalogue
#   < robot < walking < walking3d < bench < apps
# and the model headers of models/ include only the model concept (ocp/model.hpp,
# ocp/scalar_math.hpp) and each other.
cd "$1" || exit 1
order="platform codegen ocp integrators transcription solvers models catalogue robot walking walking3d bench apps"
rank() { i=0; for f in $order; do [ "$f" = "$1" ] && { echo $i; return; }; i=$((i + 1)); done; echo 99; }
status=0
for folder in $order; do
  own=$(rank "$folder")
  for file in $(find "$folder" -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.inl'); do
    for used in $(sed -n 's@^[[:space:]]*#[[:space:]]*include[[:space:]]*<stride/\([a-z0-9_]*\)/.*@\1@p' "$file" | sort -u); do
      if [ "$(rank "$used")" -gt "$own" ]; then
        echo "$file includes $used/, a layer above $folder/"; status=1
      fi
    done
  done
done
for file in models/*; do
  case "$file" in *.hpp|*.h|*.inl|*.cpp) ;; *) continue ;; esac
  bad=$(sed -n 's@^[[:space:]]*#[[:space:]]*include[[:space:]]*<stride/\([^>]*\)>.*@\1@p' "$file" |
        grep -v '^ocp/model\.hpp$\|^ocp/scalar_math\.hpp$\|^models/')
  if [ -n "$bad" ]; then echo "$file (a model) includes more than the model concept: $bad"; status=1; fi
done
[ $status -eq 0 ] && echo "every folder imports only the layers below it; model headers only the model concept"
exit $status
