/* cli_common.c — option parsing and configuration loading shared by subcommands. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dentsim/params.h"

/* Which shared option argv[*i] is (a CLI_* bit), 0 if none. */
static unsigned shared_option(const char *a)
{
    if (!strcmp(a, "--json"))
        return CLI_JSON;
    if (!strcmp(a, "--force"))
        return CLI_FORCE;
    if (!strcmp(a, "--no-plots"))
        return CLI_NO_PLOTS;
    if (!strcmp(a, "--set") || !strcmp(a, "-s") || !strncmp(a, "--set=", 6))
        return CLI_SET;
    if (!strcmp(a, "-o") || !strcmp(a, "--output") || !strncmp(a, "--output=", 9))
        return CLI_OUT;
    return 0;
}

/* Recognise a shared option at argv[*i] (advancing *i past its value).
 * Returns 1 if consumed, 0 if not a shared option, -1 after printing a
 * usage error (a missing value, an option the command does not take). */
static int common_option(cli_opts *o, int argc, char **argv, int *i, const char *cmd,
                         unsigned accepts)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
        o->help = true;
        return 1;
    }
    unsigned which = shared_option(a);
    if (!which)
        return 0;
    if (!(which & accepts)) {
        const char *eq = strncmp(a, "--", 2) ? NULL : strchr(a, '=');
        fprintf(stderr, "dentsim %s: option '%.*s' does not apply to %s (see dentsim %s --help)\n",
                cmd, eq ? (int)(eq - a) : (int)strlen(a), a, cmd, cmd);
        return -1;
    }
    switch (which) {
    case CLI_JSON:
        o->json = true;
        return 1;
    case CLI_FORCE:
        o->force = true;
        return 1;
    case CLI_NO_PLOTS:
        o->no_plots = true;
        return 1;
    default: /* --set, -o: a value, after '=' or as the next argument */
        break;
    }
    const char *eq = strncmp(a, "--", 2) ? NULL : strchr(a, '=');
    const char *val = eq ? eq + 1 : NULL;
    bool is_out = which == CLI_OUT;
    if (!val) {
        if (*i + 1 >= argc) {
            fprintf(stderr, "dentsim: option %s needs a value\n", a);
            return -1;
        }
        val = argv[++*i];
    }
    if (is_out) {
        o->outdir = val;
        return 1;
    }
    if (o->n_sets >= DS_MAX_SETS) {
        fprintf(stderr, "dentsim: at most %d --set options\n", DS_MAX_SETS);
        return -1;
    }
    o->sets[o->n_sets++] = val;
    return 1;
}

int cli_parse(cli_opts *o, int argc, char **argv, const char *cmd, const char *positional,
              unsigned accepts, cli_extra_fn extra, void *ctx)
{
    for (int i = 1; i < argc; i++) {
        int r = common_option(o, argc, argv, &i, cmd, accepts);
        if (r == 0 && extra)
            r = extra(ctx, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "dentsim %s: unknown option '%s' (see dentsim %s --help)\n", cmd,
                    argv[i], cmd);
            return 2;
        }
        if (o->config) {
            fprintf(stderr, "dentsim %s: only one %s may be given ('%s' and '%s')\n", cmd,
                    positional, o->config, argv[i]);
            return 2;
        }
        o->config = argv[i];
    }
    return 0;
}

int cli_begin(cli_opts *o, ds_config *cfg, int argc, char **argv, const char *cmd,
              unsigned accepts, void (*help)(FILE *out))
{
    int rc = cli_parse(o, argc, argv, cmd, "CONFIG file", accepts, NULL, NULL);
    if (rc)
        return rc;
    if (o->help) {
        help(stdout);
        return 0;
    }
    rc = cli_load_config(cfg, o);
    return rc ? rc : -1;
}

int cli_load_config(ds_config *cfg, const cli_opts *o)
{
    ds_error err;
    ds_error_clear(&err);
    int st = ds_config_load(cfg, o->config, o->sets, o->n_sets, &err);
    if (st != DS_OK) {
        fprintf(stderr, "dentsim: %s\n", err.message);
        return ds_status_exit_code(st);
    }
    return 0;
}

int cli_fail(const char *cmd, const ds_error *err)
{
    fprintf(stderr, "dentsim %s: %s\n", cmd, err->message);
    return ds_status_exit_code(err->status);
}

bool cli_stderr_is_tty(void) { return isatty(STDERR_FILENO) != 0; }

/* Set by SIGINT/SIGTERM (a signal handler can reach nothing else). */
static ds_stop_flag cli_stop_flag;

static void cli_on_signal(int sig)
{
    (void)sig;
    int e = errno; /* a handler must leave errno as it found it */
    atomic_store(&cli_stop_flag, 1);
    errno = e;
}

const ds_stop_flag *cli_stop_on_signals(bool once_only)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = cli_on_signal;
    sa.sa_flags = once_only ? (int)SA_RESETHAND : 0;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return &cli_stop_flag;
}

static int recording_usage(const char *cmd, const char *msg, const char *arg)
{
    fprintf(stderr, "dentsim %s: %s '%s' (see dentsim %s --help)\n", cmd, msg, arg, cmd);
    return 2;
}

int cli_recording_option(const char *cmd, const char *opt, const char *val,
                         ds_recording_options *rec, double *rpm, double band[2])
{
    ds_error err;
    char *end;
    if (!strcmp(opt, "--var")) {
        rec->var = val;
    } else if (!strcmp(opt, "--channel")) {
        rec->channel = val;
    } else if (!strcmp(opt, "--fs")) {
        if (ds_units_parse(val, DS_UNIT_FREQUENCY, &rec->fs, &err) || !(rec->fs > 0))
            return recording_usage(cmd, "--fs needs a positive frequency, got", val);
    } else if (!strcmp(opt, "--rpm")) {
        *rpm = strtod(val, &end);
        if (end == val || *end || !(*rpm > 0) || !isfinite(*rpm))
            return recording_usage(cmd, "--rpm needs a positive number of rpm, got", val);
    } else if (!strcmp(opt, "--band")) {
        if (sscanf(val, "%lf:%lf", &band[0], &band[1]) != 2 || !(band[0] >= 0) ||
            !(band[1] > band[0]))
            return recording_usage(cmd, "--band needs LO:HI in Hz with 0 <= LO < HI, got", val);
    } else {
        return 0;
    }
    return 1;
}

int cli_valued_option(const char *cmd, const char *const *names, size_t n,
                      int (*parse)(void *ctx, const char *opt, const char *val), void *ctx,
                      int argc, char **argv, int *i)
{
    const char *s = argv[*i];
    size_t k = 0;
    while (k < n && strcmp(s, names[k]))
        k++;
    if (k == n)
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "dentsim %s: missing value for '%s' (see dentsim %s --help)\n", cmd, s,
                cmd);
        return -1;
    }
    if (parse(ctx, s, argv[*i + 1]))
        return -1;
    ++*i;
    return 1;
}
