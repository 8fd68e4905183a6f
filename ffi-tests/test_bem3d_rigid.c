/* C harness of the 3-D bubble beside a rigid structure (undex::bem3d::rigid, issue 14) and of the
 * wall refinement through the C ABI: undex_bem3d_rigid_cache_len / _rigid_prepare,
 * undex_bem3d_bubble_rigid_workspace_len, _start_rigid, _refresh_rigid, _step_rigid,
 * _rigid_potential, undex_bem3d_refine_scratch_len, undex_bem3d_bubble_refine_at_wall.
 *
 * Oracle: a point source near a rigid sphere, Weiss's sphere theorem (Weiss 1944: image source
 * a/f at the inverse point a^2/f plus a uniform line sink -1/a per unit length from the centre to
 * it), as in tests/bem3d_rigid.rs: a "bubble" sphere about the source with the exact potential, the
 * rigid unit sphere with zero normal flow; q on the bubble and phi on the sphere against the exact
 * field. */
#include "check.h"
#include "undex.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double X0[3] = {0.5, -0.3, 1.6};

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Weiss field of the unit source at X0 beside the unit sphere: potential and gradient. */
static double weiss(const double *x, double *g) {
    const double f = sqrt(dot3(X0, X0)), b = 1.0 / f;
    double e[3], d[3], xb[3];
    for (int k = 0; k < 3; k++) e[k] = X0[k] / f, d[k] = x[k] - X0[k], xb[k] = x[k] - b * e[k];
    const double r = sqrt(dot3(d, d)), rb = sqrt(dot3(xb, xb)), r0 = sqrt(dot3(x, x)), z = dot3(x, e);
    const double m = 1.0 / f;
    double phi = 1.0 / r + m / rb, l;
    for (int k = 0; k < 3; k++) g[k] = -d[k] / (r * r * r) - m * xb[k] / (rb * rb * rb);
    if (z > 0.0) {
        const double u = r0 + z, w = rb + z - b;
        l = log(u / w);
        for (int k = 0; k < 3; k++) g[k] -= (x[k] / r0 + e[k]) / u - (xb[k] / rb + e[k]) / w;
    } else {
        const double u = rb + b - z, w = r0 - z;
        l = log(u / w);
        for (int k = 0; k < 3; k++) g[k] -= (xb[k] / rb - e[k]) / u - (x[k] / r0 - e[k]) / w;
    }
    return phi - l;
}

typedef struct {
    size_t nn, nt;
    double *v;
    uint32_t *t;
} Mesh;

static Mesh oct(size_t k, double r, const double *c) {
    Mesh s = {0, 0, NULL, NULL};
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_OCTAHEDRON, k, &s.nn, &s.nt));
    s.v = malloc(3 * s.nn * sizeof *s.v);
    s.t = malloc(3 * s.nt * sizeof *s.t);
    CHECK_OK(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_OCTAHEDRON, k, r, c, s.v, s.nn, s.t, s.nt));
    return s;
}

static double rel_rms(const double *a, const double *b, size_t n) {
    double e = 0, s = 0;
    for (size_t i = 0; i < n; i++) e += (a[i] - b[i]) * (a[i] - b[i]), s += b[i] * b[i];
    return sqrt(e / s);
}

/* Mixed solve through start_rigid + refresh_rigid with the Weiss data: relative rms errors. */
static void weiss_errors(size_t kb, size_t kr, double *eq, double *ep) {
    const double o[3] = {0, 0, 0};
    Mesh r = oct(kr, 1.0, o), b = oct(kb, 0.3, X0);
    UndexBubble3dParams p;
    CHECK_OK(undex_bem3d_bubble_params_benchmark(1.0, 1.4, 1.0, &p));
    size_t cl, wl;
    CHECK_OK(undex_bem3d_rigid_cache_len(r.nn, &cl));
    CHECK(cl == r.nn * r.nn + 4);
    double *cache = malloc(cl * sizeof *cache);
    CHECK_OK(undex_bem3d_rigid_prepare(&p, r.v, r.nn, r.t, r.nt, cache, cl));
    UndexRigid3d rig = {r.v, r.nn, r.t, r.nt, cache, cl};
    CHECK_OK(undex_bem3d_bubble_rigid_workspace_len(b.nn, r.nn, &wl));
    double *ws = malloc(wl * sizeof *ws), *phi = malloc(b.nn * sizeof *phi);
    UndexBubble3dState st;
    CHECK_OK(undex_bem3d_bubble_start_rigid(&p, &rig, b.t, b.nt, 0.3, X0, 0.0, b.v, phi, b.nn, ws, wl, &st));
    double *qx = malloc(b.nn * sizeof *qx), *q = malloc(b.nn * sizeof *q);
    double *px = malloc(r.nn * sizeof *px), *pr = malloc(r.nn * sizeof *pr);
    for (size_t i = 0; i < b.nn; i++) {
        double g[3], d[3];
        const double *x = b.v + 3 * i;
        phi[i] = weiss(x, g);
        for (int k = 0; k < 3; k++) d[k] = x[k] - X0[k];
        qx[i] = dot3(g, d) / sqrt(dot3(d, d));
    }
    for (size_t i = 0; i < r.nn; i++) {
        double g[3];
        px[i] = weiss(r.v + 3 * i, g);
    }
    CHECK_OK(undex_bem3d_bubble_refresh_rigid(&p, &rig, &st, b.t, b.nt, b.v, phi, b.nn, ws, wl));
    CHECK_OK(undex_bem3d_bubble_normal_derivative(&st, ws, wl, q, b.nn));
    CHECK_OK(undex_bem3d_bubble_rigid_potential(&st, ws, wl, b.nn, pr, r.nn));
    *eq = rel_rms(q, qx, b.nn);
    *ep = rel_rms(pr, px, r.nn);
    free(cache), free(ws), free(phi), free(qx), free(q), free(px), free(pr);
    free(r.v), free(r.t), free(b.v), free(b.t);
}

