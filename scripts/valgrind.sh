#!/usr/bin/env bash
# Valgrind memcheck over a full lifecycle of both FMUs (docs/reliability.md): builds the FMUs
# (./run-main) unless they exist, compiles the C master scripts/valgrind_driver.c (which includes
# the tests' C logger, crates/test-kit/src/c_logger.c), and runs it under memcheck for each FMU. Fails
# unless memcheck reports 0 errors and 0 bytes definitely (or indirectly) lost. "Still reachable"
# memory (the FMUs' one-time statics, the Rust runtime's and the dynamic loader's allocations)
# and "possibly lost" are reported but do not fail the run.
# The driver does not dlclose the FMUs (DRIVER_DLCLOSE=1 does; then the one-time statics show up
# as definitely lost, once per load: docs/reliability.md).
#   scripts/valgrind.sh [FMU_DIR]     default: target/fmu
set -euo pipefail
cd "$(dirname "$0")/.."
fmu_dir=${1:-target/fmu}
[ -f "$fmu_dir/Animalopter/modelDescription.xml" ] || ./run-main
out=target/valgrind
mkdir -p "$out"
cc -g -O1 -Wall -Wextra -o "$out/driver" scripts/valgrind_driver.c -ldl
status=0
for id in Animalopter NidController Atmosphere; do
    log="$out/$id.log"
    valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible \
        --errors-for-leak-kinds=definite,indirect --track-origins=yes --error-exitcode=99 \
        --log-file="$log" "$out/driver" "$(realpath "$fmu_dir/$id")" "$id" || status=$?
    summary=$(grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|All heap blocks" "$log" | sed 's/^==[0-9]*== *//')
    echo "$id: $summary" | tr '\n' ' '; echo
    grep -q "ERROR SUMMARY: 0 errors" "$log" || { echo "$id: memcheck errors, see $log"; status=1; }
    if grep -q "definitely lost: [1-9]\|indirectly lost: [1-9]" "$log"; then
        echo "$id: leaks, see $log"; status=1
    fi
done
exit "$status"
