/*
 * C tests of the 3-D BEM's flow at host points and the rest of its bubble ABI:
 * undex_bem3d_bubble_refresh, _normal_derivative, _node_rates against the exact motion of a
 * spherical bubble; undex_bem3d_field (phi, velocity, dphi/dt, pressure in SI) against the
 * Rayleigh-Plesset pressure field p(r) = p_inf + rho (R^2 R'' + 2 R R'^2)/r - rho R^4 R'^2/(2 r^4)
 * and against the Rust value of the same set-up (tests/bem3d_field.rs, c_harness_reference_field);
 * undex_bem3d_panel_gradient against central differences of undex_bem3d_panel_influence; and the
 * statuses (NULL, lengths, overflowing sizes, overlaps, a point inside the bubble, a stale state),
 * with the outputs untouched on every failure.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

_Static_assert(sizeof(UndexField3dSample) == 6 * sizeof(double), "UndexField3dSample size");
_Static_assert(sizeof(UndexPanelGradient) == 18 * sizeof(double), "UndexPanelGradient size");

static const double PI = 3.14159265358979323846;
static const double SENTINEL = -7.25e-77;
/* tests/bem3d_field.rs, c_harness_reference_field, prints these */
#define FIELD3D_RUST_P0 2.40193667206846760e5
#define FIELD3D_RUST_P1 2.19048103328434256e5

/* A spherical bubble of radius R = 0.5 (nondimensional), phi = -0.1 on it (R' = 0.2), gas at
 * eps = 2, on a 320-triangle icosphere; SI scales rho = 1000 kg/m^3, p_inf = 1.5 bar,
 * p_v = 2340 Pa, R_max = 0.3 m. */
