/*
 * C tests of the 3-D BEM ABI (undex_bem3d_*): the panel integrals against a brute-force quadrature
 * written here and the exact solid angle of an octant face; a sphere mesh, its collocation matrices
 * assembled in two row blocks (bit-identical to one call), the free term, the exterior
 * Dirichlet -> Neumann problem of a point source against its exact normal derivative; and the
 * statuses for NULL pointers, bad lengths, size products that overflow, overlapping outputs, bad
 * meshes and non-finite inputs, with the outputs left untouched on every failure; the 3-D bubble
 * dynamics (undex_bem3d_bubble_*): a free bubble against a Rayleigh-Plesset integration written here
 * and against the Rust run of the same set-up, energy conservation, and the statuses of its calls.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

_Static_assert(sizeof(UndexBem3dRules) == 2 * sizeof(double), "UndexBem3dRules size");
_Static_assert(sizeof(UndexPanelInfluence) == 6 * sizeof(double), "UndexPanelInfluence size");

static const double PI = 3.14159265358979323846;
static const double SENTINEL = -7.25e-77;
/* The Rust run of test_bubble_dynamics's set-up (tests/bem3d_bubble.rs, c_harness_reference_run). */
#define BUBBLE3D_RUST_T 2.33878483415393745e-1
#define BUBBLE3D_RUST_VOLUME 1.28233610794917685e0

/* The octant face x + y + z = 1 seen from the origin: solid angle 4 pi / 8 (behind the normal),
 * single layer by a brute-force midpoint rule on a barycentric grid. */
static void test_panel_influence(void) {
    const double v[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double x[3] = {0, 0, 0};
    UndexBem3dRules rules;
    CHECK_OK(undex_bem3d_rules_default(&rules));
    UndexPanelInfluence f;
    CHECK_OK(undex_bem3d_panel_influence(x, v, 0, &rules, &f));
    for (int j = 0; j < 3; j++) {
        CHECK_CLOSE(f.dlp[j], -1.0 / 24.0, 1e-13); /* by symmetry, summing to -Omega/(4 pi) = -1/8 */
    }
    /* brute force: sum of the three single-layer coefficients = integral of 1/(4 pi R) */
    const int n = 1500;
    const double area = sqrt(3.0) / 2.0;
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < n - i; k++) {
            for (int up = 0; up < 2; up++) {
                if (up && i + k + 1 >= n) continue;
                double a = (i + (up ? 2.0 : 1.0) / 3.0) / n, b = (k + (up ? 2.0 : 1.0) / 3.0) / n;
                double y[3] = {1.0 - a - b, a, b};
                s += 1.0 / (4.0 * PI * sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]));
            }
        }
    }
    s *= area / ((double)n * n);
    CHECK_CLOSE(f.slp[0] + f.slp[1] + f.slp[2], s, 1e-6);
    CHECK_CLOSE(f.slp[0], f.slp[1], 1e-13);
    /* a self panel: double layer exactly 0 */
    CHECK_OK(undex_bem3d_panel_influence(v, v, 1, &rules, &f));
    CHECK(f.dlp[0] == 0.0 && f.dlp[1] == 0.0 && f.dlp[2] == 0.0);
    CHECK(f.slp[0] > 0.0 && f.slp[1] > 0.0);
}

typedef struct {
    size_t nn, nt;
    double *v;
    uint32_t *t;
} Sphere;

static Sphere sphere(size_t k) {
    Sphere s = {0, 0, NULL, NULL};
    const double c[3] = {0, 0, 0};
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_OCTAHEDRON, k, &s.nn, &s.nt));
    s.v = malloc(3 * s.nn * sizeof *s.v);
    s.t = malloc(3 * s.nt * sizeof *s.t);
    CHECK_OK(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_OCTAHEDRON, k, 1.0, c, s.v, s.nn, s.t, s.nt));
    return s;
}

