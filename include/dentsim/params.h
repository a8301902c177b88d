/* dentsim/params.h — the declarative parameter table and configuration loading.
 *
 * One table (src/config/params_table.c) lists every configuration key with its
 * kind of unit, default, bounds and one-line help; it drives INI parsing,
 * `--set` overrides, validation, `--help` and docs/config.md.
 *
 * Values may carry a unit ("7.94 mm", "10 um", "1797 rpm", "2 kN",
 * "208 GPa", "30 deg", "48 kHz", "50 ms"); a bare number is SI.
 */
#ifndef DENTSIM_PARAMS_H
#define DENTSIM_PARAMS_H

#include <stdio.h>
#include "dentsim/config.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Kinds of unit a value can carry; each accepts its own unit suffixes. */
typedef enum ds_unit_kind {
    DS_UNIT_NONE = 0,       /* dimensionless real number */
    DS_UNIT_INTEGER,        /* whole number */
    DS_UNIT_BOOL,           /* on/off, true/false, yes/no, 1/0 */
    DS_UNIT_CHOICE,         /* one of a list of words */
    DS_UNIT_LENGTH,         /* m, mm, um, nm, in */
    DS_UNIT_ANGLE,          /* rad, deg */
    DS_UNIT_ANGULAR_SPEED,  /* rad/s, rpm, Hz (revolutions per second) */
    DS_UNIT_FORCE,          /* N, kN */
    DS_UNIT_PRESSURE,       /* Pa, kPa, MPa, GPa */
    DS_UNIT_FREQUENCY,      /* Hz, kHz */
    DS_UNIT_TIME,           /* s, ms, us */
    DS_UNIT_MASS,           /* kg, g */
    DS_UNIT_STIFFNESS,      /* N/m, kN/m, MN/m */
    DS_UNIT_DAMPING,        /* N s/m */
    DS_UNIT_CONTACT_STIFFNESS, /* N/m^1.5 */
    DS_UNIT_DECIBEL         /* dB */
} ds_unit_kind;

/* Parse `text` as a value of `kind` into SI.  A kind with a dimension
 * needs its unit ("7.94 mm"); a bare number other than 0 is refused for it
 * (decibels, plain and whole numbers are bare).  On failure returns
 * DS_ERR_INPUT and writes the reason ("'5 kg' is not a length; use m, mm,
 * um, nm or in"; "'1797' needs a unit, e.g. 1797 rpm (188.2 rad/s); ...")
 * into err. */
int ds_units_parse(const char *text, ds_unit_kind kind, double *si, ds_error *err);

/* v (SI) as text that ds_units_parse reads back exactly: "%.17g" and,
 * for a kind with a dimension, its SI unit ("0.00030000000000000003 m"). */
void ds_units_format_si(double v, ds_unit_kind kind, char *buf, size_t n);

/* Name of the SI unit of a kind, for docs and summaries ("m", "rad/s"). */
const char *ds_units_si_name(ds_unit_kind kind);

/* The unit kind of the configuration key "section.key" ("dentN.key": the
 * N-th dent's); DS_ERR_INPUT, without a message, if there is no such key
 * (ds_config_set explains, with a suggestion).  Choice keys, the shape's
 * included, are DS_UNIT_CHOICE. */
int ds_params_key_kind(const char *key, ds_unit_kind *kind);

/* The derived bearing geometry of cfg at its shaft speed (the physics
 * layers take their own parameter structs; this fills them). */
void ds_config_geometry(const ds_config *cfg, ds_geometry *g);

/* Fill cfg with the embedded default case of docs/config.md (one dent). */
void ds_config_default(ds_config *cfg);

/* Load a configuration: defaults, then the INI file `path` (NULL: none, the
 * embedded default), then each "section.key=value" of `sets` in order, then
 * validate the whole.  `dent.key` addresses the first dent, `dent2.key` the
 * second and so on (a new one is created from the defaults).  On failure cfg
 * is unspecified and err names file, line, key and the accepted range. */
int ds_config_load(ds_config *cfg, const char *path, const char *const *sets,
                   int n_sets, ds_error *err);

/* Apply one "section.key=value" override to an already loaded cfg (no
 * re-validation; call ds_config_validate after the last one). */
int ds_config_set(ds_config *cfg, const char *assignment, ds_error *err);

/* Cross-field checks: contradictory geometry, shoulder inside the dent, a
 * dent wider than allowed, ... */
int ds_config_validate(const ds_config *cfg, ds_error *err);

/* Write the key table as Markdown (docs/config.md) or as `--help` text. */
void ds_params_write_markdown(FILE *out);
void ds_params_write_help(FILE *out);
/* The CONFIGURATION section of the man page dentsim.1 (roff), from the same
 * table. */
void ds_params_write_man(FILE *out);
/* A commented INI template of every key set to its default (`dentsim config
 * --ini`): loading it gives the embedded default case. */
void ds_params_write_ini(FILE *out);

/* The resolved configuration as a JSON object text (SI values, keys as in
 * the INI file; dents as an array).  Caller frees with free(). */
char *ds_config_to_json(const ds_config *cfg);

/* The inverse for one section: every key of `section` found in the JSON
 * text's object "config".<section> (or <section> at the top; keys with
 * their SI unit, as ds_config_to_json writes them) is applied to cfg with
 * ds_config_set; keys absent are left as they are.  DS_ERR_INPUT, the
 * message naming `label` and the key, for text that is not JSON or a value
 * the key does not accept.  No re-validation (ds_config_validate). */
int ds_config_set_from_json(ds_config *cfg, const char *json, const char *section,
                            const char *label, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
