/*
 * check.h: a tiny assertion harness for the undex C tests (header-only; every test_*.c may use it).
 *
 *   static void test_something(void) { CHECK(x > 0); CHECK_CLOSE(p, 21.0e9, 1e-3); }
 *   int main(void) { RUN(test_something); return check_summary("test_area"); }
 *
 * Every failed check prints file:line, the expression and the numbers involved; RUN prints one line
 * per test case; check_summary prints "<name>: N passed, M failed" and returns the exit status.
 * A test program must exit 0 only when every check passed.
 */
#ifndef UNDEX_FFI_TESTS_CHECK_H
#define UNDEX_FFI_TESTS_CHECK_H

#include <math.h>
#include <stdio.h>

#include "undex.h"

static int check_checks = 0;   /* checks evaluated in the current test case */
static int check_failed = 0;   /* checks failed in the current test case */
static int check_cases_passed = 0;
static int check_cases_failed = 0;

/* Records one check; prints file:line and the message when it fails. */
#define CHECK_MSG(cond, ...)                                                                          \
    do {                                                                                              \
        check_checks++;                                                                               \
        if (!(cond)) {                                                                                \
            check_failed++;                                                                           \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond);                  \
            fprintf(stderr, __VA_ARGS__);                                                             \
            fputc('\n', stderr);                                                                      \
        }                                                                                             \
    } while (0)

#define CHECK(cond) CHECK_MSG(cond, "%s", "false")

/* |got/want - 1| <= rtol (want != 0), printing both numbers either way. */
#define CHECK_CLOSE(got, want, rtol)                                                                  \
    do {                                                                                              \
        const double check_g_ = (got), check_w_ = (want), check_t_ = (rtol);                         \
        const double check_e_ = fabs(check_g_ / check_w_ - 1.0);                                     \
        printf("    %s = %.10g vs %s = %.10g (rel. diff %.3g, tol %.3g)\n", #got, check_g_, #want,    \
               check_w_, check_e_, check_t_);                                                         \
        CHECK_MSG(isfinite(check_g_) && check_e_ <= check_t_, "got %.17g, want %.17g, rel. diff %.3g", \
                  check_g_, check_w_, check_e_);                                                      \
    } while (0)

/* |got - want| <= atol. */
#define CHECK_NEAR(got, want, atol)                                                                   \
    do {                                                                                              \
        const double check_g_ = (got), check_w_ = (want), check_t_ = (atol);                         \
        CHECK_MSG(isfinite(check_g_) && fabs(check_g_ - check_w_) <= check_t_,                        \
                  "got %.17g, want %.17g, abs. diff %.3g > %.3g", check_g_, check_w_,                 \
                  fabs(check_g_ - check_w_), check_t_);                                               \
    } while (0)

/* A call returns the expected status. */
#define CHECK_STATUS(call, expected)                                                                  \
    do {                                                                                              \
        const UndexStatus check_s_ = (call);                                                          \
        const UndexStatus check_x_ = (expected);                                                      \
        CHECK_MSG(check_s_ == check_x_, "returned %u (%s), expected %s = %u", (unsigned)check_s_,     \
                  undex_status_message(check_s_), #expected, (unsigned)check_x_);                     \
    } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, UNDEX_STATUS_OK)

/* Runs one test case and prints one line for it. */
#define RUN(fn)                                                                                       \
    do {                                                                                              \
        check_checks = 0;                                                                             \
        check_failed = 0;                                                                             \
        fn();                                                                                         \
        if (check_failed == 0 && check_checks > 0) {                                                  \
            check_cases_passed++;                                                                     \
            printf("  ok    %-48s (%d checks)\n", #fn, check_checks);                                 \
        } else {                                                                                      \
            check_cases_failed++;                                                                     \
            printf("  FAIL  %-48s (%d of %d checks failed)\n", #fn, check_failed, check_checks);      \
        }                                                                                             \
        fflush(stdout);                                                                               \
    } while (0)

/* Prints the program's summary line; returns 0 only if every case passed. */
static inline int check_summary(const char *name) {
    printf("%s: %d passed, %d failed\n", name, check_cases_passed, check_cases_failed);
    return check_cases_failed == 0 && check_cases_passed > 0 ? 0 : 1;
}

#endif /* UNDEX_FFI_TESTS_CHECK_H */
