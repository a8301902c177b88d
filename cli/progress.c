/* progress.c — see progress.h. */
#include "progress.h"

#include <stdio.h>
#include <time.h>

#include "cli.h"

static double progress_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_init(cli_progress *p, const char *label)
{
    p->enabled = cli_stderr_is_tty();
    p->drawn = false;
    p->start = p->last = progress_now();
    p->label = label;
}

void cli_progress_update(void *ctx, double fraction)
{
    cli_progress *p = ctx;
    if (!p->enabled)
        return;
    double now = progress_now();
    if (now - p->start < 1.0 || now - p->last < 0.1)
        return;
    p->last = now;
    if (fraction < 0)
        fraction = 0;
    if (fraction > 1)
        fraction = 1;
    int width = 40, fill = (int)(fraction * width + 0.5);
    double eta = fraction > 0 ? (now - p->start) * (1.0 - fraction) / fraction : 0.0;
    fprintf(stderr, "\r%s [", p->label);
    for (int i = 0; i < width; i++)
        fputc(i < fill ? '#' : '.', stderr);
    fprintf(stderr, "] %3.0f%%  %.0f s left ", 100.0 * fraction, eta);
    fflush(stderr);
    p->drawn = true;
}

void cli_progress_done(cli_progress *p)
{
    if (p->drawn) {
        fprintf(stderr, "\r%*s\r", 78, "");
        fflush(stderr);
        p->drawn = false;
    }
}
