#!/usr/bin/env bash
# make fuzz: builds each libFuzzer target (test/fuzz/fuzz_*.cpp) with clang, -fsanitize=fuzzer,address,undefined,
# in build-fuzz/, and runs it for FUZZ_SECONDS (default 60) seconds on a copy of its corpus test/fuzz/corpus/<target>/.
# New inputs that add coverage are merged back into the tree's corpus (commit them: `make test` replays them); a
# crash, leak or hang (-timeout, 10 s per input) stops with a non-zero status and the reproducer in build-fuzz/.
# Usage: scripts/fuzz.sh [seconds] [target ...]    Needs build/ (the generated model headers) for the includes.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-${FUZZ_SECONDS:-60}}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(mit_motor_bus mip_imu mocap_packet config_file urdf_parser model_eval mcap_scanner gamepad_stream); fi
scripts/install-deps.sh
CXX=${FUZZ_CXX:-clang++-14}
command -v "$CXX" >/dev/null || CXX=clang++
out=build-fuzz
mkdir -p "$out"
common=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
        -I. -Ibuild/generated -isystem /usr/include/eigen3 -DEIGEN_MPL2_ONLY)
declare -A sources=(
  [mit_motor_bus]="hal/motor/mit_protocol.cpp hal/motor/motor_spec.cpp hal/motor/joint_mapping.cpp hal/can/in_process_bus.cpp hal/can/can_status.cpp"
  [mip_imu]="hal/imu/mip_imu_parser.cpp"
  [mocap_packet]="hal/mocap/mocap_packet.cpp"
  [config_file]="firmware/config/config_file.cpp firmware/control/locomotion_config_file.cpp"
  [urdf_parser]="codegen/urdf/urdf_parser.cpp"
  [model_eval]="codegen/tools/model_eval_input.cpp"
  [gamepad_stream]="hal/gamepad/input_event_stream.cpp hal/gamepad/gamepad_state.cpp"
  [mcap_scanner]="firmware/log/mcap_scanner.cpp firmware/log/mcap_writer.cpp firmware/log/mcap_compression.cpp firmware/log/mcap_record_encoding.cpp firmware/log/mcap_format.cpp firmware/log/crc32.cpp"
)
declare -A libs=([urdf_parser]="-ltinyxml2" [mcap_scanner]="-lzstd")
status=0
for t in "${targets[@]}"; do
  exe="$out/fuzz_$t"
  echo "fuzz: building $exe"
  # shellcheck disable=SC2086
  "$CXX" "${common[@]}" test/fuzz/fuzz_$t.cpp ${sources[$t]} ${libs[$t]:-} -o "$exe"
  corpus="test/fuzz/corpus/$t"
  work="$out/corpus_$t"
  mkdir -p "$corpus" "$work"
  cp -n "$corpus"/* "$work"/ 2>/dev/null || true
  echo "fuzz: $t for $seconds s"
  if ! (cd "$out" && "./fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
          -artifact_prefix="crash_${t}_" "corpus_$t" 2>"fuzz_$t.log"); then
    echo "fuzz: $t FAILED (see $out/fuzz_$t.log and $out/crash_${t}_*); add the reproducer to $corpus/"
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+ +DONE" "$out/fuzz_$t.log" || true
  # Keep the tree's corpus small: only inputs that add coverage to what it already has.
  "./$exe" -merge=1 "$corpus" "$work" >/dev/null 2>&1 || true
  echo "fuzz: $t corpus now $(ls "$corpus" | wc -l) inputs"
done
exit $status