static void test_sphere_dirichlet_to_neumann(void) {
    Sphere s = sphere(8);
    CHECK(s.nn == 258 && s.nt == 512);
    const size_t n = s.nn, half = n / 2;
    UndexBem3dRules rules;
    CHECK_OK(undex_bem3d_rules_default(&rules));
    double *S = malloc(n * n * sizeof *S), *K = malloc(n * n * sizeof *K);
    double *S2 = malloc(n * n * sizeof *S2), *K2 = malloc(n * n * sizeof *K2);
    CHECK_OK(undex_bem3d_assemble_rows(s.v, n, s.t, s.nt, &rules, 0, n, S, K, n * n));
    /* two row blocks, as two threads of a host would: bit-identical */
    CHECK_OK(undex_bem3d_assemble_rows(s.v, n, s.t, s.nt, &rules, 0, half, S2, K2, half * n));
    CHECK_OK(undex_bem3d_assemble_rows(s.v, n, s.t, s.nt, &rules, half, n - half, S2 + half * n, NULL,
                                       (n - half) * n));
    CHECK_OK(undex_bem3d_assemble_rows(s.v, n, s.t, s.nt, &rules, half, n - half, NULL, K2 + half * n,
                                       (n - half) * n));
    CHECK(memcmp(S, S2, n * n * sizeof *S) == 0);
    CHECK(memcmp(K, K2, n * n * sizeof *K) == 0);
    /* free term from the rigid mode: near 1/2 on a sphere */
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double c = 1.0;
        for (size_t j = 0; j < n; j++) c += K[i * n + j];
        worst = fmax(worst, fabs(c - 0.5));
    }
    CHECK_MSG(worst < 0.1, "max |c - 1/2| = %g", worst);
    /* point source inside: u = 1/|x - x0|, du/dn = -(x - x0).x / |x - x0|^3 */
    const double x0[3] = {0.2, -0.1, 0.3};
    double *u = malloc(n * sizeof *u), *q = malloc(n * sizeof *q), *qe = malloc(n * sizeof *qe);
    for (size_t i = 0; i < n; i++) {
        const double *x = s.v + 3 * i;
        double d[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]};
        double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        u[i] = 1.0 / r;
        qe[i] = -(d[0] * x[0] + d[1] * x[1] + d[2] * x[2]) / (r * r * r);
    }
    size_t ws_len = 0;
    CHECK_OK(undex_bem3d_solve_workspace_len(n, &ws_len));
    CHECK(ws_len == n * n + 2 * n);
    double *ws = malloc(ws_len * sizeof *ws);
    CHECK_OK(undex_bem3d_neumann_from_dirichlet(S, K, n, u, q, ws, ws_len));
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < n; i++) {
        num += (q[i] - qe[i]) * (q[i] - qe[i]);
        den += qe[i] * qe[i];
    }
    /* O(h^2) on flat triangles: 512 triangles give about 1.6 % (tests/bem3d_sphere.rs prints it) */
    CHECK_MSG(sqrt(num / den) < 0.025, "dudn_rel_error %g", sqrt(num / den));
    /* statuses of the solve; q untouched on failure */
    for (size_t i = 0; i < n; i++) q[i] = SENTINEL;
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S, K, n, u, q, ws, ws_len - 1), UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S, K, n, u, q, NULL, ws_len), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S, K, n, u, u, ws, ws_len), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S, K, n, u, q, S, ws_len), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_solve_workspace_len(SIZE_MAX / 2, &ws_len), UNDEX_STATUS_OUT_OF_RANGE);
    memset(S2, 0, n * n * sizeof *S2);
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S2, K, n, u, q, ws, ws_len), UNDEX_STATUS_SINGULAR_MATRIX);
    u[3] = NAN;
    CHECK_STATUS(undex_bem3d_neumann_from_dirichlet(S, K, n, u, q, ws, ws_len), UNDEX_STATUS_NON_FINITE);
    int untouched = 1;
    for (size_t i = 0; i < n; i++) untouched &= q[i] == SENTINEL;
    CHECK(untouched);
    free(ws), free(u), free(q), free(qe), free(S), free(K), free(S2), free(K2), free(s.v), free(s.t);
}

