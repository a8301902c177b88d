/* test_cwru.c — the real recordings of the Case Western Reserve University
 * bearing data centre, as the excerpts in DS_DATA_DIR/cwru = tests/data/cwru
 * (first 3 s of 130 and 105, 2 s of 97; README there): the reader finds
 * the drive-end channel, its speed and rate; the envelope analysis finds the
 * outer-race fault of record 130 at BPFO and the inner-race fault of record
 * 105 at BPFI (published orders 3.5848 and 5.4152 of the shaft speed, to
 * 0.5 %), and no race fault in the baseline 97; the detection calls 130 and
 * 105 damaged and 97 healthy, the diagnosis names the outer and the inner
 * race; the lines keep to their windows, ambiguous ones are flagged.  A missing data directory is
 * a failure, not a skip. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "dentsim/constants.h"
#include "check.h"
#include "dentsim/params.h"
#include "dentsim/recording.h"
#include "dentsim/signal.h"

#define BPFO_ORDER 3.5848
#define BPFI_ORDER 5.4152

typedef struct record {
    const char *file;
    long samples;   /* the excerpt's, README */
    double fs;      /* Hz, README */
    double rpm;     /* README */
    int fault;      /* expected strongest family and verdict, -1: none */
    double order;   /* published order of that family */
    ds_detection_state state; /* expected detection */
    ds_component component;   /* expected diagnosis */
} record;

static const record records[] = {
    {"12k_Drive_End_OR007_at6_0_130.mat", 36000, 12000.0, 1796.0, DS_FAULT_BPFO, BPFO_ORDER,
     DS_DETECT_DAMAGED, DS_COMPONENT_OUTER},
    {"12k_Drive_End_IR007_0_105.mat", 36000, 12000.0, 1797.0, DS_FAULT_BPFI, BPFI_ORDER,
     DS_DETECT_DAMAGED, DS_COMPONENT_INNER},
    {"normal_0_97.mat", 96000, 48000.0, 1796.0, -1, 0.0, DS_DETECT_HEALTHY, DS_COMPONENT_NONE},
};

/* Frequencies of the default 6205 at the recording's speed. */
static void frequencies(ds_frequencies *f, double speed)
{
    ds_config cfg;
    ds_config_default(&cfg);
    cfg.operation.speed = speed;
    ds_geometry g;
    ds_config_geometry(&cfg, &g);
    ds_frequencies_compute(f, &g);
}

/* docs/model.md §10: every line lies in its window, the window is
 * +-max(1 % h f, 2 df) about h f s (clipped to whole bins), |s - 1| <= 2 %,
 * and a line whose window holds another component's harmonic is ambiguous. */
static void check_windows(const char *what, const ds_analysis *a)
{
    bool in = true, width = true, slip = true;
    double df = a->envelope.df;
    for (int id = 0; id < DS_FAULT_FAMILIES; id++) {
        const ds_fault_family *F = &a->faults.family[id];
        slip = slip && fabs(F->speed_factor - 1.0) <= 0.02 + 1e-12;
        for (int h = 0; h < DS_FAULT_HARMONICS; h++) {
            const ds_fault_line *L = &F->harmonic[h];
            double half = fmax(0.01 * L->expected_hz, 2.0 * df) + 1e-9;
            in = in && L->hz >= L->window_lo_hz - 1e-9 && L->hz <= L->window_hi_hz + 1e-9;
            width = width && L->window_lo_hz >= L->fitted_hz - half &&
                    L->window_hi_hz <= L->fitted_hz + half &&
                    L->window_lo_hz < L->fitted_hz - half + df &&
                    L->window_hi_hz > L->fitted_hz + half - df;
        }
    }
    char name[256];
    snprintf(name, sizeof name, "%s: every line lies inside its window", what);
    check_true(name, in);
    snprintf(name, sizeof name, "%s: each window is +-max(1 %% h f, 2 df) about h f s", what);
    check_true(name, width);
    snprintf(name, sizeof name, "%s: every speed factor within +-2 %%", what);
    check_true(name, slip);
    /* 3 BPFO and 2 BPFI of the 6205 lie 0.7 % apart (orders 10.754, 10.830). */
    const ds_fault_line *b3 = &a->faults.family[DS_FAULT_BPFO].harmonic[2];
    const ds_fault_line *i2 = &a->faults.family[DS_FAULT_BPFI].harmonic[1];
    snprintf(name, sizeof name, "%s: 2 BPFI is ambiguous (shared with 3 BPFO)", what);
    check_true(name, i2->ambiguous && i2->shared_family == DS_FAULT_BPFO && i2->shared_order == 3);
    /* 3 BPFO's window is about its own fitted factor (within +-0.5 % of
     * the common one), so it holds 2 BPFI at the common factor only when
     * the fitted BPFO factor leaves it there: on a record with BPFO lines
     * it does; on the baseline, whose fitted factors follow the noise of
     * the band, the test is the rule itself, computed here. */
    double k = a->faults.speed_factor, i2k = 2.0 * a->freqs.bpfi_hz * k;
    bool holds = i2k >= b3->window_lo_hz && i2k <= b3->window_hi_hz;
    snprintf(name, sizeof name, "%s: 3 BPFO is ambiguous (shared with 2 BPFI) iff its window "
             "holds 2 BPFI (%s)", what, holds ? "it does" : "it does not");
    check_true(name, b3->ambiguous == holds &&
                         (!holds || (b3->shared_family == DS_FAULT_BPFI && b3->shared_order == 2)));
}

