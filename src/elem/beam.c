/* Linear beam, rod and concentrated mass matrices (see include/rflex/elem.h).
 * Local DOF order: u1 v1 w1 rx1 ry1 rz1 u2 v2 w2 rx2 ry2 rz2. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "rflex/elem.h"

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double unit(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0)
        for (int i = 0; i < 3; i++)
            v[i] /= n;
    return n;
}

/* x = unit(b - a) between the offset ends, z = unit(x cross v), y = z cross x */
static double frame(const rf_grid *A, const rf_grid *B, const double wa[3], const double wb[3],
                    const double v[3], double R[9])
{
    double x[3], y[3], z[3];
    for (int i = 0; i < 3; i++)
        x[i] = (B->x[i] + wb[i]) - (A->x[i] + wa[i]);
    double L = unit(x);
    cross(x, v, z);
    if (unit(z) == 0.0) { /* v along the axis: any perpendicular (the model rejects this) */
        double t[3] = {fabs(x[0]) < 0.9 ? 1.0 : 0.0, fabs(x[0]) < 0.9 ? 0.0 : 1.0, 0.0};
        cross(x, t, z);
        unit(z);
    }
    cross(z, x, y);
    for (int i = 0; i < 3; i++)
        R[i] = x[i], R[3 + i] = y[i], R[6 + i] = z[i];
    return L;
}

double rf_beam_frame(const rf_model *m, const rf_beam *e, double R[9])
{
    return frame(&m->grids[e->ga], &m->grids[e->gb], e->wa, e->wb, e->v, R);
}

/* T (12x12) from the grids' CD DOFs to the local end DOFs:
 * u_end = R (T_g u - [w]x T_g theta), theta_end = R T_g theta. */
static void transform(const rf_grid *A, const rf_grid *B, const double wa[3], const double wb[3],
                      const double R[9], double T[144])
{
    memset(T, 0, 144 * sizeof *T);
    for (int end = 0; end < 2; end++) {
        const rf_grid *g = end ? B : A;
        const double *w = end ? wb : wa;
        const double W[9] = {0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
        double RT[9], RWT[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0, t = 0;
                for (int k = 0; k < 3; k++) {
                    s += R[3 * i + k] * g->T[3 * k + j];
                    double wt = 0;
                    for (int l = 0; l < 3; l++)
                        wt += W[3 * k + l] * g->T[3 * l + j];
                    t += R[3 * i + k] * wt;
                }
                RT[3 * i + j] = s;
                RWT[3 * i + j] = -t;
            }
        int o = 6 * end;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                T[12 * (o + i) + o + j] = RT[3 * i + j];
                T[12 * (o + i) + o + 3 + j] = RWT[3 * i + j];
                T[12 * (o + 3 + i) + o + 3 + j] = RT[3 * i + j];
            }
    }
}

/* K_g = T^T K_l T */
static void congruence(const double T[144], const double L[144], double G[144])
{
    double LT[144];
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 12; k++)
                s += L[12 * i + k] * T[12 * k + j];
            LT[12 * i + j] = s;
        }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 12; k++)
                s += T[12 * k + i] * LT[12 * k + j];
            G[12 * i + j] = s;
        }
}

static void put(double *K, int i, int j, double v)
{
    K[12 * i + j] += v;
    if (i != j) K[12 * j + i] += v;
}

/* Two-node bar: k at (a, a), (b, b), -k at (a, b). */
static void bar2(double *K, int a, int b, double k)
{
    put(K, a, a, k);
    put(K, b, b, k);
    put(K, a, b, -k);
}

/* Bending in one plane: DOFs (t1, r1, t2, r2); s = +1 for plane 1 (v, rz),
 * -1 for plane 2 (w, ry) whose rotation is -dw/dx. Timoshenko stiffness with
 * phi = 12 EI/(K A G L^2) (Przemieniecki, Theory of Matrix Structural
 * Analysis, 1968, eq. 5.116). */
