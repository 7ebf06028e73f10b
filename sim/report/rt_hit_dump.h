/*
 * rt_hit_dump.h - the hit dump of `rtsim --dump-hits FILE` (docs/reports.md,
 * "Hit dumps"): its layout and a reader, in C99 with no other dependency, so
 * any tool can include this one file.
 *
 *   FILE *f = fopen("hits.rthd", "rb");
 *   rt_hit_dump_header h;
 *   int e = rt_hit_dump_read_header(f, &h);
 *   if (e) { fprintf(stderr, "%s\n", rt_hit_dump_error(e)); return 1; }
 *   rt_hit_dump_record r;
 *   while ((e = rt_hit_dump_read_record(f, &h, &r)) == 1)
 *       ... r.org, r.dir, r.t, r.prim, ...
 *   if (e < 0) ... a truncated last record (rt_hit_dump_error(e))
 *
 * The file: a 128-byte header, then one 96-byte record per ray, in the
 * order the firmware handled them (launch by launch, each launch's rays in
 * order). Every field is a little-endian 32-bit word; floats are IEEE
 * binary32 bit patterns. There is no record count: rtsim streams the
 * records as launches complete, so the file's size gives it, and a run that
 * stops early leaves the records of its completed launches.
 */
#ifndef RT_HIT_DUMP_H
#define RT_HIT_DUMP_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RT_HIT_DUMP_MAGIC 0x44485452u   /* "RTHD" in file order */
#define RT_HIT_DUMP_VERSION 1u
#define RT_HIT_DUMP_HEADER_BYTES 128u
#define RT_HIT_DUMP_RECORD_BYTES 96u

/* Ray kinds (the record's kind; bit k of the header's kinds). */
enum { RT_HIT_DUMP_CAMERA = 0, RT_HIT_DUMP_EXTEND = 1, RT_HIT_DUMP_SHADOW = 2, RT_HIT_DUMP_KINDS = 3 };
/* The header's engine */
enum { RT_HIT_DUMP_ENGINE_RTL = 0, RT_HIT_DUMP_ENGINE_GOLDEN = 1 };

/* "camera", "extend", "shadow"; NULL for another value. */
static inline const char *rt_hit_dump_kind_name(uint32_t kind)
{
    static const char *const names[RT_HIT_DUMP_KINDS] = {"camera", "extend", "shadow"};
    return kind < RT_HIT_DUMP_KINDS ? names[kind] : NULL;
}

/* The header: byte offset = 4 x the field's position (magic at 0, version
 * at 4, ...), bytes 96..127 reserved (0). What a tool needs to trace the
 * rays again: the BVH build and the launch's settings. Under the stencil
 * wavefront (wavefront 1) every launch has width x height lanes, and a lane
 * the dump does not hold is a masked-off one: ray record org (0, 0, 0), dir
 * (0, 0, 1), tmin 0, tmax -1, which misses every box (under packets it still
 * takes its place in its packet). */
typedef struct {
    uint32_t magic, version, header_bytes, record_bytes;
    uint32_t kinds;          /* ray kinds dumped, bit k = kind k */
    uint32_t tri_count;      /* triangles of the scene (--dump-geometry's order) */
    uint32_t width, height, spp, seed;
    uint32_t engine;         /* RT_HIT_DUMP_ENGINE_*: 0 rtl, 1 golden */
    uint32_t arity, bins, leaf_max;          /* BVH build: accel.bvh, bvh.bins, bvh.leaf_max */
    uint32_t scheme, short_k;                /* traversal (0 full stack .. 3 parent backtrack) */
    uint32_t stack_onchip, stack_capacity, max_visits;
    uint32_t exec, packet_w;                 /* 0 mimd, 1 packet:W, 2 stencil, 3 simd:W; packet:W's W, else 1 */
    uint32_t box_lanes, tri_lanes;
    uint32_t wavefront;                      /* render.wavefront: 0 compact, 1 stencil */
} rt_hit_dump_header;

/* A record: bytes 0..31 are the ray record and 32..63 the hit record as the
 * accelerator reads and writes them (docs/registers.md), 64..95 the dump's
 * own words. */
typedef struct {
    float org[3], dir[3], tmin, tmax;    /* bytes 0..31 */
    float t, u, v;                       /* 32, 36, 40 */
    uint32_t prim;                       /* 44: the triangle's index in the scene; 0xffffffff no hit */
    uint32_t flags;                      /* 48: bit 0 hit, bits 11:8 status (0 ok) */
    uint32_t nodes, leaves, tri_tests;   /* 52, 56, 60: the ray's counters */
    uint32_t cycles;                     /* 64: issue to result (RTL engine; 0 untimed) */
    uint32_t kind;                       /* 68: RT_HIT_DUMP_CAMERA .. SHADOW */
    uint32_t pass, bounce, pixel;        /* 72, 76, 80: pixel = y * width + x */
    uint32_t launch, ray;                /* 84, 88: the launch's number, the ray's index in it */
    uint32_t any_hit;                    /* 92: the launch was any hit (shadow rays) */
} rt_hit_dump_record;

enum {
    RT_HIT_DUMP_OK = 0,
    RT_HIT_DUMP_ERR_SHORT = -1,     /* a truncated header or record */
    RT_HIT_DUMP_ERR_MAGIC = -2,
    RT_HIT_DUMP_ERR_VERSION = -3,
    RT_HIT_DUMP_ERR_LAYOUT = -4     /* header or record size not this version's */
};

