/*
 * cpu_harness.c - the firmware built for rv32imf as a static Linux-user
 * program, for qemu-riscv32 and the instruction-counting plugin
 * qemu_icount.c (calibrate_cpu.sh, docs/timing.md "The control CPU").
 *
 *   cpu_harness SCENE_BLOCK
 *
 * SCENE_BLOCK is device memory from address 0 up to the firmware's heap as
 * rtsim lays it out (rtsim --write-scene-block FILE). The harness renders
 * it with rt_render() and prints the outcome (status, passes, rays). Its
 * HAL: rt_hal_cpu_kernel marks each kernel's end for the plugin; the
 * accelerator is the bit-exact C model (rt_traverse, one ray at a time, the
 * result of every execution scheme), run between a PAUSE and a RESUME mark
 * so that none of its instructions are counted; a CSR access is a load or
 * store of a register array, as on the hardware; rt_hal_ray_cycles answers
 * 0 as on the untimed golden engine.
 *
 * No C library start-up: _start takes argc and argv from the stack Linux
 * gives a process, and the program talks to the kernel by ecall (openat,
 * read, write, exit). picolibc supplies memcpy, memset and libm.
 */
#include <stddef.h>
#include <stdint.h>

#include "rt_bvh.h"
#include "rt_hal.h"
#include "rt_icount.h"
#include "rt_isect.h"
#include "rt_regs.h"
#include "rt_render.h"
#include "rt_trav.h"

#define HARNESS_MEM_BYTES (48u << 20)   /* device memory: the scene block and the heap */
#define SCENE_ADDR 0x100u               /* rtsim's kSceneAddr */

enum { SYS_OPENAT = 56, SYS_CLOSE = 57, SYS_READ = 63, SYS_WRITE = 64, SYS_EXIT = 93 };
#define AT_FDCWD (-100)

static uint8_t device_mem[HARNESS_MEM_BYTES] __attribute__((aligned(64)));
static uint32_t mem_size;
static uint32_t regs[0x200 / 4];   /* the CSRs, by word offset */

static long sys4(long n, long a0, long a1, long a2, long a3)
{
    register long r_a7 __asm__("a7") = n;
    register long r_a0 __asm__("a0") = a0;
    register long r_a1 __asm__("a1") = a1;
    register long r_a2 __asm__("a2") = a2;
    register long r_a3 __asm__("a3") = a3;
    __asm__ volatile("ecall" : "+r"(r_a0) : "r"(r_a7), "r"(r_a1), "r"(r_a2), "r"(r_a3) : "memory");
    return r_a0;
}

static long sys(long n, long a0, long a1, long a2) { return sys4(n, a0, a1, a2, 0); }

static void mark(long event, long kernel, long items, long inner)
{
    sys4(RT_ICOUNT_SYSCALL, event, kernel, items, inner);
}

static size_t str_len(const char *s)
{
    size_t n = 0;
    while (s[n])
        n++;
    return n;
}

static void put(const char *s) { sys(SYS_WRITE, 1, (long)s, (long)str_len(s)); }