static void bend_k(double *K, const int d[4], double EI, double phi, double L, double s)
{
    double c = EI / ((1.0 + phi) * L * L * L);
    put(K, d[0], d[0], 12 * c);
    put(K, d[0], d[1], s * 6 * L * c);
    put(K, d[0], d[2], -12 * c);
    put(K, d[0], d[3], s * 6 * L * c);
    put(K, d[1], d[1], (4 + phi) * L * L * c);
    put(K, d[1], d[2], -s * 6 * L * c);
    put(K, d[1], d[3], (2 - phi) * L * L * c);
    put(K, d[2], d[2], 12 * c);
    put(K, d[2], d[3], -s * 6 * L * c);
    put(K, d[3], d[3], (4 + phi) * L * L * c);
}

/* Hermite consistent mass m L / 420 [156 22L 54 -13L; 4L^2 13L -3L^2; 156 -22L; 4L^2] */
static void bend_m(double *M, const int d[4], double mL, double L, double s)
{
    double c = mL / 420.0;
    put(M, d[0], d[0], 156 * c);
    put(M, d[0], d[1], s * 22 * L * c);
    put(M, d[0], d[2], 54 * c);
    put(M, d[0], d[3], -s * 13 * L * c);
    put(M, d[1], d[1], 4 * L * L * c);
    put(M, d[1], d[2], s * 13 * L * c);
    put(M, d[1], d[3], -3 * L * L * c);
    put(M, d[2], d[2], 156 * c);
    put(M, d[2], d[3], -s * 22 * L * c);
    put(M, d[3], d[3], 4 * L * L * c);
}

/* Two-node consistent line mass c/6 [2 1; 1 2] */
static void line_m(double *M, int a, int b, double c)
{
    put(M, a, a, c / 3.0);
    put(M, b, b, c / 3.0);
    put(M, a, b, c / 6.0);
}

static double shear_phi(double EI, double k, double A, double G, double L)
{
    return (k > 0.0 && G > 0.0 && A > 0.0) ? 12.0 * EI / (k * A * G * L * L) : 0.0;
}

/* The released local DOFs of PA (end A: 0-5) and PB (end B: 6-11). */
static int released(const rf_beam *e, int rel[12])
{
    int n = 0;
    memset(rel, 0, 12 * sizeof *rel);
    for (int end = 0; end < 2; end++)
        for (int x = end ? e->pb : e->pa; x > 0; x /= 10) {
            int d = x % 10;
            if (d >= 1 && d <= 6 && !rel[6 * end + d - 1]) rel[6 * end + d - 1] = 1, n++;
        }
    return n;
}

/* Static condensation of the released DOFs: with X = K_rr^-1 K_rk (Cholesky of
 * K_rr), the kept DOFs get K_kk - K_kr X and, through u_r = -X u_k,
 * M_c = T^T M T with T = [I; -X]; released rows and columns become zero.
 * Returns -1 when K_rr is not positive definite. */