static inline const char *rt_hit_dump_error(int e)
{
    switch (e) {
    case RT_HIT_DUMP_ERR_SHORT: return "truncated (a partial header or record)";
    case RT_HIT_DUMP_ERR_MAGIC: return "not a hit dump (no RTHD magic)";
    case RT_HIT_DUMP_ERR_VERSION: return "a hit dump of another version";
    case RT_HIT_DUMP_ERR_LAYOUT: return "header or record size does not match the version";
    default: return "no error";
    }
}

static inline uint32_t rt_hit_dump_le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline float rt_hit_dump_f32(const unsigned char *p)
{
    uint32_t u = rt_hit_dump_le32(p);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* Reads and checks the header: RT_HIT_DUMP_OK or an RT_HIT_DUMP_ERR_*. */
static inline int rt_hit_dump_read_header(FILE *f, rt_hit_dump_header *h)
{
    unsigned char b[RT_HIT_DUMP_HEADER_BYTES];
    if (fread(b, 1, sizeof b, f) != sizeof b)
        return RT_HIT_DUMP_ERR_SHORT;
    h->magic = rt_hit_dump_le32(b + 0);
    h->version = rt_hit_dump_le32(b + 4);
    h->header_bytes = rt_hit_dump_le32(b + 8);
    h->record_bytes = rt_hit_dump_le32(b + 12);
    h->kinds = rt_hit_dump_le32(b + 16);
    h->tri_count = rt_hit_dump_le32(b + 20);
    h->width = rt_hit_dump_le32(b + 24);
    h->height = rt_hit_dump_le32(b + 28);
    h->spp = rt_hit_dump_le32(b + 32);
    h->seed = rt_hit_dump_le32(b + 36);
    h->engine = rt_hit_dump_le32(b + 40);
    h->arity = rt_hit_dump_le32(b + 44);
    h->bins = rt_hit_dump_le32(b + 48);
    h->leaf_max = rt_hit_dump_le32(b + 52);
    h->scheme = rt_hit_dump_le32(b + 56);
    h->short_k = rt_hit_dump_le32(b + 60);
    h->stack_onchip = rt_hit_dump_le32(b + 64);
    h->stack_capacity = rt_hit_dump_le32(b + 68);
    h->max_visits = rt_hit_dump_le32(b + 72);
    h->exec = rt_hit_dump_le32(b + 76);
    h->packet_w = rt_hit_dump_le32(b + 80);
    h->box_lanes = rt_hit_dump_le32(b + 84);
    h->tri_lanes = rt_hit_dump_le32(b + 88);
    h->wavefront = rt_hit_dump_le32(b + 92);
    if (h->magic != RT_HIT_DUMP_MAGIC)
        return RT_HIT_DUMP_ERR_MAGIC;
    if (h->version != RT_HIT_DUMP_VERSION)
        return RT_HIT_DUMP_ERR_VERSION;
    if (h->header_bytes != RT_HIT_DUMP_HEADER_BYTES || h->record_bytes != RT_HIT_DUMP_RECORD_BYTES)
        return RT_HIT_DUMP_ERR_LAYOUT;
    return RT_HIT_DUMP_OK;
}

/* The next record: 1, 0 at the end of the file, RT_HIT_DUMP_ERR_SHORT for a
 * partial last record (a run killed while writing). */
static inline int rt_hit_dump_read_record(FILE *f, const rt_hit_dump_header *h, rt_hit_dump_record *r)
{
    unsigned char b[RT_HIT_DUMP_RECORD_BYTES];
    (void)h;
    size_t n = fread(b, 1, sizeof b, f);
    if (n == 0)
        return 0;
    if (n != sizeof b)
        return RT_HIT_DUMP_ERR_SHORT;
    for (int k = 0; k < 3; k++) {
        r->org[k] = rt_hit_dump_f32(b + 4 * k);
        r->dir[k] = rt_hit_dump_f32(b + 12 + 4 * k);
    }
    r->tmin = rt_hit_dump_f32(b + 24);
    r->tmax = rt_hit_dump_f32(b + 28);
    r->t = rt_hit_dump_f32(b + 32);
    r->u = rt_hit_dump_f32(b + 36);
    r->v = rt_hit_dump_f32(b + 40);
    r->prim = rt_hit_dump_le32(b + 44);
    r->flags = rt_hit_dump_le32(b + 48);
    r->nodes = rt_hit_dump_le32(b + 52);
    r->leaves = rt_hit_dump_le32(b + 56);
    r->tri_tests = rt_hit_dump_le32(b + 60);
    r->cycles = rt_hit_dump_le32(b + 64);
    r->kind = rt_hit_dump_le32(b + 68);
    r->pass = rt_hit_dump_le32(b + 72);
    r->bounce = rt_hit_dump_le32(b + 76);
    r->pixel = rt_hit_dump_le32(b + 80);
    r->launch = rt_hit_dump_le32(b + 84);
    r->ray = rt_hit_dump_le32(b + 88);
    r->any_hit = rt_hit_dump_le32(b + 92);
    return 1;
}

#ifdef __cplusplus
}
#endif

#endif
