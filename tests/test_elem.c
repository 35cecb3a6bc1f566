/* Element matrices in any orientation: symmetric stiffness and mass, zero
 * force under the six rigid-body motions (offsets and pin flags included),
 * and the rigid-body mass equal to the element's mass. A failure means an
 * element would create or lose momentum or strain energy out of nothing. */
#include <math.h>

#include "rflex/elem.h"
#include "rflex/model.h"
#include "testutil.h"

/* Rigid motion k about the origin at the two grids of an element, in CD. */
static void rigid12(const rf_model *m, int32_t ga, int32_t gb, int k, double r[12])
{
    for (int end = 0; end < 2; end++) {
        const rf_grid *g = &m->grids[end ? gb : ga];
        double ub[6] = {0};
        if (k < 3)
            ub[k] = 1;
        else {
            double w[3] = {0};
            w[k - 3] = 1;
            ub[0] = w[1] * g->x[2] - w[2] * g->x[1];
            ub[1] = w[2] * g->x[0] - w[0] * g->x[2];
            ub[2] = w[0] * g->x[1] - w[1] * g->x[0];
            ub[k] = 1;
        }
        for (int i = 0; i < 3; i++) {
            r[6 * end + i] = g->T[i] * ub[0] + g->T[3 + i] * ub[1] + g->T[6 + i] * ub[2];
            r[6 * end + 3 + i] = g->T[i] * ub[3] + g->T[3 + i] * ub[4] + g->T[6 + i] * ub[5];
        }
    }
}

static void check_element(const rf_model *m, const double K[144], const double M[144], int32_t ga,
                          int32_t gb, double mass)
{
    double kmax = 0, mmax = 0;
    for (int i = 0; i < 144; i++)
        kmax = fmax(kmax, fabs(K[i])), mmax = fmax(mmax, fabs(M[i]));
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            /* symmetric to round-off of the congruence */
            assert_true(fabs(K[12 * i + j] - K[12 * j + i]) <= 1e-12 * kmax);
            assert_true(fabs(M[12 * i + j] - M[12 * j + i]) <= 1e-12 * (mmax + 1e-300));
        }
    for (int k = 0; k < 6; k++) {
        double r[12], f = 0;
        rigid12(m, ga, gb, k, r);
        for (int i = 0; i < 12; i++) {
            double s = 0;
            for (int j = 0; j < 12; j++)
                s += K[12 * i + j] * r[j];
            f = fmax(f, fabs(s));
        }
        /* no force from a rigid motion: relative to the stiffness scale times the
           motion's size (lever arms up to ~3 here) */
        if (f > 1e-9 * kmax * 3)
            fail_msg("rigid motion %d gives a force %.3e (scale %.3e)", k, f, kmax);
        if (k < 3 && mass > 0) {
            /* a rigid translation carries the element's whole mass: r^T M r = m */
            double e = 0;
            for (int i = 0; i < 12; i++)
                for (int j = 0; j < 12; j++)
                    e += r[i] * M[12 * i + j] * r[j];
            assert_true(fabs(e - mass) <= 1e-12 * mass);
        }
    }
}

/* A skewed beam with offsets, a vector in a rotated CD, Timoshenko shear,
 * coupled mass; then the same with pin flags; a rod; lumped mass. */
static void test_beam_rigid_body(void **st)
{
    (void)st;
    const char *text =
        "CORD2R,5,,0.,0.,0.,0.3,0.4,1.,\n,1.,0.2,0.1\nGRID,1,,0.1,-0.2,0.3,5\n"
        "GRID,2,,1.3,0.7,-0.4\nMAT1,1,2.E11,8.E10,,7800.\n"
        "PBEAM,1,1,1.E-3,2.E-7,3.E-7,,4.E-7,0.5\n,\n,0.7,0.6\n"
        "CBEAM,1,1,1,2,0.,0.,1.\n,,,0.01,0.02,-0.03,-0.02,0.01,0.04\n"
        "CBEAM,2,1,1,2,0.,0.,1.\n,6,45,0.01,0.02,-0.03,-0.02,0.01,0.04\n"
        "CROD,3,3,1,2\nPROD,3,1,2.E-4,1.E-8,,0.2\nPARAM,COUPMASS,1\n"
        /* a tapered beam: A and I grow 3x, the mass per length with them */
        "PBEAM,4,1,1.E-3,2.E-7,3.E-7,,4.E-7,0.5\n,YES,1.,3.E-3,6.E-7,9.E-7,,1.2E-6,0.5\n"
        ",,,,,,,,\n,0.7,0.6\nCBEAM,4,4,1,2,0.,0.,1.\n,,,0.01,0.02,-0.03,-0.02,0.01,0.04\n";
    rf_deck *d;
    rf_model *m = bulk_model(text, &d);
    double K[144], M[144];
    for (size_t j = 0; j < m->nbeams; j++) {
        const rf_beam *e = &m->beams[j];
        rf_beam_matrices(m, e, K, M);
        double R[9], L = rf_beam_frame(m, e, R), mass = e->m * L;
        if (e->nst > 1) { /* linear m(x): the mean of the end values */
            const double *a = m->stations + e->st * RF_STATION_N, *b = a + RF_STATION_N;
            mass = 0.5 * (a[5] + b[5]) * L;
        }
        check_element(m, K, M, e->ga, e->gb, mass);
    }
    rf_rod_matrices(m, &m->rods[0], K, M);
    const rf_grid *a = &m->grids[m->rods[0].ga], *b = &m->grids[m->rods[0].gb];
    double L =
        sqrt(pow(b->x[0] - a->x[0], 2) + pow(b->x[1] - a->x[1], 2) + pow(b->x[2] - a->x[2], 2));
    check_element(m, K, M, m->rods[0].ga, m->rods[0].gb, m->rods[0].m * L);
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
}

