/*
 * rt_bvh_build.c - binned-SAH BVH builder and image validator (see
 * rt_bvh_build.h for the rules). Freestanding: no library calls.
 *
 * Scratch layout (from the 16-byte aligned start of the caller's buffer):
 *   rt_bvhb_work                the bins, the build work stack, the encoder's
 *                               depth-first frames, the median histogram
 *   rt_bvhb_prim[n]             triangle boxes and indices, partitioned in
 *                               place so every binary subtree is a range
 *   rt_bvhb_node[max(1, n-1)]   the binary tree, children's boxes in the parent
 *
 * The binary tree is built first; the encoder then walks it once to count the
 * image's nodes (only needed for arity 4) and once to write the image.
 */
#include "rt_bvh_build.h"

#define RT_BVHB_NONE  0xffffffffu
#define RT_BVHB_STACK (RT_BVH_MAX_DEPTH + 1u)

/* ---- float helpers: bit access, and min/max that never call libm ---- */

typedef union {
    float f;
    uint32_t u;
} rt_bvhb_bits;

static inline uint32_t fbits(float f)
{
    rt_bvhb_bits b;
    b.f = f;
    return b.u;
}

static inline float bitsf(uint32_t u)
{
    rt_bvhb_bits b;
    b.u = u;
    return b.f;
}

static inline float pos_inf(void) { return bitsf(0x7f800000u); }
static inline int is_nonfinite(float f) { return (fbits(f) & 0x7f800000u) == 0x7f800000u; }
static inline int finite_nonneg(float f) { return f >= 0.0f && f < pos_inf(); }
static inline float fmin2(float a, float b) { return b < a ? b : a; }
static inline float fmax2(float a, float b) { return b > a ? b : a; }

/* Smallest e with 2^e >= m. */
static uint32_t ceil_log2(uint32_t m)
{
    uint32_t e = 0;
    while (e < 32u && ((uint64_t)1 << e) < m)
        e++;
    return e;
}

/* ---- boxes ---- */

typedef struct {
    float lo[3], hi[3];
} rt_bvhb_box;

static inline void box_clear(rt_bvhb_box *b)
{
    float inf = pos_inf();
    for (int a = 0; a < 3; a++) {
        b->lo[a] = inf;
        b->hi[a] = -inf;
    }
}

/* Field by field: a struct assignment may become a memcpy call. */
static inline void box_copy(rt_bvhb_box *d, const rt_bvhb_box *s)
{
    d->lo[0] = s->lo[0];
    d->lo[1] = s->lo[1];
    d->lo[2] = s->lo[2];
    d->hi[0] = s->hi[0];
    d->hi[1] = s->hi[1];
    d->hi[2] = s->hi[2];
}

static inline void box_grow(rt_bvhb_box *b, const float lo[3], const float hi[3])
{
    for (int a = 0; a < 3; a++) {
        b->lo[a] = fmin2(b->lo[a], lo[a]);
        b->hi[a] = fmax2(b->hi[a], hi[a]);
    }
}

/* Half the surface area; the SAH only uses ratios. Fixed operation order:
 * the BVH4 collapse compares these values, and a checker must reproduce them. */
static inline float box_half_area(const rt_bvhb_box *b)
{
    float dx = b->hi[0] - b->lo[0];
    float dy = b->hi[1] - b->lo[1];
    float dz = b->hi[2] - b->lo[2];
    return dx * dy + dy * dz + dz * dx;
}

/* ---- scratch structures ---- */

typedef struct {
    float lo[3], hi[3];   /* the triangle's box */
    uint32_t idx;         /* its index in the input */
} rt_bvhb_prim;

static inline void prim_swap(rt_bvhb_prim *a, rt_bvhb_prim *b)
{
    for (int k = 0; k < 3; k++) {
        float lo = a->lo[k], hi = a->hi[k];
        a->lo[k] = b->lo[k];
        a->hi[k] = b->hi[k];
        b->lo[k] = lo;
        b->hi[k] = hi;
    }
    uint32_t idx = a->idx;
    a->idx = b->idx;
    b->idx = idx;
}

static inline float prim_centroid(const rt_bvhb_prim *p, uint32_t a)
{
    /* Halves first: lo + hi could overflow. */
    return 0.5f * p->lo[a] + 0.5f * p->hi[a];
}

/* Binary tree node; refs use the image's encoding, with leaf first = a
 * position in the prim array and interior = a binary node index. */
typedef struct {
    rt_bvhb_box box[2];
    uint32_t ref[2];
    uint32_t meta;        /* count | axis << 4, as in the image */
} rt_bvhb_node;

typedef struct {
    rt_bvhb_box box;
    uint32_t count;
} rt_bvhb_bin;

/* A subtree waiting to be built. */
typedef struct {
    uint32_t lo, hi;        /* prim range */
    uint32_t parent, slot;  /* binary node and slot that will reference it */
    uint32_t level;         /* node level it gets if it is split */
    rt_bvhb_box box, cbox;  /* bounds of its triangles, of their centroids */
} rt_bvhb_item;

/* Encoder: one image node being walked in slot order. src[k] names the
 * binary tree slot (node * 2 + slot) that image slot k came from. */
typedef struct {
    uint32_t node, level, next, count;
    uint32_t src[4];
} rt_bvhb_frame;

typedef struct {
    rt_bvhb_bin bins[3][RT_BVH_BUILD_BINS_MAX];
    rt_bvhb_item stack[RT_BVHB_STACK];
    rt_bvhb_frame frames[RT_BVHB_STACK];
    uint32_t hist[256];
} rt_bvhb_work;

/* ---- sizes ---- */

static uint64_t scratch_bytes64(uint32_t n)
{
    uint64_t nodes = n > 1u ? n - 1u : 1u;
    return 15u + sizeof(rt_bvhb_work) + (uint64_t)n * sizeof(rt_bvhb_prim) +
           nodes * sizeof(rt_bvhb_node);
}

