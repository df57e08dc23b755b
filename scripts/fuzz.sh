#!/usr/bin/env bash
# Fuzzes the case-file loader and the checkpoint reader with libFuzzer under
# AddressSanitizer + UndefinedBehaviorSanitizer (the `asan` preset: clang, build-asan/).
#
#   scripts/fuzz.sh [SECONDS]    # per target; default 600. CI runs it with 20.
#
# Seeds: the example case files, and checkpoints of a tiny run written by the sanitized
# sipdem itself. Corpora grow in build-asan/fuzz-corpus/<target>/ (kept between runs);
# a crash, hang (-timeout) or sanitizer report stops the target, leaves the input as
# build-asan/fuzz-artifacts/<target>/crash-* and makes this script fail.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
build=build-asan
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"

[ -f "$build/CMakeCache.txt" ] || cmake --preset asan >/dev/null
cmake --build "$build" -j2 --target fuzz_case_file fuzz_checkpoint sipdem

seeds="$build/fuzz-seeds"
rm -rf "$seeds" && mkdir -p "$seeds/case_file" "$seeds/checkpoint"
cp examples/*.toml "$seeds/case_file/"
# A case with an override line, for the "#set" path of the target.
printf '#set contact.friction=0.3\n[particles]\ncount = 10\n' > "$seeds/case_file/with_set.toml"
# Two checkpoints of a 12-grain run, one in the fill and one in the discharge.
"$build/sipdem" run examples/small_hopper.toml --out "$seeds/run" --threads 1 \
  --set particles.count=12 --set output.frame_interval=0 --set output.checkpoint_interval=0.02 \
  --set simulation.end_time=0.3 >/dev/null
cp "$seeds"/run/checkpoint_*.sdck "$seeds/checkpoint/"

status=0
for target in case_file checkpoint; do
  corpus="$build/fuzz-corpus/$target" artifacts="$build/fuzz-artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz: $target for $seconds s"
  # -rss_limit_mb: a length field may ask for memory; the reader must refuse, not allocate.
  if ! "$build/fuzz/fuzz_$target" "$corpus" "$seeds/$target" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=1200000 \
      -artifact_prefix="$artifacts/" -print_final_stats=1 2>"$build/fuzz-$target.log"; then
    status=1
    echo "fuzz: $target FAILED; see $build/fuzz-$target.log and $artifacts/"
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|Done [0-9]+ runs" "$build/fuzz-$target.log" || true
done
exit $status