static void test_statuses(void) {
    Sphere s = sphere(2);
    const size_t n = s.nn, nt = s.nt;
    UndexBem3dRules rules;
    CHECK_OK(undex_bem3d_rules_default(&rules));
    const size_t len = 3 * 2 * nt;
    double *a = malloc(len * sizeof *a), *b = malloc(len * sizeof *b);
    for (size_t i = 0; i < len; i++) a[i] = b[i] = SENTINEL;
    const double pts[6] = {0.1, 0.2, 0.3, 2.0, 0.0, 0.0};
    /* NULLs, lengths, size products, overlaps */
    CHECK_STATUS(undex_bem3d_influence_block(NULL, 2, s.v, n, s.t, nt, &rules, a, b, len), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, NULL, a, b, len), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len - 1),
                 UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_influence_block(pts, SIZE_MAX / 2, s.v, n, s.t, nt, &rules, a, b, len),
                 UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, SIZE_MAX / 3, &rules, a, b, len),
                 UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, a + 1, len), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, (double *)pts, b, len),
                 UNDEX_STATUS_OVERLAP);
    /* bad meshes: index out of range, repeated node, sliver, NaN and huge coordinates */
    uint32_t bad = s.t[4];
    s.t[4] = (uint32_t)n;
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len), UNDEX_STATUS_INVALID_PARAMETER);
    s.t[4] = s.t[3];
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len), UNDEX_STATUS_INVALID_PARAMETER);
    s.t[4] = bad;
    double keep = s.v[0];
    s.v[0] = NAN;
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len), UNDEX_STATUS_NON_FINITE);
    s.v[0] = 1e300;
    CHECK_STATUS(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len), UNDEX_STATUS_OUT_OF_RANGE);
    s.v[0] = keep;
    int untouched = 1;
    for (size_t i = 0; i < len; i++) untouched &= a[i] == SENTINEL && b[i] == SENTINEL;
    CHECK(untouched);
    CHECK_OK(undex_bem3d_influence_block(pts, 2, s.v, n, s.t, nt, &rules, a, b, len));
    /* the block agrees with the single-panel call */
    UndexPanelInfluence f;
    double pv[9];
    for (int m = 0; m < 3; m++)
        for (int d = 0; d < 3; d++) pv[3 * m + d] = s.v[3 * s.t[3 * 5 + m] + d];
    CHECK_OK(undex_bem3d_panel_influence(pts + 3, pv, 0, &rules, &f));
    CHECK(f.slp[1] == a[(1 * nt + 5) * 3 + 1] && f.dlp[2] == b[(1 * nt + 5) * 3 + 2]);
    /* a sliver panel, bad flags and bad rules */
    const double sliver[9] = {0, 0, 0, 1, 0, 0, 0.5, 1e-14, 0};
    CHECK_STATUS(undex_bem3d_panel_influence(pts, sliver, 0, &rules, &f), UNDEX_STATUS_INVALID_PARAMETER);
    CHECK_STATUS(undex_bem3d_panel_influence(pts, pv, 2, &rules, &f), UNDEX_STATUS_INVALID_PARAMETER);
    UndexBem3dRules wrong = {3.0, 2.0};
    CHECK_STATUS(undex_bem3d_panel_influence(pts, pv, 0, &wrong, &f), UNDEX_STATUS_INVALID_PARAMETER);
    CHECK_STATUS(undex_bem3d_panel_influence(pts, pv, 0, &rules, (UndexPanelInfluence *)pv), UNDEX_STATUS_OVERLAP);
    /* rows: both outputs NULL, rows outside the nodes, wrong length */
    CHECK_STATUS(undex_bem3d_assemble_rows(s.v, n, s.t, nt, &rules, 0, 1, NULL, NULL, n), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_assemble_rows(s.v, n, s.t, nt, &rules, n - 1, 2, a, NULL, 2 * n), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_assemble_rows(s.v, n, s.t, nt, &rules, 0, 1, a, NULL, n + 1), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_assemble_rows(s.v, n, s.t, nt, &rules, 0, 1, a, a, n), UNDEX_STATUS_OVERLAP);
    /* sphere meshes: bad base, counts, divisions */
    size_t nn2, nt2;
    CHECK_STATUS(undex_bem3d_sphere_counts(7, 2, &nn2, &nt2), UNDEX_STATUS_INVALID_PARAMETER);
    CHECK_STATUS(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 0, &nn2, &nt2), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 3, &nn2, &nt2));
    CHECK(nn2 == 92 && nt2 == 180);
    CHECK_STATUS(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 3, &nn2, &nn2), UNDEX_STATUS_OVERLAP);
    const double c[3] = {0, 0, 0};
    CHECK_STATUS(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_OCTAHEDRON, 2, 1.0, c, s.v, n + 1, s.t, nt),
                 UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_OCTAHEDRON, 2, -1.0, c, s.v, n, s.t, nt),
                 UNDEX_STATUS_NON_POSITIVE);
    UndexErrorDetail d;
    CHECK_OK(undex_last_error(&d));
    CHECK(d.status == UNDEX_STATUS_NON_POSITIVE);
    free(a), free(b), free(s.v), free(s.t);
}