static uint64_t align16(uint64_t x) { return (x + 15u) & ~(uint64_t)15u; }

/* Records start 16-byte aligned right after the nodes: no padding bytes to
 * write as long as the header and nodes are multiples of 16 bytes. */
_Static_assert(RT_BVH_HEADER_BYTES % 16u == 0 && RT_BVH_NODE_BYTES(2) % 16u == 0 &&
               RT_BVH_NODE_BYTES(4) % 16u == 0, "tri_offset alignment needs padding");

static uint64_t image_bytes64(uint32_t nodes, uint32_t tris, uint32_t arity)
{
    return align16(RT_BVH_HEADER_BYTES + (uint64_t)nodes * RT_BVH_NODE_BYTES(arity)) +
           (uint64_t)tris * RT_BVH_TRI_BYTES;
}

static size_t to_size(uint64_t x) { return x > (uint64_t)SIZE_MAX ? SIZE_MAX : (size_t)x; }

size_t rt_bvh_build_scratch_bytes(uint32_t tri_count, const rt_bvh_build_cfg *c)
{
    (void)c;
    return to_size(scratch_bytes64(tri_count));
}

static uint64_t image_max64(uint32_t n, const rt_bvh_build_cfg *c)
{
    uint32_t arity = (c && c->arity == 2u) ? 2u : 4u;
    return image_bytes64(n > 1u ? n - 1u : 1u, n, arity);
}

size_t rt_bvh_image_bytes_max(uint32_t tri_count, const rt_bvh_build_cfg *c)
{
    return to_size(image_max64(tri_count, c));
}

void rt_bvh_build_cfg_default(rt_bvh_build_cfg *c)
{
    c->arity = 2;
    c->bins = 16;
    c->leaf_max = 4;
    c->trav_cost = 1.0f;
    c->isect_cost = 1.0f;
    c->max_depth = RT_BVH_MAX_DEPTH;
}

void rt_bvh_build_cfg_for(rt_bvh_build_cfg *c, uint32_t arity, uint32_t bins, uint32_t leaf_max)
{
    rt_bvh_build_cfg_default(c);
    c->arity = arity;
    if (bins)
        c->bins = bins;
    if (leaf_max)
        c->leaf_max = leaf_max;
}

const char *rt_bvh_build_error_name(int err)
{
    switch (err) {
    case RT_BVH_BUILD_OK: return "RT_BVH_BUILD_OK";
    case RT_BVH_ERR_ARG: return "RT_BVH_ERR_ARG";
    case RT_BVH_ERR_CONFIG: return "RT_BVH_ERR_CONFIG";
    case RT_BVH_ERR_NO_TRIS: return "RT_BVH_ERR_NO_TRIS";
    case RT_BVH_ERR_TOO_MANY_TRIS: return "RT_BVH_ERR_TOO_MANY_TRIS";
    case RT_BVH_ERR_BAD_COORD: return "RT_BVH_ERR_BAD_COORD";
    case RT_BVH_ERR_SCRATCH: return "RT_BVH_ERR_SCRATCH";
    case RT_BVH_ERR_IMAGE: return "RT_BVH_ERR_IMAGE";
    case RT_BVH_ERR_INVALID: return "RT_BVH_ERR_INVALID";
    case RT_BVH_ERR_INTERNAL: return "RT_BVH_ERR_INTERNAL";
    default: return "unknown";
    }
}

/* ---- binning and partitioning ---- */

/* Bin of centroid c; c >= lo and (c - lo) * scale <= about nbins, so the
 * conversion is always defined. Monotone in c, hence a bin split leaves
 * every left centroid <= every right centroid on the split axis. */
static inline uint32_t bin_of(float c, float lo, float scale, uint32_t nbins)
{
    uint32_t k = (uint32_t)((c - lo) * scale);
    return k < nbins ? k : nbins - 1u;
}

/* Total order on floats (-0 below +0) as unsigned integers. */
static inline uint32_t sortable(float f)
{
    uint32_t u = fbits(f);
    return (u & 0x80000000u) ? ~u : u | 0x80000000u;
}

/* Median key: centroid, then input index, so all keys differ and the n/2
 * lowest are one well-defined set whatever order the range is in. */
static inline uint64_t prim_key(const rt_bvhb_prim *p, uint32_t a)
{
    return (uint64_t)sortable(prim_centroid(p, a)) << 32 | p->idx;
}

typedef struct {
    int found;
    uint32_t axis, bin;     /* left = bins 0..bin */
    uint32_t left_count;
    float score;            /* A_l * N_l + A_r * N_r */
    float scale;
} rt_bvhb_split;

/* Which side a prim goes to: by bin (SAH split) or by key (median). */
typedef struct {
    int by_key;
    uint32_t axis;
    float lo, scale;
    uint32_t nbins, last_left_bin;
    uint64_t key;           /* left iff prim key <= key */
} rt_bvhb_pred;

static inline int goes_left(const rt_bvhb_prim *p, const rt_bvhb_pred *pr)
{
    if (pr->by_key)
        return prim_key(p, pr->axis) <= pr->key;
    return bin_of(prim_centroid(p, pr->axis), pr->lo, pr->scale, pr->nbins) <= pr->last_left_bin;
}

static inline void bin_clear(rt_bvhb_bin *b)
{
    box_clear(&b->box);
    b->count = 0;
}

/* Scores every plane between bins on the usable axes. Expects all bins
 * empty and leaves them so. */
