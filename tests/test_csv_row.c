/* test_csv_row.c — the fast CSV number formatter against strtod, and byte
 * for byte against its first version (kept below as the oracle) on millions
 * of values: random bit patterns, random mantissas over exponents
 * −300..+308, powers of ten and their neighbours, rounding ties of the 9th
 * digit and their neighbours, the values of a default run; below 1e-300,
 * where the first version printed garbage, against printf's %.8e. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "dentsim/config.h"
#include "dentsim/csv.h"
#include "sim_fixture.h"

/* ---- The oracle: the first ds_csv_format, verbatim (floor(log10), pow,
 * llround, digit loop).  Valid for |x| >= 1e-300 or x == 0 or non-finite;
 * below 1e-300 10^(8−e) overflows to inf and it prints garbage. */
static double oracle_pow10(int k)
{
    static const double p[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
                               1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    if (k >= 0 && k < 16)
        return p[k];
    if (k < 0 && k > -16)
        return 1.0 / p[-k];
    return pow(10.0, k);
}

static int oracle_format(char *buf, double x)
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
    double scaled = e >= 8 ? x / oracle_pow10(e - 8) : x * oracle_pow10(8 - e);
    long long m = llround(scaled);
    if (m >= 1000000000LL) {
        m = llround(scaled / 10.0);
        e++;
    } else if (m < 100000000LL) {
        m = llround(scaled * 10.0);
        e--;
    }
    char d[9];
    for (int i = 8; i >= 0; i--) {
        d[i] = (char)('0' + m % 10);
        m /= 10;
    }
    int last = 8;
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

/* ---- An independent oracle for |x| < 1e-300: glibc's correctly rounded
 * %.8e, rewritten into the CSV form (trailing zeros and '+' dropped).  It
 * rounds the exact decimal value once, the formatter rounds x·10^(8−e) in
 * double, so they may differ only within ~1e-15 of a tie. */
static int printf_format(char *buf, double x)
{
    char s[40];
    snprintf(s, sizeof s, "%.8e", x);
    char *e = strchr(s, 'e');
    int ex = atoi(e + 1);
    *e = '\0';
    size_t n = strlen(s);
    while (s[n - 1] == '0')
        n--;
    if (s[n - 1] == '.')
        n--;
    memcpy(buf, s, n);
    if (ex != 0)
        n += (size_t)sprintf(buf + n, "e%d", ex);
    return (int)n;
}

/* ---- Comparison bookkeeping. */
typedef struct tally {
    long compared, mismatched;
    double worst_rel; /* strtod round trip */
    char first[160];  /* first mismatch, for the log */
} tally;

static void compare(tally *t, double x, int (*oracle)(char *, double))
{
    char a[40], b[40];
    int la = ds_csv_format(a, x), lb = oracle(b, x);
    a[la] = '\0';
    b[lb] = '\0';
    t->compared++;
    if (la != lb || memcmp(a, b, (size_t)la) != 0) {
        if (t->mismatched++ == 0)
            snprintf(t->first, sizeof t->first, "%a (%.17g): new %s, oracle %s", x, x, a, b);
    }
    if (isfinite(x) && x != 0.0) {
        double rel = fabs(strtod(a, NULL) - x) / fabs(x);
        if (rel > t->worst_rel)
            t->worst_rel = rel;
    }
}

/* Byte comparison with the first version where it is valid, printf below. */
static void compare_any(tally *t, double x)
{
    if (!isfinite(x) || x == 0.0 || fabs(x) >= 1e-300)
        compare(t, x, oracle_format);
    else
        compare(t, x, printf_format);
}

static void report(const char *what, const tally *t)
{
    char name[200];
    snprintf(name, sizeof name, "%s: %ld values print byte-identical to the oracle",
             what, t->compared);
    check_int(name, t->mismatched, 0);
    if (t->mismatched)
        printf("      first mismatch %s\n", t->first);
    snprintf(name, sizeof name, "%s: strtod round trip within one unit of the 9th digit", what);
    check_true(name, t->worst_rel < 1e-8);
    printf("      worst relative error %.3g\n", t->worst_rel);
}

/* A deterministic generator (64-bit LCG; the high bits are used). */
static uint64_t lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s;
}