static int condense(double *K, double *M, const int rel[12])
{
    int r[12], k[12], nr = 0, nk = 0;
    for (int i = 0; i < 12; i++) {
        if (rel[i])
            r[nr++] = i;
        else
            k[nk++] = i;
    }
    if (!nr) return 0;
    double C[144], X[144];
    for (int a = 0; a < nr; a++)
        for (int b = 0; b < nr; b++)
            C[12 * a + b] = K[12 * r[a] + r[b]];
    /* Cholesky C = L L^T in place (lower) */
    for (int j = 0; j < nr; j++) {
        double d = C[12 * j + j];
        for (int q = 0; q < j; q++)
            d -= C[12 * j + q] * C[12 * j + q];
        if (!(d > 1e-12 * fabs(C[12 * j + j])) || !(d > 0)) return -1;
        C[12 * j + j] = sqrt(d);
        for (int i = j + 1; i < nr; i++) {
            double s = C[12 * i + j];
            for (int q = 0; q < j; q++)
                s -= C[12 * i + q] * C[12 * j + q];
            C[12 * i + j] = s / C[12 * j + j];
        }
    }
    /* X = C^-1 K_rk, column by column */
    for (int c = 0; c < nk; c++) {
        double y[12];
        for (int i = 0; i < nr; i++) {
            double s = K[12 * r[i] + k[c]];
            for (int q = 0; q < i; q++)
                s -= C[12 * i + q] * y[q];
            y[i] = s / C[12 * i + i];
        }
        for (int i = nr - 1; i >= 0; i--) {
            double s = y[i];
            for (int q = i + 1; q < nr; q++)
                s -= C[12 * q + i] * X[12 * q + c];
            X[12 * i + c] = s / C[12 * i + i];
        }
    }
    /* T (12 x nk): identity on kept, -X on released */
    double T[144] = {0}, KT[144], MT[144];
    for (int c = 0; c < nk; c++) {
        T[12 * k[c] + c] = 1.0;
        for (int i = 0; i < nr; i++)
            T[12 * r[i] + c] = -X[12 * i + c];
    }
    for (int i = 0; i < 12; i++)
        for (int c = 0; c < nk; c++) {
            double a = 0, b = 0;
            for (int q = 0; q < 12; q++)
                a += K[12 * i + q] * T[12 * q + c], b += M[12 * i + q] * T[12 * q + c];
            KT[12 * i + c] = a;
            MT[12 * i + c] = b;
        }
    double Kc[144] = {0}, Mc[144] = {0};
    for (int a = 0; a < nk; a++)
        for (int c = 0; c < nk; c++) {
            double x = 0, y = 0;
            for (int q = 0; q < 12; q++)
                x += T[12 * q + a] * KT[12 * q + c], y += T[12 * q + a] * MT[12 * q + c];
            Kc[12 * k[a] + k[c]] = x;
            Mc[12 * k[a] + k[c]] = y;
        }
    memcpy(K, Kc, sizeof Kc);
    memcpy(M, Mc, sizeof Mc);
    return 0;
}

/* ---- tapered beams: flexibility integrated along the length ------------- *
 * Properties are linear in x between stations. For each bending plane the
 * tip flexibility of the element clamped at A,
 *   f_vv = int (L-x)^2/EI + int 1/(K A G),  f_vt = int (L-x)/EI,  f_tt = int 1/EI,
 * gives K_BB = F^-1 and, by equilibrium of the element, K_AB = E K_BB and
 * K_AA = E K_BB E^T (E: end-B forces carried to A). Exact for end loads, as
 * the prismatic element is; axial 1 / int 1/EA, torsion 1 / int 1/GJ. Mass
 * by Gauss integration of the shape functions with m(x). */

/* Station values at xi in [0, 1]: x, A, I1, I2, J, m, rhoJ, linear between stations */
static void station_at(const rf_model *m, const rf_beam *e, double xi, double v[RF_STATION_N])
{
    const double *st = m->stations + e->st * RF_STATION_N;
    int k = 0;
    while (k + 2 < e->nst && st[(k + 1) * RF_STATION_N] < xi)
        k++;
    const double *a = st + k * RF_STATION_N, *b = st + (k + 1) * RF_STATION_N;
    double t = b[0] > a[0] ? (xi - a[0]) / (b[0] - a[0]) : 0.0;
    for (int q = 0; q < RF_STATION_N; q++)
        v[q] = a[q] + t * (b[q] - a[q]);
}

/* 6-point Gauss-Legendre on [0, 1] */
static const double gx[6] = {0.033765242898423975, 0.16939530676686776, 0.38069040695840156,
                             0.61930959304159844,  0.83060469323313224, 0.96623475710157603};
static const double gw[6] = {0.085662246189585173, 0.18038078652406930, 0.23395696728634552,
                             0.23395696728634552,  0.18038078652406930, 0.085662246189585173};

/* Integrate over each station segment, in 4 parts of 6 Gauss points each:
 * fn(ctx, xi, props, weight * L). The integrands 1/EI(x) are rational; with
 * a 1:3 taper the rule is exact to about 1e-13. */