static void find_sah_split(rt_bvhb_work *w, const rt_bvhb_prim *prims, const rt_bvhb_item *it,
                           uint32_t nbins, rt_bvhb_split *best)
{
    float scale[3];
    int use[3], any = 0;
    best->found = 0;
    for (uint32_t a = 0; a < 3; a++) {
        float ext = it->cbox.hi[a] - it->cbox.lo[a];
        scale[a] = (float)nbins / ext;
        /* extent 0: nothing to separate; infinite extent (overflow) or a
         * tiny one whose scale overflows: the bin mapping is unusable. */
        use[a] = ext > 0.0f && scale[a] > 0.0f && scale[a] < pos_inf();
        any |= use[a];
    }
    if (!any)
        return;

    /* Locals: the bin stores could otherwise alias the bounds. */
    float clo[3] = {it->cbox.lo[0], it->cbox.lo[1], it->cbox.lo[2]};
    for (uint32_t i = it->lo, end = it->hi; i < end; i++) {
        const rt_bvhb_prim *p = &prims[i];
        for (uint32_t a = 0; a < 3; a++) {
            if (!use[a])
                continue;
            rt_bvhb_bin *b = &w->bins[a][bin_of(prim_centroid(p, a), clo[a], scale[a], nbins)];
            box_grow(&b->box, p->lo, p->hi);
            b->count++;
        }
    }

    for (uint32_t a = 0; a < 3; a++) {
        if (!use[a])
            continue;
        rt_bvhb_bin *bins = w->bins[a];
        float right_area[RT_BVH_BUILD_BINS_MAX];
        uint32_t right_count[RT_BVH_BUILD_BINS_MAX];
        rt_bvhb_box acc;
        uint32_t cnt = 0;
        /* Plane k separates bins 0..k from k+1..nbins-1. Only planes right
         * after a non-empty bin are scored: a plane after an empty bin makes
         * the same two sides as a lower plane, which wins the tie anyway. */
        box_clear(&acc);
        for (uint32_t k = nbins - 1u; k > 0; k--) {
            if (bins[k].count) {
                box_grow(&acc, bins[k].box.lo, bins[k].box.hi);
                cnt += bins[k].count;
            }
            right_count[k - 1u] = cnt;
            if (cnt && bins[k - 1u].count)
                right_area[k - 1u] = box_half_area(&acc);
        }
        box_clear(&acc);
        cnt = 0;
        for (uint32_t k = 0; k + 1u < nbins; k++) {
            if (!bins[k].count)
                continue;
            box_grow(&acc, bins[k].box.lo, bins[k].box.hi);
            cnt += bins[k].count;
            if (right_count[k] == 0)
                break;
            float score = box_half_area(&acc) * (float)cnt + right_area[k] * (float)right_count[k];
            if (!best->found || score < best->score) {
                best->found = 1;
                best->axis = a;
                best->bin = k;
                best->left_count = cnt;
                best->score = score;
                best->scale = scale[a];
            }
        }
        /* Leave the bins empty for the next node: far fewer stores than
         * clearing all of them up front when most are unused. */
        for (uint32_t k = 0; k < nbins; k++)
            if (bins[k].count)
                bin_clear(&bins[k]);
    }
}

static inline void grow_sides(rt_bvhb_box *box, rt_bvhb_box *cbox, const rt_bvhb_prim *p)
{
    for (uint32_t a = 0; a < 3; a++) {
        float c = prim_centroid(p, a);
        box->lo[a] = fmin2(box->lo[a], p->lo[a]);
        box->hi[a] = fmax2(box->hi[a], p->hi[a]);
        cbox->lo[a] = fmin2(cbox->lo[a], c);
        cbox->hi[a] = fmax2(cbox->hi[a], c);
    }
}

/* In-place two-ended partition of [lo, hi); the sides' boxes and centroid
 * boxes are gathered on the way, so children need no extra pass. Which prims
 * go left is fixed by the predicate; their order is a fixed function of the
 * input order, so the result is deterministic. Returns the split point. */
static uint32_t partition(rt_bvhb_prim *p, uint32_t lo, uint32_t hi, const rt_bvhb_pred *pr,
                          rt_bvhb_item *left, rt_bvhb_item *right)
{
    rt_bvhb_box lb, lcb, rb, rcb;
    box_clear(&lb);
    box_clear(&lcb);
    box_clear(&rb);
    box_clear(&rcb);
    uint32_t i = lo, j = hi;
    for (;;) {
        while (i < j && goes_left(&p[i], pr)) {
            grow_sides(&lb, &lcb, &p[i]);
            i++;
        }
        while (i < j && !goes_left(&p[j - 1u], pr)) {
            grow_sides(&rb, &rcb, &p[j - 1u]);
            j--;
        }
        if (i >= j)
            break;
        prim_swap(&p[i], &p[j - 1u]);
        grow_sides(&lb, &lcb, &p[i]);
        grow_sides(&rb, &rcb, &p[j - 1u]);
        i++;
        j--;
    }
    box_copy(&left->box, &lb);
    box_copy(&left->cbox, &lcb);
    box_copy(&right->box, &rb);
    box_copy(&right->cbox, &rcb);
    return i;
}

/* The key of rank r (0-based) in [lo, hi): radix select, 8 bits a pass,
 * each pass counting only the keys that match the digits found so far.
 * Linear time whatever the data. */
static uint64_t select_key(const rt_bvhb_prim *p, uint32_t lo, uint32_t hi, uint32_t axis,
                           uint32_t r, uint32_t *hist)
{
    uint64_t prefix = 0, mask = 0;
    for (int shift = 56; shift >= 0; shift -= 8) {
        for (uint32_t d = 0; d < 256u; d++)
            hist[d] = 0;
        for (uint32_t i = lo; i < hi; i++) {
            uint64_t k = prim_key(&p[i], axis);
            if ((k & mask) == prefix)
                hist[(uint32_t)(k >> shift) & 255u]++;
        }
        uint32_t d = 0;
        while (d < 255u && r >= hist[d]) {
            r -= hist[d];
            d++;
        }
        prefix |= (uint64_t)d << shift;
        mask |= (uint64_t)255u << shift;
    }
    return prefix;
}

