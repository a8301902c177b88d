/* cmd_fit.c — `dentsim fit FILE`: the defect's length along the rolling
 * direction from a recording (CSV, .mat, run directory), with an interval.
 * The method is the library's (dentsim/fit.h, docs/model.md §14). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "dentsim/constants.h"
#include "dentsim/fit.h"
#include "dentsim/params.h"
#include "dentsim/recording.h"
#include "dentsim/signal.h"

static void help(FILE *out)
{
    fprintf(out,
            "usage: dentsim fit FILE [--race outer|inner] [--rpm RPM] [--shape dent|rectangular]\n"
            "                   [--var NAME] [--channel DE|FE|BA] [--fs HZ] [--band LO:HI]\n"
            "                   [--set k=v ...] [--json]\n\n"
            "Estimate the defect's length along the rolling direction (its diameter)\n"
            "from a recording, with an interval (docs/model.md §14):\n"
            "  the passages of the ball over the defect are cut at the fault period\n"
            "  (BPFO or BPFI, re-estimated within +-2 %%), aligned (slip) and averaged\n"
            "  on the envelope of a band about fs/4 wide or more (four are tried; the one\n"
            "  giving the narrowest interval is kept); on the inner race, where a slip\n"
            "  of 1 %% would move a passage by under a sample (a period under 100\n"
            "  samples) and the dent spans 4 samples or more,\n"
            "  the bands are fitted again with the passages folded and weighted by the\n"
            "  load zone (a Fourier series of their energies in the shaft's phase),\n"
            "  and that fit kept where its misfit is the lower;\n"
            "  (a) the entry event and the exit impulse of the averaged passage, times\n"
            "      the ball's surface speed over the race, give a first length;\n"
            "  (b) dentsim's own model of the bearing is simulated for trial diameters\n"
            "      (GSL Brent minimiser seeded by (a)) and fitted to the averaged passage\n"
            "      with a free gain, floor and time shift;\n"
            "  the fit is repeated over dent depths from 0.5 to 50 um, then over\n"
            "  shoulder heights from 0 to 8 um (and in the other order where the depth moved)\n"
            "  in the band kept (where the passage spans 4 samples or more); their\n"
            "  intervals are reported, and the model at the least misfit's values, or at\n"
            "  the assumed dent.depth and dent.shoulder_height where the data cannot\n"
            "  tell them from those;\n"
            "  where the passages' lags show slip (half a sample or more), the fit is\n"
            "  made again with that slip in the model, and kept where it fits better\n"
            "  by more than the passages' noise;\n"
            "  the interval is a bootstrap over the passages (2.5 and 97.5 %%), scaled\n"
            "  up where the fit's residual exceeds what the passages' noise explains.\n"
            "The model takes the bearing, model.type, load and output.channel of --set,\n"
            "over those of a run directory's summary.json (default: the 6205, 2-DOF),\n"
            "and the shoulder's crest at --set's dent.shoulder_location - dent.diameter/2\n"
            "outside the rim.  --set dent.depth=H fixes the depth at H instead of\n"
            "estimating it, --set dent.shoulder_height=H the shoulder height,\n"
            "--set simulation.slip=S the slip the model's passages show (0: none).\n\n"
            "FILE is read as by dentsim analyze (a run directory, a .mat file with CWRU\n"
            "names recognised, or a CSV file with a header row).\n\n"
            "  --race R       outer or inner (default: the race analyze diagnoses)\n"
            "  --rpm RPM      shaft speed in rpm (overrides the file)\n"
            "  --shape S      defect model: dent (default) or rectangular\n"
            "  --var NAME     variable or column to fit\n"
            "  --channel C    CWRU channel DE, FE or BA (or a run directory's column)\n"
            "  --fs HZ        sample rate (overrides the file), e.g. '12 kHz'\n"
            "  --band LO:HI   envelope band in Hz instead of trying four\n"
            "  --set k=v      bearing, model, load and dent assumptions\n"
            "  --json         print diameter_m, diameter_interval_m, race, method, ...\n");
}

typedef struct fit_args {
    cli_opts o;
    const char *file;
    ds_recording_options rec;
    double rpm;      /* rpm, 0: from the file */
    int race;        /* -1: from the diagnosis */
    const char *shape;
    double band[2];  /* Hz, 0 0: kurtogram */
    cli_fit_given given; /* what --set gave: assumed, not estimated */
} fit_args;