typedef void (*seg_fn)(void *ctx, double xi, const double *v, double w);
static void integrate(const rf_model *m, const rf_beam *e, double L, seg_fn fn, void *ctx)
{
    const double *st = m->stations + e->st * RF_STATION_N;
    for (int k = 0; k + 1 < e->nst; k++) {
        double x0 = st[k * RF_STATION_N], x1 = st[(k + 1) * RF_STATION_N], h = (x1 - x0) / 4;
        for (int part = 0; part < 4; part++)
            for (int g = 0; g < 6; g++) {
                double xi = x0 + h * (part + gx[g]), v[RF_STATION_N];
                station_at(m, e, xi, v);
                fn(ctx, xi, v, gw[g] * h * L);
            }
    }
}

/* Tip flexibility of the element clamped at A, for loads P = (Fy, Mz, Fz, My)
 * at B. At distance r from B the moments conjugate to the curvatures v'' and
 * w'' are q1 = r Fy + Mz and q2 = r Fz - My (ry = -w'), so with the section
 * rigidity D = E [I1 I12; I12 I2] the complementary energy gives
 *   F = int B^T D^-1 B dx + diag(int 1/(K1 A G), 0, int 1/(K2 A G), 0),
 *   B = [r 1 0 0; 0 0 r -1].
 * I12 couples the two planes; with I12 = 0 they separate. */
static void flex4_add(double F[16], const rf_beam *e, double A, double I1, double I2, double I12,
                      double r, double w)
{
    double det = e->E * (I1 * I2 - I12 * I12);
    double c11 = I2 / det, c12 = -I12 / det, c22 = I1 / det;
    double B[2][4] = {{r, 1, 0, 0}, {0, 0, r, -1}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            F[4 * i + j] += w * (B[0][i] * (c11 * B[0][j] + c12 * B[1][j]) +
                                 B[1][i] * (c12 * B[0][j] + c22 * B[1][j]));
    double G = e->G;
    if (G > 0 && A > 0) {
        if (e->phi_k1 > 0) F[0] += w / (e->phi_k1 * A * G);
        if (e->phi_k2 > 0) F[10] += w / (e->phi_k2 * A * G);
    }
}

typedef struct flex_ctx {
    const rf_beam *e;
    double L;
    double ea, gj, F[16]; /* int 1/EA, int 1/GJ, the bending tip flexibility */
} flex_ctx;

static void flex_add(void *vc, double xi, const double *v, double w)
{
    flex_ctx *c = vc;
    const rf_beam *e = c->e;
    c->ea += w / (e->E * v[1]);
    c->gj += e->G * v[4] > 0 ? w / (e->G * v[4]) : 1e300;
    flex4_add(c->F, e, v[1], v[2], v[3], v[7], c->L * (1.0 - xi), w);
}

typedef struct mass_ctx {
    double L;
    int coupled;
    double Ml[144];
} mass_ctx;

static void mass_add(void *vc, double xi, const double *v, double w)
{
    mass_ctx *c = vc;
    double L = c->L, mw = v[5] * w, jw = v[6] * w;
    const double lin[2] = {1.0 - xi, xi};
    if (!c->coupled) {
        for (int i = 0; i < 3; i++)
            c->Ml[13 * i] += mw * lin[0], c->Ml[13 * (6 + i)] += mw * lin[1];
        c->Ml[13 * 3] += jw * lin[0], c->Ml[13 * 9] += jw * lin[1];
        return;
    }
    /* Hermite cubics: N1 = 1-3s^2+2s^3, N2 = L(s-2s^2+s^3), N3 = 3s^2-2s^3, N4 = L(-s^2+s^3) */
    double s2 = xi * xi, s3 = s2 * xi;
    const double N[4] = {1 - 3 * s2 + 2 * s3, L * (xi - 2 * s2 + s3), 3 * s2 - 2 * s3,
                         L * (s3 - s2)};
    static const int p1[4] = {1, 5, 7, 11}, p2[4] = {2, 4, 8, 10};
    static const double sgn2[4] = {1, -1, 1, -1}; /* plane 2 rotations are -dw/dx */
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) {
            c->Ml[12 * p1[a] + p1[b]] += mw * N[a] * N[b];
            c->Ml[12 * p2[a] + p2[b]] += mw * sgn2[a] * sgn2[b] * N[a] * N[b];
        }
    static const int ax[2] = {0, 6}, tx[2] = {3, 9};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            c->Ml[12 * ax[a] + ax[b]] += mw * lin[a] * lin[b];
            c->Ml[12 * tx[a] + tx[b]] += jw * lin[a] * lin[b];
        }
}

