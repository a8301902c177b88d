/* fit_config.c — the bearing `dentsim fit` models: the defaults, then, for
 * a run directory, the bearing, model and operation its summary.json
 * echoes (the recording's own model.type, geometry and load) and the
 * channel the recording is read from (its output.channel, or the column
 * --channel/--var names), then --set.
 * The dent is not taken from the summary: its size, depth and shoulder
 * height are what is estimated (the depth and the shoulder height unless
 * --set gives them; docs/model.md §14). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "dentsim/input_file.h"
#include "dentsim/params.h"
#include "dentsim/recording.h"

/* output.channel = the column the recording reader takes from a run
 * directory: `column` when given, else the summary's config.output.channel
 * (the reader's rule, src/output/recording_dir.c), so the model is the
 * recorded signal's. */
static int set_channel(ds_config *cfg, const char *text, const char *column, ds_error *err)
{
    cJSON *j = column ? NULL : cJSON_Parse(text);
    const cJSON *out = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(j, "config"), "output");
    const cJSON *chan = cJSON_GetObjectItemCaseSensitive(out, "channel");
    const char *name = column ? column : cJSON_IsString(chan) ? chan->valuestring : NULL;
    char set[96];
    int st = DS_OK;
    if (name && snprintf(set, sizeof set, "output.channel=%s", name) < (int)sizeof set)
        st = ds_config_set(cfg, set, err);
    cJSON_Delete(j);
    return st;
}

int cli_fit_config(ds_config *cfg, const cli_opts *o, const char *file, const char *column,
                   cli_fit_given *given)
{
    static const char *const sections[] = {"bearing", "model", "operation"};
    ds_error err;
    int st = ds_config_load(cfg, NULL, NULL, 0, &err);
    struct stat sb;
    char path[4096];
    if (!st && stat(file, &sb) == 0 && S_ISDIR(sb.st_mode) &&
        snprintf(path, sizeof path, "%s/summary.json", file) < (int)sizeof path &&
        access(path, F_OK) == 0) {
        char *text = ds_input_read_text(path, "a summary", DS_SUMMARY_MAX_BYTES, &st, &err);
        for (size_t i = 0; !st && i < sizeof sections / sizeof sections[0]; i++)
            st = ds_config_set_from_json(cfg, text, sections[i], path, &err);
        if (!st)
            st = set_channel(cfg, text, column, &err);
        free(text);
    }
    /* whether --set gives the first dent's depth and shoulder height and
     * the slip, in any form the configuration accepts (dent.depth,
     * dent1.depth, spaces): each is NaN until a --set writes it */
    double *slot[] = {&cfg->dents[0].depth, &cfg->dents[0].shoulder_height,
                      &cfg->simulation.slip};
    bool *out[] = {&given->depth, &given->shoulder, &given->slip};
    double keep[3];
    for (int k = 0; k < 3; k++)
        keep[k] = *slot[k], *slot[k] = NAN;
    for (int i = 0; !st && i < o->n_sets; i++)
        st = ds_config_set(cfg, o->sets[i], &err);
    for (int k = 0; k < 3; k++) {
        *out[k] = !st && !isnan(*slot[k]);
        if (!*out[k])
            *slot[k] = keep[k];
    }
    if (!st)
        st = ds_config_validate(cfg, &err);
    if (st) {
        fprintf(stderr, "dentsim fit: %s\n", err.message);
        return ds_status_exit_code(st);
    }
    return 0;
}
