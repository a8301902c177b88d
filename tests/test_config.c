/* test_config.c — the configuration loader against docs/config.md and docs/model.md §8: the
 * embedded defaults in SI, a file with two [dent] sections, --set
 * overrides, dent2 creation, and the JSON dump read back with cJSON. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dentsim/constants.h"
#include "check.h"
#include "dentsim/params.h"
#include "config/params_table.h"

static const double pi = DS_PI;

static void check_defaults(void)
{
    ds_config c;
    ds_config_default(&c);
    const ds_geometry_params *b = &c.bearing;
    check_int("default balls is 9", b->balls, 9);
    check_rel("default ball diameter is 7.94 mm", b->ball_diameter, 7.94e-3, 1e-15);
    check_rel("default pitch diameter is 39.04 mm", b->pitch_diameter, 39.04e-3, 1e-15);
    check_rel("default inner groove ratio is 0.52", b->inner_groove_ratio, 0.52, 0);
    check_rel("default outer groove ratio is 0.52", b->outer_groove_ratio, 0.52, 0);
    check_abs("default contact angle is 0", b->contact_angle, 0, 0);
    check_rel("default clearance is 10 um", b->clearance, 10e-6, 1e-15);
    check_rel("default Young's modulus is 208 GPa", c.material.youngs_modulus, 208e9, 1e-15);
    check_rel("default Poisson ratio is 0.3", c.material.poisson_ratio, 0.3, 0);
    check_abs("default contact stiffness is computed (0)", c.material.contact_stiffness, 0, 0);
    check_rel("default speed is 1797 rpm", c.operation.speed, 1797 * 2 * pi / 60, 1e-15);
    check_rel("default radial load is 500 N", c.operation.radial_load, 500, 0);
    check_abs("default cage angle is 0", c.operation.cage_angle, 0, 0);
    const ds_model_params *m = &c.model;
    check_true("default model is 2dof", !strcmp(m->type, "2dof"));
    check_rel("default mass is 1 kg", m->mass, 1.0, 0);
    check_rel("default damping is 1000 N s/m", m->damping, 1000, 0);
    check_rel("5dof m_s is 3.2638 kg", m->shaft_mass, 3.2638, 1e-15);
    check_rel("5dof k_s is 7.42e7 N/m", m->shaft_stiffness, 7.42e7, 1e-15);
    check_rel("5dof c_s is 1376.8 N s/m", m->shaft_damping, 1376.8, 1e-15);
    check_rel("5dof m_p is 6.638 kg", m->pedestal_mass, 6.638, 1e-15);
    check_rel("5dof k_p is 1.51e7 N/m", m->pedestal_stiffness, 1.51e7, 1e-15);
    check_rel("5dof c_p is 2210.7 N s/m", m->pedestal_damping, 2210.7, 1e-15);
    check_rel("5dof m_r is 1 kg", m->resonator_mass, 1.0, 0);
    check_rel("5dof k_r is 8.8826e9 N/m", m->resonator_stiffness, 8.8826e9, 1e-15);
    check_rel("5dof c_r is 9424.8 N s/m", m->resonator_damping, 9424.8, 1e-15);
    /* k_r / m_r gives the 15 kHz resonance docs/model.md §8 quotes. */
    check_rel("the resonator is at 15 kHz", sqrt(m->resonator_stiffness / m->resonator_mass) /
                                                (2 * pi), 15000, 1e-4);
    check_int("the default has one dent", c.n_dents, 1);
    const ds_dent_params *d = &c.dents[0];
    check_true("default dent shape is 'dent'", !strcmp(d->shape, "dent"));
    check_int("default dent is on the outer race", d->race, DS_RACE_OUTER);
    check_abs("default dent position is 0", d->position, 0, 0);
    check_rel("default dent diameter is 0.3 mm", d->diameter, 0.3e-3, 1e-15);
    check_rel("default dent depth is 5 um", d->depth, 5e-6, 1e-15);
    check_rel("default shoulder height is 1 um", d->shoulder_height, 1e-6, 1e-15);
    check_rel("default shoulder location is 0.17 mm", d->shoulder_location, 0.17e-3, 1e-15);
    check_rel("default shoulder width is 30 um", d->shoulder_width, 30e-6, 1e-15);
    check_true("default ball envelope is on", d->ball_envelope);
    const ds_simulation_params *s = &c.simulation;
    check_rel("default duration is 1 s", s->duration, 1, 0);
    check_rel("default settle time is 50 ms", s->settle_time, 0.05, 1e-15);
    check_rel("default sample rate is 48 kHz", s->sample_rate, 48000, 0);
    check_rel("default rtol is 1e-8", s->rtol, 1e-8, 0);
    check_rel("default atol is 1e-11 m (docs/model.md section 9, tolerance table)", s->atol, 1e-11, 0);
    check_abs("default internal rate is 0 (automatic)", s->internal_rate, 0, 0);
    check_abs("default slip is 0", s->slip, 0, 0);
    check_true("default noise is off", s->noise_snr == DS_NOISE_OFF);
    check_int("default seed is 1", (long)s->seed, 1);
    check_true("default output.forces is off", !c.output.forces);
    check_true("default output.mat is off", !c.output.mat);
    check_true("default output.plots is on", c.output.plots);
    check_int("default channel is ax", c.output.channel, DS_CHANNEL_AX);
    ds_error err;
    check_int("the default validates", ds_config_validate(&c, &err), DS_OK);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