/* Bending stiffness from the tip flexibility: K_BB = F^-1 and, by the
 * element's equilibrium, K_AB = E K_BB, K_AA = E K_BB E^T, where E carries
 * end-B forces to A: FyA = -FyB, MzA = -MzB - L FyB, FzA = -FzB,
 * MyA = -MyB + L FzB. Exact for end loads, as the prismatic element is.
 * Returns -1 when F is not positive definite. */
static int bending_from_flex(double *K, const double F[16], double L)
{
    static const int da[4] = {1, 5, 2, 4}, db[4] = {7, 11, 8, 10};
    double kb[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, f[16];
    memcpy(f, F, sizeof f);
    if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 4, 4, f, 4, kb, 4) != 0) return -1;
    const double E[16] = {-1, 0, 0, 0, -L, -1, 0, 0, 0, 0, -1, 0, 0, 0, L, -1};
    double kab[16], ka[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int q = 0; q < 4; q++)
                s += E[4 * i + q] * kb[4 * q + j];
            kab[4 * i + j] = s;
        }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int q = 0; q < 4; q++)
                s += kab[4 * i + q] * E[4 * j + q];
            ka[4 * i + j] = s;
        }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            K[12 * da[i] + da[j]] = ka[4 * i + j];
            K[12 * da[i] + db[j]] = kab[4 * i + j];
            K[12 * db[j] + da[i]] = kab[4 * i + j];
            K[12 * db[i] + db[j]] = kb[4 * i + j];
        }
    return 0;
}

static void tapered_local(const rf_model *m, const rf_beam *e, double L, double Kl[144],
                          double Ml[144])
{
    flex_ctx fc = {.e = e, .L = L};
    integrate(m, e, L, flex_add, &fc);
    bar2(Kl, 0, 6, 1.0 / fc.ea);
    if (fc.gj < 1e299) bar2(Kl, 3, 9, 1.0 / fc.gj);
    bending_from_flex(Kl, fc.F, L); /* the model checked I1 I2 > I12^2 */
    mass_ctx mc = {.L = L, .coupled = m->coupmass > 0};
    integrate(m, e, L, mass_add, &mc);
    memcpy(Ml, mc.Ml, sizeof mc.Ml);
}

/* Local 12x12 stiffness and mass at the offset ends, releases condensed;
 * returns the length, or -1 when the releases make a mechanism. */
static double local_matrices(const rf_model *m, const rf_beam *e, double R[9], double Kl[144],
                             double Ml[144])
{
    const rf_grid *A = &m->grids[e->ga], *B = &m->grids[e->gb];
    memset(Kl, 0, 144 * sizeof *Kl);
    memset(Ml, 0, 144 * sizeof *Ml);
    double L = frame(A, B, e->wa, e->wb, e->v, R);
    if (e->nst > 1) {
        tapered_local(m, e, L, Kl, Ml);
        int rel[12];
        if (released(e, rel) && condense(Kl, Ml, rel)) return -1;
        return L;
    }
    bar2(Kl, 0, 6, e->E * e->A / L);
    bar2(Kl, 3, 9, e->G * e->J / L);
    static const int p1[4] = {1, 5, 7, 11}, p2[4] = {2, 4, 8, 10};
    if (e->I12 != 0.0) { /* unsymmetric section: planes coupled, from the flexibility */
        double F[16] = {0};
        for (int g = 0; g < 6; g++) /* quadratic integrand: exact */
            flex4_add(F, e, e->A, e->I1, e->I2, e->I12, L * (1.0 - gx[g]), gw[g] * L);
        bending_from_flex(Kl, F, L);
    } else {
        bend_k(Kl, p1, e->E * e->I1, shear_phi(e->E * e->I1, e->phi_k1, e->A, e->G, L), L, 1.0);
        bend_k(Kl, p2, e->E * e->I2, shear_phi(e->E * e->I2, e->phi_k2, e->A, e->G, L), L, -1.0);
    }
    double mL = e->m * L;
    if (m->coupmass > 0) {
        line_m(Ml, 0, 6, mL);
        line_m(Ml, 3, 9, e->rhoJ * L);
        bend_m(Ml, p1, mL, L, 1.0);
        bend_m(Ml, p2, mL, L, -1.0);
    } else {
        for (int i = 0; i < 3; i++)
            Ml[13 * i] = Ml[13 * (6 + i)] = mL / 2.0;
        /* a CBEAM lumps its torsional inertia rho (I1 + I2) L / 2 at each end, a
           CBAR has none: NASTRAN's torsion mode of a CBAR/CBEAM cantilever with
           a tip inertia matches to its printed digits only so (test_corpus) */
        if (!e->bar) Ml[13 * 3] = Ml[13 * 9] = e->rhoJ * L / 2.0;
    }
    int rel[12];
    if (released(e, rel) && condense(Kl, Ml, rel)) return -1;
    return L;
}

