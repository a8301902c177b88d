/* dentsim/json.h — the JSON forms of the quantities every output shares, so
 * that `run`, `analyze`, `frequencies` and sweeps spell them one way.
 *
 *   statistics   {mean, rms, peak, p2p, crest, kurtosis, skewness}
 *                (signal units; crest and kurtosis dimensionless)
 *   frequencies  {shaft_hz, ftf_hz, bpfo_hz, bpfi_hz, bsf_hz}   (Hz)
 *
 * Each returns a new cJSON object owned by the caller (cJSON_Delete, or
 * hand it to a parent), NULL if out of memory. */
#ifndef DENTSIM_JSON_H
#define DENTSIM_JSON_H

#include <cjson/cJSON.h>

#include "dentsim/bearing.h"
#include "dentsim/moments.h"

#ifdef __cplusplus
extern "C" {
#endif

cJSON *ds_json_stats(const ds_stats *s);
cJSON *ds_json_frequencies(const ds_frequencies *f);

#ifdef __cplusplus
}
#endif
#endif