static void put_u64(uint64_t v)
{
    char b[24];
    int i = 23;
    b[i] = 0;
    do {
        b[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    put(b + i);
}

static void fail(const char *what)
{
    sys(SYS_WRITE, 2, (long)"cpu_harness: ", 13);
    sys(SYS_WRITE, 2, (long)what, (long)str_len(what));
    sys(SYS_WRITE, 2, (long)"\n", 1);
    sys(SYS_EXIT, 2, 0, 0);
}

/* ---- the accelerator: one launch by the C model ---- */
static void accel_launch(void)
{
    const uint32_t mode = regs[RT_REG_MODE / 4];
    rt_trav_cfg cfg;
    cfg.node_base = regs[RT_REG_NODE_BASE / 4];
    cfg.tri_base = regs[RT_REG_TRI_BASE / 4];
    cfg.node_count = regs[RT_REG_NODE_COUNT / 4];
    cfg.tri_count = regs[RT_REG_TRI_COUNT / 4];
    cfg.arity = (mode >> 8 & 1u) ? 4 : 2;
    cfg.scheme = mode & 3u;
    cfg.short_k = mode >> 4 & 15u;
    cfg.stack_onchip = regs[RT_REG_STACK_ONCHIP / 4] & 0xffu;
    cfg.stack_capacity = regs[RT_REG_STACK_CAPACITY / 4] & 0xffffu;
    cfg.any_hit = mode >> 9 & 1u;
    cfg.max_visits = regs[RT_REG_MAX_VISITS / 4];
    const rt_mem mem = {device_mem, mem_size};
    const uint32_t ray_base = regs[RT_REG_RAY_BASE / 4], hit_base = regs[RT_REG_HIT_BASE / 4];
    const uint32_t n = regs[RT_REG_RAY_COUNT / 4];
    uint32_t errors = 0, ctr[RT_TRAV_COUNTER_FIELDS] = {0};
    for (uint32_t i = 0; i < n; i++) {
        const uint8_t *p = device_mem + ray_base + (uint64_t)RT_RAY_BYTES * i;
        uint8_t *h = device_mem + hit_base + (uint64_t)RT_HIT_BYTES * i;
        if ((uint64_t)ray_base + RT_RAY_BYTES * (i + 1ull) > mem_size ||
            (uint64_t)hit_base + RT_HIT_BYTES * (i + 1ull) > mem_size)
            fail("a launch's ray or hit records lie outside device memory");
        rt_ray ray;
        for (int k = 0; k < 3; k++) {
            ray.org[k] = rt_le32(p + 4 * k);
            ray.dir[k] = rt_le32(p + 12 + 4 * k);
        }
        ray.tmin = rt_le32(p + 24);
        ray.tmax = rt_le32(p + 28);
        rt_ray_prep prep = rt_ray_setup(&ray);
        rt_hit hit;
        rt_trav_counters c;
        rt_trav_status st = rt_traverse(&mem, &cfg, &prep, &hit, &c);
        errors += st != RT_TRAV_OK;
        const uint32_t rec[8] = {hit.t, hit.u, hit.v, hit.prim, hit.hit | (uint32_t)st << 8,
                                 c.nodes, c.leaves, c.tri_tests};
        for (int k = 0; k < 8; k++)
            rt_put_le32(h + 4 * k, rec[k]);
#define ADD_COUNTER(field, lsb, bits, note) ctr[RT_TRAV_CTR_INDEX(field)] += c.field;
        RT_PKG_TRAV_CTR_T(ADD_COUNTER)
#undef ADD_COUNTER
    }
    regs[RT_REG_STATUS / 4] = 1u << RT_STATUS_DONE | (errors ? 1u << RT_STATUS_ERROR : 0u);
    regs[RT_REG_RAYS / 4] = n;
    regs[RT_REG_ERRORS / 4] = errors;
    for (int k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
        regs[RT_REG_CTR_BASE / 4 + k] = ctr[k];
}

/* ---- the HAL ---- */
/* A CSR access costs what the hardware's HAL would: a call, a bounds
 * check, one load or store. */
int rt_hal_csr_read(uint32_t offset, uint32_t *value)
{
    if (offset >= sizeof regs)
        return -1;
    *value = regs[offset / 4];
    return 0;
}

int rt_hal_csr_write(uint32_t offset, uint32_t value)
{
    if (offset >= sizeof regs)
        return -1;
    if (offset == RT_REG_CTRL && (value & 1u << RT_CTRL_START)) {
        mark(RT_ICOUNT_PAUSE, 0, 0, 0);
        accel_launch();
        mark(RT_ICOUNT_RESUME, 0, 0, 0);
    } else if (offset != RT_REG_CTRL) {
        regs[offset / 4] = value;
    }
    return 0;
}

int rt_hal_wait_irq(void) { return 0; }   /* the launch ran inside the write that started it */
uint8_t *rt_hal_mem(void) { return device_mem; }
uint32_t rt_hal_mem_size(void) { return mem_size; }
int rt_hal_pass_done(uint32_t passes) { return (void)passes, 0; }
uint32_t rt_hal_ray_cycles(uint32_t ray) { return (void)ray, 0u; }
uint32_t rt_hal_dump_kinds(void) { return 0u; }   /* no hit dump, as in a run without --dump-hits */
void rt_hal_ray_done(const rt_hal_ray_info *ray) { (void)ray; }
void rt_hal_cpu_kernel(uint32_t kernel, uint32_t items, uint32_t inner)
{
    mark(RT_ICOUNT_KERNEL, kernel, items, inner);
}

/* ---- the program ---- */
static int harness_main(int argc, char **argv)
{
    if (argc != 2)
        fail("usage: cpu_harness SCENE_BLOCK");
    long fd = sys(SYS_OPENAT, AT_FDCWD, (long)argv[1], 0);
    if (fd < 0)
        fail("cannot open the scene block");
    uint32_t got = 0;
    for (;;) {
        long r = sys(SYS_READ, fd, (long)(device_mem + got), (long)(HARNESS_MEM_BYTES - got));
        if (r < 0)
            fail("cannot read the scene block");
        if (r == 0)
            break;
        got += (uint32_t)r;
        if (got == HARNESS_MEM_BYTES)
            fail("the scene block fills the harness's device memory");
    }
    sys(SYS_CLOSE, fd, 0, 0);
    rt_fw_scene sc;
    if (got < SCENE_ADDR + sizeof sc)
        fail("the scene block is shorter than its header");
    for (size_t i = 0; i < sizeof sc; i++)
        ((uint8_t *)&sc)[i] = device_mem[SCENE_ADDR + i];
    if (sc.magic != RT_SCENE_MAGIC || sc.heap_addr != got)
        fail("not a scene block of rtsim --write-scene-block");
    if ((uint64_t)sc.heap_addr + sc.heap_bytes > HARNESS_MEM_BYTES)
        fail("the scene's device memory is larger than the harness's (lower platform.device_memory_bytes)");
    mem_size = sc.heap_addr + sc.heap_bytes;
    regs[RT_REG_STACK_ONCHIP / 4] = 8;
    regs[RT_REG_STACK_CAPACITY / 4] = 256;
    regs[RT_REG_MAX_VISITS / 4] = 1u << 20;

    rt_render_stats st;
    int rc = rt_render(SCENE_ADDR, &st);
    mark(RT_ICOUNT_PAUSE, 0, 0, 0);
    put("status ");
    put_u64(rc == 0 ? 0 : st.status);
    put(" passes ");
    put_u64(st.passes);
    put(" rays ");
    put_u64(st.rays);
    put("\n");
    return rc == 0 ? 0 : 1;
}

void harness_start(long *sp) __attribute__((noreturn, used));
void harness_start(long *sp)
{
    sys(SYS_EXIT, harness_main((int)sp[0], (char **)(sp + 1)), 0, 0);
    for (;;)
        ;
}

/* The entry: the stack pointer Linux set holds argc, then argv. */
__asm__(".section .text._start\n"
        ".globl _start\n"
        "_start:\n"
        "  mv a0, sp\n"
        "  andi sp, sp, -16\n"
        "  call harness_start\n");