double rf_beam_local(const rf_model *m, const rf_beam *e, double R[9], double Kl[144])
{
    double Ml[144];
    return local_matrices(m, e, R, Kl, Ml);
}

int rf_beam_releases_ok(const rf_model *m, const rf_beam *e)
{
    double R[9], Kl[144], Ml[144];
    return local_matrices(m, e, R, Kl, Ml) > 0;
}

void rf_beam_matrices(const rf_model *m, const rf_beam *e, double K[144], double M[144])
{
    const rf_grid *A = &m->grids[e->ga], *B = &m->grids[e->gb];
    double R[9], Kl[144], Ml[144], T[144];
    local_matrices(m, e, R, Kl, Ml); /* the model checked the releases */
    transform(A, B, e->wa, e->wb, R, T);
    congruence(T, Kl, K);
    congruence(T, Ml, M);
}

/* Local end forces f = K_l T u_e (acting on the element at its offset ends),
 * given the global displacement vector u. */
static void local_forces(const double Kl[144], const double T[144], const rf_model *m, int32_t ga,
                         int32_t gb, const double *u, double f[12])
{
    double ue[12], ul[12];
    for (int i = 0; i < 6; i++) {
        ue[i] = u[m->grids[ga].dof + i];
        ue[6 + i] = u[m->grids[gb].dof + i];
    }
    for (int i = 0; i < 12; i++) {
        double s = 0;
        for (int j = 0; j < 12; j++)
            s += T[12 * i + j] * ue[j];
        ul[i] = s;
    }
    for (int i = 0; i < 12; i++) {
        double s = 0;
        for (int j = 0; j < 12; j++)
            s += Kl[12 * i + j] * ul[j];
        f[i] = s;
    }
}

void rf_beam_forces(const rf_model *m, const rf_beam *e, const double *u, double out[RF_BEAM_NF])
{
    const rf_grid *A = &m->grids[e->ga], *B = &m->grids[e->gb];
    double R[9], Kl[144], Ml[144], T[144], f[12];
    local_matrices(m, e, R, Kl, Ml);
    transform(A, B, e->wa, e->wb, R, T);
    local_forces(Kl, T, m, e->ga, e->gb, u, f);
    /* NASTRAN's CBAR convention: M1A = -Mz(A), M1B = Mz(B), M2A = My(A),
     * M2B = -My(B), V1 = Fy(B), V2 = Fz(B), axial = Fx(B), torque = Mx(B) */
    out[0] = -f[5];
    out[1] = f[4];
    out[2] = f[11];
    out[3] = -f[10];
    out[4] = f[7];
    out[5] = f[8];
    out[6] = f[6];
    out[7] = f[9];
    for (int k = 0; k < RF_BEAM_NF; k++)
        out[k] += 0.0; /* no -0 in the tables */
}

void rf_beam_stresses(const rf_model *m, const rf_beam *e, const double *u, double out[RF_BEAM_NS])
{
    double f[RF_BEAM_NF];
    rf_beam_forces(m, e, u, f);
    rf_beam_stresses_of(m, e, f, out);
}

