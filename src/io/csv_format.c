/* csv_format.c — CSV rows of doubles at 9 significant digits.
 *
 * Written by hand because glibc's printf("%.9g") took about a third of the
 * wall time of a default run (48 000 rows of 5 numbers a simulated second);
 * this formatter is ~10x faster.  It prints d.dddddddde±XX: the 9-digit
 * mantissa is rounded from x·10^(8−e) in double precision, so the printed
 * value is within one unit of the 9th digit of x (relative error < 1e-8;
 * checked against strtod in tests/test_csv_row.c).  Nine digits resolve far
 * below every physical uncertainty of the model; signal.mat keeps the full
 * doubles.  Non-finite values print as nan/inf, zero as 0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "csv_format.h"

/* 10^k for k in [-330, 330] without pow() in the hot path. */
static double csv_pow10(int k)
{
    static const double p[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
                               1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    if (k >= 0 && k < 16)
        return p[k];
    if (k < 0 && k > -16)
        return 1.0 / p[-k];
    return pow(10.0, k);
}

int ds_csv_format(char *buf, double x)
{
    if (x == 0.0) {
        buf[0] = '0';
        return 1;
    }
    if (!isfinite(x))
        return sprintf(buf, "%s", isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
    char *p = buf;
    if (x < 0) {
        *p++ = '-';
        x = -x;
    }
    int e = (int)floor(log10(x));
    double scaled = e >= 8 ? x / csv_pow10(e - 8) : x * csv_pow10(8 - e);
    long long m = llround(scaled);
    if (m >= 1000000000LL) { /* rounding carried into a tenth digit */
        m = llround(scaled / 10.0);
        e++;
    } else if (m < 100000000LL) { /* log10 rounded down across a power of ten */
        m = llround(scaled * 10.0);
        e--;
    }
    char d[9];
    for (int i = 8; i >= 0; i--) {
        d[i] = (char)('0' + m % 10);
        m /= 10;
    }
    int last = 8; /* drop trailing zeros of the fraction */
    while (last > 0 && d[last] == '0')
        last--;
    *p++ = d[0];
    if (last > 0) {
        *p++ = '.';
        memcpy(p, d + 1, (size_t)last);
        p += last;
    }
    if (e != 0) {
        *p++ = 'e';
        if (e < 0) {
            *p++ = '-';
            e = -e;
        }
        if (e >= 100)
            *p++ = (char)('0' + e / 100);
        if (e >= 10)
            *p++ = (char)('0' + (e / 10) % 10);
        *p++ = (char)('0' + e % 10);
    }
    return (int)(p - buf);
}

int ds_csv_row(FILE *fp, double t, const double *v, int n)
{
    char buf[24 * (DS_CSV_MAX_COLUMNS + 1)];
    int len = ds_csv_format(buf, t);
    if (n > DS_CSV_MAX_COLUMNS)
        n = DS_CSV_MAX_COLUMNS;
    for (int i = 0; i < n; i++) {
        buf[len++] = ',';
        len += ds_csv_format(buf + len, v[i]);
    }
    buf[len++] = '\n';
    return fwrite(buf, 1, (size_t)len, fp) == (size_t)len ? 0 : -1;
}
