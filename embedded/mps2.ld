/* The MPS2 AN500 and AN386 images as QEMU loads them (-kernel): code and read-only data in
 * ZBT SSRAM1 at 0x0, the vector table first; data, .bss, heap and stack in ZBT SSRAM 2&3 at
 * 0x20000000 (4 MB each). QEMU loads every section at its address: no copy at start-up. */
MEMORY {
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(ftalloc_reset_handler)
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    *(.text*) *(.rodata*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    __fini_array_start = .; KEEP(*(.fini_array)) __fini_array_end = .;
  } > CODE
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx*) __exidx_end = .; } > CODE
  .data : { *(.data*) } > RAM
  .bss : { __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(8); __bss_end__ = .; } > RAM
  end = .;        /* newlib's heap starts here and grows towards the stack */
  __end__ = .;
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
