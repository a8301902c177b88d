/* cmd_analyze.c — `dentsim analyze FILE`: statistics, amplitude spectrum,
 * kurtogram band, squared-envelope spectrum and bearing fault lines of a
 * recording (a CSV, a MATLAB file such as the CWRU records, or a dentsim
 * output directory).  docs/model.md §10. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "dentsim/constants.h"
#include "cli.h"
#include "dentsim/bearing.h"
#include "dentsim/outfile.h"
#include "dentsim/params.h"
#include "dentsim/plot.h"
#include "dentsim/recording.h"
#include "dentsim/signal.h"


static void help(FILE *out)
{
    fprintf(out,
            "usage: dentsim analyze FILE [--var NAME] [--channel DE|FE|BA] [--fs HZ]\n"
            "                       [--rpm RPM] [--band LO:HI] [--levels N] [--baseline FILE]\n"
            "                       [--set k=v ...]\n"
            "                       [--json] [-o DIR] [--no-plots]\n\n"
            "Analyse a vibration recording: statistics (kurtosis 3 for Gaussian noise),\n"
            "Hann amplitude spectrum, the band of the largest spectral kurtosis (fast\n"
            "kurtogram, levels 0..N, default 6), the squared-envelope spectrum of that\n"
            "band, and the bearing fault lines FTF, BPFO, BPFI (with +-shaft sidebands),\n"
            "BSF and 2xBSF with harmonics 1..3, each as its ratio to the local median.\n"
            "A family stands out when its fundamental is >= 4x the median and a harmonic\n"
            "or sideband >= 3x: one line alone is not a verdict.  Each family's speed\n"
            "is searched within +-2 %% (nominal speeds, slip); a line in the window of\n"
            "another component's harmonic is ambiguous and counts for neither.\n"
            "Detection (healthy / damaged / undetermined) rests on impulsiveness\n"
            "(kurtosis, spectral kurtosis of the band) and the families, diagnosis\n"
            "(outer race, inner race, ball, cage, undetermined, none) on the families;\n"
            "docs/model.md §10 gives the rules.\n\n"
            "FILE is\n"
            "  a dentsim output directory (signal.csv + summary.json: rate, speed,\n"
            "    frequencies and channel come from it; --channel names a column),\n"
            "  a MATLAB .mat file (v5 or v7.3).  Case Western Reserve records are\n"
            "    recognised: XNNN_DE_time (or --channel FE/BA) and the speed XNNNRPM;\n"
            "    12 kHz for 12k_* files, 48 kHz for 48k_* and normal_* files,\n"
            "  a CSV file with a header row (--var column; rate from a t column or --fs).\n"
            "A file must be a regular file of at most 256 MiB holding at most 2^25\n"
            "samples; a .mat file whose variables declare more bytes than it holds\n"
            "(truncated or damaged) is refused, and matio/HDF5 read it in a child\n"
            "process (2 GiB, 30 s) so a crash there is an error, not a crash.\n\n"
            "  --var NAME     variable or column to analyse\n"
            "  --fs HZ        sample rate (overrides the file), e.g. 12000 or '12 kHz'\n"
            "  --rpm RPM      shaft speed in rpm (overrides the file)\n"
            "  --band LO:HI   envelope band in Hz instead of the kurtogram's\n"
            "  --baseline FILE  a recording of the same machine in good order (same\n"
            "                 --var/--channel/--fs), analysed over the same band\n"
            "  --set k=v      bearing geometry, e.g. bearing.balls=8 (default: the 6205)\n"
            "  --json         print the analysis as JSON (stats, envelope.band_hz,\n"
            "                 envelope.kurtosis, envelope.peak_hz, envelope.lines, verdict)\n"
            "  -o DIR         write spectrum.csv, envelope.csv, analysis.json (and plots)\n"
            "  --no-plots     with -o: no PNG/SVG figures\n");
}

typedef struct analyze_args {
    cli_opts o;
    const char *file;
    ds_recording_options rec;
    double rpm;        /* rpm, 0: from the file */
    const char *baseline; /* recording of the machine in good order, or NULL */
    double band[2];    /* Hz, 0 0: kurtogram */
    int levels;
} analyze_args;

