/* check.c — see check.h. */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed, failed; /* test-program state, not library state */

static bool report(const char *name, bool ok, const char *detail)
{
    printf("%-4s  %s%s%s\n", ok ? "ok" : "FAIL", name, detail[0] ? ": " : "", detail);
    if (ok)
        passed++;
    else
        failed++;
    fflush(stdout);
    return ok;
}

bool check_rel(const char *name, double got, double want, double rel)
{
    char d[256];
    double err = fabs(got - want) / (want != 0 ? fabs(want) : 1.0);
    snprintf(d, sizeof d, "got %.10g, want %.10g (rel err %.3g, tol %.3g)", got, want, err, rel);
    return report(name, isfinite(got) && err <= rel, d);
}

bool check_abs(const char *name, double got, double want, double abs)
{
    char d[256];
    snprintf(d, sizeof d, "got %.10g, want %.10g (abs err %.3g, tol %.3g)", got, want,
             fabs(got - want), abs);
    return report(name, isfinite(got) && fabs(got - want) <= abs, d);
}

bool check_true(const char *name, bool cond) { return report(name, cond, ""); }

bool check_int(const char *name, long got, long want)
{
    char d[128];
    snprintf(d, sizeof d, "got %ld, want %ld", got, want);
    return report(name, got == want, d);
}

bool check_contains(const char *name, const char *message, const char *needle)
{
    char d[1200];
    snprintf(d, sizeof d, "message \"%s\" should contain \"%s\"", message ? message : "(null)", needle);
    return report(name, message && strstr(message, needle) != NULL, d);
}

int check_summary(void)
{
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