static int usage_error(const char *msg, const char *arg)
{
    fprintf(stderr, "dentsim fit: %s '%s' (see dentsim fit --help)\n", msg, arg);
    return 2;
}

static int parse_valued(void *ctx, const char *opt, const char *val)
{
    fit_args *a = ctx;
    int taken = cli_recording_option("fit", opt, val, &a->rec, &a->rpm, a->band);
    if (taken)
        return taken == 1 ? 0 : taken;
    if (!strcmp(opt, "--race")) {
        if (!strcmp(val, "outer"))
            a->race = DS_RACE_OUTER;
        else if (!strcmp(val, "inner"))
            a->race = DS_RACE_INNER;
        else
            return usage_error("--race needs outer or inner, got", val);
    } else if (!strcmp(opt, "--shape")) {
        if (strcmp(val, "dent") && strcmp(val, "rectangular"))
            return usage_error("--shape needs dent or rectangular, got", val);
        a->shape = val;
    } else {
        return -1;
    }
    return 0;
}

static int fit_option(void *ctx, int argc, char **argv, int *i)
{
    static const char *const valued[] = {"--var",  "--channel", "--fs",  "--rpm",
                                          "--race", "--shape",   "--band"};
    return cli_valued_option("fit", valued, sizeof valued / sizeof valued[0], parse_valued, ctx,
                             argc, argv, i);
}

/* The shaft speed: --rpm, else the file's, else the configuration's. */
static void set_speed(ds_config *cfg, const fit_args *a, const ds_recording *rec)
{
    if (a->rpm > 0)
        cfg->operation.speed = ds_rpm_to_rad_s(a->rpm);
    else if (rec->shaft_speed > 0)
        cfg->operation.speed = rec->shaft_speed;
    else if (!a->o.json)
        fprintf(stderr, "dentsim fit: %s gives no shaft speed; using %.0f rpm (--rpm)\n",
                a->file, ds_rad_s_to_rpm(cfg->operation.speed));
}

/* The band and race left open: the analysis's (kurtogram band, diagnosis). */
static int analyse(ds_fit_options *fo, const fit_args *a, const ds_recording *rec,
                   const ds_config *cfg)
{
    ds_geometry g;
    ds_config_geometry(cfg, &g);
    ds_frequencies f;
    ds_frequencies_compute(&f, &g);
    ds_analysis_options ao;
    ds_analysis_options_from_config(&ao, &cfg->analysis);
    ao.band_lo_hz = a->band[0];
    ao.band_hi_hz = a->band[1];
    ds_analysis an;
    ds_error err;
    if (ds_analysis_run(&an, rec->x, rec->n, rec->fs, &f, &ao, &err))
        return cli_fail("fit", &err);
    fo->band_lo_hz = a->band[0];
    fo->band_hi_hz = a->band[1];
    int rc = 0;
    if (a->race >= 0) {
        fo->race = (ds_race)a->race;
    } else if (an.diagnosis.component == DS_COMPONENT_OUTER) {
        fo->race = DS_RACE_OUTER;
    } else if (an.diagnosis.component == DS_COMPONENT_INNER) {
        fo->race = DS_RACE_INNER;
    } else {
        fprintf(stderr, "dentsim fit: %s: the analysis finds no race fault (diagnosis: %s); "
                "give --race outer or --race inner\n", a->file,
                ds_component_name(an.diagnosis.component));
        rc = 2;
    }
    ds_analysis_free(&an);
    return rc;
}

static const char *race_word(ds_race r) { return r == DS_RACE_OUTER ? "outer" : "inner"; }

/* A grid stage's result (the depth's or the shoulder height's) and the
 * words and keys the report gives it. */
typedef struct grid_view {
    const char *noun;  /* "depth", "shoulder" */
    const char *high;  /* after "um": "" or " high" */
    const char *alike; /* why the interval is a lower bound */
    const char *few;   /* after "too few" */
    const char *what;  /* "every WHAT from ... fits alike" */
    double min, max;   /* the grid's ends, m */
    const char *key;   /* the JSON keys' stem and the dent.* key of --set */
    ds_fit_source source;
    double value, best; /* the model's and the least misfit's, m */
    const double *interval; /* m */
    bool lower_bound;
} grid_view;

