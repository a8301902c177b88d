/* test_profile.c — defect shapes, the registry and validation (MODEL.md §4). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bearing_fixture.h"
#include "check.h"
#include "dentsim/defect.h"

static ds_dent_params dent(const char *shape, double Hs)
{
    ds_dent_params p = {.race = DS_RACE_OUTER, .diameter = 0.3e-3, .depth = 5e-6,
                        .shoulder_height = Hs, .shoulder_location = 0.17e-3,
                        .shoulder_width = 30e-6, .ball_envelope = true};
    snprintf(p.shape, sizeof p.shape, "%s", shape);
    return p;
}

static void expect_error(const char *name, ds_dent_params p, const char *k1, const char *k2)
{
    ds_geometry g = fixture_geometry_6205();
    ds_error err = {0};
    ds_defect *d = ds_defect_alloc(&p, &g, &err);
    check_true(name, d == NULL && err.status == DS_ERR_INPUT);
    check_contains(name, err.message, k1);
    if (k2)
        check_contains(name, err.message, k2);
    ds_defect_free(d);
}

int main(void)
{
    ds_geometry g = fixture_geometry_6205();
    ds_error err;
    const ds_defect_type *const *types = ds_defect_types();
    int n = 0;
    while (types[n])
        n++;
    check_int("the registry holds the three shapes of the shape files", n, 3);
    check_true("the registry finds dent, rectangular and none",
               ds_defect_type_find("dent") && ds_defect_type_find("rectangular") &&
                   ds_defect_type_find("none"));
    check_true("the registry finds no unknown shape", ds_defect_type_find("bogus") == NULL);

    /* H_s = 0: the sinusoidal dent alone. */
    ds_dent_params p0 = dent("dent", 0.0);
    ds_defect *d = ds_defect_alloc(&p0, &g, &err);
    double worst = 0.0;
    for (int k = -300; k <= 300; k++) {
        double s = k * 1e-6, a = 0.15e-3;
        double want = fabs(s) <= a ? -5e-6 * cos(M_PI * s / 0.3e-3) : 0.0;
        worst = fmax(worst, fabs(ds_defect_profile(d, s) - want));
    }
    check_abs("with shoulder height 0 the profile is the sinusoidal dent -H_d cos(pi s/D_d) alone",
              worst, 0.0, 1e-20);
    check_rel("without a shoulder the extent is a and the narrowest feature is D_d",
              ds_defect_narrowest(d), 0.3e-3, 1e-15);
    ds_defect_free(d);

    ds_dent_params p = dent("dent", 1e-6);
    d = ds_defect_alloc(&p, &g, &err);
    check_rel("the shoulder crest has height H_s at s = +s_s", ds_defect_profile(d, 0.17e-3),
              1e-6, 1e-14);
    check_rel("the shoulder crest has height H_s at s = -s_s", ds_defect_profile(d, -0.17e-3),
              1e-6, 1e-14);
    check_rel("the shoulder decays by 1/e over l_s outwards",
              ds_defect_profile(d, 0.2e-3), 1e-6 / M_E, 1e-12);
    check_rel("the shoulder decays by 1/e over l_s inwards (plus the dent flank)",
              ds_defect_profile(d, 0.14e-3), 1e-6 / M_E - 5e-6 * cos(M_PI * 0.14 / 0.3), 1e-12);
    check_rel("the dent bottom is -H_d plus the shoulder tail H_s exp(-s_s/l_s)",
              ds_defect_profile(d, 0.0), -5e-6 + 1e-6 * exp(-0.17e-3 / 30e-6), 1e-12);
    double ext = 0.17e-3 + 30e-6 * log(1e-6 / 1e-12);
    check_rel("the shoulder tail falls to 1e-12 m at the extent s_s + l_s ln(H_s/1e-12 m)",
              ds_defect_profile(d, ext * (1 - 1e-12)), 1e-12, 1e-6);
    check_true("beyond the extent the profile is 0", ds_defect_profile(d, ext * 1.0001) == 0.0);
    check_rel("with a shoulder the narrowest feature is min(D_d, 2 l_s)", ds_defect_narrowest(d),
              60e-6, 1e-15);
    check_rel("the grid step is narrowest/400 or just below", ds_defect_grid_step(d),
              60e-6 / 400, 2e-3);
    check_true("the grid step does not exceed narrowest/400", ds_defect_grid_step(d) <= 60e-6 / 400);
    double R = ds_defect_rolling_radius(d);
    check_rel("the zone is the extent plus the ball's reach over H_s, sqrt(2 R_x z+), plus margin",
              ds_defect_zone(d), ext + sqrt(2 * R * 1.01e-6), 2e-3);
    ds_defect_free(d);

    ds_dent_params r = dent("rectangular", 0.0);
    d = ds_defect_alloc(&r, &g, &err);
    check_true("a rectangular spall is -H_d inside its width and 0 outside",
               ds_defect_profile(d, 0.149e-3) == -5e-6 && ds_defect_profile(d, -0.149e-3) == -5e-6 &&
                   ds_defect_profile(d, 0.151e-3) == 0.0 && ds_defect_profile(d, 0.0) == -5e-6);
    ds_defect_free(d);

    ds_dent_params nn = dent("none", 0.0);
    d = ds_defect_alloc(&nn, &g, &err);
    check_true("shape none is no defect", d && ds_defect_is_none(d));
    ds_defect_figures f;
    ds_defect_figures_compute(d, &f);
    check_true("shape none gives e = 0 and zero figures",
               ds_defect_eval(d, 0.0) == 0.0 && ds_defect_zone(d) == 0.0 && f.deepest == 0.0 &&
                   f.disturbed_width == 0.0);
    ds_defect_free(d);

    ds_dent_params bad = dent("dent", 1e-6);
    bad.shoulder_location = 0.1e-3;
    expect_error("a shoulder inside the dent is refused, naming both keys", bad,
                 "dent.shoulder_location", "dent.diameter");
    bad = dent("dent", 1e-6);
    bad.depth = 0.0;
    expect_error("a dent of depth 0 is refused", bad, "dent.depth", NULL);
    bad = dent("dent", 1e-6);
    bad.diameter = -1e-3;
    expect_error("a negative dent diameter is refused", bad, "dent.diameter", NULL);
    bad = dent("dent", 1e-6);
    bad.shoulder_width = 0.0;
    expect_error("a shoulder of width 0 is refused", bad, "dent.shoulder_width", NULL);
    bad = dent("dent", 0.0);
    bad.diameter = 9e-3; /* pi R_o / Z = 8.2 mm */
    bad.shoulder_location = 5e-3;
    expect_error("a dent wider than half the ball spacing arc is refused", bad, "dent.diameter",
                 "half the ball spacing");
    bad = dent("spall", 0.0);
    expect_error("an unknown shape is refused", bad, "dent.shape", "spall");
    bad = dent("dent", 1e-6);
    bad.line = 12;
    bad.depth = -1;
    expect_error("a refusal names the [dent] section's line", bad, "line 12", "dent.depth");
    p = dent("dent", 0.0);
    p.diameter = 8.0e-3;
    d = ds_defect_alloc(&p, &g, &err);
    check_true("a dent just under half the ball spacing arc is accepted", d != NULL);
    ds_defect_free(d);
    return check_summary();
}
