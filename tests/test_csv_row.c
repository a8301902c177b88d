/* test_csv_row.c — the fast CSV number formatter against strtod. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "io/csv_format.h"

int main(void)
{
    /* A deterministic spread of magnitudes and signs (LCG, not rand()). */
    unsigned long long s = 12345;
    double worst = 0.0;
    int n = 200000;
    for (int i = 0; i < n; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        double u = (double)(s >> 11) / 9007199254740992.0;
        double e = -20.0 + 40.0 * u;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        double m = 1.0 + 9.0 * (double)(s >> 11) / 9007199254740992.0;
        double x = (i % 2 ? -1.0 : 1.0) * m * pow(10.0, floor(e));
        char buf[32];
        int len = ds_csv_format(buf, x);
        buf[len] = '\0';
        double back = strtod(buf, NULL);
        double rel = fabs(back - x) / fabs(x);
        if (rel > worst)
            worst = rel;
    }
    check_true("200000 random values round-trip within one unit of the 9th digit",
               worst < 1e-8);
    printf("      worst relative error %.3g\n", worst);
    const double exact[] = {0.0, 1.0, -2.5, 1e-13, 48000.0, 0.05, 999999999.6, 9.999999996e-7};
    const double want[] = {0.0, 1.0, -2.5, 1e-13, 48000.0, 0.05, 1e9, 1e-6};
    for (int i = 0; i < 8; i++) {
        char buf[32], name[96];
        int len = ds_csv_format(buf, exact[i]);
        buf[len] = '\0';
        snprintf(name, sizeof name, "%.17g prints as %s", exact[i], buf);
        check_rel(name, strtod(buf, NULL), want[i], 1e-15);
    }
    char buf[32];
    int len = ds_csv_format(buf, 48000.0);
    buf[len] = '\0';
    check_contains("48000 prints without trailing zeros", buf, "4.8e4");
    return check_summary();
}
