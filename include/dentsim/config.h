/* dentsim/config.h — the resolved configuration of one case, in SI units.
 *
 * A ds_config is plain data: it owns no memory and can be copied with `=`,
 * so a sweep gives each case its own copy and cases run in parallel.  It is
 * filled by ds_config_default() (the embedded 6205 case of docs/config.md) and
 * then by ds_config_load() (params.h), which also validates it.
 *
 * Every field is SI: m, s, N, kg, rad, Pa, Hz.  Conversion from the units a
 * user writes ("7.94 mm", "1797 rpm") happens only in the parameter table.
 */
#ifndef DENTSIM_CONFIG_H
#define DENTSIM_CONFIG_H

#include <stdbool.h>

#include "dentsim/bearing.h"
#include "dentsim/defect.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DS_MAX_DENTS 8

/* Output channels: which signal statistics, spectra and plots use; their
 * words are ds_channel_name's (model.h), the columns each model's. */
typedef enum ds_channel {
    DS_CHANNEL_AX = 0,  /* inner race (shaft) acceleration along the load, m/s^2 */
    DS_CHANNEL_AY,      /* inner race (shaft) acceleration across the load, m/s^2 */
    DS_CHANNEL_PX,      /* 5dof: pedestal acceleration along the load, m/s^2 */
    DS_CHANNEL_PY,      /* 5dof: pedestal acceleration across the load, m/s^2 */
    DS_CHANNEL_SENSOR   /* 5dof: resonator (accelerometer) acceleration, m/s^2 */
} ds_channel;

typedef struct ds_model_params {
    char type[DS_NAME_MAX];    /* a registered model's name (model.h: "2dof", "5dof") */
    double mass;               /* m, 2dof: shaft + inner race, kg */
    double damping;            /* c, 2dof, N s/m */
    double shaft_mass;         /* m_s, 5dof, kg */
    double shaft_stiffness;    /* k_s, 5dof, N/m */
    double shaft_damping;      /* c_s, 5dof, N s/m */
    double support_load_share; /* 5dof: share of the static radial load the shaft
                                  support k_s carries, 1 (0: all through the bearing) */
    double pedestal_mass;      /* m_p, kg */
    double pedestal_stiffness; /* k_p, N/m */
    double pedestal_damping;   /* c_p, N s/m */
    double resonator_mass;     /* m_r, kg */
    double resonator_stiffness;/* k_r, N/m */
    double resonator_damping;  /* c_r, N s/m */
} ds_model_params;

typedef struct ds_simulation_params {
    double duration;     /* recorded time, s */
    double settle_time;  /* discarded start, s */
    double sample_rate;  /* output rate, Hz */
    double rtol;         /* integrator relative tolerance, 1 */
    double atol;         /* integrator absolute tolerance on positions, m */
    double internal_rate;/* rate simulated before decimation, Hz; 0 = automatic
                            (8x the signal's content: docs/model.md section 9) */
    double slip;         /* ball slip: rms jitter of ball angular position as a
                            fraction of the ball spacing 2 pi/Z, 1 (0 = pure rolling) */
    double noise_snr;    /* measurement noise SNR, dB; <= -1000 (default) means off */
    unsigned long seed;  /* seed of slip and noise generators */
    bool allow_unphysical; /* skip the plausibility checks of ds_config_validate */
    double max_samples;  /* limit on the samples a run integrates or writes, 1 */
} ds_simulation_params;

/* output.format: the files that hold the signal (and, with output.forces,
 * the ball forces): CSV text, one HDF5 file (signal.h5), or both. */
typedef enum ds_output_format {
    DS_FORMAT_CSV = 0,  /* signal.csv (forces.csv) */
    DS_FORMAT_HDF5,     /* signal.h5 only */
    DS_FORMAT_BOTH      /* signal.csv and signal.h5 */
} ds_output_format;

/* output.plot_format: the files of each figure of a run (output.plots):
 * PNG only (the default: the SVG cost about as much again as the PNG),
 * SVG only, or both. */
typedef enum ds_plot_format {
    DS_PLOT_FORMAT_PNG = 0, /* stem.png */
    DS_PLOT_FORMAT_SVG,     /* stem.svg */
    DS_PLOT_FORMAT_BOTH     /* stem.png and stem.svg */
} ds_plot_format;

typedef struct ds_output_params {
    bool forces;        /* write forces.csv */
    bool mat;           /* write signal.mat */
    bool plots;         /* write the figures */
    ds_channel channel; /* analysed signal */
    ds_output_format format; /* files of the signal and forces */
    ds_plot_format plot_format; /* files of each figure */
} ds_output_params;

/* Streamed analysis of a record (docs/model.md section 10): Welch segments
 * for the amplitude and squared-envelope spectra, the stretch of record the
 * kurtogram chooses the band from. */
typedef struct ds_analysis_params {
    double segment;          /* Welch segment length T_seg, s; 0: the whole record
                                (memory grows with it); frequency resolution
                                df = 1/T_seg */
    double overlap;          /* fraction of a segment shared with the next, 1 */
    double kurtogram_window; /* s of record, from its start, the kurtogram
                                chooses the envelope band from; 0: the whole record */
} ds_analysis_params;

typedef struct ds_config {
    ds_geometry_params bearing;         /* [bearing]: geometry */
    ds_material_params material;        /* [bearing]: material and contact law */
    ds_operation_params operation;
    ds_model_params model;
    int n_dents;                        /* 0..DS_MAX_DENTS */
    ds_dent_params dents[DS_MAX_DENTS];
    ds_simulation_params simulation;
    ds_output_params output;
    ds_analysis_params analysis;
    char source[256];                   /* file it came from, "(embedded default)" */
} ds_config;

#define DS_NOISE_OFF (-1.0e300)

#ifdef __cplusplus
}
#endif
#endif