static void test_sphere_field(void) {
    const double r = 0.5, phi0 = -0.1, eps = 2.0, c[3] = {0, 0, 0};
    size_t nn, nt, wl, fl;
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 4, &nn, &nt));
    double *v = malloc(3 * nn * sizeof *v), *phi = malloc(nn * sizeof *phi);
    uint32_t *t = malloc(3 * nt * sizeof *t);
    CHECK_OK(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_ICOSAHEDRON, 4, r, c, v, nn, t, nt));
    CHECK_OK(undex_bem3d_bubble_workspace_len(nn, &wl));
    double *ws = malloc(wl * sizeof *ws);
    UndexBubble3dParams p;
    CHECK_OK(undex_bem3d_bubble_params_benchmark(eps, 1.4, 4.0 / 3.0 * PI * r * r * r, &p));
    UndexBubble3dState st;
    CHECK_OK(undex_bem3d_bubble_start(&p, t, nt, r, c, phi0, v, phi, nn, ws, wl, &st));
    CHECK_OK(undex_bem3d_bubble_refresh(&p, &st, t, nt, v, phi, nn, ws, wl));

    /* the motion on the surface: dphi/dn = R' = -phi0/R, |u| = R', Dphi/Dt = 1 + u^2/2 - p_g */
    double *q = malloc(nn * sizeof *q), *vel = malloc(3 * nn * sizeof *vel), *dp = malloc(nn * sizeof *dp);
    CHECK_OK(undex_bem3d_bubble_normal_derivative(&st, ws, wl, q, nn));
    CHECK_OK(undex_bem3d_bubble_node_rates(&st, ws, wl, vel, dp, nn));
    const double rd = -phi0 / r;
    double eq = 0.0, eu = 0.0, ed = 0.0;
    for (size_t i = 0; i < nn; i++) {
        const double u = sqrt(vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]);
        eq = fmax(eq, fabs(q[i] / rd - 1.0));
        eu = fmax(eu, fabs(u / rd - 1.0));
        ed = fmax(ed, fabs(dp[i] / (1.0 + 0.5 * u * u - eps) - 1.0));
    }
    printf("    surface: max |q/R' - 1| = %.3e, max ||u|/R' - 1| = %.3e, max Dphi/Dt rel. error = %.1e\n", eq, eu, ed);
    CHECK(eq < 1e-2 && eu < 1e-2 && ed < 1e-12);

    /* the field at two host points [m] */
    UndexBemScaling sc;
    sc.density = 1000.0, sc.p_inf = 1.5e5, sc.p_vapour = 2340.0, sc.length = 0.3;
    sc.pressure = sc.p_inf - sc.p_vapour;
    sc.velocity = sqrt(sc.pressure / sc.density);
    sc.time = sc.length / sc.velocity;
    const double pts[6] = {0.6 * 0.3, -0.3 * 0.3, 0.5 * 0.3, -1.0 * 0.3, 0.4 * 0.3, 0.2 * 0.3};
    CHECK_OK(undex_bem3d_field_workspace_len(nn, 2, &fl));
    CHECK(fl == wl + 7 * nn + 12); /* the stepping workspace, 7 n for the two boundary problems, 6 per point */
    double *fws = malloc(fl * sizeof *fws);
    UndexField3dSample out[2];
    CHECK_OK(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, pts, out, fws, fl));
    const double rs = r * sc.length, rds = rd * sc.velocity;
    const double rdds = (eps - 1.0 - 1.5 * rd * rd) / r * sc.velocity * sc.velocity / sc.length;
    const double rust[2] = {FIELD3D_RUST_P0, FIELD3D_RUST_P1};
    for (int k = 0; k < 2; k++) {
        const double *y = pts + 3 * k;
        const double d = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
        const double rp = sc.p_inf + sc.density * (rs * rs * rdds + 2.0 * rs * rds * rds) / d -
                          sc.density * pow(rs, 4) * rds * rds / (2.0 * pow(d, 4));
        printf("    point %d, r = %.3f m: p = %.6e Pa, Rayleigh-Plesset %.6e Pa (p - p_inf %+.3f %%), Rust %.6e Pa\n", k, d,
               out[k].pressure, rp, 100.0 * ((out[k].pressure - sc.p_inf) / (rp - sc.p_inf) - 1.0), rust[k]);
        /* flat-triangle error 0.63 % at 320 triangles (tests/bem3d_field.rs, order 2) */
        CHECK_CLOSE(out[k].pressure - sc.p_inf, rp - sc.p_inf, 1e-2);
        CHECK_CLOSE(out[k].pressure, rust[k], 1e-9);
        /* Bernoulli from the sample's own fields (no gravity) */
        const double *u = out[k].velocity;
        const double bern = sc.p_inf - sc.density * (out[k].phi_t + 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
        CHECK_CLOSE(out[k].pressure, bern, 1e-12);
        /* the velocity is radial, R^2 R'/r^2 */
        const double ur = (u[0] * y[0] + u[1] * y[1] + u[2] * y[2]) / d;
        CHECK_CLOSE(ur, rs * rs * rds / (d * d), 1e-2);
        CHECK_CLOSE(out[k].phi, -rs * rs * rds / d, 1e-2);
    }

    /* statuses: nothing written on failure */
    UndexField3dSample keep[2];
    for (int k = 0; k < 2; k++) {
        out[k].phi = out[k].phi_t = out[k].pressure = SENTINEL;
        out[k].velocity[0] = out[k].velocity[1] = out[k].velocity[2] = SENTINEL;
    }
    memcpy(keep, out, sizeof out);
    const double inside[6] = {0.6 * 0.3, -0.3 * 0.3, 0.5 * 0.3, 0.01, 0.02, -0.03};
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, inside, out, fws, fl), UNDEX_STATUS_OUT_OF_RANGE);
    const double nonfinite[6] = {0.6 * 0.3, NAN, 0.5 * 0.3, 1, 1, 1};
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, nonfinite, out, fws, fl), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, pts, out, fws, fl - 1),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_STATUS(undex_bem3d_field(NULL, &sc, t, nt, v, phi, nn, 2, pts, out, fws, fl), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 0, pts, out, fws, fl), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, pts, (UndexField3dSample *)fws, fws, fl),
                 UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, 2, pts, out, (double *)pts, fl), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_field(&p, &sc, t, nt, v, phi, nn, SIZE_MAX / 2, pts, out, fws, fl),
                 UNDEX_STATUS_OUT_OF_RANGE);
    UndexBemScaling bad_sc = sc;
    bad_sc.velocity *= 1.1;
    CHECK_STATUS(undex_bem3d_field(&p, &bad_sc, t, nt, v, phi, nn, 2, pts, out, fws, fl),
                 UNDEX_STATUS_INVALID_PARAMETER);
    UndexBubble3dParams wall = p;
    wall.has_wall = 1; /* the plane z = 0 through the bubble */
    CHECK_STATUS(undex_bem3d_field(&wall, &sc, t, nt, v, phi, nn, 2, pts, out, fws, fl), UNDEX_STATUS_FILM_CLOSED);
    CHECK(memcmp(keep, out, sizeof out) == 0);
    size_t big;
    CHECK_STATUS(undex_bem3d_field_workspace_len(SIZE_MAX / 2, 2, &big), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_field_workspace_len(nn, 0, &big), UNDEX_STATUS_OUT_OF_RANGE);

    /* getters: a stale state, wrong counts, overlaps, a short workspace */
    double *q2 = malloc(nn * sizeof *q2);
    for (size_t i = 0; i < nn; i++) q2[i] = SENTINEL;
    UndexBubble3dState stale = st;
    stale.velocity_valid = 0;
    CHECK_STATUS(undex_bem3d_bubble_normal_derivative(&stale, ws, wl, q2, nn), UNDEX_STATUS_INVALID_STATE);
    CHECK_STATUS(undex_bem3d_bubble_normal_derivative(&st, ws, wl, q2, nn - 1), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_bubble_normal_derivative(&st, ws, wl - 1, q2, nn), UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_STATUS(undex_bem3d_bubble_normal_derivative(&st, ws, wl, ws + 5, nn), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_node_rates(&st, ws, wl, vel, vel + 1, nn), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_node_rates(&st, ws, wl, NULL, dp, nn), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_bubble_node_rates(&st, ws, wl, vel, dp, SIZE_MAX / 2), UNDEX_STATUS_OUT_OF_RANGE);
    for (size_t i = 0; i < nn; i++) CHECK(q2[i] == SENTINEL);
    /* refresh: a failure leaves the state as it was */
    const UndexBubble3dState st0 = st;
    CHECK_STATUS(undex_bem3d_bubble_refresh(&wall, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_FILM_CLOSED);
    CHECK_STATUS(undex_bem3d_bubble_refresh(&p, &st, t, nt, v, phi, nn - 1, ws, wl), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_bubble_refresh(&p, &st, t, nt, v, phi, nn, (double *)v, wl), UNDEX_STATUS_OVERLAP);
    CHECK(memcmp(&st, &st0, sizeof st) == 0);
    CHECK_OK(undex_bem3d_bubble_normal_derivative(&st, ws, wl, q2, nn));
    CHECK(memcmp(q, q2, nn * sizeof *q) == 0);
    free(q2), free(q), free(vel), free(dp), free(fws);
    free(v), free(phi), free(t), free(ws);
}

/* The panel gradients against central differences of the panel integrals, at 1 % of the panel
 * size above it and a few sizes away. */
static void test_panel_gradient(void) {
    const double a[9] = {0.1, -0.2, 0.05, 1.1, 0.1, -0.1, 0.3, 0.9, 0.2};
    const double xs[2][3] = {{0.5, 0.27, 0.05}, {2.5, -1.9, 3.1}};
    UndexBem3dRules exact = {1e300, 1e300};
    for (int k = 0; k < 2; k++) {
        UndexPanelInfluence f, fp, fm;
        UndexPanelGradient g;
        CHECK_OK(undex_bem3d_panel_gradient(xs[k], a, &f, &g));
        CHECK_OK(undex_bem3d_panel_influence(xs[k], a, 0, &exact, &fp));
        CHECK_CLOSE(f.slp[1], fp.slp[1], 1e-12);
        const double h = 1e-6;
        double err = 0.0, mag = 0.0;
        for (int d = 0; d < 3; d++) {
            double xp[3] = {xs[k][0], xs[k][1], xs[k][2]}, xm[3] = {xs[k][0], xs[k][1], xs[k][2]};
            xp[d] += h, xm[d] -= h;
            CHECK_OK(undex_bem3d_panel_influence(xp, a, 0, &exact, &fp));
            CHECK_OK(undex_bem3d_panel_influence(xm, a, 0, &exact, &fm));
            for (int j = 0; j < 3; j++) {
                const double ds = (fp.slp[j] - fm.slp[j]) / (2 * h), dd = (fp.dlp[j] - fm.dlp[j]) / (2 * h);
                err = fmax(err, fmax(fabs(g.slp[j][d] - ds) / fmax(fabs(ds), 1e-3), fabs(g.dlp[j][d] - dd) / fmax(fabs(dd), 1e-3)));
                mag = fmax(mag, fabs(dd));
            }
        }
        printf("    point %d: max gradient error against central differences %.2e (|grad D| up to %.3g)\n", k, err, mag);
        CHECK(err < 1e-5);
    }
    UndexPanelInfluence f;
    UndexPanelGradient g;
    g.slp[0][0] = SENTINEL;
    CHECK_STATUS(undex_bem3d_panel_gradient(a, a, &f, &g), UNDEX_STATUS_NON_FINITE); /* a vertex */
    CHECK_STATUS(undex_bem3d_panel_gradient(xs[0], a, &f, (UndexPanelGradient *)&f), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_panel_gradient(NULL, a, &f, &g), UNDEX_STATUS_NULL_POINTER);
    CHECK(g.slp[0][0] == SENTINEL);
}

int main(void) {
    RUN(test_sphere_field);
    RUN(test_panel_gradient);
    return check_summary("test_bem3d_field");
}