/* Envelope analysis of rec with the kurtogram's band (opt NULL) or a given one. */
static void check_analysis(const record *r, const ds_recording *rec, const ds_analysis_options *opt)
{
    char name[256], what[128];
    snprintf(what, sizeof what, "%s (%s band)", r->file, opt ? "2-5 kHz" : "kurtogram");
    ds_error err;
    ds_frequencies f;
    frequencies(&f, rec->shaft_speed);
    ds_analysis a;
    snprintf(name, sizeof name, "%s: the analysis succeeds", what);
    if (!check_int(name, ds_analysis_run(&a, rec->x, rec->n, rec->fs, &f, opt, &err), DS_OK)) {
        printf("      %s\n", err.message);
        return;
    }
    printf("      band %g-%g Hz (level %g, K %.3f), verdict %s, strongest %s\n", a.band_lo_hz,
           a.band_hi_hz, a.band_level, a.band_kurtosis, ds_fault_family_key(a.faults.verdict),
           ds_fault_family_key(a.faults.strongest));
    if (r->fault >= 0) {
        const ds_fault_line *L = &a.faults.family[r->fault].harmonic[0];
        snprintf(name, sizeof name, "%s: the strongest fault line is %s", what,
                 ds_fault_family_key(r->fault));
        check_int(name, a.faults.strongest, r->fault);
        snprintf(name, sizeof name, "%s: it lies within 0.5 %% of %.4f x shaft", what, r->order);
        check_rel(name, L->hz, r->order * rec->shaft_speed / DS_TWO_PI, 0.005);
        snprintf(name, sizeof name, "%s: its fundamental is >= 4x the local median", what);
        check_true(name, L->ratio >= 4.0);
    }
    snprintf(name, sizeof name, "%s: the verdict is %s", what, ds_fault_family_key(r->fault));
    check_int(name, a.faults.verdict, r->fault);
    const ds_diagnosis *d = &a.diagnosis;
    printf("      detection %s (%s), diagnosis %s, confidence %.2f\n",
           ds_detection_state_name(d->state), d->reason, ds_component_name(d->component),
           d->confidence);
    snprintf(name, sizeof name, "%s: detection %s", what, ds_detection_state_name(r->state));
    check_int(name, (int)d->state, (int)r->state);
    snprintf(name, sizeof name, "%s: diagnosis %s", what, ds_component_name(r->component));
    check_int(name, (int)d->component, (int)r->component);
    check_windows(what, &a);
    ds_analysis_free(&a);
}

/* The same records in Welch segments of 1 s (5 of a 3 s excerpt, 3 of the
 * 2 s baseline; the default segment, 4 s, is longer than the excerpts, so
 * check_analysis sees the whole-record analysis): the same strongest family
 * and verdict, the line within half a bin (df = 1 Hz) of the published
 * order.  The ratios to the median are lower than the whole record's (a
 * line stands sqrt(T/T_seg) less above the noise of coarser bins). */