static void test_weiss_through_c(void) {
    double eq[2], ep[2];
    weiss_errors(2, 4, &eq[0], &ep[0]);
    weiss_errors(4, 8, &eq[1], &ep[1]);
    const double oq = log2(eq[0] / eq[1]), op = log2(ep[0] / ep[1]);
    printf("    Weiss through C (bubble 32 / 128, sphere 128 / 512 triangles): q %.3e %.3e (order %.2f), "
           "phi on the sphere %.3e %.3e (order %.2f)\n",
           eq[0], eq[1], oq, ep[0], ep[1], op);
    /* tests/bem3d_rigid.rs on the unscaled meshes: q 1.56e-1, 3.89e-2; phi 5.16e-2, 1.50e-2 */
    CHECK(eq[1] < 5e-2 && ep[1] < 2e-2);
    CHECK(oq > 1.8 && op > 1.6);
}

/* Statuses, all-or-nothing, a step, and the wall refinement. */
static void test_statuses_and_refinement(void) {
    const double o[3] = {0, 0, -3.0}, c0[3] = {0, 0, 0};
    Mesh r = oct(4, 1.0, o);
    UndexBubble3dParams p, pw;
    CHECK_OK(undex_bem3d_bubble_params_benchmark(100.0, 1.4, 4.0 / 3.0 * 3.14159265358979323846 * 0.1651 * 0.1651 * 0.1651, &p));
    pw = p;
    pw.has_wall = 1;
    pw.wall_point[2] = -5.0;
    size_t cl, wl, nn, nt;
    CHECK_OK(undex_bem3d_rigid_cache_len(r.nn, &cl));
    double *cache = malloc(cl * sizeof *cache);
    CHECK_STATUS(undex_bem3d_rigid_prepare(&p, r.v, r.nn, r.t, r.nt, cache, cl - 1), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_rigid_prepare(&p, r.v, r.nn, r.t, r.nt, r.v, cl), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_rigid_prepare(NULL, r.v, r.nn, r.t, r.nt, cache, cl), UNDEX_STATUS_NULL_POINTER);
    CHECK_OK(undex_bem3d_rigid_prepare(&p, r.v, r.nn, r.t, r.nt, cache, cl));
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 2, &nn, &nt));
    /* capacity for one refinement pass */
    const size_t ncap = 4 * nn, tcap = 4 * nt;
    double *v = malloc(3 * ncap * sizeof *v), *phi = malloc(ncap * sizeof *phi);
    uint32_t *t = malloc(3 * tcap * sizeof *t);
    CHECK_OK(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_ICOSAHEDRON, 2, 0.1651, c0, v, nn, t, nt));
    CHECK_OK(undex_bem3d_bubble_rigid_workspace_len(nn, r.nn, &wl));
    CHECK_STATUS(undex_bem3d_bubble_rigid_workspace_len(SIZE_MAX / 2, 2, &wl), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_OK(undex_bem3d_bubble_rigid_workspace_len(nn, r.nn, &wl));
    double *ws = malloc(wl * sizeof *ws);
    UndexRigid3d rig = {r.v, r.nn, r.t, r.nt, cache, cl};
    UndexBubble3dState st, st0;
    /* a cache prepared for another wall: refused */
    CHECK_STATUS(undex_bem3d_bubble_start_rigid(&pw, &rig, t, nt, 0.1651, c0, 0.0, v, phi, nn, ws, wl, &st),
                 UNDEX_STATUS_INVALID_STATE);
    CHECK_STATUS(undex_bem3d_bubble_start_rigid(&p, &rig, t, nt, 0.1651, c0, 0.0, v, phi, nn, ws, wl - 1, &st),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_OK(undex_bem3d_bubble_start_rigid(&p, &rig, t, nt, 0.1651, c0, 0.0, v, phi, nn, ws, wl, &st));
    for (int s = 0; s < 3; s++) CHECK_OK(undex_bem3d_bubble_step_rigid(&p, &rig, &st, t, nt, v, phi, nn, ws, wl));
    CHECK(st.steps == 3 && st.t > 0.0);
    double *v0 = malloc(3 * nn * sizeof *v0), *phi0 = malloc(nn * sizeof *phi0);
    memcpy(v0, v, 3 * nn * sizeof *v), memcpy(phi0, phi, nn * sizeof *phi), st0 = st;
    UndexRigid3d bad = rig;
    bad.cache_len = cl - 1;
    CHECK_STATUS(undex_bem3d_bubble_step_rigid(&p, &bad, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_LENGTH_MISMATCH);
    bad = rig;
    bad.cache = ws;
    CHECK_STATUS(undex_bem3d_bubble_step_rigid(&p, &bad, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_step_rigid(&p, &rig, &st, t, nt, v, phi, nn, ws, wl - 1),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK(memcmp(&st, &st0, sizeof st) == 0);
    CHECK(memcmp(v, v0, 3 * nn * sizeof *v) == 0 && memcmp(phi, phi0, nn * sizeof *phi) == 0);
    double *pr = malloc(r.nn * sizeof *pr);
    CHECK_STATUS(undex_bem3d_bubble_rigid_potential(&st, ws, wl, nn, pr, r.nn + 1), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_OK(undex_bem3d_bubble_rigid_potential(&st, ws, wl, nn, pr, r.nn));
    /* the structure sees the growing bubble's potential, negative and largest nearest to it */
    double pmin = 0.0;
    int all_negative = 1;
    for (size_t i = 0; i < r.nn; i++) {
        all_negative &= pr[i] < 0.0;
        pmin = fmin(pmin, pr[i]);
    }
    CHECK(all_negative);
    CHECK(pmin < 0.0);
    /* wall refinement: the bubble near the wall (refine everything larger than h_min) */
    UndexBubble3dParams pr2 = p;
    pr2.has_wall = 1;
    pr2.wall_point[2] = -0.3;
    UndexWallRefine wr = {0.05, 0.5};
    size_t sl, nt_out = 0;
    CHECK_OK(undex_bem3d_refine_scratch_len(nt, &sl));
    CHECK(sl == 3 * nt);
    uint64_t *keys = malloc(sl * sizeof *keys);
    uint32_t *mids = malloc(sl * sizeof *mids);
    st0 = st;
    memcpy(v0, v, 3 * nn * sizeof *v);
    /* too little capacity: WORKSPACE_TOO_SMALL, nothing written */
    CHECK_STATUS(undex_bem3d_bubble_refine_at_wall(&pr2, &wr, &st, v, phi, nn + 1, t, nt, nt + 1, keys, mids, sl,
                                                   &nt_out),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK(memcmp(&st, &st0, sizeof st) == 0 && nt_out == 0 && memcmp(v, v0, 3 * nn * sizeof *v) == 0);
    CHECK_STATUS(undex_bem3d_bubble_refine_at_wall(&pr2, &wr, &st, v, phi, ncap, t, nt, tcap, keys, mids, sl - 1,
                                                   &nt_out),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_STATUS(undex_bem3d_bubble_refine_at_wall(&pr2, &wr, &st, v, phi, ncap, t, nt, tcap, keys, (uint32_t *)keys,
                                                   sl, &nt_out),
                 UNDEX_STATUS_OVERLAP);
    CHECK_OK(undex_bem3d_bubble_refine_at_wall(&pr2, &wr, &st, v, phi, ncap, t, nt, tcap, keys, mids, sl, &nt_out));
    printf("    refinement next to the wall: %zu -> %zu nodes, %zu -> %zu triangles\n", nn, st.n_nodes, nt, nt_out);
    CHECK(st.n_nodes > nn && nt_out > nt && st.velocity_valid == 0);
    /* the refined surface is the old polyhedron: refresh with a workspace for the new count */
    size_t wl2;
    CHECK_OK(undex_bem3d_bubble_workspace_len(st.n_nodes, &wl2));
    double *ws2 = malloc(wl2 * sizeof *ws2);
    CHECK_OK(undex_bem3d_bubble_refresh(&pr2, &st, t, nt_out, v, phi, st.n_nodes, ws2, wl2));
    CHECK_CLOSE(st.diag.volume, st0.diag.volume, 1e-12);
    free(ws2), free(keys), free(mids), free(pr), free(v0), free(phi0);
    free(cache), free(ws), free(v), free(phi), free(t), free(r.v), free(r.t);
}

/* The field at host points and the load on the structure through C, Weiss set-up, unit scaling. */
static void test_field_and_load(void) {
    const double o[3] = {0, 0, 0};
    Mesh r = oct(8, 1.0, o), b = oct(4, 0.3, X0);
    UndexBubble3dParams p;
    CHECK_OK(undex_bem3d_bubble_params_benchmark(1.0, 1.4, 1.0, &p));
    UndexBemScaling sc;
    sc.density = 1.0, sc.p_inf = 1.0, sc.p_vapour = 0.0, sc.length = 1.0, sc.pressure = 1.0, sc.velocity = 1.0;
    sc.time = 1.0;
    size_t cl, fl, ll;
    CHECK_OK(undex_bem3d_rigid_cache_len(r.nn, &cl));
    double *cache = malloc(cl * sizeof *cache);
    CHECK_OK(undex_bem3d_rigid_prepare(&p, r.v, r.nn, r.t, r.nt, cache, cl));
    UndexRigid3d rig = {r.v, r.nn, r.t, r.nt, cache, cl};
    double *phi = malloc(b.nn * sizeof *phi), g[3];
    for (size_t i = 0; i < b.nn; i++) phi[i] = weiss(b.v + 3 * i, g);
    const double f = sqrt(dot3(X0, X0));
    const double pts[9] = {1.2 * X0[0] / f, 1.2 * X0[1] / f, 1.2 * X0[2] / f, -1.3, 0.2, -0.5, 0.1, 0.2, 0.3};
    CHECK_OK(undex_bem3d_field_rigid_workspace_len(b.nn, r.nn, 2, &fl));
    CHECK_OK(undex_bem3d_field_rigid_workspace_len(b.nn, r.nn, 0, &ll));
    CHECK(ll < fl);
    double *ws = malloc(fl * sizeof *ws);
    UndexField3dSample out[3];
    memset(out, 0, sizeof out);
    CHECK_OK(undex_bem3d_field_rigid(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, 2, pts, out, ws, fl));
    for (int k = 0; k < 2; k++) {
        const double ex = weiss(pts + 3 * k, g);
        /* tests/bem3d_rigid.rs at these meshes: at most 2.1e-2 over five points */
        CHECK_CLOSE(out[k].phi, ex, 2.5e-2);
    }
    /* a point inside the structure: refused, out untouched */
    UndexField3dSample keep[3];
    memcpy(keep, out, sizeof out);
    size_t fl3;
    CHECK_OK(undex_bem3d_field_rigid_workspace_len(b.nn, r.nn, 3, &fl3));
    double *ws3 = malloc(fl3 * sizeof *ws3);
    CHECK_STATUS(undex_bem3d_field_rigid(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, 3, pts, out, ws3, fl3),
                 UNDEX_STATUS_OUT_OF_RANGE);
    CHECK(memcmp(keep, out, sizeof out) == 0);
    CHECK_STATUS(undex_bem3d_field_rigid(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, 2, pts, out, ws, fl - 1),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    /* the load: surface velocity against the exact tangential gradient */
    double *vel = malloc(3 * r.nn * sizeof *vel), *pr = malloc(r.nn * sizeof *pr);
    CHECK_STATUS(undex_bem3d_rigid_load(&p, &sc, NULL, b.t, b.nt, b.v, phi, b.nn, vel, pr, r.nn, ws, ll),
                 UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_rigid_load(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, vel, pr, r.nn - 1, ws, ll),
                 UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_rigid_load(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, vel, vel, r.nn, ws, ll),
                 UNDEX_STATUS_OVERLAP);
    CHECK_OK(undex_bem3d_rigid_load(&p, &sc, &rig, b.t, b.nt, b.v, phi, b.nn, vel, pr, r.nn, ws, ll));
    double e2 = 0, s2 = 0;
    int finite = 1;
    for (size_t i = 0; i < r.nn; i++) {
        weiss(r.v + 3 * i, g);
        for (int k = 0; k < 3; k++) e2 += pow(vel[3 * i + k] - g[k], 2), s2 += g[k] * g[k];
        finite &= isfinite(pr[i]);
    }
    const double ev = sqrt(e2 / s2);
    printf("    load on the sphere (512 triangles): surface velocity error %.3e\n", ev);
    /* tests/bem3d_rigid.rs: 1.06e-1 at these meshes */
    CHECK(ev < 0.12 && finite);
    free(vel), free(pr), free(ws), free(ws3), free(phi), free(cache);
    free(r.v), free(r.t), free(b.v), free(b.t);
}

int main(void) {
    RUN(test_weiss_through_c);
    RUN(test_field_and_load);
    RUN(test_statuses_and_refinement);
    return check_summary("test_bem3d_rigid");
}