static double unit(uint64_t *s) /* [0, 1) */
{
    return (double)(lcg(s) >> 11) / 9007199254740992.0;
}

static double from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

static double nearest_pow10(int k) /* the double nearest 10^k */
{
    char s[16];
    snprintf(s, sizeof s, "1e%d", k);
    return strtod(s, NULL);
}

/* x and its neighbours up to `ulps` ulps either side, with both signs. */
static void compare_around(tally *t, double x, int ulps)
{
    double up = x, down = x;
    compare_any(t, x);
    compare_any(t, -x);
    for (int j = 0; j < ulps; j++) {
        up = nextafter(up, INFINITY);
        down = nextafter(down, 0.0);
        compare_any(t, up);
        compare_any(t, -up);
        compare_any(t, down);
        compare_any(t, -down);
    }
}

static void random_bit_patterns(void)
{
    tally t = {0};
    uint64_t s = 1;
    for (int i = 0; i < 1000000; i++)
        compare_any(&t, from_bits(lcg(&s))); /* includes nan, inf, subnormals */
    report("1e6 random bit patterns", &t);
}

static void random_mantissas_across_exponents(void)
{
    tally t = {0};
    uint64_t s = 2;
    for (int i = 0; i < 1000000; i++) {
        int k = -300 + (int)(unit(&s) * 609.0); /* -300..308 */
        double x = (1.0 + 9.0 * unit(&s)) * nearest_pow10(k);
        compare_any(&t, (i & 1) ? -x : x);
    }
    report("1e6 random mantissas times 10^k, k in [-300, 308]", &t);
}

/* Powers of ten, 9.999999995·10^k (the carry into a tenth digit) and the
 * edges of the band where the formatter falls back to log10. */
static void powers_of_ten_and_neighbours(void)
{
    tally t = {0};
    for (int k = -300; k <= 308; k++) {
        double p = nearest_pow10(k);
        compare_around(&t, p, 40);
        compare_around(&t, 9.999999995 * p, 8);
        compare_around(&t, 9.9999999949999 * p, 2);
        for (int j = 1; j <= 30; j++) {
            double d = (double)j * 1e-11; /* 1e-11 .. 3e-10 either side */
            compare_around(&t, p * (1.0 + d), 1);
            compare_around(&t, p * (1.0 - d), 1);
        }
    }
    report("powers of ten 1e-300..1e308 and their neighbours", &t);
}

/* Decimal ties d.dddddddd5·10^k (the nearest double to each, from strtod)
 * and a few ulps either side: where a different rounding would show. */
static void rounding_ties(void)
{
    tally t = {0};
    uint64_t s = 3;
    for (int i = 0; i < 150000; i++) {
        long n = 100000000L + (long)(unit(&s) * 899999999.0);
        int k = -300 + (int)(unit(&s) * 608.0);
        char str[40];
        snprintf(str, sizeof str, "%ld5e%d", n, k - 9); /* n.5 · 10^(k-8) */
        double x = strtod(str, NULL);
        if (isfinite(x))
            compare_around(&t, x, 3);
    }
    /* Exact ties: small integers + 0.5 times powers of two are exact. */
    for (long n = 100000000L; n < 100000000L + 20000L; n++)
        compare_around(&t, (double)n + 0.5, 1);
    report("rounding ties of the 9th digit and their neighbours", &t);
}

/* Below 1e-300 (including all subnormals) the first version was wrong; the
 * formatter must match printf's correctly rounded 9 digits. */
