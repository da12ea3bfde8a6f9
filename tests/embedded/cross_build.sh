#!/usr/bin/env bash
# Cross-compiles the firmware translation unit (firmware.cpp around heliest::Estimator<float>) for
# a Cortex-M4F, links it with a minimal start-up into an ELF, prints arm-none-eabi-size, and fails
# when text > 64 KiB or data + bss > 8 KiB (issue 3's budget; section sizes are deterministic), when
# the ELF defines any heap entry point (malloc, _malloc_r, _sbrk, ...: arm-none-eabi-nm) or any
# software double-precision routine. Two builds, each checked: OUT_DIR/firmware.elf with both filter
# modes, OUT_DIR/decoupled/firmware.elf without the coupled one; the difference is printed.
#   cross_build.sh SOURCE_DIR HELIEST_INCLUDE EIGEN_INCLUDE OUT_DIR
# Exit 77 (ctest skip) when the ARM toolchain is missing and CI is not set; in CI that is a failure.
set -euo pipefail
src=$1 inc=$2 eigen=$3 out=$4
cxx=arm-none-eabi-g++ size=arm-none-eabi-size

missing=""
command -v "$cxx" >/dev/null || missing="gcc-arm-none-eabi (no $cxx)"
if [[ -z "$missing" ]] && ! echo '#include <cmath>' | "$cxx" -x c++ -fsyntax-only - 2>/dev/null; then
  missing="libstdc++-arm-none-eabi-newlib (no C++ headers for $cxx)"
fi
if [[ -n "$missing" ]]; then
  if [[ -n "${CI:-}" ]]; then
    echo "embedded: FAIL: ARM toolchain missing in CI: $missing (tools/deps/embedded.txt lists it)" >&2
    exit 1
  fi
  echo "embedded: SKIP: ARM toolchain missing: $missing; install with tools/setup test" >&2
  exit 77
fi

mkdir -p "$out"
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
# (-Wdouble-promotion is an error, no software double is linked; the check below); the raw vector
# sensors are compiled out (HELIEST_NO_VECTOR_SENSORS, 9.2 KiB: this firmware has the paper's
# inclinometers and compass); trig.cpp replaces newlib's sinf, cosf, tanf and asinf, startup.cpp
# its errno. Coupled mode in: 113 032 B of text, with the heap linked, before; 65 176 B after. The
# coupled mode's alignment in flight (HELIEST_NO_FLIGHT_ALIGNMENT: 6.5 KiB of text and 96 B of RAM)
# is compiled out: the firmware's coupled filter starts at the first fix from the attitude filter.
flags=("${cpu[@]}" -Os -flto -fno-math-errno -std=c++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections
       -fdata-sections -DNDEBUG -DHELIEST_NO_REST_DETECTION -DHELIEST_NO_TILT_LOWPASS -DHELIEST_NO_VECTOR_SENSORS -DHELIEST_NO_FLIGHT_ALIGNMENT -DEIGEN_UNROLLING_LIMIT=0
       -DEIGEN_GEMM_TO_COEFFBASED_THRESHOLD=1000 -Wall -Wextra -Wpedantic -Werror -Wdouble-promotion
       -I"$src" -I"$inc" -isystem "$eigen")
nm=arm-none-eabi-nm

# build DIR [FLAGS...]: compiles and links DIR/firmware.elf, prints its sections and sizes, sets
# text, ram (data + bss) and bss; exits on a compile error, a heap or a software double.
build() {
  local dir=$1
  shift
  mkdir -p "$dir"
  for tu in firmware startup trig; do
    "$cxx" "${flags[@]}" "$@" -c "$src/$tu.cpp" -o "$dir/$tu.o" 2> "$dir/$tu.warnings" || { cat "$dir/$tu.warnings" >&2; exit 1; }
  done
  "$cxx" "${cpu[@]}" -Os -flto -fno-math-errno -flto-partition=one -fstack-usage -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
    -Wl,-T,"$src/cortex_m4f.ld" -Wl,-Map,"$dir/firmware.map" "$dir/firmware.o" "$dir/startup.o" "$dir/trig.o" -lm \
    -o "$dir/firmware.elf"
  "$size" -A "$dir/firmware.elf" | grep -vE '^\.(debug|comment|ARM\.attributes)' || true
  local data
  read -r text data bss _ < <("$size" -B "$dir/firmware.elf" | tail -1)
  ram=$((data + bss))
  local stack
  stack=$(sort -t$'\t' -k2 -n "$dir"/firmware.elf.ltrans0.ltrans.su | tail -1 | cut -f2)
  echo "embedded: $label: Cortex-M4F, -Os, float: text $text B, data $data B, bss $bss B (data+bss $ram B), largest stack frame ${stack:-?} B"
  # No heap: the ELF's own symbol table must define none of the allocator's entry points (a map-file
  # pattern can silently stop matching; the symbol table cannot). The map's "Archive member included
  # to satisfy reference" section names whoever pulled one in.
  local heap
  heap=$("$nm" "$dir/firmware.elf" | awk '$2 ~ /^[TtWw]$/ && $3 ~ /^(malloc|_malloc_r|free|_free_r|calloc|_calloc_r|realloc|_realloc_r|_sbrk|_sbrk_r|memalign|_memalign_r|aligned_alloc)$/ {print $3}' | sort -u | tr '\n' ' ')
  if [[ -n "$heap" ]]; then
    echo "embedded: FAIL: $label: the heap is linked in: ${heap}(see $dir/firmware.map)" >&2
    exit 1
  fi
  # Float means float: no software double-precision routine (libgcc's __aeabi_d*, __*df*; libm's
  # double functions pull them in) may be linked.
  local soft
  soft=$("$nm" "$dir/firmware.elf" | awk '$2 ~ /^[TtWw]$/ && $3 ~ /^__aeabi_(d[a-z0-9]+|[a-z0-9]+2d)$/ {print $3}' | sort -u | tr '\n' ' ')
  if [[ -n "$soft" ]]; then
    echo "embedded: FAIL: $label: software double is linked in: ${soft}(see $dir/firmware.map)" >&2
    exit 1
  fi
}

fail=0
# within: the budgets (issue 3): text <= 64 KiB, data + bss <= 8 KiB.
within() {
  ((text <= 65536)) || { echo "embedded: FAIL: $label: text $text B > 64 KiB" >&2; fail=1; }
  ((ram <= 8192)) || { echo "embedded: FAIL: $label: data+bss $ram B > 8 KiB" >&2; fail=1; }
}

# The firmware, both modes compiled in (heliest_fw_init_mode picks one), and the same without the
# coupled mode (HELIEST_NO_COUPLED), whose sizes say what the coupled mode costs (issue 15).
label="decoupled only"
build "$out/decoupled" -DHELIEST_NO_COUPLED
within
text_without=$text bss_without=$bss ram_without=$ram
label="both modes"
build "$out"
within
echo "embedded: the coupled mode adds text $((text - text_without)) B, bss $((bss - bss_without)) B (data+bss $((ram - ram_without)) B)"
exit $fail
