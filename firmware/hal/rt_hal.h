/*
 * rt_hal.h - what the firmware may touch of the hardware: the accelerator's
 * CSRs (rt_regs.h), its completion interrupt, device memory, the host's
 * mailbox (progress of a render, a request to stop it) and the simulator's
 * per-ray probes (cycles, the ray dump). The platform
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

/* ---- the simulator's ray dump (rtsim --dump-hits), no hardware ---- */

/* What the firmware says of one ray of the last launch once its hit record
 * is in device memory: the host may copy the ray and hit records out (with
 * the ray's cycles), which neither the hardware's state nor its time sees. */
typedef struct {
    uint32_t kind;             /* 0 camera, 1 extend (bounce >= 1), 2 shadow */
    uint32_t pass, bounce;     /* the pass (sample) and the path's bounce */
    uint32_t pixel;            /* the path's pixel, y * width + x */
    uint32_t launch;           /* the launch's number in the render, from 0 */
    uint32_t ray;              /* the ray's index in the launch */
    uint32_t any_hit;          /* the launch's MODE.any_hit */
    uint32_t ray_addr, hit_addr;   /* device addresses of its ray and hit records */
} rt_hal_ray_info;

/* Whether the host wants rays of `kind` (a bit mask, bit k = kind k), asked
 * once per render; 0 = no dump. */
uint32_t rt_hal_dump_kinds(void);

void rt_hal_ray_done(const rt_hal_ray_info *ray);

#ifdef __cplusplus
}
#endif

#endif
