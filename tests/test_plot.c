/* test_plot.c — the plotting module writes real PNG and SVG files of the
 * requested size, draws what it is given where it should, and fails cleanly.
 *
 * Oracles: the PNG IHDR chunk (bytes 16–23, big-endian width and height);
 * the SVG root's width/height attributes; cairo's SVG output draws text as
 * one <use> glyph reference per character (blanks included), so the
 * difference in <use> count between a figure with and without a text equals
 * the number of characters of that text; marker lines and spikes are located
 * through the path coordinates, whose mapping from data must be affine. */
#include <dirent.h>
#include <ftw.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dentsim/constants.h"
#include "check.h"
#include "dentsim/outfile.h"
#include "dentsim/plot.h"

/* Figures go to OUT inside a fresh temporary directory (the test changes
 * into it first), removed at the end when every check passed. */
#define OUT "plot_test_out"

/* ---- file helpers */

static char *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    size_t got = fread(buf, 1, (size_t)n, fp);
    buf[got] = '\0';
    fclose(fp);
    if (len)
        *len = got;
    return buf;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static int png_size(const char *path, long *w, long *h)
{
    size_t n = 0;
    unsigned char *b = (unsigned char *)slurp(path, &n);
    int ok = b && n >= 24 && memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0 && memcmp(b + 12, "IHDR", 4) == 0;
    if (ok) {
        *w = ((long)b[16] << 24) | ((long)b[17] << 16) | ((long)b[18] << 8) | b[19];
        *h = ((long)b[20] << 24) | ((long)b[21] << 16) | ((long)b[22] << 8) | b[23];
    }
    free(b);
    return ok;
}

/* The number in attribute name="NNNunit" of the <svg> element, and its unit. */
static double svg_attr(const char *svg, const char *name, char *unit, size_t nunit)
{
    const char *root = strstr(svg, "<svg");
    char key[32];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = root ? strstr(root, key) : NULL;
    if (!p)
        return NAN;
    char *end;
    double v = strtod(p + strlen(key), &end);
    size_t k = 0;
    while (*end && *end != '"' && k + 1 < nunit)
        unit[k++] = *end++;
    unit[k] = '\0';
    return v;
}

static long count(const char *hay, const char *needle)
{
    long n = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    return n;
}

static long count_glyphs(const char *path)
{
    char *s = slurp(path, NULL);
    long n = s ? count(s, "<use") : -1;
    free(s);
    return n;
}

/* Does a path's style have stroke colour (r,g,b) (0..255)? */
static int stroke_is(const char *style_start, const char *style_end, int r, int g, int b)
{
    const char *p = strstr(style_start, "stroke:rgb(");
    if (!p || p > style_end)
        return 0;
    double c[3];
    if (sscanf(p, "stroke:rgb(%lf%%,%lf%%,%lf%%)", &c[0], &c[1], &c[2]) != 3)
        return 0;
    return fabs(c[0] - r / 2.55) < 0.05 && fabs(c[1] - g / 2.55) < 0.05 && fabs(c[2] - b / 2.55) < 0.05;
}

/* Visit the coordinates of every <path> stroked in colour (r,g,b). */
typedef void (*point_fn)(double x, double y, int first, void *ctx);
static void for_paths(const char *svg, int r, int g, int b, point_fn fn, void *ctx)
{
    for (const char *p = svg; (p = strstr(p, "<path ")); p++) {
        const char *end = strstr(p, "/>");
        const char *d = strstr(p, " d=\"");
        if (!end || !d || d > end || !stroke_is(p, end, r, g, b))
            continue;
        const char *q = d + 4;
        int first = 1;
        while (*q && *q != '"') {
            if (*q == 'M' || *q == 'L') {
                double x, y;
                int used = 0;
                if (sscanf(q + 1, " %lf %lf%n", &x, &y, &used) == 2) {
                    fn(x, y, first, ctx);
                    first = 0;
                    q += 1 + used;
                    continue;
                }
            }
            q++;
        }
    }
}

/* ---- collectors */

