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
source "$src/toolchain.sh"

mkdir -p "$out"

# build DIR [FLAGS...]: compiles and links DIR/firmware.elf, prints its sections and sizes, sets
# text, ram (data + bss) and bss; exits on a compile error, a heap or a software double.
build() {
  local dir=$1
  shift
  compile "$dir" firmware startup size_loop trig -- "$@"
  "$cxx" "${ldflags[@]}" -fstack-usage --specs=nano.specs --specs=nosys.specs \
    -Wl,-T,"$src/cortex_m4f.ld" -Wl,-Map,"$dir/firmware.map" "$dir"/{firmware,startup,size_loop,trig}.o -lm \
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
