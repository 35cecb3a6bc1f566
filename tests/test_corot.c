/* The corotational beam against independent facts: rotations (exp and log
 * inverse to each other, up to pi), zero force under rigid motions of any
 * size, the linear element for small displacements, and a tangent equal to
 * the central-difference derivative of the forces, spins applied on the
 * rotation group. A failure means Newton would converge slowly or to a
 * wrong state, or that a rigid rotation would strain the structure. */
#include <math.h>

#include "rflex/elem.h"
#include "rflex/model.h"
#include "testutil.h"

/* a skew beam, Timoshenko, with offsets on beam 2 and a rod */
static const char *deck_text = "GRID,1,,0.1,-0.2,0.3\nGRID,2,,0.7,0.6,0.5\n"
                               "MAT1,1,2.E11,8.E10,,7800.\n"
                               "PBEAM,1,1,1.E-3,2.E-7,3.E-7,,4.E-7\n,\n,0.7,0.6\n"
                               "CBEAM,1,1,1,2,0.,0.,1.\n"
                               "CBEAM,2,1,1,2,0.3,-1.,0.2\n,,,0.01,0.02,-0.03,-0.02,0.01,0.04\n"
                               "PROD,3,1,2.E-4,5.E-8\nCROD,3,3,1,2\n";

static void test_exp_log(void **state)
{
    (void)state;
    const double cases[][3] = {{0, 0, 0},     {1e-9, -2e-9, 3e-9}, {0.3, -0.2, 0.1},
                               {1.5, 2., -1}, {0, 0, 3.14159},     {2.2, -1.1, 1.7}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        double R[9], th[3], RtR[9];
        rf_rot_exp(cases[c], R);
        for (int i = 0; i < 3; i++) /* orthogonal to round-off */
            for (int j = 0; j < 3; j++) {
                RtR[3 * i + j] = 0;
                for (int k = 0; k < 3; k++)
                    RtR[3 * i + j] += R[3 * k + i] * R[3 * k + j];
                assert_true(fabs(RtR[3 * i + j] - (i == j)) < 1e-14);
            }
        rf_rot_log(R, th);
        double n =
            sqrt(cases[c][0] * cases[c][0] + cases[c][1] * cases[c][1] + cases[c][2] * cases[c][2]);
        /* norm <= pi: the log recovers the vector (near pi to 1e-8: sin(t) ~ 2.7e-6
           there amplifies round-off) */
        for (int k = 0; k < 3; k++)
            assert_true(fabs(th[k] - cases[c][k]) < (n > 3.1 ? 1e-8 : 1e-13));
    }
    /* T^-1 against the derivative of log(exp(S(h e_k)) R) */
    const double th0[3] = {0.7, -1.1, 0.4};
    double R[9], T[9];
    rf_rot_exp(th0, R);
    rf_rot_tinv(th0, T);
    for (int k = 0; k < 3; k++) {
        double w[3] = {0}, E[9], Rp[9], tp[3], tm[3], h = 1e-6;
        for (int s = 0; s < 2; s++) {
            w[k] = s ? -h : h;
            rf_rot_exp(w, E);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    Rp[3 * i + j] = 0;
                    for (int q = 0; q < 3; q++)
                        Rp[3 * i + j] += E[3 * i + q] * R[3 * q + j];
                }
            rf_rot_log(Rp, s ? tm : tp);
        }
        /* central difference: truncation h^2 ~ 1e-12, round-off 1e-16 / h ~ 1e-10 */
        for (int i = 0; i < 3; i++)
            assert_true(fabs((tp[i] - tm[i]) / (2 * h) - T[3 * i + k]) < 1e-8);
    }
}

/* Each side of the series' switch (|theta| = 0.03) the exponential equals
 * Rodrigues' closed form and the logarithm returns the vector: to 4e-16, a
 * few units of round-off on entries of size 1, which the logarithm carries as
 * an absolute error (the series' own truncation is
 * below 1e-16 there). */
static void test_exp_log_series(void **state)
{
    (void)state;
    const double e[3] = {0.48, -0.64, 0.6}; /* a unit axis */
    const double ts[] = {1e-6, 1e-3, 0.0299, 0.03, 0.0301, 0.05, 0.2};
    for (size_t c = 0; c < sizeof ts / sizeof *ts; c++) {
        double t = ts[c], th[3] = {t * e[0], t * e[1], t * e[2]}, R[9], back[3];
        rf_rot_exp(th, R);
        double sn = sin(t), cs = 1.0 - cos(t);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double S = i == j ? 0.0 : (3 + j - i) % 3 == 1 ? -e[3 - i - j] : e[3 - i - j];
                double ref = (i == j) + sn * S + cs * (e[i] * e[j] - (i == j));
                assert_true(fabs(R[3 * i + j] - ref) < 4e-16);
            }
        rf_rot_log(R, back);
        for (int k = 0; k < 3; k++)
            assert_true(fabs(back[k] - th[k]) < 4e-16);
    }
}