/* Rayleigh-Plesset R R'' + 1.5 R'^2 = eps (R0/R)^(3 lambda) - 1 from rest, RK4 with a fine step, to t. */
static double rayleigh_plesset(double eps, double lambda, double r0, double t_end) {
    double y[2] = {r0, 0.0};
    const int n = 200000;
    const double h = t_end / n;
    for (int i = 0; i < n; i++) {
        double k[4][2], z[2];
        for (int s = 0; s < 4; s++) {
            const double c = s == 0 ? 0.0 : (s == 3 ? h : 0.5 * h);
            z[0] = y[0] + (s ? c * k[s - 1][0] : 0.0);
            z[1] = y[1] + (s ? c * k[s - 1][1] : 0.0);
            k[s][0] = z[1];
            k[s][1] = (eps * pow(r0 / z[0], 3.0 * lambda) - 1.0 - 1.5 * z[1] * z[1]) / z[0];
        }
        y[0] += h / 6.0 * (k[0][0] + 2 * k[1][0] + 2 * k[2][0] + k[3][0]);
        y[1] += h / 6.0 * (k[0][1] + 2 * k[1][1] + 2 * k[2][1] + k[3][1]);
    }
    return y[0];
}

/* A free bubble (eps = 100, lambda = 1.4, R0 = 0.1651: R_max = 1) on a 180-triangle icosphere,
 * 60 steps of dphi = 0.05: the equivalent radius against Rayleigh-Plesset and against the Rust run of the same
 * set-up (tests/bem3d_bubble.rs, c_harness_reference_run), energy conserved; then the statuses. */
