/* gr1_beam: an independent reference for the GR-1 free-free bending
 * frequencies (SOL 103 of decks/gr1/gr1_c1.bdf .. gr1_c3.bdf).
 *
 *   gr1_beam STRUCTURE_CSV [ELEMENTS_PER_STRIP]      (of fem: 2 .. 12, default 10)
 *
 * Reads the customer's structure table (decks/gr1/data/structure.csv, columns
 * found by name in the header) and solves the bending of the free-free beam
 * x = 0 .. 3.6 m in one plane, strip by strip with piecewise-constant
 *   EI  = EI_steel (C1), EI_composite (C2), EI_composite / 1.7 (C3),
 *   mu  = (m_struct + m_propellant) / L, mass per length [kg/m],
 *   j   = mu r^2 / 4, rotary inertia per length [kg m], r = d/2 = 0.075 m:
 * the mass the decks carry (tools/gr1deck.c: all of it in the strip CONM2s,
 * RHO = 0, no other point mass; the 1.5e-5 kg above 95.25 and 75 kg is the
 * table's own rounding of the strip masses, kept here as it is there).
 * Printed per configuration ("config mass model f1 f2 f3", Hz):
 *   ref   the reference: transfer matrices, exact in each strip (the 4x4
 *         exponential of the Rayleigh beam's first-order system), the roots
 *         of the free-free determinant by bisection (Pestel and Leckie 1963);
 *   fem   a cross-check of ref by another method: ELEMENTS_PER_STRIP Hermite
 *         cubic elements a strip, consistent mass mu l/420 [156 22l 54 -13l ..]
 *         and rotary inertia j/(30 l) [36 3l -36 3l ..] (Przemieniecki 1968,
 *         11.4-11.5), LAPACK dsbgv; fem - ref is 3e-7 at most;
 *   dfem  fem at half the elements against fem, relative: below 3e-7, the
 *         round-off of the fine mesh (its discretisation error, h^4, is about
 *         1e-9 at 5 a strip);
 *   eb    ref without the rotary inertia (Euler-Bernoulli proper);
 *   deck  the decks' own discrete model, built here from its definition (not
 *         rflex code): 72 Euler-Bernoulli elements, one a strip, no distributed
 *         mass; per strip a point mass m at x0 + L/2 rigidly offset from the
 *         strip's first grid, seeing w_i + (L/2) w'_i, with its CONM2 inertia
 *         I22 = m L^2/12 + m r^2/4 on w'_i; the last grid is massless.
 * Then the exact scaling of C3: f(C3) sqrt(1.7) / f(C2) - 1 of ref, zero but
 * for round-off (same mass, EI / 1.7 everywhere): below 1e-13.
 *
 * The model differences between ref and the rflex decks, and their size
 * (C1; C2 and C3 within 0.02 % of the same):
 *  - Shear: none. PBEAM K1 = K2 = 0: the deck's CBEAM has no shear
 *    flexibility, and neither has ref.
 *  - Rotary inertia: the same. The CONM2 I22 = m L^2/12 + m r^2/4 is the
 *    strip's translational mass spread over L (which ref carries as
 *    distributed mass) plus the section's rotary inertia m r^2/4 (ref's j).
 *    Without it (eb) f1, f2, f3 are higher by 0.33 %, 0.72 %, 1.10 %: more
 *    than the tolerance, hence in ref.
 *  - Discretisation: the one difference. One element a strip is exact for
 *    the stiffness, but the lumped mass at the strip centre moves with
 *    w_i + (L/2) w'_i instead of w(x_i + L/2) = that + (L^2/8) w''_i + ...;
 *    with w'' = -k^2 w the kinetic energy comes out high by (kL)^2/4 and f
 *    low by (kL)^2/8. With k = beta_n of the uniform free-free beam
 *    (beta_n 3.6 m = 4.730, 7.853, 10.996) and L = 0.05 m: -0.054 %,
 *    -0.149 %, -0.292 %; the deck model measures -0.047 %, -0.168 %, -0.346 %
 *    (the mass and EI are not uniform: within 1.2 x of the estimate).
 * The tolerance of rflex against ref is twice the estimate, rounded: f1
 * 0.1 %, f2 0.3 %, f3 0.6 % (the measured discretisation error stays under
 * 0.6 x of it). What it still catches: a lost rotary inertia (0.33 to 1.1 %),
 * 1 % of mass or EI (0.5 %, in f1 and f2 at once), a wrong strip mass or EI
 * in the nose or tail. Beyond it, rflex against "deck" (the same discrete
 * model, independently assembled) must agree to round-off, 1e-8 (rflex's
 * own eigensolution and the deck's 11-digit fields): a check of the CBEAM
 * stiffness and the CONM2 offset and inertia themselves.
 * The deck is three-dimensional, I1 = I2: each bending mode comes twice (X-Y
 * and X-Z), and its first axial or torsion mode lies above f3 (mode 13, a
 * single one: 400, 240, 184 Hz for C1, C2, C3): its modes 7, 9 and 11 are f1,
 * f2 and f3 (8, 10, 12 their twins, equal to 1e-12).
 *
 * C11, LAPACKE only, no rflex code: cc -std=c11 -O2 gr1_beam.c -llapacke
 * -llapack -lblas -lm. Errors are "file:line: message" on stderr, exit 1.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#define RADIUS 0.075 /* r = d/2, d = 0.150 m (data README) */
