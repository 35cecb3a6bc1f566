/* 3x3 and 3-vector arithmetic shared by the element and solution code;
 * matrices row-major. */
#ifndef RFLEX_MAT3_H
#define RFLEX_MAT3_H

#include <math.h>

/* c = a x b */
static inline void rf_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* y = A x (y may be x) */
static inline void rf_m3v(const double A[9], const double x[3], double y[3])
{
    double x0 = x[0], x1 = x[1], x2 = x[2];
    y[0] = A[0] * x0 + A[1] * x1 + A[2] * x2;
    y[1] = A[3] * x0 + A[4] * x1 + A[5] * x2;
    y[2] = A[6] * x0 + A[7] * x1 + A[8] * x2;
}

/* y = A^T x (y may be x) */
static inline void rf_m3tv(const double A[9], const double x[3], double y[3])
{
    double x0 = x[0], x1 = x[1], x2 = x[2];
    y[0] = A[0] * x0 + A[3] * x1 + A[6] * x2;
    y[1] = A[1] * x0 + A[4] * x1 + A[7] * x2;
    y[2] = A[2] * x0 + A[5] * x1 + A[8] * x2;
}

/* C = A B (C distinct from A and B) */
static inline void rf_m3m(const double A[9], const double B[9], double C[9])
{
    double b[9];
    for (int k = 0; k < 9; k++)
        b[k] = B[k];
    for (int i = 0; i < 3; i++) {
        double a0 = A[3 * i], a1 = A[3 * i + 1], a2 = A[3 * i + 2];
        C[3 * i] = a0 * b[0] + a1 * b[3] + a2 * b[6];
        C[3 * i + 1] = a0 * b[1] + a1 * b[4] + a2 * b[7];
        C[3 * i + 2] = a0 * b[2] + a1 * b[5] + a2 * b[8];
    }
}

/* C = A^T B (C distinct from A and B) */
static inline void rf_m3tm(const double A[9], const double B[9], double C[9])
{
    double b[9];
    for (int k = 0; k < 9; k++)
        b[k] = B[k];
    for (int i = 0; i < 3; i++) {
        double a0 = A[i], a1 = A[3 + i], a2 = A[6 + i];
        C[3 * i] = a0 * b[0] + a1 * b[3] + a2 * b[6];
        C[3 * i + 1] = a0 * b[1] + a1 * b[4] + a2 * b[7];
        C[3 * i + 2] = a0 * b[2] + a1 * b[5] + a2 * b[8];
    }
}

/* Rodrigues' exp of a rotation vector: R = I + a S + b S^2 with a = sin t / t,
 * b = (1 - cos t) / t^2, S^2 = th th^T - t^2 I (rf_rot_exp). Below t = 0.03
 * their series, whose next terms, t^10/11! and t^10/12!, are below 1e-22. */
static inline void rf_m3exp(const double th[3], double R[9])
{
    double t2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2], a, b;
    if (t2 < 9e-4) {
        /* multiplied by the reciprocals, not divided (every grid's turn, every
           evaluation): their rounding reaches only the corrections, below
           1.5e-4 of the leading 1 */
        a = 1.0 -
            t2 * (1.0 / 6.0) *
                (1.0 - t2 * (1.0 / 20.0) * (1.0 - t2 * (1.0 / 42.0) * (1.0 - t2 * (1.0 / 72.0))));
        b = 0.5 * (1.0 - t2 * (1.0 / 12.0) *
                             (1.0 - t2 * (1.0 / 30.0) *
                                        (1.0 - t2 * (1.0 / 56.0) * (1.0 - t2 * (1.0 / 90.0)))));
    } else {
        double t = sqrt(t2);
        a = sin(t) / t;
        b = (1.0 - cos(t)) / t2;
    }
    double x = th[0], y = th[1], z = th[2], d = 1.0 - b * t2;
    R[0] = d + b * x * x, R[4] = d + b * y * y, R[8] = d + b * z * z;
    R[1] = b * x * y - a * z, R[3] = b * x * y + a * z;
    R[2] = b * x * z + a * y, R[6] = b * x * z - a * y;
    R[5] = b * y * z - a * x, R[7] = b * y * z + a * x;
}

#endif
