/* Memory map of the ARM MPS2 board with the AN386 FPGA image (Cortex-M4F), as QEMU's
   mps2-an386 models it: 4 MB ZBT SSRAM1 at 0 holds code and the vector table (the
   "flash"), SSRAM2/3 at 0x20000000 the data. The regions are sized like a small
   automotive MCU (256 KB flash, 64 KB RAM), so an image that would not fit one fails
   to link; the budgets of the images themselves are checked by tests/check_image.py. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

/* The main stack, part of the image's RAM figure (set per image by CMake). */
__stack_size = DEFINED(__stack_size) ? __stack_size : 2048;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  . = ALIGN(4);
  __data_load = .;
  .data : AT(__data_load)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM

  .bss (NOLOAD) :
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_bottom = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes) *(.comment) *(.note*) }
}