static int usage_error(const char *msg, const char *arg)
{
    fprintf(stderr, "dentsim analyze: %s '%s' (see dentsim analyze --help)\n", msg, arg);
    return 2;
}

/* One analyze-specific option with its value at argv[*i + 1]. */
static int parse_valued(void *ctx, const char *opt, const char *val)
{
    analyze_args *a = ctx;
    char *end;
    int taken = cli_recording_option("analyze", opt, val, &a->rec, &a->rpm, a->band);
    if (taken)
        return taken == 1 ? 0 : taken;
    if (!strcmp(opt, "--baseline")) {
        a->baseline = val;
    } else if (!strcmp(opt, "--levels")) {
        long v = strtol(val, &end, 10);
        if (end == val || *end || v < 1 || v > DS_KURTOGRAM_MAX_LEVEL)
            return usage_error("--levels needs an integer 1..12, got", val);
        a->levels = (int)v;
    } else {
        return -1;
    }
    return 0;
}

/* The command's own options, each with a value. */
static int analyze_option(void *ctx, int argc, char **argv, int *i)
{
    static const char *const valued[] = {"--var",  "--channel", "--fs",      "--rpm",
                                          "--band", "--levels",  "--baseline"};
    return cli_valued_option("analyze", valued, sizeof valued / sizeof valued[0], parse_valued, ctx,
                             argc, argv, i);
}

static int parse_args(analyze_args *a, int argc, char **argv)
{
    if (cli_parse(&a->o, argc, argv, "analyze", "FILE", CLI_SET | CLI_JSON | CLI_OUT | CLI_NO_PLOTS,
                  analyze_option, a))
        return 2;
    a->file = a->o.config; /* the positional argument is the recording */
    a->o.config = NULL;
    if (!a->file && !a->o.help) {
        fprintf(stderr, "dentsim analyze: no FILE given (see dentsim analyze --help)\n");
        return 2;
    }
    return 0;
}

/* Characteristic frequencies: from a dentsim summary (scaled to --rpm), else
 * the configured bearing (default 6205) at --rpm, the file's speed or the
 * configured speed (cfg: the --set keys; its speed is overwritten). */
static void fault_frequencies(ds_frequencies *f, const analyze_args *a, const ds_recording *rec,
                              ds_config *cfg)
{
    if (rec->have_frequencies && a->o.n_sets == 0) {
        *f = rec->freqs;
        if (a->rpm > 0) {
            double k = ds_rpm_to_hz(a->rpm) / f->shaft_hz;
            f->shaft_hz *= k, f->ftf_hz *= k, f->bpfo_hz *= k, f->bpfi_hz *= k, f->bsf_hz *= k;
        }
        return;
    }
    if (a->rpm > 0)
        cfg->operation.speed = ds_rpm_to_rad_s(a->rpm);
    else if (rec->shaft_speed > 0)
        cfg->operation.speed = rec->shaft_speed;
    else if (!a->o.json)
        fprintf(stderr, "dentsim analyze: %s gives no shaft speed; using %.0f rpm (--rpm)\n",
                a->file, ds_rad_s_to_rpm(cfg->operation.speed));
    ds_geometry g;
    ds_config_geometry(cfg, &g);
    ds_frequencies_compute(f, &g);
}

/* The band and levels of the command line, the segments and window of the
 * configuration's analysis.* keys (--set analysis.segment=2s). */
static void analysis_options(ds_analysis_options *opt, const analyze_args *a,
                             const ds_config *cfg)
{
    ds_analysis_options_from_config(opt, &cfg->analysis);
    opt->band_lo_hz = a->band[0];
    opt->band_hi_hz = a->band[1];
    opt->kurtogram_levels = a->levels;
}

