#!/usr/bin/env bash
# Builds the loader tests and the fuzz target with clang, ASan and UBSan in a tree of their own,
# runs the tests, then fuzzes the loader from a corpus of the scenes and their broken variants.
set -euo pipefail
SOURCE=${1:?usage: sanitized_loader_test.sh SOURCE_DIR BUILD_DIR}
BUILD=${2:?}
FUZZ_SECONDS=${BUBBLE_FUZZ_SECONDS:-45}
command -v clang++ >/dev/null || { echo "SKIP: clang++ is not installed"; exit 77; }
if [[ ! -f $BUILD/CMakeCache.txt ]]; then
    cmake -S "$SOURCE" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_C_COMPILER=clang -DBUBBLE_SANITIZE=ON -DBUBBLE_FUZZ=ON >/dev/null
fi
cmake --build "$BUILD" --target bubble_loader_tests bubble_gltf_fuzz -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
"$BUILD/bubble_loader_tests" --gtest_brief=1

corpus=$BUILD/fuzz-corpus
mkdir -p "$corpus"
cp "$SOURCE"/scenes/*.gltf "$SOURCE"/scenes/*.glb "$corpus/"
python3 "$SOURCE/tests/cli/make_broken_gltf.py" "$SOURCE/scenes" "$corpus" >/dev/null
python3 "$SOURCE/tests/cli/make_animated_gltf.py" "$SOURCE/scenes" "$corpus/animated.gltf"
# A checkpoint header (version 9, 6 patches at 16 cells) for the checkpoint reader to start from.
python3 -c "import struct,sys; sys.stdout.buffer.write(b'BUBFLOW\0' + struct.pack('<4I', 9, 6, 16, 0) + bytes(176))" >"$corpus/checkpoint.bin"
"$BUILD/bubble_gltf_fuzz" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$BUILD/" "$corpus" 2>&1 | tail -15
echo "1 passed, 0 failed"
