/* checks.h — parameter checks shared by the defect shapes (internal). */
#ifndef DS_DEFECT_CHECKS_H
#define DS_DEFECT_CHECKS_H

#include "dentsim/config.h"
#include "dentsim/status.h"

/* The opening of a pit-like shape: dent.diameter and dent.depth finite and
 * > 0; DS_ERR_INPUT naming the key otherwise. */
int ds_defect_check_opening(const ds_dent_params *p, ds_error *err);

#endif
