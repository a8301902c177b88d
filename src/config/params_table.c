/* params_table.c — the one declarative table of configuration keys
 * (docs/config.md is generated from it) and the operations on one row (see
 * config/params_table.h).
 *
 * Defaults and bounds are text in the units a user would write; they go
 * through ds_units_parse like any user value.  Bounds are in SI after
 * parsing.  Speeds, sizes and rates have generous bounds that exclude only
 * values that are physically meaningless or would break the solver. */
#include "config/params_table.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <ctype.h>
#include <string.h>
#include <strings.h>

#include "dentsim/defect.h"
#include "dentsim/model.h"

/* The races' words, in ds_race order. */
static const char *race_name(int i)
{
    static const char *const races[] = {"outer", "inner"};
    return i >= 0 && i < 2 ? races[i] : NULL;
}

/* output.format's words, in ds_output_format order. */
static const char *format_name(int i)
{
    static const char *const formats[] = {"csv", "hdf5", "both"};
    return i >= 0 && i < 3 ? formats[i] : NULL;
}

/* output.plot_format's words, in ds_plot_format order. */
static const char *plot_format_name(int i)
{
    static const char *const formats[] = {"png", "svg", "both"};
    return i >= 0 && i < 3 ? formats[i] : NULL;
}

/* Enum values are stored through int: make sure that is their size. */
_Static_assert(sizeof(ds_race) == sizeof(int), "enum size");
_Static_assert(sizeof(ds_dent_form) == sizeof(int), "enum size");
_Static_assert(sizeof(ds_dent_law) == sizeof(int), "enum size");
_Static_assert(sizeof(ds_channel) == sizeof(int), "enum size");
_Static_assert(sizeof(ds_output_format) == sizeof(int), "enum size");
_Static_assert(sizeof(ds_plot_format) == sizeof(int), "enum size");

#define DS_STR_(x) #x
#define DS_STR(x) DS_STR_(x) /* a limit's number in a help text */

#define MIN_OPEN DS_BOUND_MIN_OPEN
#define MAX_OPEN DS_BOUND_MAX_OPEN

