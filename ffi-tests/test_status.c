/*
 * C tests of the status codes: stable numbers (part of the ABI) and undex_status_message for every
 * code: never NULL, non-empty, distinct, and a distinct fallback for unknown codes.
 */
#include <stdint.h>
#include <string.h>

#include "check.h"

/* The numbers are part of the ABI: they never change (new codes are only appended). */
_Static_assert(UNDEX_STATUS_OK == 0, "status numbering");
_Static_assert(UNDEX_STATUS_NULL_POINTER == 1, "status numbering");
_Static_assert(UNDEX_STATUS_LENGTH_MISMATCH == 2, "status numbering");
_Static_assert(UNDEX_STATUS_NON_FINITE == 3, "status numbering");
_Static_assert(UNDEX_STATUS_NON_POSITIVE == 4, "status numbering");
_Static_assert(UNDEX_STATUS_OUT_OF_RANGE == 5, "status numbering");
_Static_assert(UNDEX_STATUS_INVALID_PARAMETER == 6, "status numbering");
_Static_assert(UNDEX_STATUS_COMPRESSION_LIMIT == 7, "status numbering");
_Static_assert(UNDEX_STATUS_NEIGHBOUR_OVERFLOW == 8, "status numbering");
_Static_assert(UNDEX_STATUS_CELL_OVERFLOW == 9, "status numbering");
_Static_assert(UNDEX_STATUS_WORKSPACE_TOO_SMALL == 10, "status numbering");
_Static_assert(UNDEX_STATUS_SINGULAR_MATRIX == 11, "status numbering");
_Static_assert(UNDEX_STATUS_FILM_CLOSED == 12, "status numbering");
_Static_assert(UNDEX_STATUS_PARTICLE_LOST == 13, "status numbering");
_Static_assert(UNDEX_STATUS_NOT_CONVERGED == 14, "status numbering");
_Static_assert(UNDEX_STATUS_PANIC == 15, "status numbering");
_Static_assert(UNDEX_STATUS_INVALID_STATE == 16, "status numbering");
_Static_assert(sizeof(UndexStatus) == sizeof(uint32_t), "UndexStatus is a uint32_t");

#define MAX_CODES 256

static void test_every_message_is_distinct_and_non_null(void) {
    const char *unknown = undex_status_message(UINT32_MAX);
    CHECK(unknown != NULL && unknown[0] != '\0');
    CHECK(undex_status_message(1000000u) == unknown || strcmp(undex_status_message(1000000u), unknown) == 0);
    /* Known codes are 0..n-1: the first code answered by the fallback ends them (appended codes
     * are covered automatically). */
    const char *msgs[MAX_CODES];
    uint32_t n = 0;
    while (n < MAX_CODES) {
        const char *m = undex_status_message(n);
        CHECK(m != NULL);
        if (m == NULL || strcmp(m, unknown) == 0) break;
        msgs[n++] = m;
    }
    printf("    %u known status codes; unknown codes read \"%s\"\n", n, unknown);
    CHECK(n >= (uint32_t)UNDEX_STATUS_INVALID_STATE + 1);
    CHECK(strcmp(undex_status_message(UNDEX_STATUS_OK), "success") == 0);
    int dup = 0, empty = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (msgs[i][0] == '\0') empty++;
        for (uint32_t k = 0; k < i; k++)
            if (strcmp(msgs[i], msgs[k]) == 0) dup++;
    }
    CHECK_MSG(dup == 0 && empty == 0, "%d duplicate and %d empty messages", dup, empty);
    for (uint32_t i = n; i < n + 8; i++) CHECK(strcmp(undex_status_message(i), unknown) == 0);
}

int main(void) {
    RUN(test_every_message_is_distinct_and_non_null);
    return check_summary("test_status");
}