static void check_file_and_sets(const char *path)
{
    write_file(path, "; two dents\n"
                     "[bearing]\n"
                     "balls = 8\n"
                     "ball_diameter = 0.3125 in   # 7.9375 mm\n"
                     "[operation]\n"
                     "speed = 1200 rpm\n"
                     "[dent]\n"
                     "race = inner\n"
                     "diameter = 0.2 mm\n"
                     "shoulder_location = 0.12 mm\n"
                     "[dent]\n"
                     "shape = rectangular\n"
                     "position = 90 deg\n"
                     "depth = 20 um\n"
                     "[simulation]\n"
                     "noise_snr = 20 dB\n"
                     "[output]\n"
                     "forces = yes\n");
    ds_config c;
    ds_error err;
    ds_error_clear(&err);
    int st = ds_config_load(&c, path, NULL, 0, &err);
    if (!check_int("a file with two [dent] sections loads", st, DS_OK))
        printf("      %s\n", err.message);
    check_int("it gives exactly 2 dents", c.n_dents, 2);
    check_int("balls from the file", c.bearing.balls, 8);
    check_rel("0.3125 in from the file is 7.9375 mm", c.bearing.ball_diameter, 7.9375e-3, 1e-14);
    check_rel("1200 rpm from the file", c.operation.speed, 40 * pi, 1e-14);
    check_int("dent 1 is on the inner race", c.dents[0].race, DS_RACE_INNER);
    check_rel("dent 1 diameter 0.2 mm", c.dents[0].diameter, 0.2e-3, 1e-14);
    check_rel("dent 1 keeps the default depth", c.dents[0].depth, 5e-6, 1e-14);
    check_int("dent 1 header is on line 7", c.dents[0].line, 7);
    check_true("dent 2 is rectangular", !strcmp(c.dents[1].shape, "rectangular"));
    check_rel("dent 2 at 90 deg", c.dents[1].position, pi / 2, 1e-15);
    check_rel("dent 2 depth 20 um", c.dents[1].depth, 20e-6, 1e-14);
    check_int("dent 2 header is on line 11", c.dents[1].line, 11);
    check_rel("noise 20 dB", c.simulation.noise_snr, 20, 0);
    check_true("forces yes", c.output.forces);
    check_true("the source is the file", !strcmp(c.source, path));

    const char *sets[] = {"bearing.balls=10", "operation.speed = 25 Hz", "dent2.depth=7um",
                          "dent3.race=inner", "dent3.shape=none"};
    st = ds_config_load(&c, path, sets, 5, &err);
    if (!check_int("the file with --set overrides loads", st, DS_OK))
        printf("      %s\n", err.message);
    check_int("--set overrides balls from the file", c.bearing.balls, 10);
    check_rel("--set 25 Hz overrides the speed (50 pi rad/s)", c.operation.speed, 50 * pi, 1e-14);
    check_rel("--set dent2.depth overrides the second dent", c.dents[1].depth, 7e-6, 1e-14);
    check_rel("the first dent is untouched", c.dents[0].depth, 5e-6, 1e-14);
    check_int("--set dent3 creates a third dent", c.n_dents, 3);
    check_int("dent3 race from --set", c.dents[2].race, DS_RACE_INNER);
    check_rel("dent3 starts from the default diameter", c.dents[2].diameter, 0.3e-3, 1e-14);

    /* Without a file, dent2 is created next to the default dent. */
    const char *sets2[] = {"dent2.position=180deg", "dent.depth=2um"};
    st = ds_config_load(&c, NULL, sets2, 2, &err);
    check_int("dent2 on the default case loads", st, DS_OK);
    check_int("dent2 makes 2 dents", c.n_dents, 2);
    check_rel("dent2 position 180 deg", c.dents[1].position, pi, 1e-15);
    check_rel("dent.key addresses the first dent", c.dents[0].depth, 2e-6, 1e-14);

    const char *bad[] = {"dent3.depth=1um"};
    st = ds_config_load(&c, NULL, bad, 1, &err);
    check_int("dent3 without dent2 is refused", st, DS_ERR_INPUT);
    check_contains("and the message says to set dent2 first", err.message, "dent2");
}

