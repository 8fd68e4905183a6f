/*
 * C tests of the kernel ABI: lattice normalisation and gradient consistency sums, compact support,
 * gradient sign, the published normalisation constants, and every error path.
 */
#include <stdint.h>
#include <string.h>

#include "check.h"

_Static_assert(sizeof(UndexStatus) == 4, "UndexStatus must be a 32-bit code");
_Static_assert(sizeof(UndexKernelKind) == 4, "UndexKernelKind must be a 32-bit code");
_Static_assert(UNDEX_KERNEL_KIND_CUBIC_SPLINE == 0 && UNDEX_KERNEL_KIND_WENDLAND_C2 == 1,
               "kernel kind codes are part of the ABI");

#define PI 3.14159265358979323846

static const uint32_t KINDS[2] = {UNDEX_KERNEL_KIND_CUBIC_SPLINE, UNDEX_KERNEL_KIND_WENDLAND_C2};

/*
 * Over a Cartesian lattice of spacing dx around an off-lattice point c, with ∇W = ∇_c W(c − x):
 *   Σ W dV = 1 (normalisation), Σ (x − c) W dV = 0 (first moment),
 *   Σ (x − c)_a (∇W)_b dV = δ_ab (the derivative of the partition of unity; integration by parts).
 */
static void lattice_sums(uint32_t kind, uint32_t dim, double h, double dx) {
    const int n = (int)(2.0 * h / dx) + 2;
    const double c[3] = {0.0131 * h, -0.0072 * h, 0.0047 * h};
    double s0 = 0.0, s1[3] = {0, 0, 0}, s2[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double vol = 1.0;
    for (uint32_t a = 0; a < dim; a++) vol *= dx;
    int idx[3] = {-n, dim > 1 ? -n : 0, dim > 2 ? -n : 0};
    int bad = 0;
    for (;;) {
        double sep[3], grad[3], w;
        for (uint32_t a = 0; a < dim; a++) sep[a] = c[a] - idx[a] * dx; /* c − x */
        if (undex_kernel_w_grad(kind, dim, sep, h, &w, grad) != UNDEX_STATUS_OK) bad++;
        s0 += w * vol;
        for (uint32_t a = 0; a < dim; a++) {
            s1[a] += -sep[a] * w * vol;
            for (uint32_t b = 0; b < dim; b++) s2[a][b] += -sep[a] * grad[b] * vol;
        }
        uint32_t a = 0;
        while (a < dim && ++idx[a] > n) idx[a++] = -n;
        if (a == dim) break;
    }
    printf("    kind %u, %uD, dx = h/%.0f: sum W dV = %.12f\n", kind, dim, h / dx, s0);
    CHECK(bad == 0);
    CHECK_NEAR(s0, 1.0, 1e-6);
    for (uint32_t a = 0; a < dim; a++) {
        CHECK_NEAR(s1[a] / h, 0.0, 1e-6);
        for (uint32_t b = 0; b < dim; b++) CHECK_NEAR(s2[a][b], a == b ? 1.0 : 0.0, 1e-6);
    }
}

static void test_lattice_normalisation_every_kind_and_dimension(void) {
    for (int k = 0; k < 2; k++) {
        lattice_sums(KINDS[k], 1, 0.7, 0.7 / 50.0);
        lattice_sums(KINDS[k], 2, 0.7, 0.7 / 25.0);
        lattice_sums(KINDS[k], 3, 0.7, 0.7 / 15.0);
    }
}

/* W(0) = σ_D / h^D: cubic spline σ = 2/3, 10/(7π), 1/π (Liu & Liu 2003 eq. 3.22); Wendland C2 with
 * support 2h σ = 5/8, 7/(4π), 21/(16π) (Dehnen & Aly 2012, Table 1, H = 2h). */
static void test_published_normalisation_constants(void) {
    const double sigma[2][3] = {{2.0 / 3.0, 10.0 / (7.0 * PI), 1.0 / PI}, {5.0 / 8.0, 7.0 / (4.0 * PI), 21.0 / (16.0 * PI)}};
    const double h = 0.3;
    for (int k = 0; k < 2; k++)
        for (uint32_t d = 1; d <= 3; d++) {
            double w = -1, dw = -1;
            CHECK_OK(undex_kernel_w_dw(KINDS[k], d, 0.0, h, &w, &dw));
            CHECK_CLOSE(w, sigma[k][d - 1] / pow(h, d), 1e-14);
            CHECK(dw == 0.0);
        }
}

static void test_compact_support_sign_and_derivative(void) {
    const double h = 0.05;
    for (int k = 0; k < 2; k++)
        for (uint32_t d = 1; d <= 3; d++) {
            double support = 0.0, w, dw;
            CHECK_OK(undex_kernel_support(KINDS[k], &support));
            CHECK(support == 2.0);
            CHECK_OK(undex_kernel_w_dw(KINDS[k], d, support * h, h, &w, &dw));
            CHECK(w == 0.0 && dw == 0.0);
            CHECK_OK(undex_kernel_w_dw(KINDS[k], d, 7.5 * h, h, &w, &dw));
            CHECK(w == 0.0 && dw == 0.0);
            CHECK_OK(undex_kernel_w_dw(KINDS[k], d, 1.999 * h, h, &w, &dw));
            CHECK(w > 0.0 && dw < 0.0);
            int n_bad = 0;
            double prev = INFINITY;
            for (int i = 1; i < 200; i++) {
                const double r = i / 200.0 * support * h, e = 1e-6 * h;
                double wp, wm, dummy;
                CHECK_OK(undex_kernel_w_dw(KINDS[k], d, r, h, &w, &dw));
                CHECK_OK(undex_kernel_w_dw(KINDS[k], d, r + e, h, &wp, &dummy));
                CHECK_OK(undex_kernel_w_dw(KINDS[k], d, r - e, h, &wm, &dummy));
                const double fd = (wp - wm) / (2.0 * e);
                const double scale = 1.0 / pow(h, d + 1);
                if (!(w > 0.0 && w < prev && dw < 0.0 && fabs(fd - dw) <= 1e-6 * scale)) n_bad++;
                prev = w;
            }
            CHECK_MSG(n_bad == 0, "kind %u dim %u: %d radii with W <= 0, not decreasing, or dW/dr != FD", KINDS[k], d,
                      n_bad);
        }
}

static void test_gradient_form(void) {
    const double h = 1.3;
    for (int k = 0; k < 2; k++)
        for (uint32_t d = 1; d <= 3; d++) {
            const double dx[3] = {0.4, -0.7, 0.25};
            double r = 0.0;
            for (uint32_t a = 0; a < d; a++) r += dx[a] * dx[a];
            r = sqrt(r);
            double w, dw, wg, g[3] = {9, 9, 9};
            CHECK_OK(undex_kernel_w_dw(KINDS[k], d, r, h, &w, &dw));
            CHECK_OK(undex_kernel_w_grad(KINDS[k], d, dx, h, &wg, g));
            CHECK_NEAR(wg, w, 1e-15);
            for (uint32_t a = 0; a < d; a++) {
                CHECK_NEAR(g[a], dw * dx[a] / r, 1e-14);
                CHECK(g[a] * dx[a] < 0.0); /* points against the separation */
            }
            for (uint32_t a = d; a < 3; a++) CHECK(g[a] == 9.0); /* only dim entries written */
            const double zero[3] = {0, 0, 0};
            CHECK_OK(undex_kernel_w_grad(KINDS[k], d, zero, h, &wg, g));
            for (uint32_t a = 0; a < d; a++) CHECK(g[a] == 0.0);
        }
}

static void test_axisymmetric_is_the_2d_kernel_in_the_meridian_plane(void) {
    for (int k = 0; k < 2; k++) {
        const double sep[2] = {0.3, -0.45}, h = 0.5;
        double w2, g2[2], w, gr, gz;
        CHECK_OK(undex_kernel_w_grad(KINDS[k], 2, sep, h, &w2, g2));
        CHECK_OK(undex_kernel_w_grad_axisymmetric(KINDS[k], sep[0], sep[1], h, &w, &gr, &gz));
        CHECK(w == w2 && gr == g2[0] && gz == g2[1]);
    }
    double rho = -1.0;
    CHECK_OK(undex_kernel_axisymmetric_density(3.0, 0.25, &rho));
    CHECK_NEAR(rho, 3.0 / (2.0 * PI * 0.25), 1e-14);
    rho = -1.0;
    CHECK_STATUS(undex_kernel_axisymmetric_density(3.0, 0.0, &rho), UNDEX_STATUS_NON_POSITIVE);
    CHECK_STATUS(undex_kernel_axisymmetric_density(3.0, -1.0, &rho), UNDEX_STATUS_NON_POSITIVE);
    CHECK_STATUS(undex_kernel_axisymmetric_density(NAN, 1.0, &rho), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_kernel_axisymmetric_density(1.0, 1.0, NULL), UNDEX_STATUS_NULL_POINTER);
    CHECK(rho == -1.0);
}

static void test_error_paths_leave_outputs_untouched(void) {
    double w = -7.0, dw = -7.0, g[3] = {-7, -7, -7};
    const double dx[3] = {0.1, 0.2, 0.3};
    CHECK_STATUS(undex_kernel_w_dw(2, 3, 0.5, 1.0, &w, &dw), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_dw(UINT32_MAX, 3, 0.5, 1.0, &w, &dw), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_dw(0, 0, 0.5, 1.0, &w, &dw), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_dw(0, 4, 0.5, 1.0, &w, &dw), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, -0.5, 1.0, &w, &dw), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, NAN, 1.0, &w, &dw), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, INFINITY, 1.0, &w, &dw), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, 0.5, NAN, &w, &dw), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, 0.5, 0.0, &w, &dw), UNDEX_STATUS_NON_POSITIVE);
    CHECK_STATUS(undex_kernel_w_dw(1, 2, 0.5, -1.0, &w, &dw), UNDEX_STATUS_NON_POSITIVE);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, 0.0, 1e-300, &w, &dw), UNDEX_STATUS_NON_FINITE); /* h^-3 overflows */
    CHECK_STATUS(undex_kernel_w_dw(0, 3, 0.5, 1.0, NULL, &dw), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_kernel_w_dw(0, 3, 0.5, 1.0, &w, NULL), UNDEX_STATUS_NULL_POINTER);
    CHECK(w == -7.0 && dw == -7.0);
    CHECK_STATUS(undex_kernel_w_grad(0, 3, NULL, 1.0, &w, g), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_kernel_w_grad(0, 3, dx, 1.0, NULL, g), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_kernel_w_grad(0, 3, dx, 1.0, &w, NULL), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_kernel_w_grad(5, 3, dx, 1.0, &w, g), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_grad(0, 9, dx, 1.0, &w, g), UNDEX_STATUS_OUT_OF_RANGE);
    const double nan_dx[3] = {0.1, NAN, 0.3};
    CHECK_STATUS(undex_kernel_w_grad(0, 3, nan_dx, 1.0, &w, g), UNDEX_STATUS_NON_FINITE);
    CHECK_STATUS(undex_kernel_w_grad(0, 3, dx, 0.0, &w, g), UNDEX_STATUS_NON_POSITIVE);
    CHECK(w == -7.0 && g[0] == -7.0 && g[1] == -7.0 && g[2] == -7.0);
    double gr = -7.0, gz = -7.0;
    CHECK_STATUS(undex_kernel_w_grad_axisymmetric(0, 0.1, 0.2, 1.0, &w, NULL, &gz), UNDEX_STATUS_NULL_POINTER);
    CHECK_STATUS(undex_kernel_w_grad_axisymmetric(3, 0.1, 0.2, 1.0, &w, &gr, &gz), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_w_grad_axisymmetric(0, NAN, 0.2, 1.0, &w, &gr, &gz), UNDEX_STATUS_NON_FINITE);
    CHECK(w == -7.0 && gr == -7.0 && gz == -7.0);
    double s = -7.0;
    CHECK_STATUS(undex_kernel_support(2, &s), UNDEX_STATUS_OUT_OF_RANGE);
    CHECK_STATUS(undex_kernel_support(0, NULL), UNDEX_STATUS_NULL_POINTER);
    CHECK(s == -7.0);
}

int main(void) {
    RUN(test_lattice_normalisation_every_kind_and_dimension);
    RUN(test_published_normalisation_constants);
    RUN(test_compact_support_sign_and_derivative);
    RUN(test_gradient_form);
    RUN(test_axisymmetric_is_the_2d_kernel_in_the_meridian_plane);
    RUN(test_error_paths_leave_outputs_untouched);
    return check_summary("test_kernel");
}