static grid_view depth_view(const ds_fit_result *r)
{
    return (grid_view){"depth", "", "deeper dents look alike", " to tell the depth", "depth",
                       DS_FIT_DEPTH_MIN, DS_FIT_DEPTH_MAX, "depth", r->depth_source, r->depth,
                       r->depth_best, r->depth_interval, r->depth_lower_bound};
}

static grid_view shoulder_view(const ds_fit_result *r)
{
    return (grid_view){"shoulder", " high", "higher ones look alike", "", "height", 0.0,
                       DS_FIT_SHOULDER_MAX, "shoulder_height", r->shoulder_source,
                       r->shoulder_height, r->shoulder_best, r->shoulder_interval,
                       r->shoulder_lower_bound};
}

/* The text report's line of a grid stage; samples, the passage's span. */
static void grid_text(const grid_view *v, double samples, const char *shape)
{
    double um = v->value * 1e6;
    switch (v->source) {
    case DS_FIT_SOURCE_ESTIMATED:
    case DS_FIT_SOURCE_PRIOR:
        if (v->lower_bound)
            printf("      %s at least %.2f um%s (%s)", v->noun, v->interval[0] * 1e6, v->high,
                   v->alike);
        else
            printf("      %s %.2f-%.2f um%s", v->noun, v->interval[0] * 1e6,
                   v->interval[1] * 1e6, v->high);
        if (v->source == DS_FIT_SOURCE_ESTIMATED)
            printf(", estimated: the model at %.2f um, the least misfit\n", um);
        else
            printf(": the model at the assumed %.2f um, which the data cannot tell from the "
                   "least misfit's %.2f um\n", um, v->best * 1e6);
        break;
    case DS_FIT_SOURCE_FEW_SAMPLES:
        printf("      %s %.2f um%s, assumed: the passage spans %.1f samples, too few%s (4 or "
               "more)\n", v->noun, um, v->high, samples, v->few);
        break;
    case DS_FIT_SOURCE_UNDETERMINED:
        printf("      %s %.2f um%s, assumed: every %s from %g to %g um fits alike\n", v->noun, um,
               v->high, v->what, v->min * 1e6, v->max * 1e6);
        break;
    case DS_FIT_SOURCE_NO_SHOULDER:
        printf("      no %s: the %s shape has none\n", v->noun, shape ? shape : "dent");
        break;
    default:
        printf("      %s %.2f um%s, assumed (--set dent.%s)\n", v->noun, um, v->high, v->key);
    }
}

/* The JSON keys of a grid stage: KEY_m, KEY_source, and KEY_interval_m,
 * KEY_is_lower_bound, KEY_least_misfit_m where it was estimated, else
 * assumed_KEY_m. */
static void grid_json(cJSON *j, const grid_view *v)
{
    static const char *const source[] = {"given",          "estimated", "prior kept",
                                         "too few samples", "not determined", "no shoulder"};
    char key[64];
    snprintf(key, sizeof key, "%s_m", v->key);
    cJSON_AddNumberToObject(j, key, v->value);
    snprintf(key, sizeof key, "%s_source", v->key);
    cJSON_AddStringToObject(j, key, source[v->source]);
    if (v->source == DS_FIT_SOURCE_ESTIMATED || v->source == DS_FIT_SOURCE_PRIOR) {
        snprintf(key, sizeof key, "%s_interval_m", v->key);
        cJSON_AddItemToObject(j, key, cJSON_CreateDoubleArray(v->interval, 2));
        snprintf(key, sizeof key, "%s_is_lower_bound", v->key);
        cJSON_AddBoolToObject(j, key, v->lower_bound);
        snprintf(key, sizeof key, "%s_least_misfit_m", v->key);
        cJSON_AddNumberToObject(j, key, v->best);
    } else {
        snprintf(key, sizeof key, "assumed_%s_m", v->key);
        cJSON_AddNumberToObject(j, key, v->value);
    }
}

/* Where the model's slip comes from (dentsim/fit.h, Slip): its JSON word. */
static const char *slip_source(const ds_fit_result *r)
{
    static const char *const word[] = {"none", "estimated", "not kept", "given", "model failed"};
    return word[r->slip_source];
}

/* How the passages were averaged (dentsim/fit.h): its JSON word. */
static const char *averaging_word(const ds_fit_result *r)
{
    static const char *const word[] = {"aligned", "folded", "folded, load-weighted"};
    return word[r->averaging];
}