/* Rotation by exp(S(w)) of a rotation matrix */
static void spin(const double w[3], const double R[9], double out[9])
{
    double E[9];
    rf_rot_exp(w, E);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            out[3 * i + j] = 0;
            for (int q = 0; q < 3; q++)
                out[3 * i + j] += E[3 * i + q] * R[3 * q + j];
        }
}

typedef struct cfg {
    double x[2][3], R[2][9];
} cfg;

/* the reference, rigidly moved by rotation Q about the origin and shifted by s,
 * plus a deformation (dx per end, rotation vector dth per end) */
static void place(const rf_model *m, const rf_corot *c, const double Q[9], const double s[3],
                  const double dx[2][3], const double dth[2][3], cfg *o)
{
    for (int e = 0; e < 2; e++) {
        const double *X = m->grids[e ? c->gb : c->ga].x;
        for (int i = 0; i < 3; i++)
            o->x[e][i] =
                Q[3 * i] * X[0] + Q[3 * i + 1] * X[1] + Q[3 * i + 2] * X[2] + s[i] + dx[e][i];
        spin(dth[e], Q, o->R[e]);
    }
}

static void test_rigid_and_linear(void **state)
{
    (void)state;
    rf_deck *d;
    rf_model *m = bulk_model(deck_text, &d);
    for (int el = 0; el < 3; el++) {
        rf_corot c;
        if (el < 2)
            assert_int_equal(rf_corot_beam(m, &m->beams[el], &c), 0);
        else
            assert_int_equal(rf_corot_rod(m, &m->rods[0], &c), 0);
        double Klin[144], Mlin[144];
        if (el < 2)
            rf_beam_matrices(m, &m->beams[el], Klin, Mlin);
        else
            rf_rod_matrices(m, &m->rods[0], Klin, Mlin);
        double kmax = 0;
        for (int i = 0; i < 144; i++)
            kmax = fmax(kmax, fabs(Klin[i]));
        /* rigid motion: a 2.9 rad turn and a 1 km shift leave no force */
        const double ax[3] = {1.7, -2.1, 0.9}, s[3] = {1000., -300., 20.}, zero[2][3] = {{0}};
        double Q[9], f[12], K[144];
        rf_rot_exp(ax, Q);
        cfg g;
        place(m, &c, Q, s, zero, zero, &g);
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, K, NULL), 0);
        for (int i = 0; i < 12; i++) /* round-off of positions ~1e3 * 1e-16 against k ~ kmax */
            assert_true(fabs(f[i]) < 1e-9 * kmax);
        /* at the reference the tangent is the linear stiffness */
        const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, o[3] = {0};
        place(m, &c, I, o, zero, zero, &g);
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, K, NULL), 0);
        for (int i = 0; i < 144; i++)
            assert_true(fabs(K[i] - Klin[i]) < 1e-9 * kmax);
        /* small displacements: f = K u to second order (u ~ 1e-7 of the length) */
        const double dx[2][3] = {{2e-8, -1e-8, 3e-8}, {-1e-8, 4e-8, 1e-8}},
                     dth[2][3] = {{3e-8, 1e-8, -2e-8}, {-2e-8, 2e-8, 5e-8}};
        place(m, &c, I, o, dx, dth, &g);
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, NULL, NULL), 0);
        double u[12];
        for (int e = 0; e < 2; e++)
            for (int i = 0; i < 3; i++)
                u[6 * e + i] = dx[e][i], u[6 * e + 3 + i] = dth[e][i];
        for (int i = 0; i < 12; i++) {
            double ku = 0;
            for (int j = 0; j < 12; j++)
                ku += Klin[12 * i + j] * u[j];
            assert_true(fabs(f[i] - ku) < 1e-6 * kmax * 5e-8);
        }
    }
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
}

/* d f / d (dx, dw) by central differences at a strained, turned state */
static void test_tangent(void **state)
{
    (void)state;
    rf_deck *d;
    rf_model *m = bulk_model(deck_text, &d);
    for (int el = 0; el < 3; el++) {
        rf_corot c;
        if (el < 2)
            rf_corot_beam(m, &m->beams[el], &c);
        else
            rf_corot_rod(m, &m->rods[0], &c);
        /* a rigid turn of 2 rad plus deformations of a few percent of the length,
           end rotations of 0.2 rad: strained well beyond a real structure */
        const double ax[3] = {0.4, 1.5, -1.1}, s[3] = {3., 2., 1.};
        const double dx[2][3] = {{0.01, -0.02, 0.015}, {-0.01, 0.03, 0.02}},
                     dth[2][3] = {{0.2, -0.1, 0.15}, {-0.1, 0.2, 0.05}};
        double Q[9], f[12], K[144];
        rf_rot_exp(ax, Q);
        cfg g;
        place(m, &c, Q, s, dx, dth, &g);
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, K, NULL), 0);
        double kmax = 0;
        for (int i = 0; i < 144; i++)
            kmax = fmax(kmax, fabs(K[i]));
        double fmax_ = 0;
        for (int i = 0; i < 12; i++)
            fmax_ = fmax(fmax_, fabs(f[i]));
        double h = 1e-6, err = 0;
        for (int k = 0; k < 12; k++) {
            double fp[12], fm[12];
            for (int sg = 0; sg < 2; sg++) {
                cfg p = g;
                int e = k / 6, comp = k % 6;
                double w[3] = {0};
                if (comp < 3)
                    p.x[e][comp] += sg ? -h : h;
                else {
                    w[comp - 3] = sg ? -h : h;
                    spin(w, g.R[e], p.R[e]);
                }
                assert_int_equal(
                    rf_corot_eval(&c, p.x[0], p.R[0], p.x[1], p.R[1], sg ? fm : fp, NULL, NULL), 0);
            }
            for (int i = 0; i < 12; i++)
                err = fmax(err, fabs((fp[i] - fm[i]) / (2 * h) - K[12 * i + k]));
        }
        /* Central differences: truncation ~ h^2 |f'''| and round-off ~ 1e-16 |K| / h
           ~ 1e-10 |K|. The geometric terms are of the size of the forces over the
           length (|f| / l0, some 1e-2 |K| here), so the error is measured on that
           scale: 1e-8 of it is 100x above what this element shows, and leaving out
           its smallest term (the torque turning the frame's twist) shows 2e-6. */
        double gscale = fmax_ / c.l0;
        if (getenv("RF_VERBOSE"))
            fprintf(stderr, "element %d: tangent error %.3g, |K| %.3g, |f|/l %.3g\n", el, err, kmax,
                    gscale);
        if (err >= 1e-8 * gscale + 3e-10 * kmax)
            fail_msg("element %d: tangent error %g against |f|/l %g", el, err, gscale);
    }
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
}