void rf_beam_local_forces(const rf_model *m, const rf_beam *e, const double d7[7],
                          double out[RF_BEAM_NF])
{
    double R[9], Kl[144], d[12] = {0}, f[12];
    rf_beam_local(m, e, R, Kl);
    d[3] = d7[1], d[4] = d7[2], d[5] = d7[3], d[6] = d7[0], d[9] = d7[4], d[10] = d7[5],
    d[11] = d7[6];
    for (int i = 0; i < 12; i++) {
        double s = 0;
        for (int j = 0; j < 12; j++)
            s += Kl[12 * i + j] * d[j];
        f[i] = s;
    }
    /* NASTRAN's CBAR convention, as rf_beam_forces */
    out[0] = -f[5] + 0.0, out[1] = f[4] + 0.0, out[2] = f[11] + 0.0, out[3] = -f[10] + 0.0;
    out[4] = f[7] + 0.0, out[5] = f[8] + 0.0, out[6] = f[6] + 0.0, out[7] = f[9] + 0.0;
}

/* Bending stresses at the four points sp of a section (A, I1, I2, I12) under
 * M1, M2: S = -(a y + b z), [a; b] = [I1 I12; I12 I2]^-1 [M1; M2] (with I12 = 0
 * this is -M1 y / I1 - M2 z / I2; checked against MYSTRAN with and without
 * I12), into s[4]; their largest and least into hi, lo. */
static void section_stress(const double sec[4], const double *sp, double m1, double m2, double s[4],
                           double *hi, double *lo)
{
    double I1 = sec[1], I2 = sec[2], I12 = sec[3];
    double det = I1 * I2 - I12 * I12, a, b;
    if (det > 0) {
        a = (I2 * m1 - I12 * m2) / det;
        b = (I1 * m2 - I12 * m1) / det;
    } else {
        a = I1 > 0 ? m1 / I1 : 0.0;
        b = I2 > 0 ? m2 / I2 : 0.0;
    }
    *hi = -INFINITY, *lo = INFINITY;
    for (int q = 0; q < 4; q++) {
        s[q] = -(a * sp[2 * q] + b * sp[2 * q + 1]) + 0.0;
        *hi = fmax(*hi, s[q]);
        *lo = fmin(*lo, s[q]);
    }
}

void rf_beam_stresses_of(const rf_model *m, const rf_beam *e, const double f[RF_BEAM_NF],
                         double out[RF_BEAM_NS])
{
    /* each end's own section: a tapered beam's end B is its last station */
    double sec[2][4] = {{e->A, e->I1, e->I2, e->I12}, {e->A, e->I1, e->I2, e->I12}};
    if (e->nst > 1) {
        const double *v = m->stations + (e->st + (size_t)e->nst - 1) * RF_STATION_N;
        sec[1][0] = v[1], sec[1][1] = v[2], sec[1][2] = v[3], sec[1][3] = v[7];
    }
    double ax = e->A > 0 ? f[6] / e->A : 0.0; /* AX at end A, as NASTRAN prints for a CBAR */
    for (int end = 0; end < 2; end++) {
        double hi, lo, A = sec[end][0], axe = A > 0 ? f[6] / A : 0.0;
        section_stress(sec[end], end ? e->sp_b : e->sp, f[2 * end], f[2 * end + 1], out + 4 * end,
                       &hi, &lo);
        out[9 + 2 * end] = hi + axe;
        out[10 + 2 * end] = lo + axe;
    }
    out[8] = ax + 0.0;
}

int rf_beam_nstations(const rf_beam *e)
{
    return e->nst > 2 ? e->nst - 2 : 0;
}

/* No load acts inside the element (loads are on the grids), so by its
 * equilibrium the shears, axial force and torque are those of the ends and the
 * moments are linear between the ends' (M1A, M1B share one sign convention). */