static void print_text(const fit_args *a, const ds_config *cfg, const ds_fit_result *r)
{
    printf("dentsim fit — %s\n\n", a->file);
    printf("  %s-race defect %.3f mm long along the rolling direction (%.3f-%.3f mm, "
           "model fit, bootstrap over %zu passages).\n\n",
           r->race == DS_RACE_OUTER ? "Outer" : "Inner", r->diameter * 1e3,
           r->diameter_interval[0] * 1e3, r->diameter_interval[1] * 1e3, r->passages);
    printf("  fault period %.5f ms (kinematics %.5f ms), %zu passages of %zu samples at %g Hz, "
           "%s\n", r->period * 1e3, r->nominal_period * 1e3, r->passages, r->m, r->fs,
           averaging_word(r));
    printf("  envelope band %.1f-%.1f Hz; ball surface speed over the race %.4f m/s\n",
           r->band_hz[0], r->band_hz[1], r->surface_speed);
    printf("  (a) entry to exit %.4f ms -> %.3f mm\n", r->event_separation * 1e3,
           r->signal_diameter * 1e3);
    printf("  (b) model fit (%s model, shape %s): %.3f mm, misfit %.4f, %d simulations\n",
           cfg->model.type, a->shape ? a->shape : "dent", r->diameter * 1e3, r->misfit,
           r->simulations);
    grid_view dv = depth_view(r), sv = shoulder_view(r);
    grid_text(&dv, r->depth_samples, a->shape);
    grid_text(&sv, r->depth_samples, a->shape);
    double lags = r->slip_measured * 100.0;
    switch (r->slip_source) {
    case DS_FIT_SLIP_GIVEN:
        printf("      slip %.2f %% in the model, its lags showing the %.2f %% given (--set "
               "simulation.slip); the recording's show %.2f %%\n", r->slip * 100.0,
               r->slip_target * 100.0, lags);
        break;
    case DS_FIT_SLIP_ESTIMATED:
        printf("      slip %.2f %% in the model, its lags showing the %.2f %% the "
               "recording's show\n", r->slip * 100.0, lags);
        break;
    case DS_FIT_SLIP_NOT_KEPT:
        printf("      no slip in the model: the passages' lags show %.2f %%, whose fit is no "
               "better within the noise\n", lags);
        break;
    case DS_FIT_SLIP_FAILED:
        printf("      no slip in the model: the passages' lags show %.2f %%, at which the model "
               "could not run\n", lags);
        break;
    default:
        printf("      no slip in the model: the passages' lags show %.2f %%, under half a "
               "sample\n", lags);
    }
}

