/* A generic Cortex-M4F part (512 KiB flash, 128 KiB RAM): enough for the size test, which checks the
   sections, not the part. The stack sits at the top of RAM, outside .data and .bss. */
ENTRY(Reset_Handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
_estack = ORIGIN(RAM) + LENGTH(RAM);

INCLUDE firmware_sections.ld
