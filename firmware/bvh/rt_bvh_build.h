/*
 * rt_bvh_build.h - binned-SAH BVH builder writing the accelerator's BVH
 * image (rtl_model/cmodel/rt_bvh.h), and a validator for such images.
 *
 * Freestanding C11: no allocation, no library calls, no OS. The caller
 * provides a scratch buffer (rt_bvh_build_scratch_bytes) and the image buffer
 * (rt_bvh_image_bytes_max is always enough); the triangles, the scratch and
 * the image must not overlap. Same input and configuration
 * give the same image bytes on any IEEE binary32 target that evaluates float
 * expressions in float (FLT_EVAL_METHOD 0, no FMA contraction).
 *
 * The build:
 *   - each triangle is reduced to its box (exact min/max of its vertex
 *     floats) and its centroid c = 0.5 * lo + 0.5 * hi of that box, per axis;
 *   - a binary tree is built top-down with an explicit work stack. A node of
 *     n triangles is binned into cfg->bins equal-width bins on every axis whose
 *     centroid extent is positive; the candidate planes between bins are
 *     scored by A_l * N_l + A_r * N_r (half surface areas, dx*dy + dy*dz +
 *     dz*dx), the lowest score wins (ties: lowest axis, then lowest plane).
 *     Its cost is trav_cost + isect_cost * score / A;
 *   - n <= leaf_max: a leaf when isect_cost * n <= that cost or when no plane
 *     separates the centroids; n > leaf_max: always split;
 *   - object median fallback (on the widest centroid axis, ties in the
 *     centroid broken by the original triangle index, left = the n/2 lowest):
 *     when a node of n > leaf_max triangles has no separating plane (all
 *     centroids in one bin, zero or infinite node area), and when the SAH
 *     split would make the depth bound unreachable: a child of m >= 2
 *     triangles at level L must satisfy L + ceil(log2 m) <= max_depth, which
 *     median splits can always keep, so the tree never exceeds max_depth
 *     node levels (64 by default, enough for any 2^27 triangles);
 *   - arity 4: the binary tree is collapsed node by node: start from the
 *     binary node's two children, repeatedly replace the interior child of
 *     greatest half area (ties: lowest slot) by its two children (left child
 *     in its slot, right child in the next free slot) until there are 4
 *     children or none is interior. The order byte of octant o lists the slots
 *     as a depth-first walk of the expansion tree that visits, at each
 *     binary split of axis a, the left side first iff bit a of o is 0.
 *     meta bits 5:4 hold the axis of the node's top split;
 *   - the image: header, nodes numbered in depth-first preorder (slot order)
 *     from the root at RT_BVH_HEADER_BYTES, triangle records at tri_offset
 *     (16-byte aligned) in depth-first leaf order (the order the same walk
 *     meets the leaves), so every subtree's records are contiguous. Unused
 *     slots hold the empty box (+inf, -inf) and reference 0. A scene that
 *     ends as one leaf gets a root of child count 1.
 */
#ifndef RT_BVH_BUILD_H
#define RT_BVH_BUILD_H

#include <stddef.h>
#include <stdint.h>

#include "rt_bvh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RT_BVH_BUILD_BINS_MIN 2u
#define RT_BVH_BUILD_BINS_MAX 64u
#define RT_BVH_BUILD_TRIS_MAX (1u << 27)   /* leaf first index has 27 bits */

typedef struct {
    uint32_t arity;       /* 2 or 4 */
    uint32_t bins;        /* SAH bins per axis, 2..64 */
    uint32_t leaf_max;    /* triangles per leaf, 1..16 */
    float trav_cost;      /* SAH cost of a node visit, finite, >= 0 */
    float isect_cost;     /* SAH cost of one triangle test, finite, >= 0 */
    uint32_t max_depth;   /* node levels allowed, 1..64; 0 = RT_BVH_MAX_DEPTH */
} rt_bvh_build_cfg;

typedef struct {
    uint32_t node_count;     /* nodes in the image */
    uint32_t leaf_count;
    uint32_t tri_count;
    uint32_t depth;          /* node levels, as in the header */
    uint32_t image_bytes;    /* header total_bytes */
    float sah_cost;          /* of the encoded tree: (trav_cost * sum of node
                                areas + isect_cost * sum of leaf n * area) /
                                root area; 0 if the root area is 0 or inf */
    uint32_t binary_nodes;   /* interior nodes of the binary tree */
    uint32_t median_splits;  /* binary splits made by the median fallback */
    uint32_t leaf_tris_max;  /* triangles in the largest leaf */
} rt_bvh_build_stats;

