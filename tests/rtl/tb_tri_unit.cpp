// tb_tri_unit - rt_tri_unit against rt_tri_test(), bit for bit, on N cases
// drawn from every triangle family (points inside, random rays, edges,
// vertices, degenerate triangles, raw bit patterns).
#include <cstdio>

#include "Vrt_tri_unit.h"
#include "rt_isect.h"
#include "rt_testgen.h"
#include "tb_pipe.h"

struct TriCase {
    rt_ray_prep ray;
    rt_tri tri;
    rt_tri_result want;
};

int main(int argc, char **argv)
{
    const uint64_t n = tb_arg_count(argc, argv, 200000);
    rt_suite s;
    rt_suite_begin(&s, "rtl-tri-unit");
    rt_rng rng;
    rt_rng_seed(&rng, 0x7a1);
    Vrt_tri_unit m;
    uint64_t hits = 0;

    auto next = [&](uint64_t i, TriCase &c) {
        if (i >= n)
            return false;
        rt_ray ray;
        rt_gen_tri_case(&rng, i, &ray, &c.tri);
        c.ray = rt_ray_setup(&ray);
        c.want = rt_tri_test(&c.ray, &c.tri);
        hits += c.want.hit != 0;
        return true;
    };
    auto drive = [](Vrt_tri_unit &u, const TriCase &c) {
        for (int k = 0; k < 3; k++)
            u.org_i[k] = c.ray.org[k];
        u.kx_i = c.ray.kx;
        u.ky_i = c.ray.ky;
        u.kz_i = c.ray.kz;
        u.sx_i = c.ray.sx;
        u.sy_i = c.ray.sy;
        u.sz_i = c.ray.sz;
        u.tmin_i = c.ray.tmin;
        u.tmax_i = c.ray.tmax;
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                u.vert_i[j * 3 + k] = c.tri.v[j][k];
    };
    auto check = [](Vrt_tri_unit &u, const TriCase &c, rt_suite *st) {
        const rt_ray_prep &r = c.ray;
        const rt_tri &t = c.tri;
        bool same = u.hit_o == (unsigned)c.want.hit && u.t_o == c.want.t && u.u_o == c.want.u &&
                    u.v_o == c.want.v;
        rt_check(st, same,
                 "org %08x %08x %08x k %u%u%u s %08x %08x %08x t [%08x %08x] "
                 "v0 %08x %08x %08x v1 %08x %08x %08x v2 %08x %08x %08x: "
                 "rtl hit %u t %08x u %08x v %08x, model hit %d t %08x u %08x v %08x",
                 r.org[0], r.org[1], r.org[2], r.kx, r.ky, r.kz, r.sx, r.sy, r.sz, r.tmin, r.tmax,
                 t.v[0][0], t.v[0][1], t.v[0][2], t.v[1][0], t.v[1][1], t.v[1][2], t.v[2][0],
                 t.v[2][1], t.v[2][2], u.hit_o, u.t_o, u.u_o, u.v_o, c.want.hit, c.want.t,
                 c.want.u, c.want.v);
    };
    tb_run_pipe<Vrt_tri_unit, TriCase>(&s, m, 36, next, drive, check);
    std::printf("rtl-tri-unit: %llu triangle tests, %llu hits\n", (unsigned long long)n,
                (unsigned long long)hits);
    rt_check(&s, hits > n / 10 && hits < n - n / 10, "hit fraction out of the expected range");
    m.final();
    return rt_suite_end(&s);
}
