/*
 * rt_render.h - the firmware's wavefront path tracer and the scene block it
 * reads (docs/path-tracer.md).
 *
 * The platform's loader writes a scene block into device memory: triangles,
 * their materials, the lights, the camera and the render settings. The
 * firmware builds the BVH into device memory (firmware/bvh), then renders
 * pass by pass (one sample per pixel per pass) with the kernels
 *
 *   generate -> [extend -> shade -> connect]* -> accumulate
 *
 * where extend and connect are accelerator launches (closest hit for the
 * paths' next segments, any hit for the shadow rays of next event
 * estimation) made through the HAL (rt_launch.h), and shade runs the
 * materials, light selection, Russian roulette and the next bounce on the
 * control CPU. Live paths go from one bounce to the next by compaction
 * (dense launches) or under a stencil (every path keeps its ray slot; dead
 * ones are launched masked off). Freestanding C11, fixed buffers in device
 * memory; the same seed gives the same image bit for bit whatever the
 * engine, traversal scheme or wavefront mode.
 */
#ifndef RT_RENDER_H
#define RT_RENDER_H

#include <stdint.h>

#include "rt_bsdf.h"
#include "rt_light.h"
#include "rt_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RT_SCENE_MAGIC   0x43535452u   /* "RTSC" */
#define RT_SCENE_VERSION 4u
#define RT_NO_LIGHT      0xffffffffu   /* tri_light entry of a triangle that is no light's */

/* Russian roulette: the survival probability q before each new direction. */
enum {
    RT_RR_OFF = 0,      /* q = 1 */
    RT_RR_HALF = 1,     /* q = 0.5 */
    RT_RR_AVG = 2,      /* q = clamp(avg(r, g, b), 0.1, 0.9) */
    RT_RR_MAX = 3       /* q = clamp(max(r, g, b), 0, 1) */
};
enum { RT_RR_OF_ALBEDO = 0, RT_RR_OF_THROUGHPUT = 1 };   /* what r, g, b are */
enum { RT_LSEL_UNIFORM = 0, RT_LSEL_POWER = 1 };          /* many-light selection */
enum { RT_WAVE_COMPACT = 0, RT_WAVE_STENCIL = 1 };        /* live paths between bounces */

typedef struct {
    uint32_t magic, version;
    uint32_t tri_count, tris_addr;     /* 9 floats per triangle */
    uint32_t mat_ids_addr;             /* one uint32 per triangle: its material */
    uint32_t tri_light_addr;           /* one uint32 per triangle: its light, or RT_NO_LIGHT */
    uint32_t material_count, materials_addr;   /* rt_fw_material records */
    uint32_t light_count, lights_addr;         /* rt_fw_light records */
    float eye[3];                      /* camera: the ray through pixel (x, y), y = 0 at the */
    float corner[3];                   /* top, leaves eye + a lens_u + b lens_v (a^2 + b^2 <= 1) */
    float du[3], dv[3];                /* towards eye + corner + (x + sx) du + (y + sy) dv,   */
    float lens_u[3], lens_v[3];        /* s in [0, 1): the focus plane. Pinhole: lens_* = 0   */
    uint32_t width, height, spp, seed;
    uint32_t fb_addr;                  /* width * height * 3 floats: the SUM over the passes done */
    uint32_t heap_addr, heap_bytes;    /* free device memory for the BVH, paths, rays, hits */
    uint32_t arity, bins, leaf_max;    /* BVH build */
    uint32_t scheme, short_k, stack_onchip, stack_capacity, max_visits;
    uint32_t exec_mode;                /* execution scheme: MODE's fields exec, packet_wcode,
                                          simd_rule, simd_refill (rt_launch_desc) */
    uint32_t pass_switch;              /* stencil: cycles between passes */
    /* path tracer */
    uint32_t max_depth;                /* most segments per path (1 = direct lighting); 0 = no limit */
    uint32_t rr_policy, rr_of;         /* RT_RR_*, RT_RR_OF_* */
    uint32_t hemi_mode;                /* RT_HEMI_COSINE or RT_HEMI_UNIFORM */
    uint32_t nee, mis;                 /* next event estimation; MIS (power heuristic) with it */
    uint32_t light_select;             /* RT_LSEL_* */
    uint32_t learned_occlusion;        /* per-tile learned light weights */
    uint32_t tile_px;                  /* their tile size in pixels */
    float occlusion_floor;             /* weight floor relative to the tile's largest, in (0, 1] */
    uint32_t sphere_mode;              /* RT_SPHERE_SAMPLE_* */
    uint32_t wavefront;                /* RT_WAVE_* */
    float ray_eps;                     /* secondary ray offset, relative to max(1, |position|) */
} rt_fw_scene;

/* A path ends after this many segments whatever the settings (a closed
 * mirror box under a Russian roulette of albedo 1 would never end); such
 * paths are counted in rt_render_stats.capped. */
#define RT_PATH_SEGMENTS_MAX 4096u

/* The most pixels in a frame (width * height) the renderer takes. */
#define RT_RENDER_MAX_PIXELS 0x10000000u

#define RT_RENDER_BOUNCES 16           /* per-bounce statistics; the last bin takes deeper ones */

/* Histograms of per-ray counters (the hit records' nodes and triangle
 * tests, the simulator's cycles per ray) by ray kind: bin 0 holds rays with
 * a count of 0, bin b >= 1 those with a count in [2^(b-1), 2^b), the last
 * bin everything from 2^14 up. */