static void tiny_values_and_subnormals(void)
{
    tally t = {0};
    uint64_t s = 4;
    for (int i = 0; i < 300000; i++) {
        double sub = from_bits(lcg(&s) >> 12);               /* a subnormal */
        double tiny = from_bits(lcg(&s) % 0x01c0000000000000ULL); /* < ~1e-300 */
        compare_any(&t, (i & 1) ? -sub : sub);
        if (fabs(tiny) < 1e-300)
            compare_any(&t, tiny);
    }
    compare_around(&t, DBL_TRUE_MIN, 20);
    compare_around(&t, DBL_MIN, 20);
    compare_around(&t, 1e-300, 20);
    report("subnormals and values below 1e-300 (oracle: printf %.8e)", &t);
}

/* The numbers a default run writes: time, the four outputs, ball forces,
 * the frequency axis and the amplitude spectrum of ax. */
static void values_of_a_default_run(void)
{
    ds_config cfg;
    ds_config_default(&cfg);
    sim_trace tr;
    sim_trace_run(&tr, &cfg, NULL);
    tally t = {0};
    for (long k = 0; k < tr.n; k++) {
        compare_any(&t, tr.t[k]);
        for (int i = 0; i < tr.n_out; i++)
            compare_any(&t, tr.out[k * tr.n_out + i]);
        for (int j = 0; j < tr.balls; j++)
            compare_any(&t, tr.q[k * tr.balls + j]);
    }
    double *ax = sim_trace_column(&tr, 2);
    double *amp = sim_amplitude_spectrum(ax, tr.n);
    for (long j = 0; j <= tr.n / 2; j++) {
        compare_any(&t, (double)j * tr.fs / (double)tr.n);
        compare_any(&t, amp[j]);
    }
    free(amp);
    free(ax);
    sim_trace_free(&tr);
    report("values of a default run", &t);
}

/* The abscissa of a row is exact to the sample: t = k/fs for rates from
 * 8 kHz to 10 MHz and durations to 10 000 s reads back within 1e-12 s (10^-d
 * beyond 9007 s, where d decimals keep t·10^d below 2^53), so round(t·fs)
 * is k and the spacing is 1/fs; the oracle is strtod of the text. */
static void time_column_is_exact_to_the_sample(void)
{
    static const double rates[] = {8000.0, 12000.0, 44100.0, 48000.0, 96000.0, 1e7};
    FILE *fp = tmpfile();
    if (!fp) {
        check_true("tmpfile for the time test", false);
        return;
    }
    double worst = 0.0;
    long wrong = 0, count = 0;
    uint64_t seed = 12345;
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++)
        for (int i = 0; i < 20000; i++) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            double u = (double)(seed >> 11) / 9007199254740992.0;
            long long k = (long long)(u * u * 1e4 * rates[r]); /* t up to 10 000 s */
            double t = (double)k / rates[r];
            rewind(fp);
            ds_csv_row(fp, t, NULL, 0);
            fflush(fp);
            char text[64] = "";
            rewind(fp);
            if (!fgets(text, sizeof text, fp))
                break;
            double back = strtod(text, NULL);
            int d = 12;
            while (d > 0 && t * pow(10.0, d) >= 9007199254740992.0)
                d--;
            double bound = 0.5 * pow(10.0, -d) + 4.0 * DBL_EPSILON * t;
            worst = fmax(worst, fabs(back - t) / bound);
            wrong += llround(back * rates[r]) != k;
            count++;
        }
    fclose(fp);
    printf("      %ld times: worst error %.3g of the half-decimal bound\n", count, worst);
    check_true("every time reads back within half its last decimal", worst <= 1.0);
    check_int("round(t fs) gives back every sample index", wrong, 0);
}

/* ---- The abscissa's oracle: the first fixed-point writer, verbatim
 * (llround, digit loops of % and /, trailing zeros divided off), for
 * 0 <= t < 1e9; a row "t\n" of ds_csv_row must equal its text. */