static uint32_t widest_axis(const rt_bvhb_box *cb)
{
    uint32_t best = 0;
    float ext = cb->hi[0] - cb->lo[0];
    for (uint32_t a = 1; a < 3; a++) {
        float e = cb->hi[a] - cb->lo[a];
        if (e > ext) {
            ext = e;
            best = a;
        }
    }
    return best;
}

/* ---- binary build ---- */

typedef struct {
    const rt_bvh_build_cfg *cfg;
    uint32_t max_depth;
    rt_bvhb_work *w;
    rt_bvhb_prim *prims;
    rt_bvhb_node *nodes;
    uint32_t node_count;
    uint32_t median_splits;
} rt_bvhb_builder;

/* Builds the subtree of stack[0], the whole scene. The item on top of the
 * stack is the one being built; a split replaces it by its right child and
 * pushes the left one, so nodes are numbered in preorder, left first. Items
 * are filled in place rather than copied (no struct copies: compilers may
 * turn them into memcpy calls). */
static int build_binary(rt_bvhb_builder *b)
{
    const rt_bvh_build_cfg *c = b->cfg;
    rt_bvhb_item *stack = b->w->stack;
    uint32_t top = 0;
    for (;;) {
        rt_bvhb_item *cur = &stack[top];
        uint32_t lo = cur->lo, hi = cur->hi, n = hi - lo, level = cur->level;
        int split = 0, median = 0;
        rt_bvhb_split s;
        s.found = 0;
        if (n > 1u) {
            float area = box_half_area(&cur->box);
            if (area > 0.0f && area < pos_inf())
                find_sah_split(b->w, b->prims, cur, c->bins, &s);
            if (s.found) {
                float cost = c->trav_cost + c->isect_cost * (s.score / area);
                split = n > c->leaf_max || !(c->isect_cost * (float)n <= cost);
                if (split) {
                    uint32_t m = s.left_count > n - s.left_count ? s.left_count : n - s.left_count;
                    median = m >= 2u && level + 1u + ceil_log2(m) > b->max_depth;
                }
            } else if (n > c->leaf_max) {
                split = median = 1;
            }
        }

        if (!split) {
            uint32_t ref = rt_bvh_leaf_ref(lo, n);
            if (cur->parent == RT_BVHB_NONE) {
                /* The whole scene is one leaf: a root with one child. */
                rt_bvhb_node *nd = &b->nodes[0];
                box_copy(&nd->box[0], &cur->box);
                box_clear(&nd->box[1]);
                nd->ref[0] = ref;
                nd->ref[1] = 0;
                nd->meta = 1;
                b->node_count = 1;
            } else {
                b->nodes[cur->parent].ref[cur->slot] = ref;
            }
            if (top == 0)
                return RT_BVH_BUILD_OK;
            top--;
            continue;
        }

        rt_bvhb_pred pr;
        uint32_t want_left;
        if (median) {
            pr.by_key = 1;
            pr.axis = widest_axis(&cur->cbox);
            want_left = n / 2u;
            pr.key = select_key(b->prims, lo, hi, pr.axis, want_left - 1u, b->w->hist);
            b->median_splits++;
        } else {
            pr.by_key = 0;
            pr.axis = s.axis;
            pr.lo = cur->cbox.lo[s.axis];
            pr.scale = s.scale;
            pr.nbins = c->bins;
            pr.last_left_bin = s.bin;
            want_left = s.left_count;
        }
        if (top + 1u >= RT_BVHB_STACK || level >= b->max_depth)
            return RT_BVH_ERR_INTERNAL;

        uint32_t id = b->node_count++;
        if (cur->parent != RT_BVHB_NONE)
            b->nodes[cur->parent].ref[cur->slot] = id;
        rt_bvhb_item *right = cur, *left = &stack[top + 1u];
        uint32_t mid = partition(b->prims, lo, hi, &pr, left, right);
        if (mid != lo + want_left)
            return RT_BVH_ERR_INTERNAL;
        rt_bvhb_node *nd = &b->nodes[id];
        box_copy(&nd->box[0], &left->box);
        box_copy(&nd->box[1], &right->box);
        nd->ref[0] = nd->ref[1] = 0;
        nd->meta = 2u | pr.axis << 4;

        left->lo = lo;
        left->hi = mid;
        right->lo = mid;
        right->hi = hi;
        left->parent = right->parent = id;
        left->slot = 0;
        right->slot = 1;
        left->level = right->level = level + 1u;
        top++;
    }
}

/* ---- encoder ---- */

typedef struct {
    float sum, comp;
} rt_bvhb_ksum;

/* Kahan summation: hundreds of thousands of terms in float. */
static void ksum_add(rt_bvhb_ksum *k, float x)
{
    float y = x - k->comp;
    float t = k->sum + y;
    k->comp = (t - k->sum) - y;
    k->sum = t;
}

typedef struct {
    const rt_bvhb_node *nodes;
    const rt_bvhb_prim *prims;
    const float *tris;
    uint32_t arity;
    rt_bvhb_frame *frames;
    uint8_t *image;
    uint32_t tri_offset;
    /* results of the last walk */
    uint32_t leaves, depth, leaf_tris_max;
    rt_bvhb_ksum node_area, leaf_area;
} rt_bvhb_encoder;

static inline const rt_bvhb_box *src_box(const rt_bvhb_node *nd, uint32_t src)
{
    return &nd[src >> 1].box[src & 1u];
}

static inline uint32_t src_ref(const rt_bvhb_node *nd, uint32_t src)
{
    return nd[src >> 1].ref[src & 1u];
}

/* The image node's children for binary node b: for arity 4 the expansion
 * rule of rt_bvh_build.h, with the order bytes of its expansion tree. */
