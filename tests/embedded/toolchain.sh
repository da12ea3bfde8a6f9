# The firmware's toolchain and compiler flags, sourced by cross_build.sh (the size image) and
# icount_run.sh (the emulator image), so that both compile the same code the same way. Expects src,
# inc and eigen set (the firmware sources, heliest's include directory, Eigen's).
cxx=arm-none-eabi-g++ size=arm-none-eabi-size nm=arm-none-eabi-nm

# skip_or_fail WHAT: the ctest's exit for a missing tool: 77 (ctest skip) outside CI, a failure in CI.
skip_or_fail() {
  if [[ -n "${CI:-}" ]]; then
    echo "embedded: FAIL: missing in CI: $1 (tools/deps/embedded.txt lists it)" >&2
    exit 1
  fi
  echo "embedded: SKIP: missing: $1; install with tools/setup test" >&2
  exit 77
}

command -v "$cxx" >/dev/null || skip_or_fail "gcc-arm-none-eabi (no $cxx)"
echo '#include <cmath>' | "$cxx" -x c++ -fsyntax-only - 2>/dev/null ||
  skip_or_fail "libstdc++-arm-none-eabi-newlib (no C++ headers for $cxx)"

# Strict ISO C++17: the library uses no extension (no M_PI).
cpu=(-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb)
# Link-time optimisation, as firmware is built: with the raw-vector updates and the recovery of
# issue 13 the Estimator's text was 71.6 KiB without it, 63.0 KiB with it (one partition, so that the
# stack usage comes out as one file). Issue 13's second half took it to 67.9 KiB: rest detection is
# compiled out (HELIEST_NO_REST_DETECTION, 2.4 KiB; this firmware's loop, the paper's sensors in
# flight, never enables it) and -fno-math-errno (no errno on this target): 65 300 B. The tilt
# low-pass (HELIEST_NO_TILT_LOWPASS, 1.4 KiB and 80 B of RAM; for raw accelerometers, not the
# paper's inclinometers) likewise.
# Issue 14 (the coupled mode in the firmware, chosen at init): Eigen's fixed-size loops are not
# unrolled (EIGEN_UNROLLING_LIMIT=0: 19.7 KiB of the coupled build's 113 KiB) and its fixed-size
# products stay coefficient-based (no GEMM kernels for the 15 x 15 ones); float means float
# (-Wdouble-promotion is an error, no software double is linked; cross_build.sh checks); the raw vector
# sensors are compiled out (HELIEST_NO_VECTOR_SENSORS, 9.2 KiB: this firmware has the paper's
# inclinometers and compass); trig.cpp replaces newlib's sinf, cosf, tanf and asinf, startup.cpp
# its errno. Coupled mode in: 113 032 B of text, with the heap linked, before; 65 176 B after. The
# coupled mode's alignment in flight (HELIEST_NO_FLIGHT_ALIGNMENT: 6.5 KiB of text and 96 B of RAM)
# is compiled out: the firmware's coupled filter starts at the first fix from the attitude filter.
flags=("${cpu[@]}" -Os -flto -fno-math-errno -std=c++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections
       -fdata-sections -DNDEBUG -DHELIEST_NO_REST_DETECTION -DHELIEST_NO_TILT_LOWPASS -DHELIEST_NO_VECTOR_SENSORS -DHELIEST_NO_FLIGHT_ALIGNMENT -DEIGEN_UNROLLING_LIMIT=0
       -DEIGEN_GEMM_TO_COEFFBASED_THRESHOLD=1000 -Wall -Wextra -Wpedantic -Werror -Wdouble-promotion
       -I"$src" -I"$inc" -isystem "$eigen")
# The link, as firmware is linked (one LTO partition, unused sections dropped, our own start-up).
ldflags=("${cpu[@]}" -Os -flto -fno-math-errno -flto-partition=one -nostartfiles -Wl,--gc-sections -L"$src")

# compile DIR TU... [-- FLAGS...]: compiles each TU.cpp of the firmware sources into DIR/TU.o with the
# firmware's flags (and FLAGS); exits on an error or a warning (-Werror), printing it.
compile() {
  local dir=$1 tus=() tu
  shift
  while (($#)) && [[ $1 != -- ]]; do tus+=("$1"); shift; done
  (($#)) && shift
  mkdir -p "$dir"
  for tu in "${tus[@]}"; do
    "$cxx" "${flags[@]}" "$@" -c "$src/$tu.cpp" -o "$dir/$tu.o" 2> "$dir/$tu.warnings" || { cat "$dir/$tu.warnings" >&2; exit 1; }
  done
}
