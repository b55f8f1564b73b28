/* Memory of QEMU's MPS2 AN385/AN386/AN500 boards: 4 MB ZBT SSRAM1 at 0 (code, the
 * vector table first) and 4 MB ZBT SSRAM 2&3 at 0x20000000 (data, the solvers'
 * structs in .bss, the stack at its top). */
ENTRY(Reset_Handler)
MEMORY
{
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
_estack = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS
{
  .text : {
    KEEP(*(.isr_vector))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  _sidata = LOADADDR(.data);
  .data : {
    . = ALIGN(4);
    _sdata = .;
    *(.data*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > CODE
  .bss (NOLOAD) : {
    . = ALIGN(8);
    _sbss = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM
  /* the stack grows down from _estack: 64 KB at least above .bss */
  ASSERT(_ebss + 0x10000 <= _estack, "no room for the stack")
}