static uint32_t collapse(const rt_bvhb_node *nd, uint32_t b, uint32_t arity,
                         uint32_t src[4], uint8_t order[8])
{
    uint32_t count = RT_BVH_META_COUNT(nd[b].meta);
    for (int o = 0; o < 8; o++)
        order[o] = 0;
    src[0] = 2u * b;
    if (count == 1u)
        return 1;
    src[1] = 2u * b + 1u;

    /* Expansion tree: split t has an axis and two kids; a kid below 4 is an
     * image slot, 4 + t' is split t'. where[k] = t * 2 + side holding slot k. */
    uint32_t axis[3], kid[3][2], where[4];
    uint32_t splits = 1;
    axis[0] = RT_BVH_META_AXIS(nd[b].meta);
    kid[0][0] = 0;
    kid[0][1] = 1;
    where[0] = 0;
    where[1] = 1;
    while (arity == 4u && count < 4u) {
        uint32_t pick = RT_BVHB_NONE;
        float pick_area = 0.0f;
        for (uint32_t k = 0; k < count; k++) {
            if (rt_bvh_ref_is_leaf(src_ref(nd, src[k])))
                continue;
            float area = box_half_area(src_box(nd, src[k]));
            if (pick == RT_BVHB_NONE || area > pick_area) {
                pick = k;
                pick_area = area;
            }
        }
        if (pick == RT_BVHB_NONE)
            break;
        uint32_t x = src_ref(nd, src[pick]);
        src[pick] = 2u * x;
        src[count] = 2u * x + 1u;
        uint32_t t = splits++;
        axis[t] = RT_BVH_META_AXIS(nd[x].meta);
        kid[t][0] = pick;
        kid[t][1] = count;
        kid[where[pick] >> 1][where[pick] & 1u] = 4u + t;
        where[pick] = 2u * t;
        where[count] = 2u * t + 1u;
        count++;
    }
    if (arity == 4u) {
        for (uint32_t o = 0; o < 8u; o++) {
            uint32_t stk[5], sp = 0, j = 0, bits = 0;
            stk[sp++] = 4u;
            while (sp) {
                uint32_t e = stk[--sp];
                if (e < 4u) {
                    bits |= e << (2u * j++);
                    continue;
                }
                uint32_t t = e - 4u, neg = (o >> axis[t]) & 1u;
                stk[sp++] = kid[t][neg ^ 1u];
                stk[sp++] = kid[t][neg];
            }
            order[o] = (uint8_t)bits;
        }
    }
    return count;
}

static void put_box(uint8_t *p, const rt_bvhb_box *b)
{
    for (int a = 0; a < 3; a++) {
        rt_put_le32(p + 4 * a, fbits(b->lo[a]));
        rt_put_le32(p + 12 + 4 * a, fbits(b->hi[a]));
    }
}

static void put_node(const rt_bvhb_encoder *e, uint32_t index, const rt_bvhb_frame *f,
                     uint32_t parent, uint32_t axis, const uint8_t order[8])
{
    uint32_t n = e->arity;
    uint8_t *p = e->image + RT_BVH_HEADER_BYTES + (size_t)index * RT_BVH_NODE_BYTES(n);
    rt_bvhb_box empty;
    box_clear(&empty);
    for (uint32_t k = 0; k < n; k++) {
        put_box(p + RT_BVH_BOX_OFF(n, k), k < f->count ? src_box(e->nodes, f->src[k]) : &empty);
        rt_put_le32(p + RT_BVH_REF_OFF(n, k), 0);   /* set when the walk reaches it */
    }
    rt_put_le32(p + RT_BVH_PARENT_OFF(n), parent);
    rt_put_le32(p + RT_BVH_META_OFF(n), f->count | axis << 4);
    if (n == 4u)
        for (int o = 0; o < 8; o++)
            p[RT_BVH4_ORDER_OFF + o] = order[o];
}

static void put_ref(const rt_bvhb_encoder *e, uint32_t index, uint32_t slot, uint32_t ref)
{
    uint32_t n = e->arity;
    rt_put_le32(e->image + RT_BVH_HEADER_BYTES + (size_t)index * RT_BVH_NODE_BYTES(n) +
                RT_BVH_REF_OFF(n, slot), ref);
}

static void put_records(const rt_bvhb_encoder *e, uint32_t rec, uint32_t first, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++) {
        uint8_t *p = e->image + e->tri_offset + (size_t)(rec + i) * RT_BVH_TRI_BYTES;
        uint32_t idx = e->prims[first + i].idx;
        const float *v = e->tris + (size_t)idx * 9u;
        for (int j = 0; j < 9; j++)
            rt_put_le32(p + 4 * j, fbits(v[j]));
        rt_put_le32(p + 36, idx);
        rt_put_le32(p + 40, 0);
        rt_put_le32(p + 44, 0);
    }
}

/* Depth-first walk of the image tree (slots in order): numbers the nodes in
 * preorder and the records in leaf order. write = 0 only counts. Returns
 * the node count, RT_BVHB_NONE if the depth bound was broken (a bug). */
static uint32_t encode(rt_bvhb_encoder *e, int write)
{
    rt_bvhb_frame *fr = e->frames;
    uint8_t order[8];
    uint32_t nodes = 1, rec = 0, sp = 1;
    e->leaves = 0;
    e->depth = 1;
    e->leaf_tris_max = 0;
    e->node_area.sum = e->node_area.comp = 0.0f;
    e->leaf_area.sum = e->leaf_area.comp = 0.0f;

    fr[0].node = 0;
    fr[0].level = 0;
    fr[0].next = 0;
    fr[0].count = collapse(e->nodes, 0, e->arity, fr[0].src, order);
    if (write)
        put_node(e, 0, &fr[0], RT_BVH_NO_PARENT, RT_BVH_META_AXIS(e->nodes[0].meta), order);

    while (sp) {
        rt_bvhb_frame *f = &fr[sp - 1u];
        if (f->next == f->count) {
            sp--;
            continue;
        }
        uint32_t k = f->next++;
        uint32_t ref = src_ref(e->nodes, f->src[k]);
        float area = box_half_area(src_box(e->nodes, f->src[k]));
        if (rt_bvh_ref_is_leaf(ref)) {
            uint32_t cnt = rt_bvh_ref_count(ref);
            if (write) {
                put_records(e, rec, rt_bvh_ref_first(ref), cnt);
                put_ref(e, f->node, k, rt_bvh_leaf_ref(rec, cnt));
                ksum_add(&e->leaf_area, area * (float)cnt);
            }
            rec += cnt;
            e->leaves++;
            if (cnt > e->leaf_tris_max)
                e->leaf_tris_max = cnt;
            continue;
        }
        if (sp >= RT_BVHB_STACK || f->level + 1u >= RT_BVH_MAX_DEPTH)
            return RT_BVHB_NONE;
        rt_bvhb_frame *g = &fr[sp++];
        g->node = nodes++;
        g->level = f->level + 1u;
        g->next = 0;
        g->count = collapse(e->nodes, ref, e->arity, g->src, order);
        if (g->level + 1u > e->depth)
            e->depth = g->level + 1u;
        if (write) {
            put_ref(e, f->node, k, g->node);
            put_node(e, g->node, g, f->node, RT_BVH_META_AXIS(e->nodes[ref].meta), order);
            ksum_add(&e->node_area, area);
        }
    }
    return nodes;
}

