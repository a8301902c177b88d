/* progress.h — a progress bar on stderr, drawn only on a terminal and only
 * once a run has lasted about a second. */
#ifndef DS_CLI_PROGRESS_H
#define DS_CLI_PROGRESS_H

#include <stdbool.h>

typedef struct cli_progress {
    bool enabled;   /* stderr is a terminal */
    bool drawn;     /* something is on the line */
    double start;   /* monotonic s */
    double last;    /* last redraw, s */
    const char *label;
} cli_progress;

void cli_progress_init(cli_progress *p, const char *label);
/* ds_progress_fn-compatible: ctx is a cli_progress. */
void cli_progress_update(void *ctx, double fraction);
/* Clear the line if anything was drawn. */
void cli_progress_done(cli_progress *p);

#endif
