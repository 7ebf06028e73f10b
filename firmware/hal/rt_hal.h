/*
 * rt_hal.h - what the firmware may touch of the hardware: the accelerator's
 * CSRs (rt_regs.h), its completion interrupt, device memory, the host's
 * mailbox (progress of a render, a request to stop it), the simulator's
 * per-ray probes (cycles, the ray dump) and the control CPU's kernel marks.
 * The platform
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

/* ---- the control CPU's time (docs/timing.md, "The control CPU") ---- */

/* The firmware's kernels: X(ENUM, stat name, what its items count, what
 * its inner items count, "" when it has none). Every firmware instruction
 * between two rt_hal_cpu_kernel calls belongs to the kernel the second call
 * names. */
#define RT_CPU_KERNEL_LIST(X)                                                        \
    X(RT_CPU_BVH_BUILD, bvh_build, "triangles", "")                                  \
    X(RT_CPU_SETUP, setup, "pixels", "lights, tiles and learned-occlusion entries")  \
    X(RT_CPU_RAYGEN, raygen, "camera paths", "")                                     \
    X(RT_CPU_RAY_RECORDS, ray_records, "extension ray records (compaction)", "")    \
    X(RT_CPU_STENCIL, stencil, "lanes written (stencil)", "")                        \
    X(RT_CPU_LAUNCH, launch, "launches", "")                                         \
    X(RT_CPU_SHADE, shade, "hits shaded", "light weights evaluated for NEE")         \
    X(RT_CPU_SHADOW, shadow, "shadow rays", "masked lanes skipped (stencil)")        \
    X(RT_CPU_COMPACTION, compaction, "live paths scanned", "")                       \
    X(RT_CPU_ACCUMULATE, accumulate, "pixels", "learned-occlusion weights updated")

typedef enum {
#define RT_CPU_KERNEL_ENUM(e, name, items, inner) e,
    RT_CPU_KERNEL_LIST(RT_CPU_KERNEL_ENUM)
#undef RT_CPU_KERNEL_ENUM
    RT_CPU_KERNELS
} rt_cpu_kernel;

/* The simulator's mark, no register of the hardware (a no-op there): the
 * firmware has just finished `kernel` on `items` items, of which an inner
 * loop ran `inner` times in all (0 for a kernel without one). The platform
 * advances the control CPU's simulated time by the kernel's modelled
 * instructions (sim/platform/rt_cpu_costs.h) times cpu.cpi. */
void rt_hal_cpu_kernel(uint32_t kernel, uint32_t items, uint32_t inner);

#ifdef __cplusplus
}
#endif

#endif