/* The damping force c T^T E K12 E^T T v (rf_corot_damp), which works through
 * the seven deformation rates, equals its own matrix Cd, built from the
 * 12x12 K12, times v (to round-off: 1e-12 of the largest term), in a turned
 * and strained configuration; unstrained, a rigid motion of the element (v =
 * translation + w x r) is not damped. Beams with and without offsets, and the
 * rod. */
static void test_damping(void **state)
{
    (void)state;
    rf_deck *d;
    rf_model *m = bulk_model(deck_text, &d);
    for (int el = 0; el < 3; el++) {
        rf_corot c;
        if (el < 2)
            rf_corot_beam(m, &m->beams[el], &c);
        else
            rf_corot_rod(m, &m->rods[0], &c);
        const double ax[3] = {0.4, 1.5, -1.1}, s[3] = {3., 2., 1.};
        const double dx[2][3] = {{0.01, -0.02, 0.015}, {-0.01, 0.03, 0.02}},
                     dth[2][3] = {{0.2, -0.1, 0.15}, {-0.1, 0.2, 0.05}};
        double Q[9], f[12];
        rf_rot_exp(ax, Q);
        cfg g;
        place(m, &c, Q, s, dx, dth, &g);
        rf_corot_local loc;
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, NULL, &loc), 0);
        const double v[12] = {0.3, -1.2, 0.7, 2.0, -0.5, 1.1, -0.4, 0.9, 1.3, -1.7, 0.6, 0.2};
        double fd[12], Cd[144], big = 0, err = 0;
        rf_corot_damp(&c, &loc, v, 1e-3, fd, Cd);
        for (int i = 0; i < 12; i++) {
            double cv = 0;
            for (int j = 0; j < 12; j++) {
                cv += Cd[12 * i + j] * v[j];
                big = fmax(big, fabs(Cd[12 * i + j] * v[j]));
            }
            err = fmax(err, fabs(cv - fd[i]));
        }
        if (err > 1e-12 * big) fail_msg("element %d: C v - fd = %g against %g", el, err, big);
        /* unstrained (turned and shifted only), a rigid motion, translation t and
           spin w, grid velocities t + w x (x - x_a), is not damped; strained, it
           is, by a fraction of the order of the strain (K12 is the element at l0) */
        const double zero[2][3] = {{0}};
        place(m, &c, Q, s, zero, zero, &g);
        assert_int_equal(rf_corot_eval(&c, g.x[0], g.R[0], g.x[1], g.R[1], f, NULL, &loc), 0);
        const double t[3] = {1.0, -2.0, 0.5}, w[3] = {0.3, 0.8, -0.6};
        double vr[12];
        for (int e = 0; e < 2; e++) {
            double r[3], wr[3];
            for (int i = 0; i < 3; i++)
                r[i] = g.x[e][i] - g.x[0][i];
            wr[0] = w[1] * r[2] - w[2] * r[1], wr[1] = w[2] * r[0] - w[0] * r[2],
            wr[2] = w[0] * r[1] - w[1] * r[0];
            for (int i = 0; i < 3; i++)
                vr[6 * e + i] = t[i] + wr[i], vr[6 * e + 3 + i] = w[i];
        }
        rf_corot_damp(&c, &loc, vr, 1e-3, fd, NULL);
        for (int i = 0; i < 12; i++)
            if (fabs(fd[i]) > 1e-12 * big) fail_msg("element %d: rigid motion damped", el);
    }
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exp_log),          cmocka_unit_test(test_exp_log_series),
        cmocka_unit_test(test_rigid_and_linear), cmocka_unit_test(test_tangent),
        cmocka_unit_test(test_damping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