static double num(const cJSON *o, const char *a, const char *b)
{
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(o, a);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(s, b);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void check_json(void)
{
    ds_config c;
    ds_error err;
    const char *sets[] = {"dent2.race=inner", "bearing.contact_stiffness=8e9 N/m^1.5",
                          "simulation.seed=42", "model.type=5dof", "output.channel=sensor"};
    int st = ds_config_load(&c, NULL, sets, 5, &err);
    if (!check_int("a 5dof case with two dents loads", st, DS_OK))
        printf("      %s\n", err.message);
    char *text = ds_config_to_json(&c);
    cJSON *j = cJSON_Parse(text);
    check_true("the JSON parses", j != NULL);
    check_rel("JSON ball_diameter round-trips", num(j, "bearing", "ball_diameter_m"),
              c.bearing.ball_diameter, 0);
    check_rel("JSON speed round-trips", num(j, "operation", "speed_rad_per_s"), c.operation.speed, 0);
    check_rel("JSON contact_stiffness round-trips", num(j, "bearing", "contact_stiffness_N_per_m1p5"), 8e9, 0);
    check_rel("JSON balls round-trips", num(j, "bearing", "balls"), 9, 0);
    check_rel("JSON seed round-trips", num(j, "simulation", "seed"), 42, 0);
    check_rel("JSON k_r round-trips", num(j, "model", "resonator_stiffness_N_per_m"), 8.8826e9, 0);
    const cJSON *noise =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "simulation"), "noise_snr_dB");
    check_true("JSON noise_snr off is null", cJSON_IsNull(noise));
    const cJSON *type =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "model"), "type");
    check_true("JSON model.type is the word 5dof", cJSON_IsString(type) && !strcmp(type->valuestring, "5dof"));
    const cJSON *dents = cJSON_GetObjectItemCaseSensitive(j, "dents");
    check_int("JSON has 2 dents", cJSON_GetArraySize(dents), 2);
    const cJSON *d2 = cJSON_GetArrayItem(dents, 1);
    const cJSON *race = cJSON_GetObjectItemCaseSensitive(d2, "race");
    check_true("JSON dent 2 race is inner", cJSON_IsString(race) && !strcmp(race->valuestring, "inner"));
    const cJSON *depth = cJSON_GetObjectItemCaseSensitive(d2, "depth_m");
    check_rel("JSON dent 2 depth round-trips", cJSON_IsNumber(depth) ? depth->valuedouble : NAN,
              c.dents[1].depth, 0);
    const cJSON *env = cJSON_GetObjectItemCaseSensitive(d2, "ball_envelope");
    check_true("JSON ball_envelope is true", cJSON_IsTrue(env));
    cJSON_Delete(j);
    /* and back: the sections read from the JSON onto a default case */
    ds_config d;
    ds_config_load(&d, NULL, NULL, 0, &err);
    const char *secs[] = {"bearing", "model", "operation", "simulation"};
    for (int i = 0; i < 4; i++) {
        st = ds_config_set_from_json(&d, text, secs[i], "test", &err);
        if (!check_int("JSON section read back", st, DS_OK))
            printf("      %s: %s\n", secs[i], err.message);
    }
    check_true("read back: model.type 5dof", !strcmp(d.model.type, "5dof"));
    check_rel("read back: contact_stiffness", d.material.contact_stiffness, 8e9, 0);
    check_rel("read back: ball_diameter exactly", d.bearing.ball_diameter, c.bearing.ball_diameter, 0);
    check_rel("read back: resonator stiffness", d.model.resonator_stiffness, c.model.resonator_stiffness, 0);
    check_rel("read back: seed", (double)d.simulation.seed, 42, 0);
    check_true("read back: noise off (null)", d.simulation.noise_snr == c.simulation.noise_snr);
    check_int("a summary's config object is read too",
              ds_config_set_from_json(&d, "{\"config\": {\"bearing\": {\"balls\": 8}}}", "bearing",
                                      "test", &err), DS_OK);
    check_rel("  its balls", d.bearing.balls, 8, 0);
    st = ds_config_set_from_json(&d, "{\"bearing\": {\"balls\": \"many\"}}", "bearing", "x.json", &err);
    check_int("a word for balls is refused", st, DS_ERR_INPUT);
    check_true("  naming the file and key", strstr(err.message, "x.json") && strstr(err.message, "balls"));
    st = ds_config_set_from_json(&d, "{\"bearing\": {\"balls\": 2}}", "bearing", "x.json", &err);
    check_int("2 balls is refused (range)", st, DS_ERR_INPUT);
    check_int("not JSON is refused", ds_config_set_from_json(&d, "{", "bearing", "x.json", &err),
              DS_ERR_INPUT);
    free(text);
}

