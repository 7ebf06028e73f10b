/* icount_selftest.S - the counting plugin's self-test (suite cpu-calibration):
 * a Linux-user rv32 program whose instruction counts are known by
 * reading it. Each marker sequence is 2 instructions for the syscall
 * number (lui, addi), 4 argument loads and the ecall: 7.
 *
 *   kernel 1, items 1000: 1 (li) + 1000 x 2 (the loop) + 7 = 2008
 *   kernel 2, items 10:   7 (the PAUSE marker, counted before it takes
 *                         effect) + 1 + 10 x 2 + 7 = 35; the 5000-iteration
 *                         loop between PAUSE and RESUME and the RESUME
 *                         marker itself are not counted
 */
#include "rt_icount.h"

#define MARK(event, kernel, items)  \
    li a7, RT_ICOUNT_SYSCALL;       \
    li a0, event;                   \
    li a1, kernel;                  \
    li a2, items;                   \
    li a3, 0;                       \
    ecall

    .section .text
    .globl _start
_start:
    li t0, 1000
1:  addi t0, t0, -1
    bnez t0, 1b
    MARK(RT_ICOUNT_KERNEL, 1, 1000)
    MARK(RT_ICOUNT_PAUSE, 0, 0)
    li t0, 5000
2:  addi t0, t0, -1
    bnez t0, 2b
    MARK(RT_ICOUNT_RESUME, 0, 0)
    li t0, 10
3:  addi t0, t0, -1
    bnez t0, 3b
    MARK(RT_ICOUNT_KERNEL, 2, 10)
    li a7, 93
    li a0, 0
    ecall
