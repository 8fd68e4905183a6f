/*
 * test_coupling.c: the hand-off routines from C (seed §2.3): meridian volume and containment against
 * a sphere, the BEM -> SPH lattice (gas volume = sphere volume), seed eqs. 14-15, the in-bubble
 * velocity interpolation (exact for a linear field), Bernoulli, the SPH -> BEM interface of a gas
 * sphere in water, and the error paths.
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"

_Static_assert(sizeof(UndexMeridianBox) == 3 * sizeof(double), "UndexMeridianBox layout");
_Static_assert(sizeof(UndexSphToBemState) == 6 * sizeof(double), "UndexSphToBemState layout");

#define N 129
static const double PI = 3.14159265358979323846;

static void sphere(double a, double zc, double *r, double *z) {
    for (int k = 0; k < N; k++) {
        double th = PI * k / (N - 1);
        r[k] = (k == N - 1) ? 0.0 : a * sin(th);
        z[k] = zc + a * cos(th);
    }
}

static void test_meridian(void) {
    double r[N], z[N], v = 0.0;
    sphere(0.1, -0.2, r, z);
    CHECK(undex_meridian_volume(r, z, N, &v) == UNDEX_STATUS_OK);
    CHECK_CLOSE(v, 4.0 / 3.0 * PI * 1e-3, 5e-4);
    uint32_t in = 7;
    CHECK(undex_meridian_contains(r, z, N, 0.05, -0.2, &in) == UNDEX_STATUS_OK && in == 1);
    CHECK(undex_meridian_contains(r, z, N, 0.05, -0.05, &in) == UNDEX_STATUS_OK && in == 0);
    CHECK(undex_meridian_volume(NULL, z, N, &v) == UNDEX_STATUS_NULL_POINTER);
    CHECK(undex_meridian_volume(r, z, 2, &v) == UNDEX_STATUS_LENGTH_MISMATCH);
    double bad = r[0];
    r[0] = 0.3; /* does not start on the axis */
    CHECK(undex_meridian_volume(r, z, N, &v) == UNDEX_STATUS_INVALID_PARAMETER);
    r[0] = bad;
    CHECK(undex_meridian_contains(r, z, N, NAN, 0.0, &in) == UNDEX_STATUS_NON_FINITE);
}

static void test_lattice(void) {
    double r[N], z[N];
    sphere(0.1, 0.2, r, z);
    UndexMeridianBox box = {0.3, 0.0, 0.5};
    double dx = 0.0025;
    size_t ni = 0, nj = 0;
    CHECK(undex_coupling_lattice_dims(&box, dx, &ni, &nj) == UNDEX_STATUS_OK);
    size_t n = ni * nj;
    double *pos = malloc(2 * n * sizeof(double));
    uint32_t *gas = malloc(n * sizeof(uint32_t));
    size_t ng = 0, nw = 0;
    CHECK(undex_coupling_fill_lattice(&box, dx, r, z, N, n, pos, gas, &ng, &nw) == UNDEX_STATUS_OK);
    CHECK(ng + nw == n);
    double vg = 0.0;
    for (size_t k = 0; k < n; k++)
        if (gas[k]) vg += 2.0 * PI * pos[2 * k] * dx * dx;
    CHECK_CLOSE(vg, 4.0 / 3.0 * PI * 1e-3, 0.01);
    CHECK(undex_coupling_fill_lattice(&box, dx, r, z, N, n - 1, pos, gas, &ng, &nw) == UNDEX_STATUS_LENGTH_MISMATCH);
    CHECK(undex_coupling_lattice_dims(&box, -1.0, &ni, &nj) == UNDEX_STATUS_NON_POSITIVE);
    free(pos);
    free(gas);
}