static int oracle_fixed(char *p0, double t)
{
    static const uint64_t p10[13] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull,
                                     1000000ull, 10000000ull, 100000000ull, 1000000000ull,
                                     10000000000ull, 100000000000ull, 1000000000000ull};
    char *p = p0;
    int d = 12;
    while (d > 0 && t * (double)p10[d] >= 9007199254740992.0)
        d--;
    uint64_t q = (uint64_t)llround(t * (double)p10[d]);
    uint64_t ip = q / p10[d], fp = q % p10[d];
    char digits[24];
    int k = 0;
    do
        digits[k++] = (char)('0' + ip % 10);
    while ((ip /= 10) != 0);
    while (k > 0)
        *p++ = digits[--k];
    if (fp) {
        while (fp % 10 == 0) {
            fp /= 10;
            d--;
        }
        *p++ = '.';
        for (int i = d - 1; i >= 0; i--, fp /= 10)
            p[i] = (char)('0' + fp % 10);
        p += d;
    }
    return (int)(p - p0);
}

/* ds_csv_row(fp, t, NULL, 0) against oracle_fixed: sample times k/fs,
 * spectrum bins j·df, random t over [1e-14, 1e9) log-uniform, t around the
 * 2^52 and 2^53 limits of t·10^d and the 0.5 rounding edge of t·10^12. */
static void abscissa_equals_the_first_version(void)
{
    FILE *fp = tmpfile();
    if (!fp) {
        check_true("tmpfile for the abscissa test", false);
        return;
    }
    long compared = 0, wrong = 0;
    char first[160] = "";
    uint64_t seed = 777;
    double edges[] = {0.0, 4e-13, 5e-13, 4.9999999999999996e-13, 5.0000000000000002e-13,
                      1e-12, 1.5e-12, 4503.599627370496, 9007.199254740992, 4503.6, 9007.2,
                      45035.99627370496, 90071.99254740992, 999999999.9999999};
    for (int i = 0; i < 600000; i++) {
        double t;
        if (i < (int)(sizeof edges / sizeof edges[0]))
            t = edges[i];
        else if (i % 4 == 0) {
            double u = (double)(lcg(&seed) >> 11) / 9007199254740992.0;
            t = pow(10.0, -14.0 + 23.0 * u);
        } else if (i % 4 == 1) {
            static const double rates[] = {12000.0, 44100.0, 48000.0, 96000.0};
            double u = (double)(lcg(&seed) >> 11) / 9007199254740992.0;
            double fs = rates[i % 16 / 4];
            t = (double)(long long)(u * u * 2e4 * fs) / fs;
        } else if (i % 4 == 2) {
            static const double dfs[] = {0.25, 1.0, 0.5, 48000.0 / 65536.0};
            t = (double)(i / 4 % 200000) * dfs[i % 16 / 4 % 4];
        } else { /* the neighbours of the 2^52, 2^53 limits of t·10^d */
            int d = 8 + i / 4 % 5; /* 2^53 / 10^8 < 1e9, the fixed range */
            double lim = ldexp(1.0, 52 + i / 4 % 2) / pow(10.0, d);
            t = nextafter(lim, i % 8 < 4 ? 0.0 : 1e9);
            for (int k = (int)(lcg(&seed) >> 60); k > 0; k--)
                t = nextafter(t, i % 3 ? 0.0 : 1e9);
        }
        char want[64], got[64] = "";
        int lw = oracle_fixed(want, t);
        want[lw++] = '\n';
        want[lw] = '\0';
        rewind(fp);
        ds_csv_row(fp, t, NULL, 0);
        fflush(fp);
        rewind(fp);
        if (!fgets(got, sizeof got, fp))
            break;
        compared++;
        if (strcmp(got, want) != 0 && wrong++ == 0)
            snprintf(first, sizeof first, "%.17g: new %.30s oracle %.30s", t, got, want);
    }
    fclose(fp);
    char name[120];
    snprintf(name, sizeof name, "%ld abscissae print as the first version printed them",
             compared);
    check_int(name, wrong, 0);
    if (wrong)
        printf("      first mismatch %s\n", first);
}

/* ds_csv_series equals its rows written one by one with ds_csv_row, over
 * several of its 64 KiB blocks (30 000 rows, about 600 kB). */