#define RT_RENDER_HIST_BINS 16
enum { RT_RAY_CAMERA = 0, RT_RAY_SECONDARY = 1, RT_RAY_SHADOW = 2, RT_RAY_KINDS = 3 };

/* Counters the renderer gathers (summed over launches and passes). */
typedef struct {
    uint32_t launches, passes;         /* passes: samples per pixel completed in the frame buffer */
    uint64_t rays, extend_rays, shadow_rays, masked_rays;
    uint32_t bvh_nodes, bvh_bytes;
    uint64_t cycles, box_busy, tri_busy, mem_reqs, mem_read_bytes, mem_write_bytes;
    uint64_t ctr[RT_REG_CTR_COUNT];    /* rt_trav_counters order */
    /* per bounce b (b = 0: camera rays): extend ray slots launched (live
     * and masked), live paths, and the extend launches' cycles and unit
     * busy cycles */
    uint64_t b_slots[RT_RENDER_BOUNCES], b_live[RT_RENDER_BOUNCES];
    uint64_t b_cycles[RT_RENDER_BOUNCES], b_box_busy[RT_RENDER_BOUNCES];
    uint64_t b_tri_busy[RT_RENDER_BOUNCES];
    /* execution-scheme counters (rt_launch_result) per ray kind k (0:
     * extend, 1: shadow) and, for the extend launches, per bounce */
    uint64_t k_rays[2], k_node_fetches[2], k_tri_fetches[2], k_packets[2];
    uint64_t k_box_issues[2], k_box_useful[2], k_tri_issues[2], k_tri_useful[2];
    uint64_t k_mem_bytes[2];           /* accelerator memory bytes read and written */
    uint64_t b_node_fetches[RT_RENDER_BOUNCES], b_rays[RT_RENDER_BOUNCES];
    uint64_t b_mem_bytes[RT_RENDER_BOUNCES];
    uint64_t b_box_issues[RT_RENDER_BOUNCES], b_box_useful[RT_RENDER_BOUNCES];
    uint64_t b_tri_issues[RT_RENDER_BOUNCES], b_tri_useful[RT_RENDER_BOUNCES];
    /* per bounce: the launches' per-ray counter sums of interior nodes
     * visited and triangle tests (CTR 0 and 3) */
    uint64_t b_nodes[RT_RENDER_BOUNCES], b_tri_tests[RT_RENDER_BOUNCES];
    /* per ray kind (RT_RAY_*), live rays only: histograms of the hit
     * records' nodes and triangle tests */
    uint64_t hist_nodes[RT_RAY_KINDS][RT_RENDER_HIST_BINS];
    uint64_t hist_tri_tests[RT_RAY_KINDS][RT_RENDER_HIST_BINS];
    uint64_t hist_cycles[RT_RAY_KINDS][RT_RENDER_HIST_BINS];   /* rt_hal_ray_cycles */
    /* device address of the camera rays' heatmap: per pixel (row 0 at the
     * top) three uint32, interior nodes visited, triangle tests and cycles
     * from issue to result (rt_hal_ray_cycles; 0 untimed), summed over the
     * passes done; 0 before the buffers exist */
    uint32_t heat_addr;
    uint64_t stencil[RT_REG_STENCIL_COUNT];   /* the step scheduler's counters (RT_REG_STENCIL_BASE) */
    uint64_t k_stencil[2][RT_REG_STENCIL_COUNT];   /* the same per ray kind (0 extend, 1 shadow) */
    uint64_t b_sched_passes[RT_RENDER_BOUNCES];    /* per bounce: its extend launches' passes */
    uint64_t b_sched_enabled[RT_RENDER_BOUNCES];   /* and the lanes they enabled */
    uint64_t slots[RT_REG_SLOTS_COUNT];       /* slot-cycles by class (RT_CYC_*) */
    uint32_t slot_stats;               /* the accelerator counts slot-cycles (RT_REG_LANES) */
    uint32_t lanes;                    /* RT_REG_LANES of the last launch (0 before any) */
    uint32_t deepest;                  /* most extend launches in one pass */
    uint64_t capped;                   /* paths ended at RT_PATH_SEGMENTS_MAX */
    uint32_t status;                   /* 0, or an RT_RENDER_ERR_* code */
    uint32_t err_status, err_unit, err_addr;
    uint32_t err_ray;                  /* the ray of err_status, in its launch */
} rt_render_stats;

enum {
    RT_RENDER_OK = 0,
    RT_RENDER_ERR_SCENE = 1,           /* the scene block is malformed */
    RT_RENDER_ERR_MEMORY = 2,          /* the heap is too small */
    RT_RENDER_ERR_BVH = 3,             /* the BVH build failed */
    RT_RENDER_ERR_LAUNCH = 4,          /* a launch failed or was stopped */
    RT_RENDER_ERR_ACCEL = 5            /* a launch reported errors (see err_*) */
};

/* Render the scene block at device address scene_addr. After each pass the
 * firmware calls rt_hal_pass_done(passes); a non-zero answer ends the render
 * there (the frame buffer holds the passes done). */
int rt_render(uint32_t scene_addr, rt_render_stats *stats);

#ifdef __cplusplus
}
#endif

#endif
