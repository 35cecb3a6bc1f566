/* Finite rotations: the exponential and logarithm of SO(3) and the tangent
 * operators of the rotation vector (see include/rflex/elem.h). Rotation
 * matrices are row-major; R maps body (reference) vectors to basic ones. */
#include <math.h>

#include "../util/mat3.h"
#include "rflex/elem.h"

void rf_skew(const double a[3], double S[9])
{
    S[0] = 0, S[1] = -a[2], S[2] = a[1];
    S[3] = a[2], S[4] = 0, S[5] = -a[0];
    S[6] = -a[1], S[7] = a[0], S[8] = 0;
}

void rf_rot_exp(const double th[3], double R[9])
{
    rf_m3exp(th, R);
}

/* The rotation vector of R through its unit quaternion (Shepperd's choice of
 * the largest component), so angles up to pi stay accurate. */
void rf_rot_log(const double R[9], double th[3])
{
    double tr = R[0] + R[4] + R[8], q[4];
    if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
        double s = sqrt(1.0 + tr) * 2.0;
        q[0] = 0.25 * s;
        q[1] = (R[7] - R[5]) / s;
        q[2] = (R[2] - R[6]) / s;
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] >= R[4] && R[0] >= R[8]) {
        double s = sqrt(1.0 + R[0] - R[4] - R[8]) * 2.0;
        q[0] = (R[7] - R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[1] + R[3]) / s;
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] >= R[8]) {
        double s = sqrt(1.0 + R[4] - R[0] - R[8]) * 2.0;
        q[0] = (R[2] - R[6]) / s;
        q[1] = (R[1] + R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[5] + R[7]) / s;
    } else {
        double s = sqrt(1.0 + R[8] - R[0] - R[4]) * 2.0;
        q[0] = (R[3] - R[1]) / s;
        q[1] = (R[2] + R[6]) / s;
        q[2] = (R[5] + R[7]) / s;
        q[3] = 0.25 * s;
    }
    if (q[0] < 0)
        for (int k = 0; k < 4; k++)
            q[k] = -q[k];
    double s2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3], f;
    if (s2 < 9e-4 * q[0] * q[0]) {
        /* x = sn / q0 < 0.03: t / sn = (2 / q0) atan(x) / x by its series, whose
           next term, x^10 / 11, is below 1e-16 (the elastic rotations and the
           step's increments, without atan2) */
        double x2 = s2 / (q[0] * q[0]);
        f = 2.0 / q[0] * (1.0 - x2 * (1.0 / 3 - x2 * (1.0 / 5 - x2 * (1.0 / 7 - x2 * (1.0 / 9)))));
    } else {
        double sn = sqrt(s2);
        f = 2.0 * atan2(sn, q[0]) / sn;
    }
    for (int k = 0; k < 3; k++)
        th[k] = f * q[k + 1];
}

/* The inverse of the tangent of the rotation vector under a left (spatial)
 * spin, d theta = T^-1 dw with exp(S(dw)) exp(S(theta)) = exp(S(theta + d theta)):
 *   T^-1 = k I + (1 - k) e e^T - S(theta) / 2, k = (t/2) cot(t/2), e = theta / t;
 * written c1 I + c2 theta theta^T - S(theta) / 2 with c2 = (1 - k) / t^2. */
static void tinv_coef(const double th[3], double *c1, double *c2, double *d1, double *d2)
{
    double t2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2];
    if (t2 < 0.0025) { /* t < 0.05, series: truncation below 1e-13 at this size */
        *c1 = 1.0 - t2 / 12.0 - t2 * t2 / 720.0 - t2 * t2 * t2 / 30240.0;
        *c2 = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
        *d1 = -1.0 / 6.0 - t2 / 180.0 - t2 * t2 / 5040.0; /* c1' / t */
        *d2 = 1.0 / 360.0 + t2 / 7560.0;                  /* c2' / t */
        return;
    }
    double t = sqrt(t2), h = 0.5 * t, s = sin(h), k = h * cos(h) / s;
    double kp = 0.5 * cos(h) / s - h / (2.0 * s * s); /* dk/dt */
    *c1 = k;
    *c2 = (1.0 - k) / t2;
    *d1 = kp / t;
    *d2 = (-kp / t2 - 2.0 * (1.0 - k) / (t2 * t)) / t;
}

void rf_rot_tinv(const double th[3], double T[9])
{
    double c1, c2, d1, d2;
    tinv_coef(th, &c1, &c2, &d1, &d2);
    double S[9];
    rf_skew(th, S);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[3 * i + j] = c1 * (i == j) + c2 * th[i] * th[j] - 0.5 * S[3 * i + j];
}

void rf_rot_tinvt_mul(const double th[3], const double mv[3], double out[3])
{
    double c1, c2, d1, d2;
    tinv_coef(th, &c1, &c2, &d1, &d2);
    double tm = th[0] * mv[0] + th[1] * mv[1] + th[2] * mv[2];
    out[0] = c1 * mv[0] + c2 * tm * th[0] + 0.5 * (th[1] * mv[2] - th[2] * mv[1]);
    out[1] = c1 * mv[1] + c2 * tm * th[1] + 0.5 * (th[2] * mv[0] - th[0] * mv[2]);
    out[2] = c1 * mv[2] + c2 * tm * th[2] + 0.5 * (th[0] * mv[1] - th[1] * mv[0]);
}

/* H = d (T^-T(theta) m) / d theta, with T^-T m = c1 m + c2 theta (theta . m)
 * + theta x m / 2. */
void rf_rot_tinv_dm(const double th[3], const double mv[3], double H[9])
{
    double c1, c2, d1, d2;
    tinv_coef(th, &c1, &c2, &d1, &d2);
    double tm = th[0] * mv[0] + th[1] * mv[1] + th[2] * mv[2], S[9];
    rf_skew(mv, S);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            H[3 * i + j] = d1 * mv[i] * th[j] + c2 * (tm * (i == j) + th[i] * mv[j]) +
                           d2 * tm * th[i] * th[j] - 0.5 * S[3 * i + j];
}