typedef enum {
    RT_BVH_BUILD_OK = 0,
    RT_BVH_ERR_ARG = -1,            /* null cfg or triangle pointer */
    RT_BVH_ERR_CONFIG = -2,         /* a cfg field out of range, or max_depth
                                       below ceil(log2(tri_count)) */
    RT_BVH_ERR_NO_TRIS = -3,        /* tri_count == 0 */
    RT_BVH_ERR_TOO_MANY_TRIS = -4,  /* above 2^27, or the worst-case image
                                       exceeds 32-bit offsets */
    RT_BVH_ERR_BAD_COORD = -5,      /* a NaN or infinite coordinate */
    RT_BVH_ERR_SCRATCH = -6,        /* scratch null or too small */
    RT_BVH_ERR_IMAGE = -7,          /* image null or too small */
    RT_BVH_ERR_INVALID = -8,        /* rt_bvh_validate: the image breaks a rule */
    RT_BVH_ERR_INTERNAL = -9        /* a builder invariant failed (a bug) */
} rt_bvh_build_error;

/* arity 2, 16 bins, leaf_max 4, trav_cost 1, isect_cost 1, max_depth 64.
 * Costs 1/1: one node fetch tests all its children's boxes, about the work
 * of one triangle test in the datapath's cycle budget. */
void rt_bvh_build_cfg_default(rt_bvh_build_cfg *c);

/* The defaults with a scene's choices: its arity, and its bins and leaf_max
 * where they are not 0 (the firmware's scene block, bvh.bins, bvh.leaf_max). */
void rt_bvh_build_cfg_for(rt_bvh_build_cfg *c, uint32_t arity, uint32_t bins, uint32_t leaf_max);

/* Scratch needed for tri_count triangles (any alignment; does not depend on
 * the configuration). About 88 bytes per triangle. SIZE_MAX on overflow. */
size_t rt_bvh_build_scratch_bytes(uint32_t tri_count, const rt_bvh_build_cfg *c);

/* Upper bound of the image size: header, max(1, n - 1) nodes, n records.
 * A null c or an arity other than 2 is assumed 4. SIZE_MAX on overflow. */
size_t rt_bvh_image_bytes_max(uint32_t tri_count, const rt_bvh_build_cfg *c);

/* tris: 9 floats per triangle (v0 xyz, v1 xyz, v2 xyz). Writes the image into
 * image[0 .. st->image_bytes). st may be null; it is zeroed on error.
 * Returns RT_BVH_BUILD_OK or a negative rt_bvh_build_error. */
int rt_bvh_build(const float *tris, uint32_t tri_count, const rt_bvh_build_cfg *c,
                 void *scratch, size_t scratch_bytes,
                 uint8_t *image, size_t image_cap, rt_bvh_build_stats *st);

/* Checks an image of the layout rt_bvh_build writes: header fields and
 * regions, magic and version; every node reached once from the root, in
 * depth-first preorder (which rules out cycles and sharing); parent fields;
 * child counts 1..arity, meta reserved bits 0, axis <= 2; unused slots empty
 * with reference 0; every box ordered and inside its parent's box (the root's
 * inside the header bounds); leaves of 1..16 records, laid out in depth-first
 * leaf order so that every record belongs to exactly one leaf; each record's
 * vertices inside its leaf box, index below tri_count, reserved words 0;
 * depth within 64 and equal to the header; BVH4 order bytes: the first count
 * entries a permutation of the slots, the rest 0. Returns 0 or
 * RT_BVH_ERR_INVALID with the first broken rule in msg (NUL-terminated,
 * truncated to msg_len; msg may be null). */
int rt_bvh_validate(const uint8_t *image, size_t bytes, char *msg, size_t msg_len);

/* "RT_BVH_ERR_CONFIG" and so on; "unknown" for other values. */
const char *rt_bvh_build_error_name(int err);

#ifdef __cplusplus
}
#endif

#endif
