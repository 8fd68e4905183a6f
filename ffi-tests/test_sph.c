/*
 * C tests of the SPH ABI: a 1-D Sod shock tube run entirely from C arrays (the post-shock state is
 * checked against the exact Riemann solution, docs/physics.md §5: p* = 0.30313, ρ*_R = 0.26557), the
 * neighbour lists of a lattice against a brute-force count, overflow and bad-input statuses; the
 * density-diffusion term (delta-SPH) against the pair formula with the cubic spline written out here;
 * the wall-penetration status.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* Layout of the exported structs (also asserted on the Rust side in src/ffi/sph.rs). */
_Static_assert(sizeof(UndexSphConfig) == 328, "UndexSphConfig layout");
_Static_assert(sizeof(UndexWallSurface) == 80, "UndexWallSurface layout");
_Static_assert(sizeof(UndexSphMaterial) == 184, "UndexSphMaterial layout");
_Static_assert(sizeof(UndexSphParticles) == 13 * sizeof(void *), "UndexSphParticles layout");
_Static_assert(sizeof(UndexSphWorkspaceLen) == 2 * sizeof(size_t), "UndexSphWorkspaceLen layout");
_Static_assert(sizeof(UndexSphStepInfo) == 24, "UndexSphStepInfo layout");

enum { GEOMETRY_CARTESIAN = 0, MATERIAL_IDEAL_GAS = 3, KIND_FLUID = 0 };

typedef struct {
    size_t n;
    double *x, *v, *rho, *e, *h, *p, *c, *m, *t_light;
    uint32_t *mat, *kind;
} Arrays;

static Arrays alloc_arrays(size_t n) {
    Arrays a;
    a.n = n;
    a.x = calloc(n, sizeof(double));
    a.v = calloc(n, sizeof(double));
    a.rho = calloc(n, sizeof(double));
    a.e = calloc(n, sizeof(double));
    a.h = calloc(n, sizeof(double));
    a.p = calloc(n, sizeof(double));
    a.c = calloc(n, sizeof(double));
    a.m = calloc(n, sizeof(double));
    a.t_light = calloc(n, sizeof(double));
    a.mat = calloc(n, sizeof(uint32_t));
    a.kind = calloc(n, sizeof(uint32_t));
    for (size_t i = 0; i < n; i++) a.t_light[i] = INFINITY;
    return a;
}

static void free_arrays(Arrays *a) {
    free(a->x), free(a->v), free(a->rho), free(a->e), free(a->h), free(a->p), free(a->c), free(a->m);
    free(a->t_light), free(a->mat), free(a->kind);
}

static UndexSphParticles view(Arrays *a) {
    UndexSphParticles p = {a->n, a->x, a->v, a->rho, a->e, a->h, a->p, a->c, a->m, a->mat, a->kind, a->t_light, NULL};
    return p;
}

static UndexSphMaterial ideal_gas(double gamma) {
    UndexSphMaterial m;
    memset(&m, 0, sizeof m);
    m.kind = MATERIAL_IDEAL_GAS;
    m.ideal_gas.gamma = gamma;
    return m;
}

/* Sod: 200 particles per unit length on the left (ρ = 1, p = 1), equal masses, 8x spacing on the
 * right (ρ = 0.125, p = 0.1), free ends far away; run to t = 0.2 with undex_sph_step, with the
 * seed's Monaghan viscosity or the reconstructed one (visc_reconstruct). */