#define MAX_STRIPS 1000
#define MAX_LINE 4096
#define KD 3      /* half-bandwidth of the pencil, 2 DOF a node */
#define NFREQ 3   /* elastic frequencies printed */
#define NRIGID 2  /* rigid-body modes in one plane: translation, rotation */
#define SHIFT 1e4 /* s of the pencil (M, K + s M) [rad^2/s^2] */
#define HS 0.05   /* scale of the w' DOFs: a strip length [m] */
#define PI 3.14159265358979323846

enum { X0, X1, EI_ST, EI_CO, MS_ST, MS_CO, MP, NCOL };
static const char *const COLS[NCOL] = {"x_start_m",
                                       "x_end_m",
                                       "EI_steel_Nm2",
                                       "EI_composite_Nm2",
                                       "mass_struct_steel_kg",
                                       "mass_struct_composite_kg",
                                       "mass_propellant_kg"};

typedef struct table {
    double v[MAX_STRIPS][NCOL]; /* the columns above, strip by strip */
    int n;                      /* strips */
} table;

typedef struct beam {
    int n;                 /* strips */
    double x0[MAX_STRIPS]; /* strip start [m] */
    double L[MAX_STRIPS];  /* strip length [m] */
    double ei[MAX_STRIPS]; /* bending stiffness [N m^2] */
    double m[MAX_STRIPS];  /* strip mass [kg] */
} beam;

/* ---- the table ------------------------------------------------------------ */

/* Split line at commas in place into at most max fields; returns the count. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    for (char *p = line; n < max; p++) {
        f[n++] = p;
        p = strchr(p, ',');
        if (!p) break;
        *p = 0;
    }
    return n;
}

/* Print "file:line: message" on stderr; returns -1. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int
fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s:%d: ", file, line);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return -1;
}

static int read_table(const char *file, table *t)
{
    char line[MAX_LINE], *f[64];
    int pos[NCOL], ln = 1, rc = 0;
    FILE *fp = fopen(file, "r");
    if (!fp) return fail(file, 0, "cannot open: %s", strerror(errno));
    if (!fgets(line, sizeof line, fp)) rc = fail(file, 1, "no header");
    char *head = rc ? NULL : strtok(line, "\r\n");
    if (!rc && !head) rc = fail(file, 1, "empty header");
    int nh = rc ? 0 : split(head, f, 64);
    for (int c = 0; c < NCOL && !rc; c++) {
        pos[c] = -1;
        for (int k = 0; k < nh; k++)
            if (strcmp(f[k], COLS[c]) == 0) pos[c] = k;
        if (pos[c] < 0) rc = fail(file, 1, "no column %s", COLS[c]);
    }
    t->n = 0;
    while (!rc && fgets(line, sizeof line, fp)) {
        ln++;
        char *s = strtok(line, "\r\n");
        if (!s) continue;
        if (t->n == MAX_STRIPS) rc = fail(file, ln, "over %d strips", MAX_STRIPS);
        int nf = rc ? 0 : split(s, f, 64);
        for (int c = 0; c < NCOL && !rc; c++) {
            char *end;
            errno = 0;
            t->v[t->n][c] = pos[c] < nf ? strtod(f[pos[c]], &end) : 0.0;
            if (pos[c] >= nf || end == f[pos[c]] || *end || errno)
                rc = fail(file, ln, "%s: not a number", COLS[c]);
        }
        if (!rc) t->n++;
    }
    if (!rc && t->n == 0) rc = fail(file, ln, "no strips");
    fclose(fp);
    return rc;
}

/* Configuration c (1, 2, 3) of the table: EI and strip mass (data README). */
static int beam_of(const table *t, int c, beam *b, const char *file)
{
    b->n = t->n;
    for (int i = 0; i < t->n; i++) {
        const double *v = t->v[i];
        b->x0[i] = v[X0];
        b->L[i] = v[X1] - v[X0];
        b->ei[i] = c == 1 ? v[EI_ST] : c == 2 ? v[EI_CO] : v[EI_CO] / 1.7;
        b->m[i] = (c == 1 ? v[MS_ST] : v[MS_CO]) + v[MP];
        if (!(b->L[i] > 0) || !(b->ei[i] > 0) || b->m[i] < 0 ||
            (i > 0 && fabs(b->x0[i] - b->x0[i - 1] - b->L[i - 1]) > 1e-9))
            return fail(file, i + 2, "strip not abutting, or L, EI or mass not positive");
    }
    return 0;
}

