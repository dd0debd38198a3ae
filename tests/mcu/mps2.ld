/* tests/mcu/mps2.ld - the memory map QEMU's mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7)
 * boards share: 4 MB SSRAM1 at 0 (code, read-only data, the vector table; "flash" here) and 4 MB
 * SSRAM2/3 at 0x20000000 (data, bss, heap, stack). Used by scripts/mcu-check only. */
ENTRY(Reset_Handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_top = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  __data_load = LOADADDR(.data);
  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM
  end = .;            /* newlib's _sbrk: the heap starts here and grows up to the stack */
  __end__ = .;
}