static void print_line(const char *label, const ds_fault_family *F)
{
    printf("  %-6s %9.2f %9.2f %11.4g %8.1f", label, F->harmonic[0].expected_hz,
           F->harmonic[0].hz, F->harmonic[0].amplitude, F->harmonic[0].ratio);
    for (int h = 1; h < DS_FAULT_HARMONICS; h++)
        printf(" %7.1f", F->harmonic[h].ratio);
    if (F->has_sidebands)
        printf("  sidebands %.1f/%.1f", F->lower[0].ratio, F->upper[0].ratio);
    int amb = 0;
    for (int h = 0; h < DS_FAULT_HARMONICS; h++)
        amb += F->harmonic[h].ambiguous;
    printf("%s%s\n", F->stands_out ? "  *" : "", amb ? "  (ambiguous lines)" : "");
}

/* The one sentence the report starts with. */
static void print_verdict(const ds_diagnosis *d)
{
    if (d->state == DS_DETECT_HEALTHY)
        printf("  Healthy: %s.\n", d->reason);
    else if (d->component == DS_COMPONENT_UNDETERMINED)
        printf("  %s, type undetermined: %s.\n",
               d->state == DS_DETECT_DAMAGED ? "Damaged" : "Undetermined", d->reason);
    else
        printf("  %s: %s fault (confidence %.2f): %s.\n",
               d->state == DS_DETECT_DAMAGED ? "Damaged" : "Undetermined",
               ds_component_name(d->component), d->confidence, d->reason);
}

static void print_text(const ds_recording *rec, const ds_analysis *an)
{
    const ds_stats *s = &an->stats;
    printf("dentsim analyze — %s\n\n", rec->source);
    print_verdict(&an->diagnosis);
    printf("\n");
    printf("  signal %s: %zu samples at %g Hz (%.3f s), units %s\n", rec->name, rec->n, rec->fs,
           (double)rec->n / rec->fs, rec->units[0] ? rec->units : "as in the file");
    printf("  shaft %.1f rpm (%.3f Hz)\n\n", ds_hz_to_rpm(an->freqs.shaft_hz), an->freqs.shaft_hz);
    printf("  mean %.4g  rms %.4g  peak %.4g  peak-to-peak %.4g\n", s->mean, s->rms, s->peak,
           s->p2p);
    printf("  crest factor %.3f  kurtosis %.3f (3 for Gaussian)  skewness %.3f\n\n", s->crest,
           s->kurtosis, s->skewness);
    printf("  envelope band %.1f-%.1f Hz (%s", an->band_lo_hz, an->band_hi_hz,
           an->band_from_kurtogram ? "kurtogram" : "given");
    if (an->band_from_kurtogram)
        printf(", level %g", an->band_level);
    printf("), spectral kurtosis %.3f\n", an->band_kurtosis);
    printf("  strongest envelope line %.2f Hz\n\n", an->peak_hz);
    printf("  family  expected     found   amplitude  ratio   2x      3x   (ratio to local "
           "median)\n");
    for (int id = 0; id < DS_FAULT_FAMILIES; id++)
        print_line(ds_fault_family_key(id), &an->faults.family[id]);
    const ds_diagnosis *d = &an->diagnosis;
    printf("\n  detection: %s (kurtosis %.2f, crest %.2f, band spectral kurtosis %.2f)\n",
           ds_detection_state_name(d->state), d->kurtosis, d->crest, d->band_kurtosis);
    if (d->have_baseline)
        printf("  against the baseline: std x%.2f, kurtosis %+.2f, band SK %+.2f, line x%.2f\n",
               d->baseline_rms_ratio, d->baseline_kurtosis_step, d->baseline_band_kurtosis_step,
               d->baseline_line_gain);
    printf("  diagnosis: %s", ds_component_name(d->component));
    if (d->family >= 0 && d->component != DS_COMPONENT_NONE)
        printf(" (%s, confidence %.2f, %zu supporting lines)", ds_fault_family_key(d->family),
               d->confidence, d->n_support);
    printf("\n");
}

