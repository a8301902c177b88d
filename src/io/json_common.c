/* json_common.c — shared JSON forms (see dentsim/json.h). */
#include "dentsim/json.h"

cJSON *ds_json_stats(const ds_stats *s)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    cJSON_AddNumberToObject(o, "mean", s->mean);
    cJSON_AddNumberToObject(o, "rms", s->rms);
    cJSON_AddNumberToObject(o, "peak", s->peak);
    cJSON_AddNumberToObject(o, "p2p", s->p2p);
    cJSON_AddNumberToObject(o, "crest", s->crest);
    cJSON_AddNumberToObject(o, "kurtosis", s->kurtosis);
    cJSON_AddNumberToObject(o, "skewness", s->skewness);
    return o;
}

cJSON *ds_json_frequencies(const ds_frequencies *f)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    cJSON_AddNumberToObject(o, "shaft_hz", f->shaft_hz);
    cJSON_AddNumberToObject(o, "ftf_hz", f->ftf_hz);
    cJSON_AddNumberToObject(o, "bpfo_hz", f->bpfo_hz);
    cJSON_AddNumberToObject(o, "bpfi_hz", f->bpfi_hz);
    cJSON_AddNumberToObject(o, "bsf_hz", f->bsf_hz);
    return o;
}