/* ---- banded pencil ----------------------------------------------------------- */

/* Upper band storage, column major, ldab = KD + 1: A(i,j) at ab[KD + i - j + j (KD+1)]. */
static void band_add(double *ab, int i, int j, double a)
{
    ab[KD + i - j + j * (KD + 1)] += a; /* i <= j <= i + KD: callers pass the upper part */
}

/* Add a 4x4 element matrix e (DOFs w_a, w'_a, w_b, w'_b at node a) with factor s. */
static void band_elem(double *ab, int a, const double e[4][4], double s)
{
    for (int p = 0; p < 4; p++)
        for (int q = p; q < 4; q++)
            band_add(ab, 2 * a + p, 2 * a + q, s * e[p][q]);
}

/* Euler-Bernoulli Hermite element of length l: K = EI/l^3 [12 6l -12 6l; ..]. */
static void k_elem(double l, double e[4][4])
{
    double k[4][4] = {{12, 6 * l, -12, 6 * l},
                      {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                      {-12, -6 * l, 12, -6 * l},
                      {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
    for (int p = 0; p < 4; p++)
        for (int q = 0; q < 4; q++)
            e[p][q] = k[p][q] / (l * l * l);
}

/* Consistent mass per unit mu: l/420 [156 22l 54 -13l; ..] plus rotary inertia
 * per unit mu: rr/(30 l) [36 3l -36 3l; ..], rr = r^2/4 (0 for Euler-Bernoulli). */
static void m_elem(double l, double rr, double e[4][4])
{
    double m[4][4] = {{156, 22 * l, 54, -13 * l},
                      {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                      {54, 13 * l, 156, -22 * l},
                      {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
    double j[4][4] = {{36, 3 * l, -36, 3 * l},
                      {3 * l, 4 * l * l, -3 * l, -l * l},
                      {-36, -3 * l, 36, -3 * l},
                      {3 * l, -l * l, -3 * l, 4 * l * l}};
    for (int p = 0; p < 4; p++)
        for (int q = 0; q < 4; q++)
            e[p][q] = m[p][q] * l / 420.0 + j[p][q] * rr / (30.0 * l);
}

/* The lowest NFREQ elastic frequencies [Hz] of K x = omega^2 M x (banded, n,
 * KD; M positive semi-definite, K + s M positive definite) into f: the pencil
 * M x = mu (K + s M) x, omega^2 = 1/mu - s, by LAPACK dsbgv (split Cholesky of
 * K + s M, Crawford's reduction, tridiagonal QR); its largest mu are the lowest
 * omega^2, and a massless DOF gives mu = 0. The NRIGID largest are the
 * rigid-body modes, omega^2 = 0 but for round-off, which grows with the
 * condition of K, as (elements)^4: 3e-7 of f1 at 10 elements a strip (dfem),
 * 1e-6 of the first elastic root in the rigid ones at 16, where this stops.
 * K and M are overwritten. 0 ok, -1 failed. */
static int pencil_freqs(int n, double *k, double *m, double hs, double *f)
{
    double z, *w = malloc((size_t)n * sizeof *w);
    int rc = -1;
    if (!w) return fprintf(stderr, "gr1_beam: out of memory\n"), -1;
    /* D K D, D M D with D = diag(1, hs, 1, hs, ..): w' scaled to hs w', the same
     * eigenvalues, element matrices of one size */
    for (int j = 0; j < n; j++)
        for (int i = j - KD < 0 ? 0 : j - KD; i <= j; i++) {
            double d = (i % 2 ? hs : 1.0) * (j % 2 ? hs : 1.0);
            k[KD + i - j + j * (KD + 1)] *= d;
            m[KD + i - j + j * (KD + 1)] *= d;
        }
    for (int j = 0; j < n * (KD + 1); j++)
        k[j] += SHIFT * m[j]; /* K + s M, both in the same band storage */
    lapack_int info =
        LAPACKE_dsbgv(LAPACK_COL_MAJOR, 'N', 'U', n, KD, KD, m, KD + 1, k, KD + 1, w, &z, 1);
    if (info) {
        fprintf(stderr, "gr1_beam: dsbgv info %d (n = %d)\n", (int)info, n);
        goto done;
    }
    /* descending mu from w[n-1]; a rigid-body root off zero by e moves the
     * elastic ones by about as much: below 1e-6 of the first */
    for (int q = 0; q < NRIGID; q++)
        if (fabs(1.0 / w[n - 1 - q] - SHIFT) > 1e-6 * (1.0 / w[n - 1 - NRIGID] - SHIFT)) {
            fprintf(stderr, "gr1_beam: rigid-body root %g rad^2/s^2\n", 1.0 / w[n - 1 - q] - SHIFT);
            goto done;
        }
    for (int q = 0; q < NFREQ; q++)
        f[q] = sqrt(1.0 / w[n - 1 - NRIGID - q] - SHIFT) / (2.0 * PI);
    rc = 0;
done:
    free(w);
    return rc;
}

/* The continuum by Hermite elements, sub a strip, consistent mass; rotary
 * inertia mu r^2/4 when rot. The first NFREQ elastic frequencies into f. */
static int solve_continuum(const beam *bm, int sub, int rot, double *f)
{
    int ne = bm->n * sub, n = 2 * (ne + 1), rc = -1;
    double *k = calloc((size_t)n * (KD + 1), sizeof *k);
    double *m = calloc((size_t)n * (KD + 1), sizeof *m);
    if (k && m) {
        for (int i = 0; i < bm->n; i++) {
            double l = bm->L[i] / sub, mu = bm->m[i] / bm->L[i], ke[4][4], me[4][4];
            k_elem(l, ke);
            m_elem(l, rot ? RADIUS * RADIUS / 4.0 : 0.0, me);
            for (int s = 0; s < sub; s++) {
                band_elem(k, i * sub + s, ke, bm->ei[i]);
                band_elem(m, i * sub + s, me, mu);
            }
        }
        rc = pencil_freqs(n, k, m, HS / sub, f);
    } else {
        fprintf(stderr, "gr1_beam: out of memory\n");
    }
    free(k), free(m);
    return rc;
}

/* The decks' discretisation (see the top): one element a strip, lumped offset
 * strip masses; the last grid is massless. */
static int solve_deck(const beam *bm, double *f)
{
    int n = 2 * (bm->n + 1), rc = -1;
    double *k = calloc((size_t)n * (KD + 1), sizeof *k);
    double *m = calloc((size_t)n * (KD + 1), sizeof *m);
    if (k && m) {
        for (int i = 0; i < bm->n; i++) {
            double L = bm->L[i], mi = bm->m[i], h = L / 2.0, ke[4][4];
            double i22 = mi * L * L / 12.0 + mi * RADIUS * RADIUS / 4.0;
            /* w_c = w_i + h w'_i: m [1 h; h h^2] + I22 on w'_i */
            double me[4][4] = {{mi, mi * h, 0, 0}, {mi * h, mi * h * h + i22, 0, 0}};
            k_elem(L, ke);
            band_elem(k, i, ke, bm->ei[i]);
            band_elem(m, i, me, 1.0);
        }
        rc = pencil_freqs(n, k, m, HS, f);
    } else {
        fprintf(stderr, "gr1_beam: out of memory\n");
    }
    free(k), free(m);
    return rc;
}

/* ---- transfer matrices ---------------------------------------------------------- */

/* e = exp(a), 4x4: scaling and squaring of the Taylor series (30 terms on a
 * norm below 1/2: the remainder is below 1e-40). */
static void expm4(const double a[4][4], double e[4][4])
{
    double nrm = 0.0, b[4][4], t[4][4], u[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            nrm = fmax(nrm, fabs(a[i][j]) * 4.0);
    int sq = nrm > 0.5 ? (int)ceil(log2(nrm / 0.5)) : 0;
    double sc = ldexp(1.0, -sq);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            b[i][j] = a[i][j] * sc, t[i][j] = e[i][j] = (i == j);
    for (int n = 1; n <= 30; n++) { /* t = t b / n, e += t */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                u[i][j] = 0.0;
                for (int k = 0; k < 4; k++)
                    u[i][j] += t[i][k] * b[k][j] / n;
            }
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                t[i][j] = u[i][j], e[i][j] += u[i][j];
    }
    for (; sq > 0; sq--) { /* e = e e */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                u[i][j] = 0.0;
                for (int k = 0; k < 4; k++)
                    u[i][j] += e[i][k] * e[k][j];
            }
        memcpy(e, u, sizeof u);
    }
}

/* The frequency determinant of the free-free beam at omega [rad/s]. In each
 * strip (EI, mu, j = mu rr constant; rr = r^2/4, or 0 for Euler-Bernoulli) the
 * Rayleigh beam EI W'''' + j omega^2 W'' - mu omega^2 W = 0 as a first-order
 * system in y = (W, W', M = EI W'', S = EI W''' + j omega^2 W'):
 *   W'' = M / EI,  M' = S - j omega^2 W',  S' = mu omega^2 W,
 * y continuous between strips, M = S = 0 at both free ends (S is the shear
 * force with the rotary inertia's part: both are the natural boundary
 * conditions of the energy). Scaled by the wavenumber k = (mu0 omega^2 /
 * EI0)^(1/4) of the mean beam, z = (W, W'/k, M/(EI0 k^2), S/(EI0 k^3)), so
 * that A L is of order k L per strip. z(L) = T z(0), T = prod exp(A_i L_i),
 * z(0) = (W0, W0', 0, 0): D = T31 T42 - T32 T41 = 0 at a natural frequency (a
 * positive multiple of the determinant in y: the same roots and signs). */
static double tmm_det(const beam *bm, double rr, double omega)
{
    double len = 0.0, ei0 = 0.0, m0 = 0.0, w2 = omega * omega;
    for (int i = 0; i < bm->n; i++)
        len += bm->L[i], ei0 += bm->ei[i] * bm->L[i], m0 += bm->m[i];
    ei0 /= len, m0 /= len;
    double k = sqrt(sqrt(m0 * w2 / ei0)), t[4][4], e[4][4], u[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            t[i][j] = (i == j);
    for (int i = 0; i < bm->n; i++) {
        double mu = bm->m[i] / bm->L[i], L = bm->L[i];
        /* dz/dx = A z: z1' = k z2, z2' = k (EI0/EI) z3,
         * z3' = k z4 - (j w^2 / (EI0 k)) z2, z4' = (mu w^2 / (EI0 k^3)) z1 */
        double a[4][4] = {{0, k * L, 0, 0},
                          {0, 0, k * L * ei0 / bm->ei[i], 0},
                          {0, -mu * rr * w2 / (ei0 * k) * L, 0, k * L},
                          {mu * w2 / (ei0 * k * k * k) * L, 0, 0, 0}};
        expm4(a, e);
        for (int p = 0; p < 4; p++) /* t = e t */
            for (int q = 0; q < 4; q++) {
                u[p][q] = 0.0;
                for (int r = 0; r < 4; r++)
                    u[p][q] += e[p][r] * t[r][q];
            }
        memcpy(t, u, sizeof u);
    }
    return t[2][0] * t[3][1] - t[2][1] * t[3][0];
}

/* The first NFREQ roots of tmm_det above 0 (the rigid-body double root) into
 * f [Hz]: a scan in steps of 0.25 Hz from 0.25 Hz, then bisection to round-off. */
static int solve_tmm(const beam *bm, double rr, double *f)
{
    int q = 0;
    double lo = 0.25, dlo = tmm_det(bm, rr, 2.0 * PI * lo);
    for (double hi = 0.5; q < NFREQ && hi < 1e4; hi += 0.25) {
        double dhi = tmm_det(bm, rr, 2.0 * PI * hi);
        if ((dlo < 0) != (dhi < 0)) {
            double a = lo, b = hi, da = dlo;
            for (int it = 0; it < 200 && b - a > 4e-16 * b; it++) {
                double c = 0.5 * (a + b), dc = tmm_det(bm, rr, 2.0 * PI * c);
                if ((dc < 0) == (da < 0))
                    a = c, da = dc;
                else
                    b = c;
            }
            f[q++] = 0.5 * (a + b);
        }
        lo = hi, dlo = dhi;
    }
    if (q < NFREQ) return fprintf(stderr, "gr1_beam: %d roots below 10 kHz\n", q), -1;
    return 0;
}

/* ---- main ------------------------------------------------------------------------ */

static void row(const char *cfg, double mass, const char *what, const double *f)
{
    printf("%s %.10g %-4s", cfg, mass, what);
    for (int q = 0; q < NFREQ; q++)
        printf(" %.12e", f[q]);
    printf("\n");
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: gr1_beam STRUCTURE_CSV [ELEMENTS_PER_STRIP]\n");
        return 1;
    }
    int sub = argc == 3 ? atoi(argv[2]) : 10;
    if (sub < 2 || sub > 12) /* above 12, round-off (pencil_freqs) */
        return fprintf(stderr, "gr1_beam: elements a strip: 2 .. 12\n"), 1;
    static table t;
    static beam b;
    if (read_table(argv[1], &t)) return 1;
    printf("# GR-1 free-free bending frequencies [Hz] from %s (%d strips)\n", argv[1], t.n);
    printf("# config mass_kg model f1 f2 f3\n"
           "#  ref:  transfer matrices, rotary inertia m r^2/4 (the reference)\n"
           "#  fem:  %d Hermite elements a strip, consistent mass and rotary inertia\n"
           "#  dfem: fem at %d a strip minus fem, relative (discretisation and round-off)\n"
           "#  eb:   transfer matrices without rotary inertia (Euler-Bernoulli)\n"
           "#  deck: the decks' 72 elements and lumped offset CONM2s\n",
           sub, sub / 2);
    double ref[4][NFREQ], rr = RADIUS * RADIUS / 4.0;
    for (int c = 1; c <= 3; c++) {
        double fem[NFREQ], half[NFREQ], eb[NFREQ], dk[NFREQ], conv[NFREQ], mass = 0.0;
        char name[4];
        snprintf(name, sizeof name, "C%d", c);
        if (beam_of(&t, c, &b, argv[1])) return 1;
        for (int i = 0; i < b.n; i++)
            mass += b.m[i];
        if (solve_tmm(&b, rr, ref[c]) || solve_continuum(&b, sub, 1, fem) ||
            solve_continuum(&b, sub / 2, 1, half) || solve_tmm(&b, 0.0, eb) || solve_deck(&b, dk))
            return 1;
        for (int q = 0; q < NFREQ; q++)
            conv[q] = (half[q] - fem[q]) / fem[q];
        row(name, mass, "ref", ref[c]);
        row(name, mass, "fem", fem);
        row(name, mass, "dfem", conv);
        row(name, mass, "eb", eb);
        row(name, mass, "deck", dk);
    }
    /* f(C3) sqrt(1.7) / f(C2) - 1: zero but for round-off */
    double sc[NFREQ];
    for (int q = 0; q < NFREQ; q++)
        sc[q] = ref[3][q] * sqrt(1.7) / ref[2][q] - 1.0;
    row("C3/C2", 0.0, "scal", sc);
    return 0;
}