/* The analysis JSON plus where it came from; caller frees. */
static char *analysis_json(const ds_recording *rec, const ds_analysis *an)
{
    char *text = ds_analysis_to_json(an);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    free(text);
    if (!j)
        return NULL;
    cJSON_AddStringToObject(j, "source", rec->source);
    cJSON_AddStringToObject(j, "variable", rec->name);
    cJSON_AddStringToObject(j, "units", rec->units);
    cJSON_AddNumberToObject(j, "rpm", ds_hz_to_rpm(an->freqs.shaft_hz));
    text = cJSON_Print(j);
    cJSON_Delete(j);
    return text;
}

/* Figures of the spectra (src/plot/, dentsim/plot.h). */
static int write_plots(const char *dir, const ds_recording *rec, const ds_analysis *an,
                       ds_error *err)
{
    const ds_spectrum *sp = &an->spectrum, *en = &an->envelope;
    size_t n = sp->n_bins > en->n_bins ? sp->n_bins : en->n_bins;
    double *f = malloc(n * sizeof *f);
    if (!f)
        return ds_error_set(err, DS_ERR_NOMEM, "plots: out of memory");
    for (size_t j = 0; j < n; j++)
        f[j] = (double)j * sp->df;
    bool g = !strcmp(rec->units, "g");
    int st = ds_plot_spectrum(dir, "spectrum", f, sp->amplitude, sp->n_bins, 0.0, 1,
                              g ? "amplitude (g)" : NULL, DS_PLOT_PNG | DS_PLOT_SVG, err);
    for (size_t j = 0; j < en->n_bins; j++)
        f[j] = (double)j * en->df;
    const ds_frequencies *q = &an->freqs;
    ds_plot_marker marks[8 + DS_DIAGNOSIS_MAX_LINES] = {
        {q->ftf_hz, "FTF", DS_PLOT_GREY},         {q->bpfo_hz, "BPFO", DS_PLOT_GREY},
        {2 * q->bpfo_hz, "2×BPFO", DS_PLOT_GREY}, {3 * q->bpfo_hz, "3×BPFO", DS_PLOT_GREY},
        {q->bpfi_hz, "BPFI", DS_PLOT_GREY},       {2 * q->bpfi_hz, "2×BPFI", DS_PLOT_GREY},
        {q->bsf_hz, "BSF", DS_PLOT_GREY},         {2 * q->bsf_hz, "2×BSF", DS_PLOT_GREY}};
    size_t nmarks = 8;
    /* The lines the diagnosis rests on, where they were found (red; the
     * nominal frequencies grey). */
    char labels[DS_DIAGNOSIS_MAX_LINES][24];
    const ds_diagnosis *d = &an->diagnosis;
    for (size_t i = 0; i < d->n_support; i++, nmarks++) {
        const ds_support_line *L = &d->support[i];
        static const char *const up[DS_FAULT_FAMILIES] = {"FTF", "BPFO", "BPFI", "BSF", "2BSF"};
        snprintf(labels[i], sizeof labels[i], "%d×%s%s", L->order, up[L->family],
                 L->side < 0 ? "−" : L->side > 0 ? "+" : "");
        marks[nmarks] = (ds_plot_marker){L->hz, labels[i], DS_PLOT_AUTO};
    }
    double fmax = fmin(an->band_hi_hz - an->band_lo_hz, 4.0 * q->bpfi_hz);
    if (!st)
        st = ds_plot_envelope(dir, "envelope", f, en->amplitude, en->n_bins, fmax, marks, nmarks, g ? "squared envelope (g²)" : NULL,
                              DS_PLOT_PNG | DS_PLOT_SVG, err);
    free(f);
    return st;
}

/* Diagnose `an` again against the baseline recording `file`, analysed over
 * the same band with the same frequencies.  Returns an exit status. */