/* ---- the build ---- */

static void clear_stats(rt_bvh_build_stats *st)
{
    st->node_count = st->leaf_count = st->tri_count = st->depth = 0;
    st->image_bytes = 0;
    st->sah_cost = 0.0f;
    st->binary_nodes = st->median_splits = st->leaf_tris_max = 0;
}

static int cfg_ok(const rt_bvh_build_cfg *c)
{
    return (c->arity == 2u || c->arity == 4u) &&
           c->bins >= RT_BVH_BUILD_BINS_MIN && c->bins <= RT_BVH_BUILD_BINS_MAX &&
           c->leaf_max >= 1u && c->leaf_max <= RT_BVH_LEAF_MAX &&
           c->max_depth <= RT_BVH_MAX_DEPTH &&
           finite_nonneg(c->trav_cost) && finite_nonneg(c->isect_cost);
}

int rt_bvh_build(const float *tris, uint32_t n, const rt_bvh_build_cfg *c,
                 void *scratch, size_t scratch_bytes,
                 uint8_t *image, size_t image_cap, rt_bvh_build_stats *st)
{
    if (st)
        clear_stats(st);
    if (!c)
        return RT_BVH_ERR_ARG;
    uint32_t max_depth = c->max_depth ? c->max_depth : RT_BVH_MAX_DEPTH;
    if (!cfg_ok(c))
        return RT_BVH_ERR_CONFIG;
    if (n == 0)
        return RT_BVH_ERR_NO_TRIS;
    if (!tris)
        return RT_BVH_ERR_ARG;
    if (n > RT_BVH_BUILD_TRIS_MAX || image_max64(n, c) > 0xffffffffu)
        return RT_BVH_ERR_TOO_MANY_TRIS;
    if (ceil_log2(n) > max_depth)
        return RT_BVH_ERR_CONFIG;
    if (!scratch || scratch_bytes64(n) > scratch_bytes)
        return RT_BVH_ERR_SCRATCH;
    if (!image || image_bytes64(1, n, c->arity) > image_cap)
        return RT_BVH_ERR_IMAGE;

    uintptr_t base = ((uintptr_t)scratch + 15u) & ~(uintptr_t)15u;
    rt_bvhb_builder b;
    b.cfg = c;
    b.max_depth = max_depth;
    b.w = (rt_bvhb_work *)base;
    b.prims = (rt_bvhb_prim *)(base + sizeof(rt_bvhb_work));
    b.nodes = (rt_bvhb_node *)(base + sizeof(rt_bvhb_work) + (size_t)n * sizeof(rt_bvhb_prim));
    b.node_count = 0;
    b.median_splits = 0;
    for (uint32_t a = 0; a < 3; a++)
        for (uint32_t k = 0; k < RT_BVH_BUILD_BINS_MAX; k++)
            bin_clear(&b.w->bins[a][k]);

    /* The root item: the whole scene. */
    rt_bvhb_item *root = &b.w->stack[0];
    rt_bvhb_box scene;
    box_clear(&root->box);
    box_clear(&root->cbox);
    for (uint32_t i = 0; i < n; i++) {
        const float *v = tris + (size_t)i * 9u;
        rt_bvhb_prim *p = &b.prims[i];
        for (int j = 0; j < 9; j++)
            if (is_nonfinite(v[j]))
                return RT_BVH_ERR_BAD_COORD;
        for (int a = 0; a < 3; a++) {
            p->lo[a] = fmin2(fmin2(v[a], v[3 + a]), v[6 + a]);
            p->hi[a] = fmax2(fmax2(v[a], v[3 + a]), v[6 + a]);
        }
        p->idx = i;
        grow_sides(&root->box, &root->cbox, p);
    }
    box_copy(&scene, &root->box);
    root->lo = 0;
    root->hi = n;
    root->parent = RT_BVHB_NONE;
    root->slot = 0;
    root->level = 0;
    int rc = build_binary(&b);
    if (rc != RT_BVH_BUILD_OK)
        return rc;

    rt_bvhb_encoder e;
    e.nodes = b.nodes;
    e.prims = b.prims;
    e.tris = tris;
    e.arity = c->arity;
    e.frames = b.w->frames;
    e.image = image;
    uint32_t node_count = c->arity == 2u ? b.node_count : encode(&e, 0);
    if (node_count == RT_BVHB_NONE)
        return RT_BVH_ERR_INTERNAL;
    uint64_t total = image_bytes64(node_count, n, c->arity);
    if (total > image_cap)
        return RT_BVH_ERR_IMAGE;
    uint32_t tri_offset = (uint32_t)align16(RT_BVH_HEADER_BYTES +
                                            (uint64_t)node_count * RT_BVH_NODE_BYTES(c->arity));
    e.tri_offset = tri_offset;
    if (encode(&e, 1) != node_count)
        return RT_BVH_ERR_INTERNAL;

    uint32_t hdr[16];
    hdr[0] = RT_BVH_MAGIC;
    hdr[1] = RT_BVH_VERSION;
    hdr[2] = c->arity;
    hdr[3] = node_count;
    hdr[4] = n;
    hdr[5] = RT_BVH_HEADER_BYTES;
    hdr[6] = tri_offset;
    hdr[7] = (uint32_t)total;
    hdr[8] = e.depth;
    for (int a = 0; a < 3; a++) {
        hdr[9 + a] = fbits(scene.lo[a]);
        hdr[12 + a] = fbits(scene.hi[a]);
    }
    hdr[15] = 0;
    for (int i = 0; i < 16; i++)
        rt_put_le32(image + 4 * i, hdr[i]);

    if (st) {
        float root_area = box_half_area(&scene);
        st->node_count = node_count;
        st->leaf_count = e.leaves;
        st->tri_count = n;
        st->depth = e.depth;
        st->image_bytes = (uint32_t)total;
        /* The root's own visit counts too: its area ratio is 1. */
        if (root_area > 0.0f && root_area < pos_inf())
            st->sah_cost = (c->trav_cost * (e.node_area.sum + root_area) +
                            c->isect_cost * e.leaf_area.sum) / root_area;
        st->binary_nodes = b.node_count;
        st->median_splits = b.median_splits;
        st->leaf_tris_max = e.leaf_tris_max;
    }
    return RT_BVH_BUILD_OK;
}

