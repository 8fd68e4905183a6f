/*
 * C tests of the BEM ABI (undex_bem_*): a free-field cycle of a spherical gas bubble
 * (eps = 100, lambda = 1.4, physics.md §4) checked against a Rayleigh–Plesset integrator written
 * here in C, the jet-detector query, and the statuses for NULL pointers, bad lengths and bad
 * parameters. Self-contained (no shared harness needed).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "undex.h"

_Static_assert(sizeof(UndexBemParams) == 10 * sizeof(double) + 4 * sizeof(uint32_t), "UndexBemParams size");
_Static_assert(offsetof(UndexBemParams, has_wall) == 10 * sizeof(double), "UndexBemParams layout");
_Static_assert(sizeof(UndexBemDiagnostics) == 17 * sizeof(double), "UndexBemDiagnostics size");
_Static_assert(sizeof(UndexBubbleState) == sizeof(size_t) + sizeof(uint64_t) + 5 * sizeof(double) +
                                               sizeof(UndexBemDiagnostics) + 4 * sizeof(uint32_t),
               "UndexBubbleState size");
_Static_assert(sizeof(UndexSiBubbleParams) == 9 * sizeof(double) + 2 * sizeof(uint32_t), "UndexSiBubbleParams size");
_Static_assert(sizeof(UndexBemScaling) == 7 * sizeof(double), "UndexBemScaling size");

static int failures = 0;
#define EXPECT(cond)                                                                                  \
    do {                                                                                              \
        if (!(cond)) {                                                                                \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                   \
            failures++;                                                                               \
        }                                                                                             \
    } while (0)
#define EXPECT_STATUS(call, want)                                                                     \
    do {                                                                                              \
        UndexStatus got_ = (call);                                                                    \
        if (got_ != (want)) {                                                                         \
            fprintf(stderr, "%s:%d: %s returned %u, want %u\n", __FILE__, __LINE__, #call,             \
                    (unsigned)got_, (unsigned)(want));                                                \
            failures++;                                                                               \
        }                                                                                             \
    } while (0)

/* R R'' + 1.5 R'^2 = eps (R0/R)^(3 lambda) - 1 from rest at R0 (RK4): first period (time of the
 * first minimum of R). */
static double rp_period(double eps, double lambda, double r0) {
    double r = r0, v = 0.0, t = 0.0;
    const double dt = 1e-6;
    int past_max = 0;
#define RP_ACC(R, V) ((eps * pow(r0 / (R), 3.0 * lambda) - 1.0 - 1.5 * (V) * (V)) / (R))
    while (t < 5.0) {
        double k1r = v, k1v = RP_ACC(r, v);
        double k2r = v + 0.5 * dt * k1v, k2v = RP_ACC(r + 0.5 * dt * k1r, v + 0.5 * dt * k1v);
        double k3r = v + 0.5 * dt * k2v, k3v = RP_ACC(r + 0.5 * dt * k2r, v + 0.5 * dt * k2v);
        double k4r = v + dt * k3v, k4v = RP_ACC(r + dt * k3r, v + dt * k3v);
        double vn = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        r += dt / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        if (!past_max && v > 0.0 && vn <= 0.0) past_max = 1;
        if (past_max && v < 0.0 && vn >= 0.0) return t + dt * (-v) / (vn - v);
        v = vn;
        t += dt;
    }
#undef RP_ACC
    return NAN;
}

