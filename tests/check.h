/* check.h — a minimal test harness: named checks of numbers against oracles.
 *
 * Each check prints one line "ok|FAIL  name: got G, want W (tol T)".  A test
 * program ends with `return check_summary();`, which prints
 * "N passed, N failed" and returns non-zero if anything failed. */
#ifndef DS_TEST_CHECK_H
#define DS_TEST_CHECK_H

#include <stdbool.h>

/* |got - want| <= rel * |want| */
bool check_rel(const char *name, double got, double want, double rel);
/* |got - want| <= abs */
bool check_abs(const char *name, double got, double want, double abs);
/* a boolean condition, with a formatted description */
bool check_true(const char *name, bool cond);
/* integers equal */
bool check_int(const char *name, long got, long want);
/* the message contains `needle` (case-sensitive) */
bool check_contains(const char *name, const char *message, const char *needle);
int check_summary(void);

#endif