static void check_errors(const char *path)
{
    ds_config c;
    ds_error err;
    write_file(path, "[bearing]\nballs = 9\nball_diamter = 8 mm\n");
    check_int("a misspelt key is refused", ds_config_load(&c, path, NULL, 0, &err), DS_ERR_INPUT);
    check_contains("the message has file:line", err.message, ":3:");
    check_contains("the message suggests the key", err.message, "did you mean 'bearing.ball_diameter'");
    write_file(path, "[bearing]\nballs = 2\n");
    check_int("2 balls are refused", ds_config_load(&c, path, NULL, 0, &err), DS_ERR_INPUT);
    check_contains("the message gives the range", err.message,
                   "bearing.balls = 2 is out of range: accepted 3 to 64");
    write_file(path, "[dent]\nshoulder_location = 0.1 mm\n");
    check_int("a shoulder inside the dent is refused", ds_config_load(&c, path, NULL, 0, &err),
              DS_ERR_INPUT);
    check_contains("the message names dent.diameter", err.message, "dent.diameter");
    check_contains("the message names the [dent] line", err.message, "line 1");
}

/* The table's invariant: each default parses and lies within its bounds,
 * and each bound itself parses in the row's kind of unit. */
static void check_table(void)
{
    int bad = 0;
    for (size_t i = 0; i < ds_params_count; i++) {
        const ds_param *p = &ds_params[i];
        ds_config c;
        ds_config_default(&c);
        ds_error err;
        double v;
        if (ds_param_assign(p, ds_param_address(p, &c, 0), p->def, &err) != DS_OK ||
            (p->min && ds_units_parse(p->min, p->kind, &v, &err) != DS_OK) ||
            (p->max && ds_units_parse(p->max, p->kind, &v, &err) != DS_OK)) {
            printf("      %s.%s: %s\n", p->section, p->key, err.message);
            bad++;
        }
    }
    check_int("every table default and bound parses and is in range", bad, 0);
    check_true("the table has every key of config.h (58 rows)", ds_params_count == 58);
    /* output.plot_format: png by default, each word stored, others refused */
    ds_config pc;
    ds_config_default(&pc);
    ds_error perr;
    check_true("output.plot_format defaults to png", pc.output.plot_format == DS_PLOT_FORMAT_PNG);
    check_int("output.plot_format=svg is accepted", ds_config_set(&pc, "output.plot_format=svg", &perr), DS_OK);
    check_true("... and stored", pc.output.plot_format == DS_PLOT_FORMAT_SVG);
    check_int("output.plot_format=both is accepted", ds_config_set(&pc, "output.plot_format=both", &perr), DS_OK);
    check_true("... and stored", pc.output.plot_format == DS_PLOT_FORMAT_BOTH);
    check_int("output.plot_format=eps is refused", ds_config_set(&pc, "output.plot_format=eps", &perr), DS_ERR_INPUT);
    check_true("... naming the key and the choices", strstr(perr.message, "output.plot_format") &&
                                                     strstr(perr.message, "png, svg or both"));
}

int main(void)
{
    check_table();
    char path[64];
    snprintf(path, sizeof path, "/tmp/ds_test_config_%ld.ini", (long)getpid());
    check_defaults();
    check_file_and_sets(path);
    check_json();
    check_errors(path);
    remove(path);
    return check_summary();
}
