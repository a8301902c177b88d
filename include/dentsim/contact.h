/* dentsim/contact.h — Hertz point contact of a ball on its races (MODEL.md §3).
 *
 * Q = K delta^{3/2}  (Q in N, delta in m, K in N/m^1.5).  Curvature sums
 * rho (1/m) of ball (I) and race (II), curvature difference F(rho); the
 * ellipticity kappa = a/b solves
 *   F(rho) = [(kappa^2+1) E(m) - 2 K(m)] / [(kappa^2-1) E(m)],  m = 1 - 1/kappa^2
 * with the complete elliptic integrals K, E (GSL, parameter m = k^2) and a
 * GSL bracketing root finder.  Then
 *   delta* = (2K/pi) (pi / (2 kappa^2 E))^{1/3}
 *   delta  = delta* [ (3Q/(2 sum rho)) 2(1-nu^2)/E_Y ]^{2/3} sum rho / 2
 * so K_contact = Q / delta^{3/2}.  Inner and outer contacts in series:
 *   K = (K_i^{-2/3} + K_o^{-2/3})^{-3/2}.
 * The second method uses the Hamrock–Brewe closed forms
 *   kappa ~ 1.0339 (R_y/R_x)^0.6360, E ~ 1.0003 + 0.5968 R_x/R_y,
 *   K ~ 1.5277 + 0.6023 ln(R_y/R_x)
 * (Hamrock & Brewe, J. Lubr. Technol. 105 (1983) 171).
 * Semi-axes a = (6 kappa^2 E Q R / (pi E'))^{1/3}, b = a/kappa, with
 * 1/R = sum rho / 2... expressed through the same Hertz constants, and
 * p_max = 3Q / (2 pi a b).
 */
#ifndef DENTSIM_CONTACT_H
#define DENTSIM_CONTACT_H

#include "dentsim/config.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_hertz_method { DS_HERTZ_EXACT = 0, DS_HERTZ_APPROXIMATE = 1 } ds_hertz_method;

/* One ball–race contact. */
typedef struct ds_hertz {
    double sum_rho;      /* curvature sum, 1/m */
    double f_rho;        /* curvature difference F(rho), 1 */
    double kappa;        /* ellipticity a/b, 1 */
    double ellint_k;     /* K(m), first kind, 1 */
    double ellint_e;     /* E(m), second kind, 1 */
    double delta_star;   /* dimensionless deflection delta*, 1 */
    double stiffness;    /* K of this contact, N/m^1.5 */
} ds_hertz;

/* Both contacts of a ball and their series stiffness. */
typedef struct ds_contact {
    ds_hertz inner;
    ds_hertz outer;
    double stiffness;    /* series K, N/m^1.5 */
} ds_contact;

/* Hertz constants of the bearing by `method`.  Returns DS_ERR_NUMERIC if
 * the ellipticity equation has no root (degenerate geometry). */
int ds_contact_compute(ds_contact *c, const ds_bearing_params *b,
                       ds_hertz_method method, ds_error *err);

/* Stiffness the simulation uses: the configured K if given (> 0), else the
 * exact Hertz value. */
int ds_contact_stiffness(double *k, const ds_bearing_params *b, ds_error *err);

/* Contact ellipse of one contact under load q (N): semi-axes a (along the
 * groove, major) and b (along rolling), m, and maximum pressure, Pa. */
void ds_hertz_ellipse(const ds_hertz *h, const ds_bearing_params *b, double q,
                      double *a, double *bsemi, double *p_max);

/* Residual of the ellipticity equation at kappa (0 at the solution). */
double ds_hertz_ellipticity_residual(double kappa, double f_rho);

#ifdef __cplusplus
}
#endif
#endif