static void test_free_field_cycle(void) {
    const size_t n = 25;
    const double r0 = 0.16510;
    size_t len = 0;
    EXPECT_STATUS(undex_bem_workspace_len(n, &len), UNDEX_STATUS_OK);
    double *ws = calloc(len, sizeof *ws);
    double r[25], z[25], phi[25];
    UndexBemParams p;
    EXPECT_STATUS(undex_bem_params_benchmark(100.0, 1.4, r0, &p), UNDEX_STATUS_OK);
    p.dphi = 0.02;
    UndexBubbleState st;
    EXPECT_STATUS(undex_bem_init_sphere(&p, r0, 0.0, 0.0, n, r, z, phi, ws, len, &st), UNDEX_STATUS_OK);
    double prev2 = st.diag.r_eq, prev = st.diag.r_eq, tprev2 = 0.0, tprev = 0.0, period = NAN;
    double r_max = 0.0;
    int past_max = 0;
    while (st.t < 3.0) {
        UndexStatus s = undex_bem_step(&p, &st, n, r, z, phi, ws, len);
        EXPECT(s == UNDEX_STATUS_OK);
        if (s != UNDEX_STATUS_OK) break;
        UndexBemDiagnostics d;
        EXPECT_STATUS(undex_bem_diagnostics(&st, &d), UNDEX_STATUS_OK);
        if (d.r_eq > r_max) r_max = d.r_eq;
        if (!past_max && d.r_eq < prev) past_max = 1;
        if (past_max && prev <= prev2 && prev < d.r_eq) {
            /* parabola through the last three samples */
            const double t0 = tprev2, t1 = tprev, t2 = d.t, y0 = prev2, y1 = prev, y2 = d.r_eq;
            const double d1 = (y1 - y0) / (t1 - t0), d2 = (y2 - y1) / (t2 - t1);
            const double a = (d2 - d1) / (t2 - t0), b = d1 - a * (t0 + t1);
            period = -b / (2.0 * a);
            break;
        }
        prev2 = prev;
        tprev2 = tprev;
        prev = d.r_eq;
        tprev = d.t;
    }
    const double ref = rp_period(100.0, 1.4, r0);
    printf("    C: BEM (n = %zu) R_max = %.5f (RP 1), period = %.5f vs RP %.5f (rel. diff %.2e, %llu steps)\n", n,
           r_max, period, ref, fabs(period / ref - 1.0), (unsigned long long)st.steps);
    EXPECT(fabs(r_max - 1.0) < 5e-3);
    EXPECT(fabs(period / ref - 1.0) < 5e-3);
    uint32_t fired = 7;
    double t_jet = -1.0, speed = -1.0;
    int32_t dir = 7;
    EXPECT_STATUS(undex_bem_jet_status(&st, &fired, &t_jet, &speed, &dir), UNDEX_STATUS_OK);
    EXPECT(fired == 0); /* a spherical bubble forms no jet */
    /* node velocities of the current state: the top pole moves with dR/dt, purely along z */
    double ur[25], uz[25], dpdt[25];
    EXPECT_STATUS(undex_bem_node_velocities(&st, n, ws, len, ur, uz, dpdt), UNDEX_STATUS_OK);
    EXPECT(ur[0] == 0.0 && fabs(uz[0] - st.diag.w_top) < 1e-12);
    EXPECT_STATUS(undex_bem_node_velocities(&st, n, ws, len - 1, ur, uz, dpdt), UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    free(ws);
}

static void test_statuses(void) {
    const size_t n = 9;
    size_t len = 0;
    EXPECT_STATUS(undex_bem_workspace_len(n, NULL), UNDEX_STATUS_NULL_POINTER);
    EXPECT_STATUS(undex_bem_workspace_len(2, &len), UNDEX_STATUS_OUT_OF_RANGE);
    EXPECT_STATUS(undex_bem_workspace_len(n, &len), UNDEX_STATUS_OK);
    double *ws = calloc(len, sizeof *ws);
    double r[9], z[9], phi[9];
    UndexBemParams p;
    EXPECT_STATUS(undex_bem_params_benchmark(100.0, 1.0, 0.2, &p), UNDEX_STATUS_INVALID_PARAMETER);
    EXPECT_STATUS(undex_bem_params_benchmark(100.0, 1.4, -0.2, &p), UNDEX_STATUS_NON_POSITIVE);
    EXPECT_STATUS(undex_bem_params_benchmark(NAN, 1.4, 0.2, &p), UNDEX_STATUS_NON_FINITE);
    EXPECT_STATUS(undex_bem_params_benchmark(100.0, 1.4, 0.2, &p), UNDEX_STATUS_OK);
    UndexBubbleState st;
    EXPECT_STATUS(undex_bem_init_sphere(&p, 0.2, 0.0, 0.0, n, NULL, z, phi, ws, len, &st), UNDEX_STATUS_NULL_POINTER);
    EXPECT_STATUS(undex_bem_init_sphere(&p, 0.2, 0.0, 0.0, n, r, z, phi, ws, len - 1, &st),
                  UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    EXPECT_STATUS(undex_bem_init_sphere(&p, -1.0, 0.0, 0.0, n, r, z, phi, ws, len, &st), UNDEX_STATUS_NON_POSITIVE);
    EXPECT_STATUS(undex_bem_init_sphere(NULL, 0.2, 0.0, 0.0, n, r, z, phi, ws, len, &st), UNDEX_STATUS_NULL_POINTER);
    EXPECT_STATUS(undex_bem_init_sphere(&p, 0.2, 0.0, 0.0, n, r, z, phi, ws, len, &st), UNDEX_STATUS_OK);
    /* wrong node count for this state */
    EXPECT_STATUS(undex_bem_step(&p, &st, n - 1, r, z, phi, ws, len), UNDEX_STATUS_LENGTH_MISMATCH);
    EXPECT_STATUS(undex_bem_step(&p, NULL, n, r, z, phi, ws, len), UNDEX_STATUS_NULL_POINTER);
    UndexBemParams bad = p;
    bad.dphi = -1.0;
    EXPECT_STATUS(undex_bem_step(&bad, &st, n, r, z, phi, ws, len), UNDEX_STATUS_NON_POSITIVE);
    bad = p;
    bad.lambda = 0.5;
    EXPECT_STATUS(undex_bem_params_validate(&bad), UNDEX_STATUS_INVALID_PARAMETER);
    EXPECT_STATUS(undex_bem_step(&p, &st, n, r, z, phi, ws, len), UNDEX_STATUS_OK);
    /* a wall through the bubble: film closed */
    bad = p;
    bad.has_wall = 1;
    bad.wall_z = 0.0;
    EXPECT_STATUS(undex_bem_refresh(&bad, &st, n, r, z, phi, ws, len), UNDEX_STATUS_FILM_CLOSED);
    EXPECT_STATUS(undex_bem_diagnostics(NULL, NULL), UNDEX_STATUS_NULL_POINTER);
    EXPECT_STATUS(undex_bem_jet_status(&st, NULL, NULL, NULL, NULL), UNDEX_STATUS_NULL_POINTER);
    /* SI set-up: a non-positive density is refused */
    UndexSiBubbleParams si = {1000.0, 101325.0, 9.81, 1.0, 0.0, 0.0086, 1.3e9, 1.25, 0.19, 1, 0};
    UndexBemScaling sc;
    double r_init = 0.0;
    EXPECT_STATUS(undex_bem_setup_si(&si, &p, &sc, &r_init), UNDEX_STATUS_OK);
    printf("    C: SI set-up: R_max scale %.4f m, Delta p %.1f Pa, eps %.1f, delta %.4f, wall z %.4f\n", sc.length,
           sc.pressure, p.epsilon, p.delta, p.wall_z);
    EXPECT(sc.length > 0.25 && sc.length < 0.35 && p.has_wall == 1 && p.wall_z < 0.0);
    si.rho = 0.0;
    EXPECT_STATUS(undex_bem_setup_si(&si, &p, &sc, &r_init), UNDEX_STATUS_NON_POSITIVE);
    /* Dirichlet solve on the sphere: phi = 1 on a sphere of radius 0.2 -> dphi/dn = 1/R = 5 */
    size_t slen = 0;
    EXPECT_STATUS(undex_bem_solve_workspace_len(n, &slen), UNDEX_STATUS_OK);
    double *sws = calloc(slen, sizeof *sws);
    double one[9], q[9];
    EXPECT_STATUS(undex_bem_init_sphere(&p, 0.2, 0.0, 0.0, n, r, z, phi, ws, len, &st), UNDEX_STATUS_OK);
    for (size_t i = 0; i < n; i++) one[i] = 1.0;
    EXPECT_STATUS(undex_bem_solve_dirichlet(n, r, z, 0, 0.0, one, q, sws, slen), UNDEX_STATUS_OK);
    printf("    C: Dirichlet phi = 1 on R = 0.2: dphi/dn at the equator %.6f (exact 5)\n", q[n / 2]);
    EXPECT(fabs(q[n / 2] - 5.0) < 1e-3);
    EXPECT_STATUS(undex_bem_solve_dirichlet(n, r, z, 0, 0.0, one, q, sws, slen - 1), UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    free(sws);
    free(ws);
}

int main(void) {
    printf("test_bem: free-field cycle\n");
    test_free_field_cycle();
    printf("test_bem: statuses\n");
    test_statuses();
    printf("test_bem: %s (%d failed checks)\n", failures ? "FAILED" : "ok", failures);
    return failures ? 1 : 0;
}