static char *result_json(const fit_args *a, const ds_config *cfg, const ds_fit_result *r)
{
    cJSON *j = cJSON_CreateObject();
    if (!j)
        return NULL;
    cJSON_AddStringToObject(j, "source", a->file);
    cJSON_AddStringToObject(j, "race", race_word(r->race));
    cJSON_AddStringToObject(j, "shape", a->shape ? a->shape : "dent");
    /* the grids the fit searched: a value given (or a shape without
     * shoulder) is not searched */
    bool dgrid = r->depth_source != DS_FIT_SOURCE_GIVEN;
    bool sgrid = r->shoulder_source != DS_FIT_SOURCE_GIVEN &&
                 r->shoulder_source != DS_FIT_SOURCE_NO_SHOULDER;
    char method[384];
    snprintf(method, sizeof method,
             "model fit (GSL Brent over the diameter, seeded by the entry-exit "
             "separation%s%s%s%s%s); interval: bootstrap over passages",
             dgrid || sgrid ? ", at each " : "",
             dgrid && sgrid ? "depth and shoulder height"
             : dgrid        ? "depth"
             : sgrid        ? "shoulder height"
                            : "",
             dgrid || sgrid ? " of a grid where the passage resolves them" : "",
             r->slip > 0.0 ? ", with slip in the model" : "",
             r->averaging == DS_FIT_FOLDED_WEIGHTED
                 ? "; passages folded and weighted by the load zone"
             : r->averaging == DS_FIT_FOLDED ? "; passages folded"
                                             : "");
    cJSON_AddStringToObject(j, "method", method);
    cJSON_AddNumberToObject(j, "diameter_m", r->diameter);
    double iv[2] = {r->diameter_interval[0], r->diameter_interval[1]};
    cJSON_AddItemToObject(j, "diameter_interval_m", cJSON_CreateDoubleArray(iv, 2));
    cJSON_AddNumberToObject(j, "signal_diameter_m", r->signal_diameter);
    cJSON_AddNumberToObject(j, "event_separation_s", r->event_separation);
    cJSON_AddNumberToObject(j, "surface_speed_m_per_s", r->surface_speed);
    cJSON_AddNumberToObject(j, "period_s", r->period);
    cJSON_AddNumberToObject(j, "nominal_period_s", r->nominal_period);
    double b[2] = {r->band_hz[0], r->band_hz[1]};
    cJSON_AddItemToObject(j, "band_hz", cJSON_CreateDoubleArray(b, 2));
    cJSON_AddNumberToObject(j, "passages", (double)r->passages);
    cJSON_AddStringToObject(j, "averaging", averaging_word(r));
    cJSON_AddNumberToObject(j, "sample_rate_hz", r->fs);
    cJSON_AddNumberToObject(j, "misfit", r->misfit);
    cJSON_AddNumberToObject(j, "simulations", r->simulations);
    cJSON_AddNumberToObject(j, "slip", r->slip);
    cJSON_AddStringToObject(j, "slip_source", slip_source(r));
    cJSON_AddNumberToObject(j, "slip_measured", r->slip_measured);
    cJSON_AddNumberToObject(j, "slip_target", r->slip_target);
    cJSON_AddStringToObject(j, "model", cfg->model.type);
    cJSON_AddStringToObject(j, "channel", ds_channel_name((int)cfg->output.channel));
    grid_view dv = depth_view(r), sv = shoulder_view(r);
    grid_json(j, &dv);
    if (r->depth_samples > 0.0)
        cJSON_AddNumberToObject(j, "passage_samples", r->depth_samples);
    grid_json(j, &sv);
    cJSON_AddNumberToObject(j, "rpm", ds_rad_s_to_rpm(cfg->operation.speed));
    cJSON_AddItemToObject(j, "averaged_passage", cJSON_CreateDoubleArray(r->averaged, (int)r->m));
    cJSON_AddItemToObject(j, "fitted_passage", cJSON_CreateDoubleArray(r->model, (int)r->m));
    char *text = cJSON_Print(j);
    cJSON_Delete(j);
    return text;
}

static int fit_record(const fit_args *a, ds_config *cfg, const ds_recording *rec)
{
    set_speed(cfg, a, rec);
    ds_fit_options fo;
    ds_fit_options_default(&fo);
    if (a->shape)
        fo.shape = a->shape;
    fo.estimate_depth = !a->given.depth;
    fo.estimate_shoulder = !a->given.shoulder;
    fo.slip = a->given.slip ? cfg->simulation.slip : -1.0;
    int rc = analyse(&fo, a, rec, cfg);
    if (rc)
        return rc;
    ds_fit_result r;
    ds_error err;
    if (ds_fit_run(&r, rec->x, rec->n, rec->fs, cfg, &fo, &err))
        return cli_fail("fit", &err);
    if (a->o.json) {
        char *text = result_json(a, cfg, &r);
        if (text)
            printf("%s\n", text);
        rc = text ? 0 : 1;
        free(text);
    } else {
        print_text(a, cfg, &r);
    }
    ds_fit_result_free(&r);
    return rc;
}

static int run(int argc, char **argv)
{
    fit_args a = {0};
    a.race = -1;
    if (cli_parse(&a.o, argc, argv, "fit", "FILE", CLI_SET | CLI_JSON, fit_option, &a))
        return 2;
    if (a.o.help) {
        help(stdout);
        return 0;
    }
    a.file = a.o.config; /* the positional argument is the recording */
    a.o.config = NULL;
    if (!a.file) {
        fprintf(stderr, "dentsim fit: no FILE given (see dentsim fit --help)\n");
        return 2;
    }
    ds_config cfg;
    int rc = cli_fit_config(&cfg, &a.o, a.file, a.rec.var ? a.rec.var : a.rec.channel,
                            &a.given);
    if (rc)
        return rc;
    ds_error err;
    ds_recording rec;
    if (ds_recording_read(&rec, a.file, &a.rec, &err))
        return cli_fail("fit", &err);
    rc = fit_record(&a, &cfg, &rec);
    ds_recording_free(&rec);
    return rc;
}

const ds_command ds_command_fit = {
    "fit", "defect size along the rolling direction from a recording, with an interval", run,
    help};