/* CONM2 with an offset in a rotated system: its 6x6 matrix is symmetric and
 * positive semi-definite, with the mass on every translation. */
static void test_conm2_matrix(void **st)
{
    (void)st;
    const char *text = "CORD2R,5,,0.,0.,0.,0.3,0.4,1.,\n,1.,0.2,0.1\nGRID,1,,0.1,-0.2,0.3,5\n"
                       "CONM2,1,1,5,2.,0.1,0.2,0.3\n,0.5,0.01,0.6,0.02,0.03,0.7\n";
    rf_deck *d;
    rf_model *m = bulk_model(text, &d);
    double M[36];
    rf_conm_matrix(m, &m->conms[0], M);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            assert_true(fabs(M[6 * i + j] - M[6 * j + i]) < 1e-14);
    /* translation along any direction d in CD: d^T M d = m |d|^2 */
    double dvec[3] = {0.3, -0.5, 0.8}, e = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            e += dvec[i] * M[6 * i + j] * dvec[j];
    assert_true(fabs(e - 2.0 * (0.09 + 0.25 + 0.64)) < 1e-13);
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
}

/* An unsymmetric section is a principal-axis section turned about the beam
 * axis. With (cos, sin) = (0.6, 0.8) the principal moments (5, 1) e-7 in the
 * element frame of v = (0, 1, 0) are I1 = c^2 5 + s^2 1 = 2.44, I2 = 3.56,
 * I12 = c s (5 - 1) = 1.92 (I12 = int y z dA). So a beam with those and
 * v = (0, 1, 0) is the same body as one with I1 = 5, I2 = 1, I12 = 0 and
 * v = (0, 0.6, 0.8): their global stiffness must agree, prismatic and
 * tapered (end B three times end A, properties linear between). Shear
 * factors K1 = K2 keep the shear compliance isotropic, so it turns too. The
 * two computations differ only in round-off: 1e-11 of the largest term. */
static void test_beam_unsymmetric_section(void **st)
{
    (void)st;
    const char *text =
        "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nMAT1,1,7.E10,2.6E10,,2700.\n"
        "PBEAM,1,1,4.E-4,2.44E-7,3.56E-7,1.92E-7,4.E-7\n,\n,0.8,0.8\n"
        "PBEAM,2,1,4.E-4,5.E-7,1.E-7,,4.E-7\n,\n,0.8,0.8\n"
        "PBEAM,3,1,4.E-4,2.44E-7,3.56E-7,1.92E-7,4.E-7\n"
        ",YES,1.,1.2E-3,7.32E-7,10.68E-7,5.76E-7,1.2E-6\n,\n,0.8,0.8\n"
        "PBEAM,4,1,4.E-4,5.E-7,1.E-7,,4.E-7\n,YES,1.,1.2E-3,15.E-7,3.E-7,,1.2E-6\n,\n,0.8,0.8\n"
        "CBEAM,1,1,1,2,0.,1.,0.\nCBEAM,2,2,1,2,0.,0.6,0.8\n"
        "CBEAM,3,3,1,2,0.,1.,0.\nCBEAM,4,4,1,2,0.,0.6,0.8\n";
    rf_deck *d;
    rf_model *m = bulk_model(text, &d);
    assert_int_equal(m->nbeams, 4);
    for (int pair = 0; pair < 2; pair++) {
        double K1[144], K2[144], M1[144], M2[144], big = 0, diff = 0;
        rf_beam_matrices(m, &m->beams[2 * pair], K1, M1);
        rf_beam_matrices(m, &m->beams[2 * pair + 1], K2, M2);
        for (int i = 0; i < 144; i++) {
            big = fmax(big, fabs(K2[i]));
            diff = fmax(diff, fabs(K1[i] - K2[i]));
        }
        assert_true(diff <= 1e-11 * big);
        check_element(m, K1, M1, m->beams[2 * pair].ga, m->beams[2 * pair].gb,
                      rf_beam_frame(m, &m->beams[2 * pair], (double[9]){0}) *
                          (pair ? 0.5 * (4.E-4 + 1.2E-3) : 4.E-4) * 2700.0);
    }
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
    /* a tapered beam without stiffness in plane 2 (I2 = 0) is said, at its CBEAM */
    d = bulk("GRID,1\nGRID,2,,2.\nMAT1,1,2.E11,8.E10\nPBEAM,3,1,4.E-4,2.E-7,0.,,4.E-7\n"
             ",YES,1.,1.2E-3,1.E-7,0.,,1.2E-6\nCBEAM,3,3,1,2,0.,1.,0.\n");
    rf_diags dg;
    rf_diags_init(&dg, 100);
    m = NULL;
    assert_true(rf_model_build(d, 0, &dg, &m) < 0);
    assert_non_null(rf_diags_find(&dg, "CBEAM 3: I1 I2 must exceed I12^2 at station X/XB = 0"));
    rf_model_destroy(&m);
    rf_diags_free(&dg);
    rf_deck_destroy(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_beam_rigid_body),
        cmocka_unit_test(test_conm2_matrix),
        cmocka_unit_test(test_beam_unsymmetric_section),
    };
    return cmocka_run_group_tests_name("elem", tests, NULL, NULL);
}
