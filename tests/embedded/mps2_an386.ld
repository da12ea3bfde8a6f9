/* The emulator image (icount_main.cpp) on QEMU's mps2-an386 (Cortex-M4 with FPU, AN386's memory
   map): code memory at 0x0 (ZBT SSRAM1, 4 MiB: the vector table is read at 0x0 at reset), data
   memory at 0x20000000 (ZBT SSRAM2/3, 4 MiB). Both are RAM to QEMU; the names follow the size image.
   newlib's stdio (semihosting) takes its heap from end upwards, towards the stack. */
ENTRY(Reset_Handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
_estack = ORIGIN(RAM) + LENGTH(RAM);

INCLUDE firmware_sections.ld
