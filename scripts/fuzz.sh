#!/usr/bin/env bash
# Runs each libFuzzer target (tests/fuzz, built by `cmake --preset fuzz && cmake --build --preset
# fuzz`) for SECONDS (default 60) under ASan + UBSan, two at a time, from seed corpora: data/'s
# scenes, tests/fuzz/seeds/ and images made here with oiiotool. A crash leaves its input in
# build/fuzz/crashes/TARGET/ (add it as a regression case) and makes this script fail; so does an
# input that takes more than 10 s (a hang).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bin=build/fuzz/tests/fuzz
work=build/fuzz/corpus
rm -rf "$work" build/fuzz/crashes
mkdir -p "$work"/{scene_file,mesh_import,gate,image_load,compare}

cp data/scenes/*.json data/suites/*.json "$work/scene_file/"
cp tests/fuzz/seeds/mesh/* "$work/mesh_import/"
cp tests/fuzz/seeds/gate/* "$work/gate/"
cp tests/fuzz/seeds/compare/* "$work/compare/"
for f in exr png hdr tif ppm; do
  oiiotool --pattern fill:top=0.1,0.2,0.3:bottom=0.9,0.5,0.1 8x6 3 -o "$work/image_load/seed.$f" >/dev/null
done
oiiotool --pattern checker:color1=1,0,0,1:color2=0,0,1,0 8x8 4 -d half -o "$work/image_load/alpha.exr" >/dev/null

run() {
  local target=$1 leaks=1
  # Assimp and OpenImageIO (libpng's longjmp past OIIO's destructors) leak on some error paths;
  # their leaks are not valo's. The scene-file, gate and compare targets run only valo's code:
  # leaks count.
  case $target in mesh_import|image_load) leaks=0 ;; esac
  mkdir -p "build/fuzz/crashes/$target"
  # -seed fixes the mutation sequence; a run is bounded by time and by count.
  ASAN_OPTIONS=detect_leaks=$leaks "$bin/${target}_fuzz" "$work/$target" -seed=1 -max_total_time="$seconds" -runs=100000000 -max_len=65536 \
    -detect_leaks=$leaks \
    -rss_limit_mb=4096 -timeout=10 -artifact_prefix="build/fuzz/crashes/$target/" -print_final_stats=1 \
    >"build/fuzz/$target.log" 2>&1 || { echo "fuzz: $target FAILED (see build/fuzz/$target.log)"; tail -30 "build/fuzz/$target.log"; return 1; }
  echo "fuzz: $target: $(grep -m1 -o 'stat::number_of_executed_units: [0-9]*' "build/fuzz/$target.log" | awk '{print $2}') inputs in ${seconds} s, no crash"
}

status=0
run scene_file & a=$!; run mesh_import & b=$!
wait $a || status=1; wait $b || status=1
run gate & a=$!; run image_load & b=$!
wait $a || status=1; wait $b || status=1
run compare || status=1
exit $status
