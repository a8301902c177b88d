/* cli.h — the subcommand table and what every subcommand shares.
 *
 * A subcommand is one file cli/cmd_<name>.c defining
 *   const ds_command ds_command_<name> = { "name", "summary", run, help };
 * The build collects them (generated ds_commands.inc), so adding a
 * subcommand is adding a file.  Subcommands use only the public headers.
 */
#ifndef DS_CLI_H
#define DS_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "dentsim/config.h"
#include "dentsim/recording.h"
#include "dentsim/sim.h"
#include "dentsim/status.h"

typedef struct ds_command {
    const char *name;
    const char *summary;          /* one line for `dentsim --help` */
    int (*run)(int argc, char **argv); /* argv[0] is the subcommand; returns exit status */
    void (*help)(FILE *out);      /* full usage text */
} ds_command;

#define DS_MAX_SETS 64

/* Options most subcommands share. */
typedef struct cli_opts {
    const char *config;            /* CONFIG positional, NULL: embedded default */
    const char *sets[DS_MAX_SETS]; /* --set section.key=value, in order */
    int n_sets;
    const char *outdir;            /* -o DIR */
    bool json;                     /* --json */
    bool force;                    /* --force */
    bool no_plots;                 /* --no-plots */
    bool help;                     /* --help / -h */
} cli_opts;

/* The shared options a command accepts (--help always is): any other
 * shared option given to it is a usage error naming the option. */
enum {
    CLI_SET = 1u << 0,      /* --set / -s section.key=value */
    CLI_OUT = 1u << 1,      /* -o / --output DIR */
    CLI_JSON = 1u << 2,     /* --json */
    CLI_FORCE = 1u << 3,    /* --force */
    CLI_NO_PLOTS = 1u << 4, /* --no-plots */
};

/* A subcommand's own options.  Called with argv[*i] when it is not a shared
 * option; returns 1 if it consumed it (advancing *i past a value), 0 if it
 * is not one of the command's, -1 after printing a usage error. */
typedef int (*cli_extra_fn)(void *ctx, int argc, char **argv, int *i);

/* Parse argv: the shared options in `accepts` (CLI_* bits), the command's
 * own (extra may be NULL), and at most one positional argument (CONFIG, or
 * `positional` for the message) stored in o->config.  Returns 0, or 2
 * after printing a usage error naming the command. */
int cli_parse(cli_opts *o, int argc, char **argv, const char *cmd, const char *positional,
              unsigned accepts, cli_extra_fn extra, void *ctx);

/* The start of every configuration-driven subcommand without options of
 * its own: parse, print `help` on --help, load the configuration.  Returns
 * -1 when the command should go on with cfg, else the exit status. */
int cli_begin(cli_opts *o, ds_config *cfg, int argc, char **argv, const char *cmd,
              unsigned accepts, void (*help)(FILE *out));

/* Load the configuration named by o (defaults, file, --set). Prints the
 * error and returns its exit status (2 for bad input) on failure, 0 on success. */
int cli_load_config(ds_config *cfg, const cli_opts *o);
/* dentsim fit's bearing: defaults, then the bearing, model and operation
 * sections of `file`'s summary.json when `file` is a run directory, and
 * its output.channel (or `column`, the --var/--channel the recording is
 * read with, when not NULL), then o's --set overrides, validated
 * (cli/fit_config.c); *given says which of the values the fit would
 * otherwise estimate --set gave.  0 or the exit status, the reason
 * printed. */
typedef struct cli_fit_given {
    bool depth;    /* the first dent's depth */
    bool shoulder; /* its shoulder height */
    bool slip;     /* simulation.slip */
} cli_fit_given;
int cli_fit_config(ds_config *cfg, const cli_opts *o, const char *file, const char *column,
                   cli_fit_given *given);

/* Print "dentsim CMD: message" to stderr; returns the exit status. */
int cli_fail(const char *cmd, const ds_error *err);

/* The recording options analyze and fit share, OPT with its value VAL:
 * --var, --channel, --fs (a frequency with its unit), --rpm (a positive
 * number) and --band LO:HI (Hz, 0 <= LO < HI).  Returns 1 when OPT is one
 * of them and VAL is good, 0 when OPT is not one of them, and 2 after
 * printing "dentsim CMD: ..." for a bad VAL (the usage error's exit). */
int cli_recording_option(const char *cmd, const char *opt, const char *val,
                         ds_recording_options *rec, double *rpm, double band[2]);

/* A command's own options that take a value (cli_parse's extra-option
 * hook): when argv[*i] is one of names[0..n-1], parse(ctx, opt, value) gets
 * argv[*i + 1] and *i moves past it.  Returns 1 when taken, 0 when argv[*i]
 * is not one of them, -1 after "dentsim CMD: missing value for ..." or
 * when parse fails (parse prints its own reason). */
int cli_valued_option(const char *cmd, const char *const *names, size_t n,
                      int (*parse)(void *ctx, const char *opt, const char *val), void *ctx,
                      int argc, char **argv, int *i);


/* Stop on SIGINT and SIGTERM: the returned flag (the CLI's only
 * process-wide state) is set by the handler, which keeps errno; with
 * once_only a second signal ends the process at once (SA_RESETHAND). */
const ds_stop_flag *cli_stop_on_signals(bool once_only);

/* True if stderr is a terminal (progress bars are shown only then). */
bool cli_stderr_is_tty(void);

/* The manual page dentsim.1 (roff): commands and the key table (main.c). */
void cli_write_man(FILE *out);

#endif