static void test_gas_and_bernoulli(void) {
    UndexAdiabaticGasParams g;
    CHECK(undex_adiabatic_gas_params_seed_bubble(&g) == UNDEX_STATUS_OK);
    double rho = 0.0, p = 0.0;
    CHECK(undex_coupling_bubble_gas_state(&g, 0.004, 0.01, &rho, &p) == UNDEX_STATUS_OK);
    CHECK_CLOSE(rho, 0.4, 1e-14);
    CHECK_CLOSE(p, 1.39e5 * pow(0.4, 1.25), 1e-12);
    CHECK(undex_coupling_bubble_gas_state(&g, 0.004, 0.0, &rho, &p) == UNDEX_STATUS_NON_POSITIVE);
    /* u = (0, 3 - 8 z) on a sphere: the interpolant reproduces a field linear in z. */
    double r[N], z[N], u[2 * N];
    sphere(0.5, 0.0, r, z);
    for (int k = 0; k < N; k++) {
        u[2 * k] = 0.0;
        u[2 * k + 1] = 3.0 - 8.0 * z[k];
    }
    double ur = 1.0, uz = 0.0;
    CHECK(undex_coupling_gas_velocity(r, z, u, N, 0.2, -0.3, &ur, &uz) == UNDEX_STATUS_OK);
    CHECK(fabs(uz - (3.0 + 2.4)) < 1e-9 && fabs(ur) < 1e-12);
    CHECK(undex_coupling_gas_velocity(r, z, u, N, 0.7, 0.0, &ur, &uz) == UNDEX_STATUS_OUT_OF_RANGE);
    double pb = 0.0;
    CHECK(undex_coupling_bernoulli_pressure(1e5, 1000.0, 0.0, 6.0, 8.0, 9.81, 0.0, &pb) == UNDEX_STATUS_OK);
    CHECK_CLOSE(pb, 5e4, 1e-12);
    CHECK(undex_coupling_bernoulli_pressure(1e5, 1000.0, NAN, 0.0, 0.0, 9.81, 0.0, &pb) == UNDEX_STATUS_NON_FINITE);
}

static void test_interface(void) {
    /* Gas sphere of radius a in water on a meridian lattice: the extracted nodes lie on the sphere. */
    double a = 0.02, dx = 0.0005;
    int nr = (int)(2.5 * a / dx), nz = (int)(5.0 * a / dx);
    size_t n = (size_t)nr * (size_t)nz;
    double *pos = malloc(2 * n * sizeof(double)), *vel = calloc(2 * n, sizeof(double));
    double *area = malloc(n * sizeof(double)), *h = malloc(n * sizeof(double));
    double *mass = malloc(n * sizeof(double)), *pres = malloc(n * sizeof(double));
    uint32_t *mat = malloc(n * sizeof(uint32_t));
    size_t k = 0;
    for (int i = 0; i < nr; i++)
        for (int j = 0; j < nz; j++, k++) {
            double rr = (i + 0.5) * dx, zz = -2.5 * a + (j + 0.5) * dx;
            pos[2 * k] = rr;
            pos[2 * k + 1] = zz;
            area[k] = dx * dx;
            h[k] = 1.3 * dx;
            int g = rr * rr + zz * zz < a * a;
            mat[k] = g ? 0u : 1u;
            mass[k] = 2.0 * PI * rr * dx * dx * (g ? 10.0 : 1000.0);
            pres[k] = g ? 1e7 : 1e5;
        }
    double rn[33], zn[33], un[66];
    UndexSphToBemState st;
    CHECK(undex_coupling_extract_interface(UNDEX_KERNEL_KIND_CUBIC_SPLINE, n, pos, vel, area, h, mass, pres, mat, 0, 33,
                                           rn, zn, un, &st) == UNDEX_STATUS_OK);
    for (int q = 0; q < 33; q++) CHECK(fabs(sqrt(rn[q] * rn[q] + zn[q] * zn[q]) - a) < 0.75 * dx);
    CHECK_CLOSE(st.v0, 4.0 / 3.0 * PI * a * a * a, 0.03);
    CHECK_CLOSE(st.p0, 1e7, 1e-9);
    CHECK(undex_coupling_extract_interface(99, n, pos, vel, area, h, mass, pres, mat, 0, 33, rn, zn, un, &st) ==
          UNDEX_STATUS_INVALID_PARAMETER);
    CHECK(undex_coupling_extract_interface(0, n, pos, NULL, area, h, mass, pres, mat, 0, 33, rn, zn, un, &st) ==
          UNDEX_STATUS_NULL_POINTER);
    CHECK(undex_coupling_extract_interface(0, n, pos, vel, area, h, mass, pres, mat, 7, 33, rn, zn, un, &st) ==
          UNDEX_STATUS_INVALID_STATE);
    free(pos); free(vel); free(area); free(h); free(mass); free(pres); free(mat);
}

int main(void) {
    RUN(test_meridian);
    RUN(test_lattice);
    RUN(test_gas_and_bernoulli);
    RUN(test_interface);
    return check_summary("test_coupling");
}