static void sod_from_c(uint32_t reconstruct) {
    const size_t nl = 200, nr = 25, n = nl + nr;
    const double dx = 1.0 / (double)nl;
    Arrays a = alloc_arrays(n);
    for (size_t i = 0; i < n; i++) {
        int left = i < nl;
        a.x[i] = left ? -1.0 + ((double)i + 0.5) * dx : ((double)(i - nl) + 0.5) * 8.0 * dx;
        a.rho[i] = left ? 1.0 : 0.125;
        a.e[i] = (left ? 1.0 : 0.1) / (0.4 * a.rho[i]);
        a.m[i] = dx;
        a.h[i] = 1.3 * (left ? dx : 8.0 * dx);
        a.kind[i] = KIND_FLUID;
    }
    const double lo[3] = {-1.5, 0, 0}, hi[3] = {1.5, 0, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    cfg.alpha = 1.0;
    cfg.beta = 2.0;
    cfg.cfl = 0.3;
    cfg.visc_reconstruct = reconstruct;
    UndexSphMaterial gas = ideal_gas(1.4);
    size_t cells = 0, cap = 16;
    CHECK_OK(undex_sph_cells_needed(&cfg, 1, n, a.h, &cells));
    cells *= 4; /* room for the smoothing lengths to change */
    UndexSphWorkspaceLen wl;
    CHECK_OK(undex_sph_workspace_len(1, n, cap, cells, &wl));
    double *dw = calloc(wl.doubles, sizeof(double));
    uint32_t *iw = calloc(wl.indices, sizeof(uint32_t));
    UndexSphParticles pv = view(&a);
    double t = 0.0;
    int steps = 0;
    UndexStatus st = UNDEX_STATUS_OK;
    while (t < 0.2 - 1e-12 && st == UNDEX_STATUS_OK) {
        UndexSphStepInfo info;
        st = undex_sph_step(&cfg, &gas, 1, 1, &pv, t, 0.2 - t, cap, cells, dw, wl.doubles, iw, wl.indices, &info);
        t += info.dt;
        steps++;
    }
    CHECK(st == UNDEX_STATUS_OK);
    /* Post-shock plateau between the contact (u* t = 0.1855) and the shock (0.3504). */
    double rho_sum = 0, p_sum = 0, u_sum = 0;
    int cnt = 0;
    for (size_t i = 0; i < n; i++) {
        if (a.x[i] > 0.23 && a.x[i] < 0.32) {
            rho_sum += a.rho[i];
            p_sum += 0.4 * a.rho[i] * a.e[i];
            u_sum += a.v[i];
            cnt++;
        }
    }
    CHECK(cnt > 0);
    /* Shock position: where the density falls through the mean of the plateau and right states
     * (exact: x = Us t = 1.75216 * 0.2 = 0.35043), linear between the two particles around it. */
    const double rho_mid = 0.5 * (0.26557 + 0.125);
    double x_shock = NAN;
    for (size_t i = 0; i + 1 < n; i++) {
        if (a.x[i] > 0.2 && a.x[i] < 0.6 && a.rho[i] >= rho_mid && a.rho[i + 1] < rho_mid) {
            x_shock = a.x[i] + (a.rho[i] - rho_mid) / (a.rho[i] - a.rho[i + 1]) * (a.x[i + 1] - a.x[i]);
        }
    }
    printf("  Sod from C (visc_reconstruct %u): %d steps, %d plateau particles, rho = %.4f (exact 0.26557), "
           "p = %.4f (exact 0.30313), u = %.4f (exact 0.92745); shock at x = %.4f (exact 0.35043)\n",
           (unsigned)reconstruct, steps, cnt, rho_sum / cnt, p_sum / cnt, u_sum / cnt, x_shock);
    /* Both viscosity forms: plateau velocity within 3 %, shock within one right-side spacing
     * (8 dx = 0.04), plateau density and pressure within 5 % (measured: raw 0.2631 and 0.3016,
     * reconstructed 0.2695 and 0.3091; with the van Leer pair limiter, since replaced, the
     * reconstructed plateau sat +5 % high). */
    CHECK_CLOSE(u_sum / cnt, 0.92745, 0.03);
    CHECK(fabs(x_shock - 0.35043) < 8.0 * dx);
    CHECK_CLOSE(rho_sum / cnt, 0.26557, 0.05);
    CHECK_CLOSE(p_sum / cnt, 0.30313, 0.05);
    /* Momentum: zero to round-off. */
    double pm = 0, pabs = 0;
    for (size_t i = 0; i < n; i++) pm += a.m[i] * a.v[i], pabs += a.m[i] * fabs(a.v[i]);
    CHECK(fabs(pm) < 1e-12 * pabs);
    free(dw), free(iw);
    free_arrays(&a);
}

static void test_sod_from_c(void) {
    sod_from_c(0);
}

static void test_sod_from_c_reconstructed_viscosity(void) {
    sod_from_c(1);
}

/* 2-D lattice: neighbour counts against a brute-force count; capacity overflow status. */
static void test_neighbours_and_overflow(void) {
    const size_t side = 20, n = side * side;
    double *x = malloc(2 * n * sizeof(double)), *h = malloc(n * sizeof(double));
    uint32_t *kind = calloc(n, sizeof(uint32_t));
    const double dx = 0.05;
    for (size_t i = 0; i < n; i++) {
        x[2 * i] = ((double)(i % side) + 0.5) * dx;
        x[2 * i + 1] = ((double)(i / side) + 0.5) * dx;
        h[i] = 1.3 * dx;
    }
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    size_t cells = 0;
    CHECK_OK(undex_sph_cells_needed(&cfg, 2, n, h, &cells));
    const size_t cap = 64;
    uint32_t *nbr = malloc(n * cap * sizeof(uint32_t)), *count = malloc(n * sizeof(uint32_t));
    uint32_t *iw = malloc((cells + 1 + n) * sizeof(uint32_t));
    double *dw = malloc(cells * sizeof(double));
    CHECK_OK(undex_sph_neighbours(&cfg, 2, n, x, h, kind, cap, nbr, count, cells, iw, cells + 1 + n, dw, cells));
    const double reach = (1.0 + cfg.skin) * 2.0 * 1.3 * dx; /* (1 + skin)(h_i + h_j) */
    int mismatches = 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t bf = 0;
        for (size_t j = 0; j < n; j++) {
            double dxx = x[2 * i] - x[2 * j], dyy = x[2 * i + 1] - x[2 * j + 1];
            if (j != i && dxx * dxx + dyy * dyy < reach * reach) bf++;
        }
        if (bf != count[i]) mismatches++;
    }
    CHECK_MSG(mismatches == 0, "%d particles with a neighbour count different from brute force", mismatches);
    /* Capacity too small: overflow status, and the outputs of the last good call untouched (all or
       nothing: the overflow is found by a counting pass before anything is written). */
    uint32_t *nbr_before = malloc(n * cap * sizeof(uint32_t));
    uint32_t *count_before = malloc(n * sizeof(uint32_t));
    memcpy(nbr_before, nbr, n * cap * sizeof(uint32_t));
    memcpy(count_before, count, n * sizeof(uint32_t));
    CHECK_STATUS(undex_sph_neighbours(&cfg, 2, n, x, h, kind, 4, nbr, count, cells, iw, cells + 1 + n, dw, cells),
                 UNDEX_STATUS_NEIGHBOUR_OVERFLOW);
    int rewritten = memcmp(count_before, count, n * sizeof(uint32_t)) != 0;
    for (size_t i = 0; i < n && !rewritten; i++) /* the used slots only: the rest were never set */
        rewritten = memcmp(nbr_before + i * cap, nbr + i * cap, count_before[i] * sizeof(uint32_t)) != 0;
    CHECK_MSG(!rewritten, "an overflowing neighbour build wrote its outputs");
    free(nbr_before), free(count_before);
    /* Cell buffers too short: workspace status. */
    CHECK_STATUS(undex_sph_neighbours(&cfg, 2, n, x, h, kind, cap, nbr, count, cells, iw, cells, dw, cells),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    /* Bad input. */
    CHECK_STATUS(undex_sph_neighbours(&cfg, 4, n, x, h, kind, cap, nbr, count, cells, iw, cells + 1 + n, dw, cells),
                 UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_sph_neighbours(&cfg, 2, n, NULL, h, kind, cap, nbr, count, cells, iw, cells + 1 + n, dw, cells),
                 UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_sph_neighbours(NULL, 2, n, x, h, kind, cap, nbr, count, cells, iw, cells + 1 + n, dw, cells),
                 UNDEX_STATUS_NULL_POINTER);
    x[7] = NAN;
    CHECK_STATUS(undex_sph_neighbours(&cfg, 2, n, x, h, kind, cap, nbr, count, cells, iw, cells + 1 + n, dw, cells),
                 UNDEX_STATUS_PARTICLE_LOST);
    free(x), free(h), free(kind), free(nbr), free(count), free(iw), free(dw);
}

static void test_bad_step_inputs(void) {
    Arrays a = alloc_arrays(10);
    for (size_t i = 0; i < 10; i++) a.x[i] = 0.1 * (double)i, a.rho[i] = 1, a.e[i] = 1, a.m[i] = 0.1, a.h[i] = 0.13;
    const double lo[3] = {-1, 0, 0}, hi[3] = {2, 0, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    UndexSphMaterial gas = ideal_gas(1.4);
    size_t cells = 64, cap = 16;
    UndexSphWorkspaceLen wl;
    CHECK_OK(undex_sph_workspace_len(1, 10, cap, cells, &wl));
    double *dw = calloc(wl.doubles, sizeof(double));
    uint32_t *iw = calloc(wl.indices, sizeof(uint32_t));
    UndexSphParticles pv = view(&a);
    pv.t_light = NULL; /* allowed: no explosive lit */
    UndexSphStepInfo info;
    CHECK_OK(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles, iw, wl.indices, &info));
    CHECK(info.dt > 0.0 && info.dt <= 1e-3);
    /* Workspace too small. */
    CHECK_STATUS(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles - 1, iw, wl.indices, &info),
                 UNDEX_STATUS_WORKSPACE_TOO_SMALL);
    /* Material id out of range; bad material parameters; bad geometry code. */
    a.mat[3] = 5;
    CHECK_STATUS(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_OUT_OF_RANGE);
    a.mat[3] = 0;
    UndexSphMaterial bad = ideal_gas(0.9);
    CHECK_STATUS(undex_sph_step(&cfg, &bad, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_INVALID_PARAMETER);
    UndexSphConfig badcfg = cfg;
    badcfg.geometry = 7;
    CHECK_STATUS(undex_sph_step(&badcfg, &gas, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_OUT_OF_RANGE);
    /* A NaN velocity: the particle is reported lost, not propagated. */
    a.v[4] = NAN;
    CHECK_STATUS(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-3, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_PARTICLE_LOST);
    free(dw), free(iw);
    free_arrays(&a);
}

/* 1-D cubic spline dW/dr (support 2h, sigma = 2/(3h)), written out independently of the library. */
static double cubic_dw_1d(double r, double h) {
    const double q = r / h, sigma = 2.0 / (3.0 * h);
    if (q < 1.0) return sigma / h * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) return -0.75 * sigma / h * (2.0 - q) * (2.0 - q);
    return 0.0;
}

/* One undex_sph_evaluate at t = 0 of the n particles of `a` (1-D, ideal gas γ = 1.4, capacity
 * 16, 256 cells) with a workspace of its own; returns the status. */
static UndexStatus evaluate_gas_1d(const UndexSphConfig *cfg, Arrays *a, size_t n, double *drho, double *dv,
                                   double *de) {
    UndexSphMaterial gas = ideal_gas(1.4);
    size_t cells = 256, cap = 16;
    UndexSphWorkspaceLen wl;
    CHECK_OK(undex_sph_workspace_len(1, n, cap, cells, &wl));
    double *dw = calloc(wl.doubles, sizeof(double));
    uint32_t *iw = calloc(wl.indices, sizeof(uint32_t));
    UndexSphParticles pv = view(a);
    UndexStatus st = undex_sph_evaluate(cfg, &gas, 1, 1, &pv, 0.0, cap, cells, dw, wl.doubles, iw, wl.indices, drho, dv, de);
    free(dw), free(iw);
    return st;
}

/* Ideal gas at rest on a 1-D lattice with one denser particle k: with v = 0 the seed's continuity
 * term vanishes, so dρ/dt is the density diffusion alone, D_j = -2 delta h c̄ (ρ_k - ρ_j) f V_k for
 * the neighbours j of k (f = W'(r)/r, Molteni & Colagrossi 2009), and sum_i V_i D_i = 0. */
static void test_density_diffusion(void) {
    const size_t n = 40, k = 20;
    const double dx = 0.01, h = 1.3 * dx, delta = 0.1;
    Arrays a = alloc_arrays(n);
    for (size_t i = 0; i < n; i++) {
        a.x[i] = ((double)i + 0.5) * dx;
        a.rho[i] = i == k ? 1.1 : 1.0;
        a.e[i] = 2.5e5; /* p = 0.4 rho e */
        a.m[i] = dx;
        a.h[i] = h;
    }
    const double lo[3] = {-1, 0, 0}, hi[3] = {2, 0, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    cfg.h_factor = 0.0;
    CHECK(cfg.density_diffusion == 0 && cfg.wall_check == 0);
    cfg.density_diffusion = 1;
    cfg.density_diffusion_delta = delta;
    double *drho = calloc(n, sizeof(double)), *dv = calloc(n, sizeof(double)), *de = calloc(n, sizeof(double));
    CHECK_OK(evaluate_gas_1d(&cfg, &a, n, drho, dv, de));
    double sum = 0, sabs = 0, worst = 0;
    for (size_t j = 0; j < n; j++) {
        sum += a.m[j] / a.rho[j] * drho[j];
        sabs += fabs(a.m[j] / a.rho[j] * drho[j]);
        if (j == k) continue;
        const double r = fabs(a.x[j] - a.x[k]);
        const double cbar = 0.5 * (a.c[j] + a.c[k]);
        const double want = -2.0 * delta * h * cbar * (a.rho[k] - a.rho[j]) * cubic_dw_1d(r, h) / r * a.m[k] / a.rho[k];
        worst = fmax(worst, fabs(drho[j] - want));
    }
    printf("  density diffusion from C: D_k = %.4e, neighbour D = %.4e, max error vs the pair formula %.2e, "
           "sum V D = %.2e (of %.2e)\n",
           drho[k], drho[k + 1], worst, sum, sabs);
    CHECK(drho[k] < 0.0 && drho[k + 1] > 0.0);
    CHECK(worst < 1e-12 * fabs(drho[k]));
    CHECK(fabs(sum) < 1e-12 * sabs);
    /* Off: no rate at rest. */
    cfg.density_diffusion = 0;
    CHECK_OK(evaluate_gas_1d(&cfg, &a, n, drho, dv, de));
    CHECK(drho[k] == 0.0);
    /* Bad code and coefficient. */
    cfg.density_diffusion = 3;
    CHECK_STATUS(evaluate_gas_1d(&cfg, &a, n, drho, dv, de), UNDEX_STATUS_OUT_OF_RANGE);
    cfg.density_diffusion = 2;
    cfg.density_diffusion_delta = NAN;
    CHECK_STATUS(evaluate_gas_1d(&cfg, &a, n, drho, dv, de), UNDEX_STATUS_INVALID_PARAMETER);
    free(drho), free(dv), free(de);
    free_arrays(&a);
}

/* Kernel-gradient correction (gradient_correction, Bonet & Lok 1999): a 1-D lattice (h = 1.3 dx,
 * no pressure) with the linear velocity v = a x + b. Raw, the continuity rate of an interior
 * particle is -rho a times the lattice's first kernel moment (1.0224 for the cubic spline at
 * h = 1.3 dx); corrected, dρ/dt = -rho a exactly (round-off), at the free ends too. */
static void test_gradient_correction(void) {
    const size_t n = 40;
    const double dx = 0.01, slope = -3.0;
    Arrays a = alloc_arrays(n);
    for (size_t i = 0; i < n; i++) {
        a.x[i] = ((double)i + 0.5) * dx;
        a.v[i] = slope * a.x[i] + 0.7;
        a.rho[i] = 1.0;
        a.e[i] = 0.0;
        a.m[i] = dx;
        a.h[i] = 1.3 * dx;
    }
    const double lo[3] = {-1, 0, 0}, hi[3] = {2, 0, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    CHECK(cfg.gradient_correction == 0);
    double *drho = calloc(n, sizeof(double)), *dv = calloc(n, sizeof(double)), *de = calloc(n, sizeof(double));
    CHECK_OK(evaluate_gas_1d(&cfg, &a, n, drho, dv, de));
    const double moment = drho[n / 2] / (-slope * a.rho[n / 2]);
    double worst = 0;
    for (uint32_t mode = 1; mode <= 3; mode++) {
        cfg.gradient_correction = mode;
        CHECK_OK(evaluate_gas_1d(&cfg, &a, n, drho, dv, de));
        for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(drho[i] / a.rho[i] + slope) / fabs(slope));
    }
    printf("  gradient correction from C: raw lattice moment %.5f (cubic spline, h = 1.3 dx: 1.0224); corrected "
           "divergence error %.2e\n",
           moment, worst);
    CHECK(fabs(moment - 1.0224) < 1e-3);
    CHECK(worst < 1e-12);
    cfg.gradient_correction = 4;
    CHECK_STATUS(evaluate_gas_1d(&cfg, &a, n, drho, dv, de), UNDEX_STATUS_OUT_OF_RANGE);
    free(drho), free(dv), free(de);
    free_arrays(&a);
}

/* A fluid particle behind a wall surface (1-D, wall x = 0 with the fluid at x > 0, four dummy
 * layers): with the check on, the step returns UNDEX_STATUS_WALL_PENETRATED; without, OK. */
static void test_wall_penetration_status(void) {
    const size_t nf = 20, nw = 4, n = nf + nw;
    const double dx = 0.01;
    Arrays a = alloc_arrays(n);
    for (size_t i = 0; i < n; i++) {
        int wall = i >= nf;
        a.x[i] = wall ? -((double)(i - nf) + 0.5) * dx : ((double)i + 0.5) * dx;
        a.rho[i] = 1.0;
        a.e[i] = 2.5e5;
        a.m[i] = dx; /* dummies: volume */
        a.h[i] = 1.3 * dx;
        a.kind[i] = wall ? 1u : 0u;
    }
    a.x[0] = -0.3 * dx; /* the leak */
    const double lo[3] = {-1, 0, 0}, hi[3] = {2, 0, 0};
    UndexSphConfig cfg;
    CHECK_OK(undex_sph_params_default(GEOMETRY_CARTESIAN, lo, hi, &cfg));
    cfg.wall_slip = 1; /* no slip: no normals needed */
    UndexSphMaterial gas = ideal_gas(1.4);
    size_t cells = 256, cap = 32;
    UndexSphWorkspaceLen wl;
    CHECK_OK(undex_sph_workspace_len(1, n, cap, cells, &wl));
    double *dw = calloc(wl.doubles, sizeof(double));
    uint32_t *iw = calloc(wl.indices, sizeof(uint32_t));
    UndexSphParticles pv = view(&a);
    UndexSphStepInfo info;
    CHECK(cfg.wall_riemann == 0);
    CHECK_OK(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-7, cap, cells, dw, wl.doubles, iw, wl.indices, &info));
    cfg.wall_riemann = 1; /* the Riemann wall runs from C too */
    CHECK_OK(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-7, cap, cells, dw, wl.doubles, iw, wl.indices, &info));
    a.x[0] = -0.3 * dx;
    cfg.wall_check = 1;
    cfg.wall_surface.axis = 0;
    cfg.wall_surface.side = 1.0;
    cfg.wall_surface.position = 0.0;
    cfg.wall_surface.depth = 4.0 * dx;
    CHECK_STATUS(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-7, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_WALL_PENETRATED);
    CHECK(strlen(undex_status_message(UNDEX_STATUS_WALL_PENETRATED)) > 0);
    cfg.wall_surface.depth = 0.0; /* invalid surface */
    CHECK_STATUS(undex_sph_step(&cfg, &gas, 1, 1, &pv, 0.0, 1e-7, cap, cells, dw, wl.doubles, iw, wl.indices, &info),
                 UNDEX_STATUS_INVALID_PARAMETER);
    free(dw), free(iw);
    free_arrays(&a);
}

int main(void) {
    RUN(test_sod_from_c);
    RUN(test_sod_from_c_reconstructed_viscosity);
    RUN(test_neighbours_and_overflow);
    RUN(test_bad_step_inputs);
    RUN(test_density_diffusion);
    RUN(test_gradient_correction);
    RUN(test_wall_penetration_status);
    return check_summary("test_sph");
}
