#!/usr/bin/env bash
# Cross-compiles the firmware translation unit (firmware.cpp around heliest::Estimator<float>) for
# a Cortex-M4F, links it with a minimal start-up into an ELF, prints arm-none-eabi-size, and fails
# when text > 64 KiB or data + bss > 8 KiB (issue 3's budget; section sizes are deterministic) or when the
# ELF defines any heap entry point (malloc, _malloc_r, _sbrk, ...: arm-none-eabi-nm).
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
# paper's inclinometers) likewise, and the coupled mode of issue 14 (HELIEST_NO_COUPLED: the 15-state
# filter does not fit the 172 B left until issue 15 wins flash back).
flags=("${cpu[@]}" -Os -flto -fno-math-errno -std=c++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections
       -fdata-sections -DNDEBUG -DHELIEST_NO_REST_DETECTION -DHELIEST_NO_TILT_LOWPASS -DHELIEST_NO_COUPLED -Wall -Wextra -Wpedantic -Werror -Wdouble-promotion -Wno-error=double-promotion
       -I"$src" -I"$inc" -isystem "$eigen")
for tu in firmware startup; do
  "$cxx" "${flags[@]}" -c "$src/$tu.cpp" -o "$out/$tu.o" 2> "$out/$tu.warnings" || { cat "$out/$tu.warnings" >&2; exit 1; }
done
"$cxx" "${cpu[@]}" -Os -flto -fno-math-errno -flto-partition=one -fstack-usage -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
  -Wl,-T,"$src/cortex_m4f.ld" -Wl,-Map,"$out/firmware.map" "$out/firmware.o" "$out/startup.o" -lm \
  -o "$out/firmware.elf"

"$size" -A "$out/firmware.elf" | grep -vE '^\.(debug|comment|ARM\.attributes)' || true
read -r text data bss _ < <("$size" -B "$out/firmware.elf" | tail -1)
ram=$((data + bss))
stack=$(sort -t$'\t' -k2 -n "$out"/firmware.elf.ltrans0.ltrans.su | tail -1 | cut -f2)
echo "embedded: Cortex-M4F, -Os, float: text $text B, data $data B, bss $bss B (data+bss $ram B), largest stack frame ${stack:-?} B"
# No heap: the ELF's own symbol table must define none of the allocator's entry points (a map-file
# pattern can silently stop matching; the symbol table cannot). The map's "Archive member included
# to satisfy reference" section names whoever pulled one in.
nm=arm-none-eabi-nm
heap=$("$nm" "$out/firmware.elf" | awk '$2 ~ /^[TtWw]$/ && $3 ~ /^(malloc|_malloc_r|free|_free_r|calloc|_calloc_r|realloc|_realloc_r|_sbrk|_sbrk_r|memalign|_memalign_r|aligned_alloc)$/ {print $3}' | sort -u | tr '\n' ' ')
if [[ -n "$heap" ]]; then
  echo "embedded: FAIL: the heap is linked in: ${heap}(see $out/firmware.map)" >&2
  exit 1
fi
fail=0
((text <= 65536)) || { echo "embedded: FAIL: text $text B > 64 KiB" >&2; fail=1; }
((ram <= 8192)) || { echo "embedded: FAIL: data+bss $ram B > 8 KiB" >&2; fail=1; }
exit $fail