static void test_bubble_dynamics(void) {
    const double r0 = 0.1651, eps = 100.0, lambda = 1.4, c[3] = {0, 0, 0};
    size_t nn, nt, wl;
    CHECK_OK(undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_ICOSAHEDRON, 3, &nn, &nt));
    double *v = malloc(3 * nn * sizeof *v), *phi = malloc(nn * sizeof *phi);
    uint32_t *t = malloc(3 * nt * sizeof *t);
    CHECK_OK(undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_ICOSAHEDRON, 3, r0, c, v, nn, t, nt));
    CHECK_OK(undex_bem3d_bubble_workspace_len(nn, &wl));
    CHECK(wl == nn * nn + 48 * nn);
    double *ws = malloc(wl * sizeof *ws);
    UndexBubble3dParams p;
    CHECK_OK(undex_bem3d_bubble_params_benchmark(eps, lambda, 4.0 / 3.0 * PI * r0 * r0 * r0, &p));
    p.dphi = 0.05;
    UndexBubble3dState st;
    CHECK_OK(undex_bem3d_bubble_start(&p, t, nt, r0, c, 0.0, v, phi, nn, ws, wl, &st));
    UndexBubble3dDiagnostics d0, d;
    CHECK_OK(undex_bem3d_bubble_diagnostics(&st, &d0));
    CHECK_CLOSE(d0.volume, 4.0 / 3.0 * PI * r0 * r0 * r0, 1e-12);
    for (int i = 0; i < 60; i++) CHECK_OK(undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn, ws, wl));
    CHECK_OK(undex_bem3d_bubble_diagnostics(&st, &d));
    const double r_rp = rayleigh_plesset(eps, lambda, r0, d.t);
    printf("3-D bubble via the C ABI, 180 triangles, 60 steps: t = %.6f, R_eq = %.6f (Rayleigh-Plesset %.6f, "
           "%+.3f %%), E/E0 - 1 = %.2e\n",
           d.t, d.r_eq, r_rp, 100.0 * (d.r_eq / r_rp - 1.0), d.e_total / d0.e_total - 1.0);
    CHECK(st.steps == 60 && d.t > 0.2 && d.t == st.t);
    /* flat-triangle DtN error: R_max -0.75 % at 180 triangles (docs/bem3d.md) */
    CHECK_MSG(fabs(d.r_eq / r_rp - 1.0) < 1e-2, "R_eq %g against Rayleigh-Plesset %g", d.r_eq, r_rp);
    CHECK_MSG(fabs(d.e_total / d0.e_total - 1.0) < 2e-2, "energy error %g", d.e_total / d0.e_total - 1.0);
    /* the Rust run of the same set-up (tests/bem3d_bubble.rs prints these) */
    CHECK_CLOSE(d.t, BUBBLE3D_RUST_T, 1e-9);
    CHECK_CLOSE(d.volume, BUBBLE3D_RUST_VOLUME, 1e-9);
    /* statuses: nothing written on failure */
    const UndexBubble3dState st0 = st;
    double *v0 = malloc(3 * nn * sizeof *v0), *phi0 = malloc(nn * sizeof *phi0);
    memcpy(v0, v, 3 * nn * sizeof *v), memcpy(phi0, phi, nn * sizeof *phi);
    CHECK_STATUS(undex_bem3d_bubble_step(NULL, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn, ws, wl - 1), UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    CHECK_STATUS(undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn - 1, ws, wl), UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK_STATUS(undex_bem3d_bubble_step(&p, &st, t, nt, v, v + 1, nn, ws, wl), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn, (double *)t, wl), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_step(&p, &st, t, SIZE_MAX / 2, v, phi, nn, ws, wl), UNDEX_STATUS_OUT_OF_RANGE);
    UndexBubble3dParams bad = p;
    bad.lambda = 1.0;
    CHECK_STATUS(undex_bem3d_bubble_step(&bad, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_INVALID_PARAMETER);
    bad = p;
    bad.fair_band = -1.0; /* the fairing's wall band must be >= 0 */
    CHECK_STATUS(undex_bem3d_bubble_step(&bad, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_INVALID_PARAMETER);
    bad = p;
    bad.has_wall = 1; /* the plane z = 0 through the bubble: the film check refuses the step */
    CHECK_STATUS(undex_bem3d_bubble_step(&bad, &st, t, nt, v, phi, nn, ws, wl), UNDEX_STATUS_FILM_CLOSED);
    CHECK_STATUS(undex_bem3d_bubble_start(&p, t, nt, -1.0, c, 0.0, v, phi, nn, ws, wl, &st), UNDEX_STATUS_NON_POSITIVE);
    CHECK_STATUS(undex_bem3d_bubble_start(&p, t, nt, r0, NULL, 0.0, v, phi, nn, ws, wl, &st), UNDEX_STATUS_NULL_POINTER);
    CHECK(memcmp(&st, &st0, sizeof st) == 0);
    CHECK(memcmp(v, v0, 3 * nn * sizeof *v) == 0 && memcmp(phi, phi0, nn * sizeof *phi) == 0);
    CHECK_STATUS(undex_bem3d_bubble_diagnostics(&st, (UndexBubble3dDiagnostics *)&st), UNDEX_STATUS_OVERLAP);
    CHECK_STATUS(undex_bem3d_bubble_workspace_len(SIZE_MAX / 2, &wl), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_bem3d_bubble_params_benchmark(100.0, NAN, 1.0, &bad), UNDEX_STATUS_NON_FINITE);
    CHECK(bad.has_wall == 1);
    /* and the run goes on from where it was */
    CHECK_OK(undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn, ws, wl));
    CHECK(st.steps == 61 && st.t > st0.t);
    free(v0), free(phi0);
    free(v), free(phi), free(t), free(ws);
}

int main(void) {
    RUN(test_panel_influence);
    RUN(test_sphere_dirichlet_to_neumann);
    RUN(test_statuses);
    RUN(test_bubble_dynamics);
    return check_summary("test_bem3d");
}
