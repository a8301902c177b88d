/* diagnosis.c — detection (is the bearing damaged?) and diagnosis (which
 * component?) from an analysis: the rules and their reasons are stated in
 * dentsim/signal.h and docs/model.md §10.  Detection rests on
 * impulsiveness, because a healthy bearing's varying compliance is a real
 * line at BPFO (10^7 times weaker than a dent's, yet far above white noise)
 * but smooth: kurtosis <= 3.  Diagnosis rests on the fault families of
 * faultlines.c, grouped by component. */
#include "dentsim/signal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Impulsiveness thresholds: kurtosis 3 and spectral kurtosis 0 for
 * Gaussian noise; the CWRU baseline 97 has 2.76 and 1.15; the simulated
 * healthy bearing (examples/healthy.ini, clearance 10 um) 4.25 without
 * noise — its balls enter the load zone with a small jerk — and at most
 * 1.5 band SK at SNR <= 20 dB (above ~25 dB SNR those weak, periodic jerks
 * are impulsive in their band: a scale-free test cannot tell them from a
 * small dent's). */
#define KURTOSIS_IMPULSIVE 4.5
#define SK_IMPULSIVE 2.0
#define KURTOSIS_STRONG 5.0
#define SK_STRONG 5.0
/* A band's spectral kurtosis is evidence only if the band holds
 * DS_BAND_MIN_POWER_SHARE of the record's power (dentsim/signal.h). */
#define BAND_POWER_MIN DS_BAND_MIN_POWER_SHARE

/* Baseline comparison: changed at or above, unchanged below. */
#define BASE_RMS_CHANGED 2.0
#define BASE_K_CHANGED 1.0
#define BASE_SK_CHANGED 2.0
#define BASE_LINE_CHANGED 4.0
#define BASE_RMS_SAME 1.5
#define BASE_K_SAME 0.5
#define BASE_SK_SAME 1.0
#define BASE_LINE_SAME 2.0

/* The support threshold of faultlines.c's defaults: a supporting line. */
#define SUPPORT_RATIO 3.0

static const char *const states[] = {"healthy", "damaged", "undetermined"};
static const char *const components[] = {"none", "outer race", "inner race",
                                         "ball", "cage", "undetermined"};

const char *ds_detection_state_name(ds_detection_state state)
{
    int s = (int)state;
    return s >= 0 && s <= (int)DS_DETECT_UNDETERMINED ? states[s] : "unknown";
}

const char *ds_component_name(ds_component component)
{
    int c = (int)component;
    return c >= 0 && c <= (int)DS_COMPONENT_UNDETERMINED ? components[c] : "unknown";
}

static ds_component component_of(int family)
{
    switch (family) {
    case DS_FAULT_FTF:
        return DS_COMPONENT_CAGE;
    case DS_FAULT_BPFO:
        return DS_COMPONENT_OUTER;
    case DS_FAULT_BPFI:
        return DS_COMPONENT_INNER;
    case DS_FAULT_BSF:
    case DS_FAULT_2BSF:
        return DS_COMPONENT_BALL;
    default:
        return DS_COMPONENT_NONE;
    }
}

/* Best score of a family of another component than c (the runner-up). */
static double other_score(const ds_fault_report *r, ds_component c)
{
    double best = -INFINITY;
    for (int id = 0; id < DS_FAULT_FAMILIES; id++)
        if (component_of(id) != c)
            best = fmax(best, r->family[id].score);
    return best;
}

/* The diagnosed family: the standing-out one with the best score (the
 * report's verdict), or, for the ball, a BSF line and a 2 BSF line that
 * support each other (the one line they share, 2 x BSF, counted once). */
static int diagnosed_family(const ds_fault_report *r)
{
    if (r->verdict >= 0)
        return r->verdict;
    const ds_fault_line *b = &r->family[DS_FAULT_BSF].harmonic[0];
    const ds_fault_line *b2 = &r->family[DS_FAULT_2BSF].harmonic[0];
    if (!b->ambiguous && !b2->ambiguous && fmax(b->ratio, b2->ratio) >= 4.0 &&
        fmin(b->ratio, b2->ratio) >= SUPPORT_RATIO)
        return b2->ratio >= b->ratio ? DS_FAULT_2BSF : DS_FAULT_BSF;
    return -1;
}

static void add_line(ds_diagnosis *d, int family, int order, int side, const ds_fault_line *L)
{
    if (L->ambiguous || L->ratio < SUPPORT_RATIO || d->n_support >= DS_DIAGNOSIS_MAX_LINES)
        return;
    for (size_t i = 0; i < d->n_support; i++)
        if (d->support[i].hz == L->hz)
            return; /* the same bin reached by two families of the component */
    d->support[d->n_support++] = (ds_support_line){family, order, side, L->hz, L->ratio};
}

/* The lines of every family of component c that reach the support ratio. */
static void collect_support(ds_diagnosis *d, const ds_fault_report *r, ds_component c)
{
    for (int id = 0; id < DS_FAULT_FAMILIES; id++) {
        if (component_of(id) != c)
            continue;
        const ds_fault_family *F = &r->family[id];
        for (int h = 0; h < DS_FAULT_HARMONICS; h++) {
            add_line(d, id, h + 1, 0, &F->harmonic[h]);
            if (F->has_sidebands) {
                add_line(d, id, h + 1, -1, &F->lower[h]);
                add_line(d, id, h + 1, +1, &F->upper[h]);
            }
        }
    }
}

/* Share of the amplitude spectrum's power within the band [lo, hi], 1. */
static double band_power_fraction(const ds_analysis *a)
{
    const ds_spectrum *s = &a->spectrum;
    double in = 0.0, all = 0.0;
    for (size_t j = 1; j < s->n_bins; j++) {
        double p = s->amplitude[j] * s->amplitude[j], f = (double)j * s->df;
        all += p;
        if (f >= a->band_lo_hz && f <= a->band_hi_hz)
            in += p;
    }
    return all > 0.0 ? in / all : 0.0;
}

static double deviation(const ds_stats *s)
{
    return sqrt(fmax(s->rms * s->rms - s->mean * s->mean, 0.0));
}

/* Compare with the baseline: +1 changed, -1 unchanged, 0 neither. */
static int baseline_change(ds_diagnosis *d, const ds_analysis *a, const ds_analysis *b)
{
    d->have_baseline = true;
    double sb = deviation(&b->stats);
    d->baseline_rms_ratio = sb > 0.0 ? deviation(&a->stats) / sb : INFINITY;
    d->baseline_kurtosis_step = a->stats.kurtosis - b->stats.kurtosis;
    d->baseline_band_kurtosis_step = a->band_kurtosis - b->band_kurtosis;
    int id = d->family >= 0 ? d->family : a->faults.strongest;
    double lb = b->faults.family[id].harmonic[0].amplitude;
    double la = a->faults.family[id].harmonic[0].amplitude;
    d->baseline_line_gain = lb > 0.0 ? la / lb : INFINITY;
    if (d->baseline_rms_ratio >= BASE_RMS_CHANGED || d->baseline_kurtosis_step >= BASE_K_CHANGED ||
        d->baseline_band_kurtosis_step >= BASE_SK_CHANGED ||
        d->baseline_line_gain >= BASE_LINE_CHANGED)
        return 1;
    if (d->baseline_rms_ratio < BASE_RMS_SAME && d->baseline_kurtosis_step < BASE_K_SAME &&
        d->baseline_band_kurtosis_step < BASE_SK_SAME && d->baseline_line_gain < BASE_LINE_SAME)
        return -1;
    return 0;
}

static ds_detection_state detect(ds_diagnosis *d, const ds_analysis *a, const ds_analysis *base)
{
    bool family = d->family >= 0;
    int change = base ? baseline_change(d, a, base) : 0;
    if (change > 0 && (d->impulsive || family))
        return DS_DETECT_DAMAGED;
    if (change < 0)
        return DS_DETECT_HEALTHY;
    if ((d->impulsive && family) || d->strongly_impulsive)
        return DS_DETECT_DAMAGED;
    return d->impulsive || change > 0 ? DS_DETECT_UNDETERMINED : DS_DETECT_HEALTHY;
}

static void explain(ds_diagnosis *d, const ds_analysis *a)
{
    char imp[160];
    int n = snprintf(imp, sizeof imp, "kurtosis %.2f, band spectral kurtosis %.3g", d->kurtosis,
                     d->band_kurtosis);
    if (d->band_power_fraction < BAND_POWER_MIN)
        snprintf(imp + n, sizeof imp - (size_t)n, " (disregarded: the band holds %.2g of the power)",
                 d->band_power_fraction);
    const char *fam = ds_fault_family_key(d->family);
    const ds_fault_line *L = d->family >= 0 ? &a->faults.family[d->family].harmonic[0] : NULL;
    if (d->state == DS_DETECT_HEALTHY && d->have_baseline)
        snprintf(d->reason, sizeof d->reason, "unchanged from the baseline: %s", imp);
    else if (d->state == DS_DETECT_HEALTHY && L)
        snprintf(d->reason, sizeof d->reason,
                 "not impulsive (%s): the %s line (%.1f x median) is periodic forcing, not impacts",
                 imp, fam, L->ratio);
    else if (d->state == DS_DETECT_HEALTHY)
        snprintf(d->reason, sizeof d->reason, "not impulsive (%s), no fault family stands out",
                 imp);
    else if (d->component == DS_COMPONENT_UNDETERMINED)
        snprintf(d->reason, sizeof d->reason,
                 "impulsive (%s) but no fault family stands out (strongest %s, %.1f x median)",
                 imp, ds_fault_family_key(a->faults.strongest),
                 a->faults.family[a->faults.strongest].harmonic[0].ratio);
    else
        snprintf(d->reason, sizeof d->reason, "%s (%s); %s at %.2f Hz, %.1f x median, %zu "
                 "supporting lines", d->impulsive ? "impulsive" : "changed from the baseline",
                 imp, fam, L->hz, L->ratio, d->n_support);
}

void ds_diagnose(ds_diagnosis *d, const ds_analysis *a, const ds_analysis *baseline)
{
    memset(d, 0, sizeof *d);
    d->family = -1;
    if (!a->have_faults)
        return;
    d->done = true;
    d->kurtosis = a->stats.kurtosis;
    d->crest = a->stats.crest;
    d->band_kurtosis = a->band_kurtosis;
    d->band_power_fraction = band_power_fraction(a);
    bool band = d->band_power_fraction >= BAND_POWER_MIN;
    d->impulsive = d->kurtosis >= KURTOSIS_IMPULSIVE || (band && d->band_kurtosis >= SK_IMPULSIVE);
    d->strongly_impulsive =
        d->kurtosis >= KURTOSIS_STRONG || (band && d->band_kurtosis >= SK_STRONG);
    d->family = diagnosed_family(&a->faults);
    d->state = detect(d, a, baseline && baseline->have_faults ? baseline : NULL);
    if (d->state == DS_DETECT_HEALTHY) {
        d->component = DS_COMPONENT_NONE;
    } else if (d->family < 0) {
        d->component = DS_COMPONENT_UNDETERMINED;
    } else {
        d->component = component_of(d->family);
        d->score = a->faults.family[d->family].score;
        d->confidence = fmax(0.0, 1.0 - exp(-(d->score - other_score(&a->faults, d->component))));
        collect_support(d, &a->faults, d->component);
    }
    explain(d, a);
}
