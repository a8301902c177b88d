/* config_json.c — the resolved configuration as JSON (see ds_config_to_json).
 *
 * Walks the parameter table, so every key appears under its INI section
 * with its SI value and, for a quantity with a dimension, its SI unit in
 * the name ("ball_diameter_m", "speed_rad_per_s"; dentsim/names.h): numbers as numbers, switches as true/false, choices
 * as their words, and a special word (contact_stiffness "computed",
 * noise_snr "off") as null.  Dents form the array "dents". */
#include "config/params_table.h"

#include <cjson/cJSON.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* cJSON prints 15 significant digits when they round-trip only to within
 * its epsilon; print the shortest text that reads back exactly instead. */
static cJSON *exact_number(double v)
{
    char text[40];
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(text, sizeof text, "%.*g", digits, v);
        if (strtod(text, NULL) == v)
            break;
    }
    return cJSON_CreateRaw(text);
}

static cJSON *value_json(const ds_param *p, const void *src)
{
    char text[64];
    switch (p->store) {
    case DS_STORE_DOUBLE: {
        double v = *(const double *)src;
        if (p->special && v == p->special_value)
            return cJSON_CreateNull();
        return exact_number(v);
    }
    case DS_STORE_INT: return cJSON_CreateNumber((double)*(const int *)src);
    case DS_STORE_ULONG: return cJSON_CreateNumber((double)*(const unsigned long *)src);
    case DS_STORE_BOOL: return cJSON_CreateBool(*(const bool *)src);
    case DS_STORE_ENUM:
    case DS_STORE_NAME:
        ds_param_format(p, src, text, sizeof text);
        return cJSON_CreateString(text);
    }
    return cJSON_CreateNull();
}

/* Add every row of `section` to obj, reading from cfg (dent rows: dent i). */
static bool add_section(cJSON *obj, const char *section, const ds_config *cfg, int dent)
{
    for (size_t i = 0; i < ds_params_count; i++) {
        const ds_param *p = &ds_params[i];
        if (strcmp(p->section, section))
            continue;
        cJSON *v = value_json(p, ds_param_address_const(p, cfg, dent));
        char key[96]; /* the key with its SI unit, as every number dentsim writes */
        ds_names_with_unit(key, sizeof key, p->key, ds_units_si_name(p->kind));
        if (!v || !cJSON_AddItemToObject(obj, key, v)) {
            cJSON_Delete(v);
            return false;
        }
    }
    return true;
}

char *ds_config_to_json(const ds_config *cfg)
{
    cJSON *root = cJSON_CreateObject();
    bool ok = root != NULL;
    for (int s = 0; ok && ds_param_sections[s]; s++) {
        const char *sec = ds_param_sections[s];
        if (!strcmp(sec, "dent")) {
            cJSON *arr = cJSON_AddArrayToObject(root, "dents");
            ok = arr != NULL;
            for (int d = 0; ok && d < cfg->n_dents; d++) {
                cJSON *o = cJSON_CreateObject();
                ok = o && cJSON_AddItemToArray(arr, o) && add_section(o, "dent", cfg, d);
            }
            continue;
        }
        cJSON *o = cJSON_AddObjectToObject(root, sec);
        ok = o && add_section(o, sec, cfg, 0);
    }
    ok = ok && cJSON_AddStringToObject(root, "source", cfg->source);
    char *text = ok ? cJSON_Print(root) : NULL;
    cJSON_Delete(root);
    return text;
}

/* One key of the JSON object as the text ds_config_set reads: SI numbers
 * with their SI unit, null as the row's special word, switches and words
 * as written.  False if the value is not one the row can take. */
static bool value_text(const ds_param *p, const cJSON *v, char *buf, size_t n)
{
    if (cJSON_IsNull(v) && p->special) {
        snprintf(buf, n, "%s", p->special);
        return true;
    }
    if (cJSON_IsBool(v) && p->store == DS_STORE_BOOL) {
        snprintf(buf, n, "%s", cJSON_IsTrue(v) ? "true" : "false");
        return true;
    }
    if (cJSON_IsString(v) && (p->store == DS_STORE_ENUM || p->store == DS_STORE_NAME)) {
        snprintf(buf, n, "%s", v->valuestring);
        return true;
    }
    if (!cJSON_IsNumber(v))
        return false;
    if (p->store == DS_STORE_DOUBLE)
        ds_units_format_si(v->valuedouble, p->kind, buf, n);
    else
        snprintf(buf, n, "%.17g", v->valuedouble);
    return p->store == DS_STORE_DOUBLE || p->store == DS_STORE_INT || p->store == DS_STORE_ULONG;
}

int ds_config_set_from_json(ds_config *cfg, const char *json, const char *section,
                            const char *label, ds_error *err)
{
    cJSON *root = cJSON_Parse(json);
    if (!root)
        return ds_error_set(err, DS_ERR_INPUT, "%s: not JSON", label);
    const cJSON *cj = cJSON_GetObjectItemCaseSensitive(root, "config");
    const cJSON *obj = cJSON_GetObjectItemCaseSensitive(cj ? cj : root, section);
    int st = DS_OK;
    for (size_t i = 0; obj && !st && i < ds_params_count; i++) {
        const ds_param *p = &ds_params[i];
        if (strcmp(p->section, section))
            continue;
        char key[96], text[96], assignment[200];
        ds_names_with_unit(key, sizeof key, p->key, ds_units_si_name(p->kind));
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
        if (!v)
            continue;
        if (!value_text(p, v, text, sizeof text)) {
            st = ds_error_set(err, DS_ERR_INPUT, "%s: config.%s.%s is not a value of %s.%s",
                              label, section, key, section, p->key);
            break;
        }
        snprintf(assignment, sizeof assignment, "%s.%s=%s", section, p->key, text);
        ds_error e;
        st = ds_config_set(cfg, assignment, &e);
        if (st)
            ds_error_set(err, st, "%s: config.%s.%s: %s", label, section, key, e.message);
    }
    cJSON_Delete(root);
    return st;
}
