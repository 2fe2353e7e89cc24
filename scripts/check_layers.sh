#!/usr/bin/env bash
# Fails on a back edge between the stages of lib/weft (../shared/STYLE.md, "The folders are the pipeline"): a stage
# folder that includes a header of a later stage, or whose CMake target links one, or a folder that is no stage.
#   scripts/check_layers.sh [ROOT]   (ROOT: the source tree, default the one this script is in; ctest runs it)
set -euo pipefail
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
# The order of a step, and of the link graph: each stage may use only those before it.
stages=(core character scene model integrate obstacle proximity collision response failsafe cache sim farm)
declare -A rank
for i in "${!stages[@]}"; do rank[${stages[$i]}]=$i; done

errors=0
for dir in "$root"/lib/weft/*/; do
  stage=$(basename "$dir")
  if [[ -z "${rank[$stage]+x}" ]]; then
    echo "lib/weft/$stage: not a stage of scripts/check_layers.sh (${stages[*]})"
    errors=$((errors + 1))
    continue
  fi
  # Headers of other stages, as file:line:module.
  while IFS=: read -r file line used; do
    if [[ -z "${rank[$used]+x}" ]]; then
      echo "${file#"$root"/}:$line: includes weft/$used/, which is no stage"
      errors=$((errors + 1))
    elif ((rank[$used] > rank[$stage])); then
      echo "${file#"$root"/}:$line: $stage includes a header of $used, a later stage"
      errors=$((errors + 1))
    fi
  done < <(grep -HnoE '^#include "weft/[a-z_]+/' "$dir"*.hpp "$dir"*.cpp 2>/dev/null |
    sed -E 's|^([^:]+):([0-9]+):#include "weft/([a-z_]+)/$|\1:\2:\3|')
  # Targets linked, as module names.
  if [[ -f "$dir/CMakeLists.txt" ]]; then
    for used in $(grep -oE 'weft::[a-z_]+' "$dir/CMakeLists.txt" | sed 's/weft:://'); do
      if [[ -z "${rank[$used]+x}" ]] || ((rank[$used] >= rank[$stage])); then
        echo "lib/weft/$stage/CMakeLists.txt: $stage links weft::$used, not an earlier stage"
        errors=$((errors + 1))
      fi
    done
  fi
done
if ((errors > 0)); then
  echo "check_layers: $errors back edge(s)"
  exit 1
fi
echo "check_layers: ${#stages[@]} stages, no back edge"