static void series_equals_its_rows(void)
{
    enum { N = 30000 };
    static double v[N];
    uint64_t seed = 99;
    for (int j = 0; j < N; j++)
        v[j] = (j % 7 ? 1.0 : -1.0) * pow(10.0, -12.0 + 8.0 * (double)(lcg(&seed) >> 11) /
                                                     9007199254740992.0);
    v[5] = 0.0;
    v[6] = NAN;
    FILE *a = tmpfile(), *b = tmpfile();
    if (!a || !b) {
        check_true("tmpfiles for the series test", false);
        return;
    }
    int st = ds_csv_series(a, 0.25, v, N);
    for (int j = 0; j < N; j++)
        ds_csv_row(b, (double)j * 0.25, &v[j], 1);
    long la = ftell(a), lb = ftell(b);
    rewind(a);
    rewind(b);
    long same = 0;
    int ca, cb;
    while ((ca = getc(a)) != EOF && (cb = getc(b)) != EOF && ca == cb)
        same++;
    fclose(a);
    fclose(b);
    check_true("ds_csv_series reports success", st == 0);
    check_true("the series spans several 64 KiB blocks", la > 4 * 65536);
    check_int("ds_csv_series's bytes equal its rows' (length)", la, lb);
    check_int("ds_csv_series's bytes equal its rows' (bytes equal)", same, lb);
}

/* A whole row through ds_csv_row equals the oracle's numbers joined. */
static void rows_join_numbers_with_commas(void)
{
    double v[DS_CSV_MAX_COLUMNS + 3];
    for (int i = 0; i < DS_CSV_MAX_COLUMNS + 3; i++)
        v[i] = -1.23456789e-299 * (double)(i + 1);
    v[0] = NAN;
    v[1] = INFINITY;
    v[2] = -INFINITY;
    v[3] = -0.0;
    v[4] = 48000.0;
    FILE *fp = tmpfile();
    if (!fp) {
        check_true("tmpfile for the row test", false);
        return;
    }
    int st1 = ds_csv_row(fp, 5e-2, v, 4);
    int st2 = ds_csv_row(fp, -1.7976931348623157e308, v, DS_CSV_MAX_COLUMNS + 3);
    char want[4096];
    size_t w = 0;
    for (int row = 0; row < 2; row++) {
        int n = row == 0 ? 4 : DS_CSV_MAX_COLUMNS + 3; /* longer rows go out whole */
        /* the abscissa: 5e-2 in fixed point, a negative one in 9 digits */
        if (row == 0)
            w += (size_t)snprintf(want + w, sizeof want - w, "0.05");
        else
            w += (size_t)oracle_format(want + w, -1.7976931348623157e308);
        for (int i = 0; i < n; i++) {
            want[w++] = ',';
            w += (size_t)oracle_format(want + w, v[i]);
        }
        want[w++] = '\n';
    }
    want[w] = '\0';
    char got[4096];
    rewind(fp);
    size_t g = fread(got, 1, sizeof got - 1, fp);
    got[g] = '\0';
    fclose(fp);
    check_true("ds_csv_row reports success", st1 == 0 && st2 == 0);
    check_int("two rows (4 and 69 columns) have the oracle's length", (long)g, (long)w);
    check_true("two rows equal the oracle's numbers joined by commas", strcmp(got, want) == 0);
    char first[64];
    snprintf(first, sizeof first, "%.*s", (int)strcspn(got, "\n") + 1, got);
    check_contains("the first row is the time, nan, inf, -inf, 0 and a newline", first,
                   "0.05,nan,inf,-inf,0\n");
}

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
    len = ds_csv_format(buf, DBL_TRUE_MIN);
    buf[len] = '\0';
    check_contains("the smallest subnormal prints as 4.94065646e-324", buf, "4.94065646e-324");

    random_bit_patterns();
    random_mantissas_across_exponents();
    powers_of_ten_and_neighbours();
    rounding_ties();
    tiny_values_and_subnormals();
    values_of_a_default_run();
    time_column_is_exact_to_the_sample();
    abscissa_equals_the_first_version();
    series_equals_its_rows();
    rows_join_numbers_with_commas();
    return check_summary();
}
