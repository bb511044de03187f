#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (docs/reliability.md) with AddressSanitizer on the stable
# toolchain (RUSTC_BOOTSTRAP=1 unlocks the -Z flags cargo-fuzz passes).
#   fuzz/run.sh [RUNS] [TARGET...]      default: 1000000 runs of each of plant, controller, atmosphere
#   FUZZ_SECONDS=N fuzz/run.sh ...      also stop each target after N seconds
#   FUZZ_CARGO_FLAGS="--no-trace-compares" fuzz/run.sh ...   extra cargo-fuzz flags (without
#                                        comparison tracing an input runs faster, libFuzzer
#                                        sees fewer comparisons; a rebuild follows)
#   FUZZ_ASAN_OPTIONS=...               AddressSanitizer options (default below:
#                                        malloc_context_size=0 records no allocation stacks, which
#                                        halves ASan's malloc/free cost; errors are still detected,
#                                        replay a finding with the default options for its stacks)
# Needs `cargo install cargo-fuzz`. New corpus entries go to fuzz/corpus/<target>/ (not
# committed); the committed seeds are fuzz/seeds/<target>/ (regenerate: fuzz/make_seeds.py).
# A finding stops the run and leaves fuzz/artifacts/<target>/crash-*; replay it with
#   RUSTC_BOOTSTRAP=1 cargo fuzz run <target> fuzz/artifacts/<target>/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(plant controller atmosphere)
export RUSTC_BOOTSTRAP=1
for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    # -detect_leaks=1: LeakSanitizer checks each input frees what it allocates.
    ASAN_OPTIONS=${FUZZ_ASAN_OPTIONS:-detect_leaks=1:malloc_context_size=0} cargo fuzz run ${FUZZ_CARGO_FLAGS:-} --sanitizer address "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
        -runs="$runs" ${FUZZ_SECONDS:+-max_total_time=$FUZZ_SECONDS} -max_len=2048 -timeout=10 -print_final_stats=1 2>&1 | tee "fuzz/last-$t.log" | grep -E "^(#[0-9]+ +(DONE|pulse|INITED)|Done|stat::|==[0-9]+==ERROR|SUMMARY)" || true
    grep -qE "^Done [0-9]+ runs" "fuzz/last-$t.log" || { echo "fuzz target $t did not finish cleanly (see fuzz/last-$t.log)"; exit 1; }
done