static void check_welch(const record *r, const ds_recording *rec)
{
    char name[256];
    ds_analysis_options o;
    ds_analysis_options_default(&o);
    o.segment_s = 1.0;
    ds_frequencies f;
    frequencies(&f, rec->shaft_speed);
    ds_analysis a;
    ds_error err;
    snprintf(name, sizeof name, "%s (1 s Welch segments): the analysis succeeds", r->file);
    if (!check_int(name, ds_analysis_run(&a, rec->x, rec->n, rec->fs, &f, &o, &err), DS_OK)) {
        printf("      %s\n", err.message);
        return;
    }
    snprintf(name, sizeof name, "%s (1 s Welch segments): resolution 1 Hz", r->file);
    check_rel(name, a.envelope.df, 1.0, 1e-12);
    if (r->fault >= 0) {
        const ds_fault_line *L = &a.faults.family[r->fault].harmonic[0];
        snprintf(name, sizeof name, "%s (1 s Welch segments): the strongest line is %s", r->file,
                 ds_fault_family_key(r->fault));
        check_int(name, a.faults.strongest, r->fault);
        snprintf(name, sizeof name, "%s (1 s Welch segments): it lies within half a bin of "
                 "%.4f x shaft", r->file, r->order);
        check_true(name, fabs(L->hz - r->order * rec->shaft_speed / DS_TWO_PI) <= 0.5 * a.envelope.df + 0.005 * L->hz);
    }
    snprintf(name, sizeof name, "%s (1 s Welch segments): the verdict is %s", r->file,
             ds_fault_family_key(r->fault));
    check_int(name, a.faults.verdict, r->fault);
    ds_analysis_free(&a);
}

static void check_record(const char *dir, const record *r)
{
    char path[1024], name[256];
    snprintf(path, sizeof path, "%s/%s", dir, r->file);
    ds_recording rec;
    ds_error err;
    snprintf(name, sizeof name, "%s reads", r->file);
    if (!check_int(name, ds_recording_read(&rec, path, NULL, &err), DS_OK)) {
        printf("      %s\n", err.message);
        return;
    }
    snprintf(name, sizeof name, "%s: its sample count is the README's", r->file);
    check_int(name, (long)rec.n, r->samples);
    snprintf(name, sizeof name, "%s: the sample rate follows the file name", r->file);
    check_rel(name, rec.fs, r->fs, 0.0);
    snprintf(name, sizeof name, "%s: the speed comes from XNNNRPM", r->file);
    check_rel(name, rec.shaft_speed * 60.0 / DS_TWO_PI, r->rpm, 1e-12);
    snprintf(name, sizeof name, "%s: the drive-end channel is read", r->file);
    check_contains(name, rec.name, "_DE_time");

    /* The README's band: what was seen in these files with 2-5 kHz (the
     * default Welch segments, as with the kurtogram's band). */
    ds_analysis_options readme;
    ds_analysis_options_default(&readme);
    readme.band_lo_hz = 2000.0;
    readme.band_hi_hz = 5000.0;
    check_analysis(r, &rec, NULL);
    check_analysis(r, &rec, &readme);
    check_welch(r, &rec);
    ds_recording_free(&rec);
}

int main(void)
{
    const char *dir = DS_DATA_DIR "/cwru";
    struct stat sb;
    if (!check_true("the CWRU data directory " DS_DATA_DIR "/cwru exists",
                    stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)))
        return check_summary();
    for (size_t i = 0; i < sizeof records / sizeof records[0]; i++)
        check_record(dir, &records[i]);

    /* The fan-end channel and a missing channel. */
    char path[1024];
    snprintf(path, sizeof path, "%s/normal_0_97.mat", dir);
    ds_recording rec;
    ds_error err;
    ds_recording_options fe = {NULL, "FE", 0.0};
    check_int("--channel FE reads X097_FE_time", ds_recording_read(&rec, path, &fe, &err), DS_OK);
    check_contains("  its name", rec.name, "X097_FE_time");
    ds_recording_free(&rec);
    ds_recording_options ba = {NULL, "BA", 0.0};
    check_int("the baseline has no BA channel", ds_recording_read(&rec, path, &ba, &err),
              DS_ERR_INPUT);
    check_contains("  the error names the channel", err.message, "XNNN_BA_time");
    return check_summary();
}