/* ---- validator ---- */

typedef struct {
    char *buf;
    size_t cap, len;
} rt_bvhb_msg;

static void msg_str(rt_bvhb_msg *m, const char *s)
{
    while (*s && m->len + 1u < m->cap)
        m->buf[m->len++] = *s++;
    if (m->cap)
        m->buf[m->len] = 0;
}

static void msg_u32(rt_bvhb_msg *m, uint32_t v)
{
    char d[11];
    int n = 0;
    do {
        d[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    char s[12];
    for (int i = 0; i < n; i++)
        s[i] = d[n - 1 - i];
    s[n] = 0;
    msg_str(m, s);
}

/* "node <node> slot <slot>: <what>", either number left out when NONE. */
static int fail_at(rt_bvhb_msg *m, uint32_t node, uint32_t slot, const char *what)
{
    if (node != RT_BVHB_NONE) {
        msg_str(m, "node ");
        msg_u32(m, node);
        if (slot != RT_BVHB_NONE) {
            msg_str(m, " slot ");
            msg_u32(m, slot);
        }
        msg_str(m, ": ");
    }
    msg_str(m, what);
    return RT_BVH_ERR_INVALID;
}

static void get_box(const uint8_t *p, float lo[3], float hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = bitsf(rt_le32(p + 4 * a));
        hi[a] = bitsf(rt_le32(p + 12 + 4 * a));
    }
}

/* inner inside outer; false for any NaN. */
static int box_inside(const float ilo[3], const float ihi[3], const float olo[3], const float ohi[3])
{
    for (int a = 0; a < 3; a++)
        if (!(ilo[a] >= olo[a] && ihi[a] <= ohi[a] && ilo[a] <= ihi[a]))
            return 0;
    return 1;
}

typedef struct {
    uint32_t node, level, next, count;
    uint32_t box_off;   /* the box this node's children must lie in */
} rt_bvhb_vframe;

static int check_node(rt_bvhb_msg *m, const uint8_t *img, uint32_t node_off, uint32_t arity,
                      uint32_t v, uint32_t parent, uint32_t box_off, uint32_t *count_out)
{
    const uint8_t *p = img + node_off + (size_t)v * RT_BVH_NODE_BYTES(arity);
    uint32_t meta = rt_le32(p + RT_BVH_META_OFF(arity));
    uint32_t count = RT_BVH_META_COUNT(meta);
    float olo[3], ohi[3], lo[3], hi[3];
    if (count < 1u || count > arity)
        return fail_at(m, v, RT_BVHB_NONE, "child count out of range");
    if ((meta & ~0x37u) != 0 || RT_BVH_META_AXIS(meta) > 2u)
        return fail_at(m, v, RT_BVHB_NONE, "meta reserved bits or axis");
    if (rt_le32(p + RT_BVH_PARENT_OFF(arity)) != parent)
        return fail_at(m, v, RT_BVHB_NONE, "parent field is not the referencing node");
    get_box(img + box_off, olo, ohi);
    for (uint32_t k = 0; k < arity; k++) {
        get_box(p + RT_BVH_BOX_OFF(arity, k), lo, hi);
        if (k < count) {
            if (!box_inside(lo, hi, olo, ohi))
                return fail_at(m, v, k, "box not ordered or not inside the parent's box");
            continue;
        }
        for (int a = 0; a < 3; a++)
            if (fbits(lo[a]) != 0x7f800000u || fbits(hi[a]) != 0xff800000u)
                return fail_at(m, v, k, "unused slot box is not empty (+inf, -inf)");
        if (rt_le32(p + RT_BVH_REF_OFF(arity, k)) != 0)
            return fail_at(m, v, k, "unused slot reference is not 0");
    }
    if (arity == 4u) {
        for (uint32_t o = 0; o < 8u; o++) {
            uint32_t ob = p[RT_BVH4_ORDER_OFF + o], seen = 0;
            for (uint32_t j = 0; j < count; j++)
                seen |= 1u << ((ob >> (2u * j)) & 3u);
            if (seen != (1u << count) - 1u || (count < 4u && (ob >> (2u * count)) != 0))
                return fail_at(m, v, RT_BVHB_NONE, "an order byte is not a permutation of the children");
        }
    }
    *count_out = count;
    return 0;
}

int rt_bvh_validate(const uint8_t *img, size_t bytes, char *msg, size_t msg_len)
{
    rt_bvhb_msg m;
    m.buf = msg;
    m.cap = msg ? msg_len : 0;
    m.len = 0;
    if (m.cap)
        msg[0] = 0;
    if (!img || bytes < RT_BVH_HEADER_BYTES)
        return fail_at(&m, RT_BVHB_NONE, 0, "image shorter than the header");

    uint32_t arity = rt_le32(img + 8), node_count = rt_le32(img + 12), tri_count = rt_le32(img + 16);
    uint32_t node_off = rt_le32(img + 20), tri_off = rt_le32(img + 24);
    uint32_t total = rt_le32(img + 28), depth = rt_le32(img + 32);
    if (rt_le32(img) != RT_BVH_MAGIC || rt_le32(img + 4) != RT_BVH_VERSION)
        return fail_at(&m, RT_BVHB_NONE, 0, "header: bad magic or version");
    if (arity != 2u && arity != 4u)
        return fail_at(&m, RT_BVHB_NONE, 0, "header: arity is not 2 or 4");
    if (node_count == 0 || tri_count == 0 || tri_count > RT_BVH_BUILD_TRIS_MAX)
        return fail_at(&m, RT_BVHB_NONE, 0, "header: node or triangle count out of range");
    if (depth < 1u || depth > RT_BVH_MAX_DEPTH)
        return fail_at(&m, RT_BVHB_NONE, 0, "header: depth out of range");
    if (rt_le32(img + 60) != 0)
        return fail_at(&m, RT_BVHB_NONE, 0, "header: reserved word is not 0");
    uint64_t node_end = (uint64_t)node_off + (uint64_t)node_count * RT_BVH_NODE_BYTES(arity);
    uint64_t tri_end = (uint64_t)tri_off + (uint64_t)tri_count * RT_BVH_TRI_BYTES;
    if (total > bytes || (node_off & 3u) || (tri_off & 3u) ||
        node_off < RT_BVH_HEADER_BYTES || tri_off < RT_BVH_HEADER_BYTES ||
        node_end > total || tri_end > total || (node_off < tri_end && tri_off < node_end))
        return fail_at(&m, RT_BVHB_NONE, 0, "header: node and triangle regions do not fit the image");
    {
        float lo[3], hi[3];
        get_box(img + 36, lo, hi);
        if (!box_inside(lo, hi, lo, hi))
            return fail_at(&m, RT_BVHB_NONE, 0, "header: bounds not ordered");
    }

    rt_bvhb_vframe fr[RT_BVHB_STACK];
    uint32_t sp = 1, next_node = 1, next_rec = 0, levels = 1, count = 0;
    int rc = check_node(&m, img, node_off, arity, 0, RT_BVH_NO_PARENT, 36, &count);
    if (rc)
        return rc;
    fr[0].node = 0;
    fr[0].level = 0;
    fr[0].next = 0;
    fr[0].count = count;
    fr[0].box_off = 36;
    while (sp) {
        rt_bvhb_vframe *f = &fr[sp - 1u];
        if (f->next == f->count) {
            sp--;
            continue;
        }
        uint32_t k = f->next++;
        uint32_t p_off = node_off + f->node * RT_BVH_NODE_BYTES(arity);
        uint32_t ref = rt_le32(img + p_off + RT_BVH_REF_OFF(arity, k));
        uint32_t box_off = p_off + RT_BVH_BOX_OFF(arity, k);
        if (rt_bvh_ref_is_leaf(ref)) {
            uint32_t first = rt_bvh_ref_first(ref), cnt = rt_bvh_ref_count(ref);
            float lo[3], hi[3];
            if (first != next_rec)
                return fail_at(&m, f->node, k, "leaf records not in depth-first leaf order "
                                               "(shared, overlapping or skipped records)");
            if ((uint64_t)first + cnt > tri_count)
                return fail_at(&m, f->node, k, "leaf records past tri_count");
            get_box(img + box_off, lo, hi);
            for (uint32_t i = 0; i < cnt; i++) {
                const uint8_t *r = img + tri_off + (size_t)(first + i) * RT_BVH_TRI_BYTES;
                for (int vtx = 0; vtx < 3; vtx++) {
                    float pt[3];
                    for (int a = 0; a < 3; a++)
                        pt[a] = bitsf(rt_le32(r + 12 * vtx + 4 * a));
                    if (!box_inside(pt, pt, lo, hi))
                        return fail_at(&m, f->node, k, "leaf box does not contain a vertex");
                }
                if (rt_le32(r + 36) >= tri_count || rt_le32(r + 40) || rt_le32(r + 44))
                    return fail_at(&m, f->node, k, "record index out of range or reserved words not 0");
            }
            next_rec += cnt;
            continue;
        }
        uint32_t child = rt_bvh_ref_node(ref);
        if (child >= node_count)
            return fail_at(&m, f->node, k, "child node index out of range");
        if (child != next_node)
            return fail_at(&m, f->node, k, "child is not the next node in depth-first preorder "
                                           "(cycle, sharing or reordering)");
        if (f->level + 1u >= RT_BVH_MAX_DEPTH)
            return fail_at(&m, f->node, k, "deeper than RT_BVH_MAX_DEPTH levels");
        rc = check_node(&m, img, node_off, arity, child, f->node, box_off, &count);
        if (rc)
            return rc;
        next_node++;
        rt_bvhb_vframe *g = &fr[sp++];
        g->node = child;
        g->level = f->level + 1u;
        g->next = 0;
        g->count = count;
        g->box_off = box_off;
        if (g->level + 1u > levels)
            levels = g->level + 1u;
    }
    if (next_node != node_count)
        return fail_at(&m, RT_BVHB_NONE, 0, "nodes not reached from the root");
    if (next_rec != tri_count)
        return fail_at(&m, RT_BVHB_NONE, 0, "triangle records not in any leaf");
    if (levels != depth)
        return fail_at(&m, RT_BVHB_NONE, 0, "header depth differs from the tree's");
    return 0;
}