void rf_beam_station_forces(const rf_model *m, const rf_beam *e, int k, const double f[RF_BEAM_NF],
                            double out[RF_BEAM_NSTF])
{
    double xi = m->stations[(e->st + (size_t)k) * RF_STATION_N];
    out[0] = xi;
    out[1] = f[0] + xi * (f[2] - f[0]) + 0.0;
    out[2] = f[1] + xi * (f[3] - f[1]) + 0.0;
    for (int q = 4; q < RF_BEAM_NF; q++)
        out[q - 1] = f[q];
}

int rf_beam_station_has_stresses(const rf_model *m, const rf_beam *e, int k)
{
    return m->stsp[(e->st + (size_t)k) * RF_STSP_N] != 0.0; /* its SO flag */
}

int rf_beam_station_stresses(const rf_model *m, const rf_beam *e, int k, const double f[RF_BEAM_NF],
                             double out[RF_BEAM_NSTS])
{
    const double *v = m->stations + (e->st + (size_t)k) * RF_STATION_N;
    const double *ss = m->stsp + (e->st + (size_t)k) * RF_STSP_N;
    if (!rf_beam_station_has_stresses(m, e, k)) return 0;
    double sf[RF_BEAM_NSTF], sec[4] = {v[1], v[2], v[3], v[7]}, hi, lo;
    rf_beam_station_forces(m, e, k, f, sf);
    out[0] = v[0];
    section_stress(sec, ss + 1, sf[1], sf[2], out + 1, &hi, &lo);
    double ax = v[1] > 0 ? f[6] / v[1] : 0.0;
    out[5] = hi + ax;
    out[6] = lo + ax;
    return 1;
}

/* A rod's frame (any v not along it), its local axial and torsion stiffness
 * and the transformation from its grids; returns the length. */
static double rod_local(const rf_model *m, const rf_rod *e, double Kl[144], double T[144])
{
    const rf_grid *A = &m->grids[e->ga], *B = &m->grids[e->gb];
    static const double zero[3] = {0, 0, 0};
    double R[9], v[3] = {0, 0, 0}, x[3];
    for (int i = 0; i < 3; i++)
        x[i] = B->x[i] - A->x[i];
    v[fabs(x[0]) <= fabs(x[1]) && fabs(x[0]) <= fabs(x[2]) ? 0
      : fabs(x[1]) <= fabs(x[2])                           ? 1
                                                           : 2] = 1;
    double L = frame(A, B, zero, zero, v, R);
    memset(Kl, 0, 144 * sizeof *Kl);
    bar2(Kl, 0, 6, e->E * e->A / L);
    bar2(Kl, 3, 9, e->G * e->J / L);
    transform(A, B, zero, zero, R, T);
    return L;
}

void rf_rod_forces(const rf_model *m, const rf_rod *e, double const *u, double out[2])
{
    double Kl[144], T[144], f[12];
    rod_local(m, e, Kl, T);
    local_forces(Kl, T, m, e->ga, e->gb, u, f);
    out[0] = f[6] + 0.0; /* axial force, tension positive */
    out[1] = f[9] + 0.0; /* torque */
}

void rf_rod_matrices(const rf_model *m, const rf_rod *e, double K[144], double M[144])
{
    double Kl[144], Ml[144] = {0}, T[144];
    double L = rod_local(m, e, Kl, T);
    double mL = e->m * L;
    for (int i = 0; i < 3; i++) {
        if (m->coupmass > 0)
            line_m(Ml, i, 6 + i, mL);
        else
            Ml[13 * i] = Ml[13 * (6 + i)] = mL / 2.0;
    }
    congruence(T, Kl, K);
    congruence(T, Ml, M);
}

void rf_conm_matrix(const rf_model *m, const rf_conm *e, double M[36])
{
    const rf_grid *g = &m->grids[e->g];
    /* M_cd = Tg6^T M_basic Tg6, Tg6 = diag(Tg, Tg) */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++)
                for (int l = 0; l < 6; l++) {
                    if ((k < 3) != (i < 3) || (l < 3) != (j < 3)) continue;
                    s += g->T[3 * (k % 3) + i % 3] * e->M[6 * k + l] * g->T[3 * (l % 3) + j % 3];
                }
            M[6 * i + j] = s;
        }
}