static int against_baseline(const analyze_args *a, ds_analysis *an, const ds_frequencies *f,
                            const ds_analysis_options *main_opt)
{
    ds_error err;
    ds_error_clear(&err);
    ds_recording rec;
    if (ds_recording_read(&rec, a->baseline, &a->rec, &err))
        return cli_fail("analyze", &err);
    ds_analysis base;
    /* the record's own segments and window, over the band it was analysed in */
    ds_analysis_options opt = *main_opt;
    opt.band_lo_hz = an->band_lo_hz;
    opt.band_hi_hz = an->band_hi_hz;
    int rc = 0;
    if (an->band_hi_hz > rec.fs / 2.0) {
        fprintf(stderr, "dentsim analyze: --baseline %s: its rate %g Hz cannot hold the band "
                "%g-%g Hz of %s\n", a->baseline, rec.fs, an->band_lo_hz, an->band_hi_hz, a->file);
        rc = 2;
    } else if (ds_analysis_run(&base, rec.x, rec.n, rec.fs, f, &opt, &err)) {
        rc = cli_fail("analyze", &err);
    } else {
        ds_diagnose(&an->diagnosis, an, &base);
        ds_analysis_free(&base);
    }
    ds_recording_free(&rec);
    return rc;
}

static int write_outputs(const analyze_args *a, const ds_recording *rec, const ds_analysis *an,
                         ds_error *err)
{
    const char *dir = a->o.outdir;
    int st = ds_mkdir_p(dir, err);
    if (!st)
        st = ds_analysis_write_spectra(an, dir, err);
    char *text = st ? NULL : analysis_json(rec, an);
    if (!st && !text)
        st = ds_error_set(err, DS_ERR_NOMEM, "analysis.json: out of memory");
    if (!st) {
        char path[1100];
        snprintf(path, sizeof path, "%s/analysis.json", dir);
        ds_outfile f;
        st = ds_outfile_open(&f, path, err);
        if (!st) {
            fprintf(f.fp, "%s\n", text);
            st = ds_outfile_commit(&f, err);
        }
    }
    free(text);
    if (!st && !a->o.no_plots)
        st = write_plots(dir, rec, an, err);
    return st;
}

static int run(int argc, char **argv)
{
    analyze_args a = {0};
    int rc = parse_args(&a, argc, argv);
    if (rc || a.o.help) {
        if (a.o.help)
            help(stdout);
        return rc;
    }
    /* the bearing, speed and analysis.* keys of --set (the positional
     * argument is the recording, not a configuration) */
    ds_config cfg;
    cli_opts o = a.o;
    o.config = NULL;
    rc = cli_load_config(&cfg, &o);
    if (rc)
        return rc;
    ds_error err;
    ds_error_clear(&err);
    ds_recording rec;
    if (ds_recording_read(&rec, a.file, &a.rec, &err))
        return cli_fail("analyze", &err);
    ds_frequencies freqs;
    fault_frequencies(&freqs, &a, &rec, &cfg);
    ds_analysis an;
    ds_analysis_options opt;
    analysis_options(&opt, &a, &cfg);
    if (ds_analysis_run(&an, rec.x, rec.n, rec.fs, &freqs, &opt, &err))
        rc = cli_fail("analyze", &err);
    if (rc) {
        ds_recording_free(&rec);
        return rc;
    }
    if (a.baseline)
        rc = against_baseline(&a, &an, &freqs, &opt);
    if (!rc && a.o.outdir && write_outputs(&a, &rec, &an, &err))
        rc = cli_fail("analyze", &err);
    if (!rc && a.o.json) {
        char *text = analysis_json(&rec, &an);
        if (text)
            printf("%s\n", text);
        rc = text ? 0 : 1;
        free(text);
    } else if (!rc) {
        print_text(&rec, &an);
    }
    ds_analysis_free(&an);
    ds_recording_free(&rec);
    return rc;
}

const ds_command ds_command_analyze = {
    "analyze", "envelope analysis of a recording (CSV, .mat, run directory): fault lines", run,
    help};
