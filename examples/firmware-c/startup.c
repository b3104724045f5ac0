/* Startup code for the Cortex-M4F of qemu's mps2-an386 board: the vector table, the reset
 * handler (copy .data, zero .bss, enable the FPU, run main, exit through semihosting) and a
 * fault handler that reports through semihosting and exits, so that a fault in the
 * firmware ends qemu with an error instead of hanging it. */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
extern int main(void);

void reset_handler(void);
void fault_handler(void);
void _init(void);
void _fini(void);

/* newlib's __libc_init_array and __libc_fini_array call these around the init and fini
 * arrays; crti.o would provide them, which -nostartfiles leaves out. Nothing to do. */
void _init(void) {}
void _fini(void) {}

/* Coprocessor access control: full access to CP10 and CP11 (the FPU). */
#define CPACR (*(volatile uint32_t *)0xE000ED88u)

typedef void (*vector)(void);

/* Initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".vectors"), used)) static const vector vectors[7] = {
    (vector)(uintptr_t)__stack_top, reset_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, fault_handler,
};

void reset_handler(void)
{
    uint32_t *src = __data_load;
    uint32_t *dst;
    for (dst = __data_start; dst < __data_end; ++dst) {
        *dst = *src++;
    }
    for (dst = __bss_start; dst < __bss_end; ++dst) {
        *dst = 0;
    }
    CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    initialise_monitor_handles();
    __libc_init_array();
    exit(main());
}

/* Semihosting SYS_WRITE0 of a message, then SYS_EXIT with a run-time error. */
void fault_handler(void)
{
    static const char msg[] = "firmware: fault\n";
    register uint32_t op __asm("r0") = 0x04u;
    register const char *arg __asm("r1") = msg;
    __asm volatile("bkpt 0xAB" : "+r"(op) : "r"(arg) : "memory");
    op = 0x18u;
    arg = (const char *)0x20023u; /* ADP_Stopped_RunTimeErrorUnknown */
    __asm volatile("bkpt 0xAB" : "+r"(op) : "r"(arg) : "memory");
    for (;;) {
    }
}
