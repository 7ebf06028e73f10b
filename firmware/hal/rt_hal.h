/*
 * rt_hal.h - what the firmware may touch of the hardware: the accelerator's
 * CSRs (rt_regs.h), its completion interrupt, device memory, the host's
 * mailbox (progress of a render, a request to stop it) and the simulator's
 * per-ray cycle probe. The platform
 * (sim/platform) implements these as TLM-2.0 transactions on the control
 * CPU's bus (CSRs) and a direct memory pointer (device memory); nothing else
 * in the firmware reaches hardware.
 */
#ifndef RT_HAL_H
#define RT_HAL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A CSR access; 0, or -1 when the bus answered with an error (the access is
 * then void; the platform also records the error). */
int rt_hal_csr_read(uint32_t offset, uint32_t *value);
int rt_hal_csr_write(uint32_t offset, uint32_t value);

/* Block until the accelerator's interrupt line is high. 0, or -1 when the
 * platform stopped the run (watchdog) while waiting. */
int rt_hal_wait_irq(void);

/* Device memory as the accelerator addresses it: bytes [0, size). */
uint8_t *rt_hal_mem(void);
uint32_t rt_hal_mem_size(void);

/* The host's mailbox: the firmware reports that `passes` samples per pixel
 * are complete in the frame buffer (the host may write a checkpoint image).
 * The answer is 0 to go on, non-zero when the host asks the render to stop
 * there (Ctrl-C). */
int rt_hal_pass_done(uint32_t passes);

/* The simulator's probe, no register of the hardware: the cycles from the
 * launch engine's request for ray `ray`'s record to its request to write
 * that ray's hit record, in the last launch; 0 on an untimed engine, for a
 * ray outside the launch, or one whose hit record was not written. */
uint32_t rt_hal_ray_cycles(uint32_t ray);

#ifdef __cplusplus
}
#endif

#endif
