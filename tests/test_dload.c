/* Dynamic loads: DLOAD combinations of TLOAD1 (tables) and TLOAD2
 * (analytic) on DAREA and static load sets, with delays, against the
 * formulas of the NASTRAN manuals evaluated by hand. A failure means a
 * transient run would be driven by another load than the deck describes. */
#include <math.h>

#include "rflex/model.h"
#include "rflex/solve.h"
#include "testutil.h"

static rf_deck *deck;
static rf_model *model_of(const char *text)
{
    deck = bulk(text);
    assert_clean(deck);
    rf_diags dg;
    rf_diags_init(&dg, 100);
    rf_model *m = NULL;
    int rc = rf_model_build(deck, 0, &dg, &m);
    if (rc) rf_diags_print(&dg, stderr, RF_NOTE);
    assert_int_equal(rc, 0);
    rf_diags_free(&dg);
    return m;
}

static double at(const rf_model *m, const double *p, int32_t grid, int comp)
{
    long g = rf_model_grid(m, grid);
    assert_true(g >= 0);
    return p[m->grids[g].dof + comp - 1];
}

/* round-off of a few operations on O(100) values: 1e-12 */
static void near(double got, double want)
{
    if (!(fabs(got - want) <= 1e-12 * fmax(1.0, fabs(want))))
        fail_msg("got %.17g, expected %.17g", got, want);
}

#define GRIDS "GRID,1\nGRID,2,,1.\n"

/* DLOAD 10 = 2 (3 TLOAD1 1 + 0.5 TLOAD2 2): TLOAD1 1 drives DAREA 5 (40 at
 * grid 1 T2, 7 at grid 2 R3) with a ramp table delayed by the real 0.25;
 * TLOAD2 2 drives the static FORCE set 6 (100 N along x at grid 2) with a
 * half-sine cos(2 pi 2 u - 90 deg) = sin(4 pi u) on [0.1, 0.35], delayed
 * per DOF by DELAY 8 (0.05 at grid 2 T1). */
static void test_dload_combination(void **st)
{
    (void)st;
    rf_model *m = model_of(GRIDS "DAREA,5,1,2,40.,2,6,7.\nFORCE,6,2,,100.,1.,0.,0.\n"
                                 "TABLED1,20\n,0.,0.,1.,10.,ENDT\n"
                                 "TLOAD1,1,5,0.25,,20\nTLOAD2,2,6,8,,0.1,0.35,2.,-90.\n"
                                 "DELAY,8,2,1,0.05\nDLOAD,10,2.,3.,1,0.5,2\n");
    rf_diags dg;
    rf_diags_init(&dg, 100);
    rf_dload d;
    assert_int_equal(rf_dload_build(m, 10, &dg, &d), 0);
    assert_int_equal(d.n, 2);
    double p[12];
    const double ts[5] = {0.0, 0.3, 0.2, 0.5, 0.4};
    for (int q = 0; q < 5; q++) {
        double t = ts[q];
        rf_dload_eval(&d, t, p);
        double ramp = 10.0 * (t - 0.25); /* the table extrapolates below 0 too */
        near(at(m, p, 1, 2), 2 * 3 * 40 * ramp);
        near(at(m, p, 2, 6), 2 * 3 * 7 * ramp);
        double u = t - 0.1 - 0.05, hs = (u >= 0 && u <= 0.25) ? sin(4 * M_PI * u) : 0.0;
        near(at(m, p, 2, 1), 2 * 0.5 * 100 * hs);
        near(at(m, p, 1, 1), 0.0);
    }
    rf_dload_free(&d);
    rf_diags_free(&dg);
    rf_model_destroy(&m);
    rf_deck_destroy(&deck);
}

/* TLOAD2 with growth and decay: u^B e^(C u) cos(2 pi F u + P), selected
 * without a DLOAD; TLOAD1 with a real TID is a constant. */
static void test_tload2_shape_and_constant(void **st)
{
    (void)st;
    rf_model *m = model_of(GRIDS "DAREA,5,2,3,2.\nTLOAD2,3,5,,,0.,4.,0.5,30.\n,-0.7,1.5\n"
                                 "TLOAD1,4,5,,,2.5\n");
    rf_diags dg;
    rf_diags_init(&dg, 100);
    rf_dload d;
    double p[12];
    assert_int_equal(rf_dload_build(m, 3, &dg, &d), 0);
    for (double t = 0.0; t <= 5.0; t += 0.45) {
        rf_dload_eval(&d, t, p);
        double want =
            t <= 4.0 ? 2 * pow(t, 1.5) * exp(-0.7 * t) * cos(M_PI * t + 30 * M_PI / 180) : 0.0;
        near(at(m, p, 2, 3), want);
    }
    rf_dload_free(&d);
    assert_int_equal(rf_dload_build(m, 4, &dg, &d), 0);
    rf_dload_eval(&d, 7.0, p);
    near(at(m, p, 2, 3), 5.0);
    rf_dload_free(&d);
    rf_diags_free(&dg);
    rf_model_destroy(&m);
    rf_deck_destroy(&deck);
}

/* Each error names the card: enforced motion, a missing table, an EXCITEID
 * with nothing behind it, a DLOAD member that is no TLOAD, no set at all. */
static void test_dload_errors(void **st)
{
    (void)st;
    rf_model *m = model_of(GRIDS "DAREA,5,2,3,2.\nTLOAD1,1,5,,DISP,2.\nTLOAD1,2,5,,,99\n"
                                 "TLOAD1,3,77,,,1.\nDLOAD,10,1.,1.,55\n");
    struct {
        int32_t sid;
        const char *msg;
    } cases[] = {
        {1, "t.bdf:4: TLOAD1 1: enforced motion (TYPE field 5) is not supported yet"},
        {2, "t.bdf:5: TLOAD1 2: TABLEDi 99 is not defined"},
        {3, "t.bdf:6: TLOAD1 3: EXCITEID 77 has no DAREA and no static load set"},
        {10, "t.bdf:7: DLOAD 10: load set 55 has no TLOAD1 or TLOAD2"},
        {42, "DLOAD = 42: no DLOAD, TLOAD1 or TLOAD2 with that SID"},
    };
    for (size_t q = 0; q < sizeof cases / sizeof *cases; q++) {
        rf_diags dg;
        rf_diags_init(&dg, 100);
        rf_dload d;
        assert_int_equal(rf_dload_build(m, cases[q].sid, &dg, &d), -1);
        if (!rf_diags_find(&dg, cases[q].msg)) {
            rf_diags_print(&dg, stderr, RF_NOTE);
            fail_msg("expected: %s", cases[q].msg);
        }
        rf_diags_free(&dg);
    }
    rf_model_destroy(&m);
    rf_deck_destroy(&deck);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dload_combination),
        cmocka_unit_test(test_tload2_shape_and_constant),
        cmocka_unit_test(test_dload_errors),
    };
    return cmocka_run_group_tests_name("dload", tests, NULL, NULL);
}
