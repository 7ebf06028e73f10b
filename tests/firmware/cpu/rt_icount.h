/* rt_icount.h - the calibration harness's markers, as the plugin
 * qemu_icount.c reads them: an ecall with syscall number RT_ICOUNT_SYSCALL,
 * a0 the event, a1 the kernel (rt_hal.h's rt_cpu_kernel), a2 its items, a3
 * its inner items. */
#ifndef RT_ICOUNT_H
#define RT_ICOUNT_H

#define RT_ICOUNT_SYSCALL 0x7274   /* "rt": no Linux port uses this number */
#define RT_ICOUNT_KERNEL 1        /* the events, in a0 (also read by icount_selftest.S) */
#define RT_ICOUNT_PAUSE 2
#define RT_ICOUNT_RESUME 3

#endif
