#!/usr/bin/env bash
# Long libFuzzer runs of every parser target (docs/FUZZING.md): builds the targets with clang and
# AddressSanitizer in build-fuzz/, then runs each for RUNS inputs (default 10 million) from the suite's seeds,
# with a per-input timeout (a hang is a failure) and leak detection on. Exit status: non-zero if any target
# found a crash, a leak, a timeout or a violated invariant (the input is saved as build-fuzz/fuzz/<target>-crash-*).
#
#   tests/fuzz/long-run.sh [RUNS] [target ...]      targets: mavlink_parser mcap_reader mcap_recover aerodb
#                                                            yaml_config scenario_file (default: all)
# Needs: clang++ (Debian: clang-14), the project's build dependencies. Runs on one core per target, in turn.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-10000000}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(mavlink_parser mcap_reader mcap_recover aerodb yaml_config scenario_file)
build=${VDT_FUZZ_BUILD:-$root/build-fuzz}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVDT_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DVDT_WITH_BUS=OFF >/dev/null
ninja -C "$build" $(printf '%s_fuzz ' "${targets[@]}")

# Seeds: the shipped YAML files for the text parsers; the MCAP recordings and the AeroDB of the suite's corpus
# test when its binary is given (VDT_CORPUS_TEST=<gcc build>/tests/test_parser_fuzz_corpus). Without them the
# binary targets start from nothing: a 720 s mcap_reader run so (6.8 M inputs) reached only 229 edges.
seeds=$build/fuzz/seeds
if [ -n "${VDT_CORPUS_TEST:-}" ]; then
  VDT_FUZZ_SEED_DIR=$seeds "$VDT_CORPUS_TEST" --gtest_filter='ParserFuzzCorpus.Mcap*:ParserFuzzCorpus.AeroDb' >/dev/null
  cp "$seeds"/mcap_reader/* "$seeds/mcap_recover/" 2>/dev/null || true
fi
mkdir -p "$seeds/yaml_config" "$seeds/scenario_file" "$seeds/mcap_reader" "$seeds/mcap_recover" "$seeds/aerodb" \
         "$seeds/mavlink_parser"
cp "$root"/config/*.yaml "$root"/config/vehicles/*.yaml "$seeds/yaml_config/"
cp "$root"/config/scenarios/*.yaml "$seeds/scenario_file/"

export VDT_FUZZ_SCRATCH=${VDT_FUZZ_SCRATCH:-/dev/shm}
status=0
for t in "${targets[@]}"; do
  corpus=$build/fuzz/corpus/$t
  mkdir -p "$corpus"
  echo "== $t: $runs inputs"
  start=$(date +%s)
  # The fuzzer's own memory grows with ASan's store of allocation stacks (a recursive parser makes many new
  # ones) and its quarantine, not with the parser (the YAML parser natively: 6 MB flat over 0.95 M inputs), and
  # libFuzzer purges the allocator every second once the peak RSS passes half of -rss_limit_mb: at 2048 the
  # YAML target passed 1 GB after 0.5 M inputs and fell from 2 500 to 150 inputs/s. So the RSS limit is 16 GB,
  # while any single allocation over 2 GB (a length field believed) is still a finding (-malloc_limit_mb), and
  # allocation stacks are not stored (malloc_context_size=0): with 10 frames the store still grew ~0.7 MB per
  # 1 000 inputs and the rate fell below 1 000/s by 2 M inputs. A report still has the faulting access's stack,
  # and the saved input, rerun with ASAN_OPTIONS=malloc_context_size=30, gives the allocation's.
  if ! ASAN_OPTIONS=detect_leaks=1:malloc_context_size=0 "$build/fuzz/${t}_fuzz" -runs="$runs" -timeout=10 \
        -rss_limit_mb=16384 -malloc_limit_mb=2048 \
        -artifact_prefix="$build/fuzz/$t-crash-" -print_final_stats=1 "$corpus" "$seeds/$t" \
        2>"$build/fuzz/$t.log"; then
    echo "   FAILED: see $build/fuzz/$t.log"; status=1
  fi
  echo "   $(( $(date +%s) - start )) s; $(grep -E 'stat::number_of_executed_units' "$build/fuzz/$t.log" || true)"
done
exit $status