/* ROW(area, struct type, section, field, kind, store, default, min, max, flags, help) */
#define ROW(AREA, TYPE, SEC, F, KIND, STORE, DEF, MIN, MAX, FL, HELP)                          \
    {SEC, #F, KIND, STORE, DEF, MIN, MAX, FL, HELP, AREA, offsetof(TYPE, F), NULL, NULL, 0.0}
#define B(F, K, S, D, LO, HI, FL, H)                                                           \
    ROW(DS_AREA_BEARING, ds_geometry_params, "bearing", F, K, S, D, LO, HI, FL, H)
#define MAT(F, K, D, LO, HI, FL, H)                                                            \
    ROW(DS_AREA_MATERIAL, ds_material_params, "bearing", F, K, DS_STORE_DOUBLE, D, LO, HI, FL, H)
#define OP(F, K, D, LO, HI, FL, H)                                                             \
    ROW(DS_AREA_OPERATION, ds_operation_params, "operation", F, K, DS_STORE_DOUBLE, D, LO, HI, \
        FL, H)
#define M(F, K, D, LO, HI, FL, H)                                                              \
    ROW(DS_AREA_MODEL, ds_model_params, "model", F, K, DS_STORE_DOUBLE, D, LO, HI, FL, H)
#define DENT(F, K, D, LO, HI, FL, H)                                                           \
    ROW(DS_AREA_DENT, ds_dent_params, "dent", F, K, DS_STORE_DOUBLE, D, LO, HI, FL, H)
#define SIM(F, K, S, D, LO, HI, FL, H)                                                         \
    ROW(DS_AREA_SIMULATION, ds_simulation_params, "simulation", F, K, S, D, LO, HI, FL, H)
#define OUT(F, H, D)                                                                           \
    ROW(DS_AREA_OUTPUT, ds_output_params, "output", F, DS_UNIT_BOOL, DS_STORE_BOOL, D, NULL,   \
        NULL, 0, H)
#define AN(F, K, D, LO, HI, FL, H)                                                             \
    ROW(DS_AREA_ANALYSIS, ds_analysis_params, "analysis", F, K, DS_STORE_DOUBLE, D, LO, HI, FL, H)
#define CHOICE(AREA, TYPE, SEC, F, STORE, D, NAMES, H)                                        \
    {SEC, #F, DS_UNIT_CHOICE, STORE, D, NULL, NULL, 0, H, AREA, offsetof(TYPE, F), NAMES, NULL, \
     0.0}

const ds_param ds_params[] = {
    /* bearing: geometry and material (docs/model.md §2, §3) */
    B(balls, DS_UNIT_INTEGER, DS_STORE_INT, "9", "3", "64", 0, "Z, number of balls"),
    B(ball_diameter, DS_UNIT_LENGTH, DS_STORE_DOUBLE, "7.94 mm", "0 m", "1 m", MIN_OPEN,
      "D, ball diameter"),
    B(pitch_diameter, DS_UNIT_LENGTH, DS_STORE_DOUBLE, "39.04 mm", "0 m", "10 m", MIN_OPEN,
      "d_m, pitch diameter (must exceed D)"),
    B(inner_groove_ratio, DS_UNIT_NONE, DS_STORE_DOUBLE, "0.52", "0.5", "1", MIN_OPEN,
      "f_i, inner groove radius / D"),
    B(outer_groove_ratio, DS_UNIT_NONE, DS_STORE_DOUBLE, "0.52", "0.5", "1", MIN_OPEN,
      "f_o, outer groove radius / D"),
    B(contact_angle, DS_UNIT_ANGLE, DS_STORE_DOUBLE, "0 deg", "0 deg", "60 deg", 0,
      "alpha, contact angle"),
    B(clearance, DS_UNIT_LENGTH, DS_STORE_DOUBLE, "10 um", "0 m", "1 mm", 0,
      "P_d, diametral clearance (radial clearance P_d/2)"),
    MAT(youngs_modulus, DS_UNIT_PRESSURE, "208 GPa", "1 GPa", "1000 GPa", 0,
        "E_Y, Young's modulus of balls and races"),
    MAT(poisson_ratio, DS_UNIT_NONE, "0.3", "0", "0.5", MIN_OPEN | MAX_OPEN,
        "nu, Poisson's ratio of balls and races"),
    {"bearing", "contact_stiffness", DS_UNIT_CONTACT_STIFFNESS, DS_STORE_DOUBLE, "computed",
     "0 N/m^1.5", "1e14 N/m^1.5", MIN_OPEN,
     "K of Q = K delta^1.5 per ball; 'computed': from Hertz theory (docs/model.md section 3)",
     DS_AREA_MATERIAL, offsetof(ds_material_params, contact_stiffness), NULL, "computed", 0.0},

    /* operation */
    OP(speed, DS_UNIT_ANGULAR_SPEED, "1797 rpm", "0 rpm", "100000 rpm", MIN_OPEN,
       "omega_s, shaft (inner race) speed; the outer race is fixed"),
    OP(radial_load, DS_UNIT_FORCE, "500 N", "0 N", "1000 kN", MIN_OPEN,
       "F_r, radial load on the shaft along +x (gravity included by the user)"),
    OP(cage_angle, DS_UNIT_ANGLE, "0 deg", "-360 deg", "360 deg", 0,
       "phi_0, angle of ball 0 at t = 0 from the load-zone centre"),

    /* model (docs/model.md §7, §8) */
    CHOICE(DS_AREA_MODEL, ds_model_params, "model", type, DS_STORE_NAME, "2dof", ds_model_type_name,
           "2dof: the paper's shaft model; 5dof: shaft, pedestal and sensor resonator"),
    M(mass, DS_UNIT_MASS, "1.0 kg", "0 kg", "10000 kg", MIN_OPEN,
      "m, 2dof: mass of shaft and inner race"),
    M(damping, DS_UNIT_DAMPING, "1000 N s/m", "0 N s/m", "1e9 N s/m", 0,
      "c, 2dof: viscous damping (about 5 % of critical)"),
    M(shaft_mass, DS_UNIT_MASS, "3.2638 kg", "0 kg", "10000 kg", MIN_OPEN, "m_s, 5dof: shaft mass"),
    M(shaft_stiffness, DS_UNIT_STIFFNESS, "7.42e7 N/m", "0 N/m", "1e13 N/m", MIN_OPEN,
      "k_s, 5dof: shaft support stiffness"),
    M(shaft_damping, DS_UNIT_DAMPING, "1376.8 N s/m", "0 N s/m", "1e9 N s/m", 0,
      "c_s, 5dof: shaft damping"),
    M(support_load_share, DS_UNIT_NONE, "0", "0", "1", MAX_OPEN,
      "5dof: share of the static radial load carried by the shaft support k_s "
      "(0: the whole load passes through the bearing, as on a rig)"),
    M(pedestal_mass, DS_UNIT_MASS, "6.638 kg", "0 kg", "10000 kg", MIN_OPEN,
      "m_p, 5dof: pedestal (housing) mass"),
    M(pedestal_stiffness, DS_UNIT_STIFFNESS, "1.51e7 N/m", "0 N/m", "1e13 N/m", MIN_OPEN,
      "k_p, 5dof: pedestal-to-ground stiffness"),
    M(pedestal_damping, DS_UNIT_DAMPING, "2210.7 N s/m", "0 N s/m", "1e9 N s/m", 0,
      "c_p, 5dof: pedestal damping"),
    M(resonator_mass, DS_UNIT_MASS, "1 kg", "0 kg", "10000 kg", MIN_OPEN,
      "m_r, 5dof: sensor resonator mass"),
    M(resonator_stiffness, DS_UNIT_STIFFNESS, "8.8826e9 N/m", "0 N/m", "1e13 N/m", MIN_OPEN,
      "k_r, 5dof: resonator stiffness (15 kHz with m_r = 1 kg)"),
    M(resonator_damping, DS_UNIT_DAMPING, "9424.8 N s/m", "0 N s/m", "1e9 N s/m", 0,
      "c_r, 5dof: resonator damping (5 % of critical)"),

    /* dent: one [dent] section per dent (docs/model.md §5) */
    CHOICE(DS_AREA_DENT, ds_dent_params, "dent", shape, DS_STORE_NAME, "dent",
           ds_defect_type_name, "defect type, one of the registered shapes (none: healthy); at most "
           DS_STR(DS_MAX_DENTS) " [dent] sections"),
    CHOICE(DS_AREA_DENT, ds_dent_params, "dent", race, DS_STORE_ENUM, "outer", race_name,
           "race that carries the dent (outer: fixed, inner: turns with the shaft)"),
    DENT(position, DS_UNIT_ANGLE, "0 deg", "-360 deg", "360 deg", 0,
         "theta_d0, dent centre angle at t = 0 from the load-zone centre"),
    DENT(diameter, DS_UNIT_LENGTH, "0.3 mm", "0 m", "0.1 m", 0,
         "D_d, dent width along the rolling direction (a = D_d/2)"),
    DENT(depth, DS_UNIT_LENGTH, "5 um", "0 m", "1 mm", 0, "H_d, depth of the dent bottom"),
    DENT(shoulder_height, DS_UNIT_LENGTH, "1 um", "0 m", "1 mm", 0,
         "H_s, height of the raised rim (0: no shoulder)"),
    DENT(shoulder_location, DS_UNIT_LENGTH, "0.17 mm", "0 m", "0.1 m", 0,
         "s_s, distance of each shoulder crest from the dent centre (>= D_d/2)"),
    DENT(shoulder_width, DS_UNIT_LENGTH, "30 um", "0 m", "0.1 m", 0,
         "l_s, decay length of the exponential shoulder (slope 1/l_s)"),
    ROW(DS_AREA_DENT, ds_dent_params, "dent", ball_envelope, DS_UNIT_BOOL, DS_STORE_BOOL, "on",
        NULL, NULL, 0, "finite-ball envelope (off: point contact follows the profile)"),
    CHOICE(DS_AREA_DENT, ds_dent_params, "dent", form, DS_STORE_ENUM, "line", ds_dent_form_name,
           "line: the profile is the same across the track (the paper's assumption); round: "
           "revolved about the dent centre, r = sqrt(s^2 + (y - y_d)^2) (elastic contact only)"),
    DENT(lateral_offset, DS_UNIT_LENGTH, "0 m", "-10 mm", "10 mm", 0,
         "y_d, round dent: centre's distance from the groove bottom across the track"),
    CHOICE(DS_AREA_DENT, ds_dent_params, "dent", contact, DS_STORE_ENUM, "envelope",
           ds_dent_law_name,
           "envelope: Hertz on the finite-ball envelope (the paper's model); elastic: the "
           "half-space solver's load map Q(delta, s), cached on disk (docs/model.md §6.1)"),

    /* simulation (docs/model.md §9) */
    SIM(duration, DS_UNIT_TIME, DS_STORE_DOUBLE, "1 s", "0 s", "10000 s", MIN_OPEN,
        "recorded time"),
    SIM(settle_time, DS_UNIT_TIME, DS_STORE_DOUBLE, "50 ms", "0 s", "1000 s", 0,
        "simulated and discarded before recording"),
    SIM(sample_rate, DS_UNIT_FREQUENCY, DS_STORE_DOUBLE, "48 kHz", "100 Hz", "10 MHz", 0,
        "output sampling rate"),
    SIM(rtol, DS_UNIT_NONE, DS_STORE_DOUBLE, "1e-8", "1e-14", "1e-2", 0,
        "integrator relative tolerance"),
    SIM(atol, DS_UNIT_LENGTH, DS_STORE_DOUBLE, "1e-11 m", "0 m", "1 um", MIN_OPEN,
        "integrator absolute tolerance on positions"),
    SIM(internal_rate, DS_UNIT_FREQUENCY, DS_STORE_DOUBLE, "0 Hz", "0 Hz", "100 MHz", 0,
        "rate simulated before decimation (0: automatic); else >= sample_rate"),
    SIM(slip, DS_UNIT_NONE, DS_STORE_DOUBLE, "0", "0", "0.1", 0,
        "rms jitter of ball positions as a fraction of the ball spacing (0: pure rolling)"),
    {"simulation", "noise_snr", DS_UNIT_DECIBEL, DS_STORE_DOUBLE, "off", "-100 dB", "300 dB", 0,
     "signal-to-noise ratio of added measurement noise ('off': none)", DS_AREA_SIMULATION,
     offsetof(ds_simulation_params, noise_snr), NULL, "off", DS_NOISE_OFF},
    SIM(seed, DS_UNIT_INTEGER, DS_STORE_ULONG, "1", "0", "4294967295", 0,
        "seed of the slip and noise generators"),
    SIM(allow_unphysical, DS_UNIT_BOOL, DS_STORE_BOOL, "off", NULL, NULL, 0,
        "accept what the plausibility checks refuse: balls that do not fit (Z D >= pi d_m), "
        "a static Hertz deflection >= 1 % of D, a contact pressure > 4.2 GPa, overlapping dents"),
    SIM(max_samples, DS_UNIT_INTEGER, DS_STORE_DOUBLE, "1e9", "1", "1e15", 0,
        "limit on the samples a run integrates ((settle_time + duration) x internal rate) "
        "and writes, checked before the run"),

    /* output */
    OUT(forces, "also write each ball's contact force (forces.csv, or the dataset forces of signal.h5)", "off"),
    OUT(mat, "also write a MATLAB file (signal.mat)", "off"),
    OUT(plots, "write the figures of a run (waveform, spectrum, envelope, force; files as "
        "output.plot_format says)", "on"),
    CHOICE(DS_AREA_OUTPUT, ds_output_params, "output", channel, DS_STORE_ENUM, "ax",
           ds_channel_name, "signal analysed: one of the model's output columns"),
    CHOICE(DS_AREA_OUTPUT, ds_output_params, "output", format, DS_STORE_ENUM, "csv", format_name,
           "files of the signal and the forces: csv (signal.csv, forces.csv), hdf5 (signal.h5: "
           "one chunked, compressed dataset per column) or both"),
    CHOICE(DS_AREA_OUTPUT, ds_output_params, "output", plot_format, DS_STORE_ENUM, "png",
           plot_format_name,
           "files of each figure of a run (output.plots): png, svg (vector, about as costly "
           "again as the PNG) or both"),

    /* analysis of the record, streamed (docs/model.md section 10) */
    AN(segment, DS_UNIT_TIME, "4 s", "0 s", "1000 s", 0,
       "Welch segment T_seg of the amplitude and squared-envelope spectra: resolution "
       "1/T_seg Hz (0: the whole record, memory grows with it)"),
    AN(overlap, DS_UNIT_NONE, "0.5", "0", "0.95", 0,
       "fraction of a Welch segment shared with the next"),
    AN(kurtogram_window, DS_UNIT_TIME, "10 s", "0 s", "1000 s", 0,
       "the kurtogram chooses the envelope band from this much of the record's start "
       "(held at 8 bytes a sample; 0: the whole record)"),
};

const size_t ds_params_count = sizeof ds_params / sizeof ds_params[0];

const char *const ds_param_sections[] = {"bearing", "operation", "model", "dent",
                                         "simulation", "output", "analysis", NULL};

const ds_param *ds_param_find(const char *section, const char *key)
{
    for (size_t i = 0; i < ds_params_count; i++)
        if (!strcmp(ds_params[i].section, section) && !strcmp(ds_params[i].key, key))
            return &ds_params[i];
    return NULL;
}

int ds_params_key_kind(const char *key, ds_unit_kind *kind)
{
    char sec[32];
    const char *dot = strchr(key, '.');
    if (!dot || (size_t)(dot - key) >= sizeof sec)
        return DS_ERR_INPUT;
    memcpy(sec, key, (size_t)(dot - key));
    sec[dot - key] = '\0';
    if (!strncmp(sec, "dent", 4) && sec[4]) { /* "dent3.depth" is dent.depth */
        for (const char *c = sec + 4; *c; c++)
            if (!isdigit((unsigned char)*c))
                return DS_ERR_INPUT;
        sec[4] = '\0';
    }
    const ds_param *p = ds_param_find(sec, dot + 1);
    if (!p)
        return DS_ERR_INPUT;
    *kind = p->kind;
    return DS_OK;
}

int ds_param_section_known(const char *section)
{
    for (int i = 0; ds_param_sections[i]; i++)
        if (!strcmp(ds_param_sections[i], section))
            return 1;
    return 0;
}

static char *area_base(ds_param_area a, ds_config *cfg, int dent)
{
    switch (a) {
    case DS_AREA_BEARING: return (char *)&cfg->bearing;
    case DS_AREA_MATERIAL: return (char *)&cfg->material;
    case DS_AREA_OPERATION: return (char *)&cfg->operation;
    case DS_AREA_MODEL: return (char *)&cfg->model;
    case DS_AREA_DENT: return (char *)&cfg->dents[dent];
    case DS_AREA_SIMULATION: return (char *)&cfg->simulation;
    case DS_AREA_OUTPUT: return (char *)&cfg->output;
    case DS_AREA_ANALYSIS: return (char *)&cfg->analysis;
    }
    return (char *)cfg;
}

void *ds_param_address(const ds_param *p, ds_config *cfg, int dent)
{
    return area_base(p->area, cfg, dent) + p->offset;
}

const void *ds_param_address_const(const ds_param *p, const ds_config *cfg, int dent)
{
    /* area_base only computes an address; the const is restored on return. */
    return area_base(p->area, (ds_config *)(uintptr_t)cfg, dent) + p->offset;
}

void *ds_param_dent_address(const ds_param *p, ds_dent_params *d) { return (char *)d + p->offset; }

void ds_dent_default(ds_dent_params *d)
{
    memset(d, 0, sizeof *d);
    for (size_t i = 0; i < ds_params_count; i++)
        if (ds_params[i].area == DS_AREA_DENT)
            (void)ds_param_assign(&ds_params[i], ds_param_dent_address(&ds_params[i], d),
                                  ds_params[i].def, NULL);
}

/* ---- one row: parse, check, store, format ---- */

static void name_of(const ds_param *p, char *buf, size_t n)
{
    snprintf(buf, n, "%s.%s", p->section, p->key);
}

/* The words of names as "a, b or c". */
static void list_words(ds_name_fn names, char *buf, size_t n)
{
    size_t len = 0, count = 0;
    while (names((int)count))
        count++;
    buf[0] = '\0';
    for (size_t i = 0; i < count && len < n; i++) {
        int k = snprintf(buf + len, n - len, "%s%s",
                         i == 0 ? "" : (i + 1 == count ? " or " : ", "), names((int)i));
        if (k < 0)
            break;
        len += (size_t)k;
    }
}

void ds_param_accepted(const ds_param *p, char *buf, size_t n)
{
    char words[256];
    if (p->store == DS_STORE_NAME || p->store == DS_STORE_ENUM) {
        list_words(p->names, words, sizeof words);
        snprintf(buf, n, "%s", words);
        return;
    }
    if (p->kind == DS_UNIT_BOOL) {
        snprintf(buf, n, "on/off, true/false, yes/no or 1/0");
        return;
    }
    const char *lo = (p->bounds & DS_BOUND_MIN_OPEN) ? ">" : ">=";
    const char *hi = (p->bounds & DS_BOUND_MAX_OPEN) ? "<" : "<=";
    char extra[64] = "";
    if (p->special)
        snprintf(extra, sizeof extra, ", or '%s'", p->special);
    if (p->min && p->max && !p->bounds)
        snprintf(buf, n, "%s to %s%s", p->min, p->max, extra);
    else if (p->min && p->max)
        snprintf(buf, n, "%s %s and %s %s%s", lo, p->min, hi, p->max, extra);
    else if (p->min)
        snprintf(buf, n, "%s %s%s", lo, p->min, extra);
    else if (p->max)
        snprintf(buf, n, "%s %s%s", hi, p->max, extra);
    else
        snprintf(buf, n, "any%s", extra);
}

/* value (white space around it ignored, case ignored) is `word`. */
static bool word_is(const char *value, const char *word)
{
    while (*value == ' ' || *value == '\t')
        value++;
    size_t n = strlen(value);
    while (n > 0 && (value[n - 1] == ' ' || value[n - 1] == '\t'))
        n--;
    return n == strlen(word) && !strncasecmp(value, word, n);
}

static int assign_word(const ds_param *p, void *dst, const char *value, ds_error *err)
{
    char name[64], acc[256];
    name_of(p, name, sizeof name);
    ds_param_accepted(p, acc, sizeof acc);
    for (int i = 0; p->names(i); i++) {
        if (!word_is(value, p->names(i)))
            continue;
        if (p->store == DS_STORE_ENUM) {
            *(int *)dst = i;
            return DS_OK;
        }
        if (strlen(p->names(i)) < DS_NAME_MAX) {
            snprintf((char *)dst, DS_NAME_MAX, "%s", p->names(i));
            return DS_OK;
        }
        return ds_error_set(err, DS_ERR_INPUT, "%s = '%s': the name is longer than the "
                            "%d-byte limit of a registered name", name, value, DS_NAME_MAX - 1);
    }
    return ds_error_set(err, DS_ERR_INPUT, "%s = '%s' is not accepted: use %s", name, value, acc);
}

/* Check v (SI) against the row's bounds. */
static int check_bounds(const ds_param *p, const char *value, double v, ds_error *err)
{
    double lo = -INFINITY, hi = INFINITY;
    if (p->min)
        (void)ds_units_parse(p->min, p->kind, &lo, NULL);
    if (p->max)
        (void)ds_units_parse(p->max, p->kind, &hi, NULL);
    bool ok_lo = (p->bounds & DS_BOUND_MIN_OPEN) ? v > lo : v >= lo;
    bool ok_hi = (p->bounds & DS_BOUND_MAX_OPEN) ? v < hi : v <= hi;
    if (ok_lo && ok_hi)
        return DS_OK;
    char name[64], acc[256];
    name_of(p, name, sizeof name);
    ds_param_accepted(p, acc, sizeof acc);
    return ds_error_set(err, DS_ERR_INPUT, "%s = %s is out of range: accepted %s", name, value,
                        acc);
}

int ds_param_assign(const ds_param *p, void *dst, const char *value, ds_error *err)
{
    if (p->store == DS_STORE_NAME || p->store == DS_STORE_ENUM)
        return assign_word(p, dst, value, err);
    if (p->special && word_is(value, p->special)) {
        *(double *)dst = p->special_value;
        return DS_OK;
    }
    double v;
    ds_error e;
    ds_error_clear(&e);
    if (ds_units_parse(value, p->kind, &v, &e) != DS_OK) {
        char name[64];
        name_of(p, name, sizeof name);
        if (p->special)
            return ds_error_set(err, DS_ERR_INPUT, "%s: %s (or write '%s')", name, e.message,
                                p->special);
        return ds_error_set(err, DS_ERR_INPUT, "%s: %s", name, e.message);
    }
    if (p->kind != DS_UNIT_BOOL && check_bounds(p, value, v, err) != DS_OK)
        return DS_ERR_INPUT;
    switch (p->store) {
    case DS_STORE_DOUBLE: *(double *)dst = v; break;
    case DS_STORE_INT: *(int *)dst = (int)v; break;
    case DS_STORE_ULONG: *(unsigned long *)dst = (unsigned long)v; break;
    case DS_STORE_BOOL: *(bool *)dst = v != 0.0; break;
    default: break;
    }
    return DS_OK;
}

void ds_param_format(const ds_param *p, const void *src, char *buf, size_t n)
{
    switch (p->store) {
    case DS_STORE_DOUBLE: {
        double v = *(const double *)src;
        if (p->special && v == p->special_value)
            snprintf(buf, n, "%s", p->special);
        else
            ds_units_format_si(v, p->kind, buf, n);
        break;
    }
    case DS_STORE_INT: snprintf(buf, n, "%d", *(const int *)src); break;
    case DS_STORE_ULONG: snprintf(buf, n, "%lu", *(const unsigned long *)src); break;
    case DS_STORE_BOOL: snprintf(buf, n, "%s", *(const bool *)src ? "on" : "off"); break;
    case DS_STORE_ENUM: {
        const char *w = p->names(*(const int *)src);
        snprintf(buf, n, "%s", w ? w : "?");
        break;
    }
    case DS_STORE_NAME: snprintf(buf, n, "%s", (const char *)src); break;
    }
}

/* ---- suggestions ---- */

/* Optimal string alignment distance (Levenshtein plus adjacent swaps). */
static int edit_distance(const char *a, const char *b)
{
    enum { W = 72 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= W || lb >= W)
        return 1000;
    int d[W][W];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int cost = a[i - 1] != b[j - 1];
            int best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best)
                best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[la][lb];
}

const char *ds_param_suggest(const char *name, char *buf, size_t n)
{
    int best = 1000;
    char cand[80];
    for (size_t i = 0; i < ds_params_count; i++) {
        name_of(&ds_params[i], cand, sizeof cand);
        int dist = edit_distance(name, cand);
        if (dist < best) {
            best = dist;
            snprintf(buf, n, "%s", cand);
        }
    }
    /* Close enough: a few typos, scaled with the length of the name. */
    int limit = (int)strlen(name) / 4;
    if (limit < 2)
        limit = 2;
    return best <= limit ? buf : NULL;
}

const char *ds_param_suggest_section(const char *section)
{
    int best = 1000;
    const char *pick = NULL;
    for (int i = 0; ds_param_sections[i]; i++) {
        int dist = edit_distance(section, ds_param_sections[i]);
        if (dist < best) {
            best = dist;
            pick = ds_param_sections[i];
        }
    }
    return best <= 3 ? pick : NULL;
}
