/* Memory map of qemu's mps2-an386 board (ARM MPS2 with the AN386 FPGA image, Cortex-M4F):
 * ZBT SSRAM1 at 0x00000000 (4 MiB) holds the image and the vector table (VTOR resets to 0),
 * as flash would; ZBT SSRAM2/3 at 0x20000000 (4 MiB) is the RAM. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The stack: the top 64 KiB of RAM, growing down from the end; the heap (newlib's
 * semihosting file buffers) lies between the end of .bss and the stack. */
STACK_SIZE = 64K;

ENTRY(reset_handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .init_array :
    {
        PROVIDE_HIDDEN(__init_array_start = .);
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        PROVIDE_HIDDEN(__init_array_end = .);
    } > FLASH

    __data_load = LOADADDR(.data);
    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    . = ALIGN(8);
    end = .;
    PROVIDE(_end = .);
    PROVIDE(__end__ = .);

    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    __stack_limit = __stack_top - STACK_SIZE;
    /* newlib's _sbrk (semihosting) keeps the heap below the stack. */
    PROVIDE(__HeapLimit = __stack_limit);
}