typedef struct vlines { double x[64]; int n; double lastx; int vertical; } vlines;
static void collect_vertical(double x, double y, int first, void *ctx)
{
    (void)y;
    vlines *v = ctx;
    if (first) { v->lastx = x; return; }
    if (fabs(x - v->lastx) > 1e-6) return; /* not a vertical segment */
    for (int i = 0; i < v->n; i++)
        if (fabs(v->x[i] - x) < 0.01) return;
    if (v->n < 64) v->x[v->n++] = x;
}

typedef struct ylevels { double ymin, ymax; long n; } ylevels;
static void collect_y(double x, double y, int first, void *ctx)
{
    (void)x;
    (void)first;
    ylevels *l = ctx;
    if (l->n == 0 || y < l->ymin) l->ymin = y;
    if (l->n == 0 || y > l->ymax) l->ymax = y;
    l->n++;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---- checks shared by the figure tests */

static void check_files(const char *name, const char *stem, long w, long h)
{
    char png[512], svg[512], msg[600];
    snprintf(png, sizeof png, "%s.png", stem);
    snprintf(svg, sizeof svg, "%s.svg", stem);
    long pw = 0, ph = 0;
    snprintf(msg, sizeof msg, "%s: the PNG is a non-empty PNG file", name);
    check_true(msg, file_size(png) > 1000 && png_size(png, &pw, &ph));
    snprintf(msg, sizeof msg, "%s: the PNG IHDR width is the requested width", name);
    check_int(msg, pw, w);
    snprintf(msg, sizeof msg, "%s: the PNG IHDR height is the requested height", name);
    check_int(msg, ph, h);
    char *s = slurp(svg, NULL);
    char uw[16] = "", uh[16] = "";
    double sw = s ? svg_attr(s, "width", uw, sizeof uw) : NAN;
    double sh = s ? svg_attr(s, "height", uh, sizeof uh) : NAN;
    snprintf(msg, sizeof msg, "%s: the SVG width attribute is the requested width in px", name);
    check_true(msg, sw == (double)w && strcmp(uw, "px") == 0);
    snprintf(msg, sizeof msg, "%s: the SVG height attribute is the requested height in px", name);
    check_true(msg, sh == (double)h && strcmp(uh, "px") == 0);
    free(s);
}

static void path_of(char *buf, size_t n, const char *stem, const char *ext)
{
    snprintf(buf, n, OUT "/%s.%s", stem, ext);
}

static int no_tmp_files(void)
{
    DIR *d = opendir(OUT);
    if (!d)
        return 0;
    int ok = 1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp."))
            ok = 0;
    closedir(d);
    return ok;
}

/* ---- synthetic signals */

static unsigned long lcg_state = 12345;
static double noise(void)
{
    lcg_state = lcg_state * 6364136223846793005UL + 1442695040888963407UL;
    return ((double)(lcg_state >> 11) / 9007199254740992.0 - 0.5);
}

#define NW 100000
static double t_w[NW], a_w[NW];

static void test_waveform(void)
{
    const double fs = 100e3, bpfo = 87.3, fr = 3000.0;
    for (size_t i = 0; i < NW; i++) {
        double t = (double)i / fs;
        double since = fmod(t, 1.0 / bpfo);
        t_w[i] = t;
        a_w[i] = 40.0 * exp(-since * 900.0) * sin(2 * DS_PI * fr * since) + 2.0 * noise();
    }
    ds_error err = {0};
    int st = ds_plot_waveform(OUT, "waveform", t_w, a_w, NW, 3.0 / bpfo - 1e-3, 3.0 / bpfo + 8e-3,
                              "a_x (m/s²)", 0, &err);
    check_int("the waveform figure is written", st, DS_OK);
    if (st) printf("  %s\n", err.message);
    check_files("waveform", OUT "/waveform", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    /* 1e5 points drawn one by one would take > 2 MB of SVG path data;
     * decimated to min/max per pixel column (2 panels × ≤ 2×1200 points) it
     * is a few hundred kB. */
    char svg[256];
    path_of(svg, sizeof svg, "waveform", "svg");
    long sz = file_size(svg);
    printf("  waveform.svg: %ld bytes\n", sz);
    check_true("a 100000-point waveform is decimated to an SVG under 600 kB", sz > 0 && sz < 600000);
}

/* A spike of +1 and one of -0.5 on a zero line of 200000 points, drawn
 * with fixed limits: after decimation both peaks must still be drawn, at
 * heights in the ratio 1 : -0.5 from the zero line (affine y mapping). */
static void test_decimation_keeps_peaks(void)
{
    enum { N = 200000 };
    double *x = malloc(N * sizeof *x), *y = calloc(N, sizeof *y);
    for (size_t i = 0; i < N; i++) x[i] = (double)i;
    y[123457] = 1.0;
    y[150001] = -0.5;
    ds_plot_series s = {.x = x, .y = y, .n = N, .colour = DS_PLOT_GREEN};
    ds_plot_panel p = ds_plot_panel_default();
    p.series = &s;
    p.nseries = 1;
    p.xlabel = "i";
    p.ylabel = "y";
    p.ymin = -1.2;
    p.ymax = 1.2;
    ds_plot_figure fig = {.title = NULL, .panels = &p, .npanels = 1};
    ds_error err = {0};
    check_int("a 200000-point series with two spikes is plotted", ds_plot_write(&fig, OUT "/spikes", 1000, 600, &err), DS_OK);
    char *svg = slurp(OUT "/spikes.svg", NULL);
    ylevels l = {0};
    /* PLplot draws y up; the SVG path coordinates are flipped by a transform,
     * so larger path y is higher data y. */
    if (svg) for_paths(svg, 44, 160, 44, collect_y, &l);
    printf("  spikes: %ld points drawn, path y in [%g, %g]\n", l.n, l.ymin, l.ymax);
    check_true("decimation draws at most 2 points per pixel column (+4)", l.n > 0 && l.n <= 2 * 1000 + 4);
    /* the zero line is the median drawn y */
    double *ys = malloc((size_t)(l.n ? l.n : 1) * sizeof *ys);
    long k = 0;
    for (const char *p2 = svg; svg && k < l.n && (p2 = strstr(p2, "<path ")); p2++) {
        const char *end = strstr(p2, "/>"), *d = strstr(p2, " d=\"");
        if (!end || !d || d > end || !stroke_is(p2, end, 44, 160, 44)) continue;
        for (const char *q = d + 4; *q && *q != '"' && k < l.n; q++) {
            double xx, yy;
            int used = 0;
            if ((*q == 'M' || *q == 'L') && sscanf(q + 1, " %lf %lf%n", &xx, &yy, &used) == 2) {
                ys[k++] = yy;
                q += used;
            }
        }
    }
    qsort(ys, (size_t)k, sizeof *ys, cmp_double);
    double y0 = k ? ys[k / 2] : NAN;
    double up = l.ymax - y0, down = y0 - l.ymin;
    check_rel("the +1 spike survives decimation at twice the height of the -0.5 spike", up / down, 2.0, 0.01);
    free(ys);
    free(svg);
    free(x);
    free(y);
}

static void test_spectrum(void)
{
    enum { N = 8193 };
    static double f[N], a[N];
    for (size_t i = 0; i < N; i++) {
        f[i] = (double)i * 25000.0 / (N - 1);
        a[i] = 1e-3 + 0.5 * exp(-pow((f[i] - 3000.0) / 150.0, 2)) + 0.05 * exp(-pow((f[i] - 87.3) / 5.0, 2));
    }
    ds_error err = {0};
    check_int("the linear amplitude spectrum is written", ds_plot_spectrum(OUT, "spectrum", f, a, N, 10000.0, 0, NULL, 0, &err), DS_OK);
    check_files("spectrum", OUT "/spectrum", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    check_int("the log-amplitude spectrum is written", ds_plot_spectrum(OUT, "spectrum_log", f, a, N, 0.0, 1, NULL, 0, &err), DS_OK);
    check_files("log spectrum", OUT "/spectrum_log", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
}

/* Envelope spectrum with four markers, one beyond fmax. */
static const double bpfo = 87.3, bpfi = 131.7, bsf = 680.0;
static double f_e[4001], a_e[4001];

static int write_envelope(const char *stem, const char *labels[4])
{
    for (size_t i = 0; i < 4001; i++) {
        f_e[i] = (double)i * 0.25;
        double v = 1e-4;
        for (int h = 1; h <= 4; h++)
            v += 1.0 / h * exp(-pow((f_e[i] - h * bpfo) / 1.0, 2));
        a_e[i] = v;
    }
    ds_plot_marker m[4] = {{bpfo, labels[0], 0}, {2 * bpfo, labels[1], 0},
                           {bpfi, labels[2], DS_PLOT_PURPLE}, {bsf, labels[3], 0}};
    ds_error err = {0};
    return ds_plot_envelope(OUT, stem, f_e, a_e, 4001, 500.0, m, 4, NULL, 0, &err);
}

static void test_envelope(void)
{
    const char *with[4] = {"BPFO", "2×BPFO", "BPFI", "BSF"};
    const char *none[4] = {"", "", "", ""};
    check_int("the envelope spectrum with markers is written", write_envelope("envelope", with), DS_OK);
    check_int("the envelope spectrum with unlabelled markers is written", write_envelope("envelope_nolabel", none), DS_OK);
    check_files("envelope", OUT "/envelope", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    /* Labels in range: BPFO (4) + 2×BPFO (6) + BPFI (4) = 14 glyphs; BSF is
     * beyond fmax = 500 Hz and must not be drawn. */
    long g1 = count_glyphs(OUT "/envelope.svg"), g0 = count_glyphs(OUT "/envelope_nolabel.svg");
    check_int("the SVG draws one glyph per character of the in-range marker labels", g1 - g0, 14);
    /* Marker lines: red vertical dashes at BPFO and 2×BPFO, purple at BPFI. */
    char *svg = slurp(OUT "/envelope.svg", NULL);
    vlines red = {0}, purple = {0};
    if (svg) {
        for_paths(svg, 214, 39, 40, collect_vertical, &red);
        for_paths(svg, 148, 103, 189, collect_vertical, &purple);
    }
    check_int("two red marker lines are drawn (BPFO, 2×BPFO; BSF is beyond fmax)", red.n, 2);
    check_int("one purple marker line is drawn (BPFI)", purple.n, 1);
    if (red.n == 2 && purple.n == 1) {
        qsort(red.x, 2, sizeof red.x[0], cmp_double);
        /* affine x mapping: positions in proportion to frequency from 0 Hz */
        check_rel("the BPFI line sits where an affine frequency axis puts it",
                  (purple.x[0] - red.x[0]) / (red.x[1] - red.x[0]), (bpfi - bpfo) / (2 * bpfo - bpfo), 0.005);
    }
    free(svg);
}

static void test_title_glyphs(void)
{
    double x[3] = {0, 1, 2}, y[3] = {0, 1, 0};
    ds_plot_series s = {.x = x, .y = y, .n = 3};
    ds_plot_panel p = ds_plot_panel_default();
    p.series = &s;
    p.nseries = 1;
    p.xlabel = "s (mm)";
    p.ylabel = "z (µm)";
    ds_plot_figure a = {.title = "Dent #1: 2×BPFO µm", .panels = &p, .npanels = 1};
    ds_plot_figure b = {.title = NULL, .panels = &p, .npanels = 1};
    ds_error err = {0};
    int st = ds_plot_write(&a, OUT "/title_a", 900, 600, &err) | ds_plot_write(&b, OUT "/title_b", 900, 600, &err);
    check_int("two figures differing only in their title are written", st, DS_OK);
    check_files("900×600 figure", OUT "/title_a", 900, 600);
    /* "Dent #1: 2×BPFO µm" has 18 characters (blanks included: cairo emits a
     * <use> for a blank glyph too); '#' is drawn, not taken as a PLplot
     * escape, which would swallow it and the character after it */
    check_int("the title is drawn with one glyph per character",
              count_glyphs(OUT "/title_a.svg") - count_glyphs(OUT "/title_b.svg"), 18);
}

static void test_profile_and_force(void)
{
    enum { N = 801 };
    static double s[N], z[N], e[N], t[N], q[N];
    const double w = 0.5e-3, depth = 5e-6;
    for (size_t i = 0; i < N; i++) {
        s[i] = -1e-3 + 2e-3 * (double)i / (N - 1);
        double u = s[i] / w;
        z[i] = fabs(u) < 1 ? -depth * cos(DS_PI * u / 2) * cos(DS_PI * u / 2) : 0.0;
        e[i] = fabs(u) < 0.8 ? 0.6 * z[i] : z[i] * (fabs(u) < 1);
        t[i] = 0.5 + 2e-3 * (double)i / (N - 1);
        double tau = (t[i] - 0.501) / 1e-4;
        q[i] = 850.0 * (1 - exp(-tau * tau)) + 900.0 * exp(-pow((t[i] - 0.5013) / 3e-5, 2));
    }
    ds_error err = {0};
    check_int("the dent profile figure is written", ds_plot_profile(OUT, "profile", s, z, e, N, &err), DS_OK);
    check_files("profile", OUT "/profile", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    check_int("the contact force figure is written", ds_plot_force(OUT, "force", t, q, N, 850.0, 0, &err), DS_OK);
    check_files("force", OUT "/force", DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    /* the healthy level: one horizontal black dashed line, drawn in
     * segments all at the same height */
    char *svg = slurp(OUT "/force.svg", NULL);
    ylevels l = {0};
    if (svg) for_paths(svg, 0, 0, 0, collect_y, &l);
    free(svg);
    check_true("the force figure has black strokes (axes and the healthy level)", l.n > 0);
}

static void test_failures(void)
{
    ds_error err = {0};
    double x[2] = {0, 1}, y[2] = {1, 2};
    /* a regular file where a directory should be: nothing can be created below it */
    check_int("a blocking file is created", ds_outfile_write_text(OUT "/afile", "x\n", &err), DS_OK);
    int st = ds_plot_force(OUT "/afile/sub", "force", x, y, 2, 1.0, 0, &err);
    check_int("plotting into an unwritable directory fails with DS_ERR_IO", st, DS_ERR_IO);
    check_true("  and says which path", strstr(err.message, "afile") != NULL);
    ds_plot_series s = {.x = x, .y = y, .n = 2};
    ds_plot_panel p = ds_plot_panel_default();
    p.series = &s;
    p.nseries = 1;
    ds_plot_figure fig = {.panels = &p, .npanels = 1};
    st = ds_plot_write(&fig, OUT "/afile/fig", DS_PLOT_WIDTH, DS_PLOT_HEIGHT, &err);
    check_int("ds_plot_write to a path under a file fails with DS_ERR_IO", st, DS_ERR_IO);
    check_true("  and leaves no PNG or SVG behind",
               file_size(OUT "/afile/fig.png") < 0 && file_size(OUT "/afile/fig.svg") < 0);
    check_true("no temporary file is left in the output directory", no_tmp_files());

    ds_plot_figure nopanel = {.panels = &p, .npanels = 0};
    check_int("a figure without panels is bad input", ds_plot_write(&nopanel, OUT "/bad", 1200, 800, &err), DS_ERR_INPUT);
    check_int("a 50 px wide figure is bad input", ds_plot_write(&fig, OUT "/bad", 50, 800, &err), DS_ERR_INPUT);
    p.xmin = 1.0;
    p.xmax = 1.0;
    check_int("x limits with min = max are bad input", ds_plot_write(&fig, OUT "/bad", 1200, 800, &err), DS_ERR_INPUT);
    p = ds_plot_panel_default();
    double neg[2] = {-1, 0};
    ds_plot_series sn = {.x = x, .y = neg, .n = 2};
    p.series = &sn;
    p.nseries = 1;
    p.log_y = 1;
    st = ds_plot_write(&fig, OUT "/bad", 1200, 800, &err);
    check_int("a log axis over data without positive values is bad input", st, DS_ERR_INPUT);
    check_true("  and no file named bad.* exists", file_size(OUT "/bad.png") < 0 && file_size(OUT "/bad.svg") < 0);
}

/* ---- concurrency: PLplot calls are serialised, figures from threads come out whole */

typedef struct job { int id; int status; } job;
static void *plot_job(void *arg)
{
    job *j = arg;
    double x[500], y[500];
    for (int i = 0; i < 500; i++) {
        x[i] = i;
        y[i] = sin(i * 0.05 * (j->id + 1));
    }
    char stem[64];
    snprintf(stem, sizeof stem, "thread%d", j->id);
    ds_error err = {0};
    j->status = ds_plot_spectrum(OUT, stem, x, y, 500, 0.0, 0, "y (1)", 0, &err);
    return NULL;
}

static void test_threads(void)
{
    pthread_t th[4];
    job jobs[4];
    for (int i = 0; i < 4; i++) {
        jobs[i] = (job){i, -1};
        pthread_create(&th[i], NULL, plot_job, &jobs[i]);
    }
    int bad = 0;
    for (int i = 0; i < 4; i++) {
        pthread_join(th[i], NULL);
        bad += jobs[i].status != DS_OK;
    }
    check_int("four threads plotting at once all succeed", bad, 0);
    for (int i = 0; i < 4; i++) {
        char stem[64];
        snprintf(stem, sizeof stem, OUT "/thread%d", i);
        check_files(stem, stem, DS_PLOT_WIDTH, DS_PLOT_HEIGHT);
    }
}

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

int main(void)
{
    ds_error err = {0};
    const char *tmp = getenv("TMPDIR");
    char work[1024];
    snprintf(work, sizeof work, "%s/ds_test_plot.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(work) || chdir(work) != 0) {
        printf("cannot make and enter a temporary directory %s\n", work);
        return 1;
    }
    if (ds_mkdir_p(OUT, &err)) {
        printf("cannot create %s: %s\n", OUT, err.message);
        return 1;
    }
    remove(OUT "/afile");
    /* PLplot must print nothing in normal operation: capture stdout and
     * stderr around figure calls (no checks inside) and check it stays empty. */
    static double f[2000], amp[2000];
    for (size_t i = 0; i < 2000; i++) {
        f[i] = (double)i;
        amp[i] = 1.0 + sin(0.01 * (double)i);
    }
    ds_plot_marker mk[1] = {{100.0, "BPFO", 0}};
    fflush(stdout);
    fflush(stderr);
    int so = dup(1), se = dup(2);
    FILE *cap = tmpfile();
    dup2(fileno(cap), 1);
    dup2(fileno(cap), 2);
    int st = ds_plot_spectrum(OUT, "quiet_a", f, amp, 2000, 0.0, 1, NULL, 0, &err);
    st |= ds_plot_envelope(OUT, "quiet_b", f, amp, 2000, 500.0, mk, 1, NULL, 0, &err);
    st |= ds_plot_waveform(OUT, "quiet_c", f, amp, 2000, 10.0, 20.0, NULL, 0, &err);
    fflush(stdout);
    fflush(stderr);
    long captured = ftell(cap);
    dup2(so, 1);
    dup2(se, 2);
    if (captured > 0) { /* show what was printed */
        rewind(cap);
        char line[512];
        while (fgets(line, sizeof line, cap)) printf("  captured: %s", line);
    }
    fclose(cap);
    check_int("three figures are written while output is captured", st, DS_OK);
    check_int("PLplot prints nothing to stdout or stderr (bytes captured)", captured, 0);
    test_spectrum();
    test_threads();
    test_waveform();
    test_decimation_keeps_peaks();
    test_envelope();
    test_title_glyphs();
    test_profile_and_force();
    test_failures();
    int failed = check_summary();
    if (chdir("/") == 0 && !failed)
        nftw(work, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    else
        printf("figures kept in %s/%s\n", work, OUT);
    return failed;
}
