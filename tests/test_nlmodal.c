/* SOL 129 in a floating frame (PARAM,RFMODAL) against conservation laws and
 * against the direct path on the same decks:
 * - a free-free beam under a follower end thrust: the centre of mass moves as
 *   T t^2 / (2 M) and, once the axial vibration has been damped, the axial
 *   force is N(x) = T (mass ahead of x) / M (the thrust's static shape
 *   carries it exactly, with few modes);
 * - the same beam with a lateral load as well, against the direct path with
 *   every DOF: with every elastic mode the two are the same linear system
 *   plus the axial force's chord stiffness, which the corotational beams
 *   carry too;
 * - a beam tumbling end over end, undamped: the trapezoidal rule's energy
 *   error stays of order (w dt)^2, as in the direct path;
 * - the errors: without LGDISP, with MPCs, located at the PARAM. */
#include <math.h>

#include "rflex/elem.h"
#include "rflex/model.h"
#include "rflex/solve.h"
#include "testutil.h"

typedef struct hist {
    size_t n, cap, ndof;
    double *t, *u;
    rf_nlstep first, last;
    size_t nlog;
    double emax; /* largest |E - E0| / E0 of kinetic + strain - work + damping */
} hist;

static int keep(void *vc, const rf_tstate *s)
{
    hist *h = vc;
    if (h->n == h->cap) {
        h->cap = h->cap ? 2 * h->cap : 64;
        h->t = realloc(h->t, h->cap * sizeof *h->t);
        h->u = realloc(h->u, h->cap * h->ndof * sizeof *h->u);
    }
    h->t[h->n] = s->t;
    memcpy(h->u + h->n * h->ndof, s->u, h->ndof * sizeof *s->u);
    h->n++;
    return 0;
}

static void logstep(void *vc, const rf_nlstep *s)
{
    hist *h = vc;
    if (!h->nlog++) h->first = *s;
    h->last = *s;
    double e0 = h->first.ekin + h->first.estrain - h->first.wext + h->first.wdamp;
    double e = s->ekin + s->estrain - s->wext + s->wdamp;
    if (e0 != 0) h->emax = fmax(h->emax, fabs(e - e0) / fabs(e0));
}

/* Run the deck's first subcase with the trapezoidal rule; rf_sol129's status,
 * its messages in dg. */
static int run(const char *text, hist *h, rf_diags *dg)
{
    rf_deck *d = whole(text);
    rf_model *m = model_ok(d, dg);
    memset(h, 0, sizeof *h);
    h->ndof = m->ndof;
    rf_hht newmark;
    rf_hht_of(0.0, &newmark);
    int rc = rf_sol129(m, &d->cc.sub[0], &newmark, NULL, dg, keep, h, logstep, h);
    rf_model_destroy(&m);
    rf_deck_destroy(&d);
    return rc;
}

static void hist_free(hist *h)
{
    free(h->t), free(h->u);
}

/* n CBEAMs along x from x0 over L (27 kg/m), as in test_sol129.c */
static void beam_cards(char *b, size_t cap, int n, double x0, double L)
{
    size_t k = strlen(b);
    k += (size_t)snprintf(b + k, cap - k,
                          "MAT1,1,7.E10,2.7E10,,2700.\nPBEAM,1,1,0.01,1.E-5,1.E-5,,2.E-5\n");
    for (int i = 0; i <= n; i++)
        k += (size_t)snprintf(b + k, cap - k, "GRID,%d,,%#.17g,0.,0.\n", i + 1, x0 + L * i / n);
    for (int i = 0; i < n; i++)
        k += (size_t)snprintf(b + k, cap - k, "CBEAM,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1, i + 2);
}

static void test_modal_thrust(void **state)
{
    (void)state;
    static char deck[8192];
    const double T = 1000.0, M = 270.0, L = 10.0;
    /* four elastic modes: the lowest are bending, so the axial response is the
       thrust's static shape alone */
    snprintf(deck, sizeof deck,
             "SOL 129\nCEND\nTSTEPNL = 1\nDLOAD = 1\nBEGIN BULK\nPARAM,LGDISP,1\n"
             "PARAM,RFMODAL,4\nPARAM,G,0.2\nPARAM,W3,1600.\n"
             "TSTEPNL,1,400,5.-4,400,,,,,\n,1.-8,1.-8,1.-12\n"
             "FORCE1,5,1,%.1f,1,2\nTLOAD1,1,5,,,7\nTABLED1,7\n,0.,1.,10.,1.,ENDT\n",
             T);
    beam_cards(deck, sizeof deck, 10, 0.0, L);
    strcat(deck, "ENDDATA\n");
    hist h;
    rf_diags dg;
    rf_diags_init(&dg, 100);
    int rc = run(deck, &h, &dg);
    if (rc) rf_diags_print(&dg, stderr, RF_NOTE);
    assert_int_equal(rc, 0);
    assert_int_equal(h.n, 2);
    const double *u = h.u + h.ndof;
    double t = h.t[1], cm = 0, mass[11];
    for (int i = 0; i <= 10; i++)
        mass[i] = (i == 0 || i == 10) ? 13.5 : 27.0;
    for (int i = 0; i <= 10; i++)
        cm += mass[i] * u[6 * i] / M;
    /* momentum: the frame's translation carries it; to the convergence
       tolerance (EPSP 1e-8 of the forces) */
    double want = 0.5 * T / M * t * t;
    assert_true(fabs(cm - want) < 1e-7 * want);
    /* the axial force from each element's stretch against T times the mass
       ahead over M: the thrust's relieved static shape is in the basis, and
       G / W3 has damped its vibration to below 1e-6 T (as the direct path) */
    for (int i = 0; i < 10; i++) {
        double l = L / 10 + u[6 * (i + 1)] - u[6 * i];
        double N = 7e10 * 0.01 * (l - L / 10) / (L / 10), ahead = 0;
        for (int j = i + 1; j <= 10; j++)
            ahead += mass[j];
        double Nref = -T * ahead / M;
        if (fabs(N - Nref) > 1e-6 * T) fail_msg("element %d: N %g against %g", i + 1, N, Nref);
    }
    /* the energy balance: kinetic + strain + damping work = applied work */
    double bal = h.last.ekin + h.last.estrain + h.last.wdamp - h.last.wext;
    assert_true(fabs(bal) < 1e-6 * h.last.wext);
    rf_diags_free(&dg);
    hist_free(&h);
}

/* the thrust beam with a lateral tip load: direct against modal */
static void lateral_deck(char *deck, size_t cap, int modes)
{
    char pm[32] = "";
    if (modes) snprintf(pm, sizeof pm, "PARAM,RFMODAL,%d\n", modes);
    snprintf(deck, cap,
             "SOL 129\nCEND\nTSTEPNL = 1\nDLOAD = 1\nBEGIN BULK\nPARAM,LGDISP,1\n%s"
             "TSTEPNL,1,400,5.-4,10,,,,,\n,1.-10,1.-12,1.-16\n"
             "FORCE1,5,1,2000.,1,2\nFORCE,5,11,,1.,0.,50.,20.\n"
             "TLOAD1,1,5,,,7\nTABLED1,7\n,0.,0.,0.05,1.,10.,1.,ENDT\n",
             pm);
    beam_cards(deck, cap, 10, 0.0, 10.0);
    strcat(deck, "ENDDATA\n");
}

static void test_modal_matches_direct(void **state)
{
    (void)state;
    static char deck[8192];
    hist hd, hm, h8;
    rf_diags dg;
    rf_diags_init(&dg, 100);
    lateral_deck(deck, sizeof deck, 0);
    assert_int_equal(run(deck, &hd, &dg), 0);
    /* 66 DOFs: 33 translations and 11 torsions carry mass, 38 elastic modes;
       asking for more takes them all (warned) */
    lateral_deck(deck, sizeof deck, 60);
    assert_int_equal(run(deck, &hm, &dg), 0);
    assert_true(dg.nwarn > 0);
    lateral_deck(deck, sizeof deck, 8);
    assert_int_equal(run(deck, &h8, &dg), 0);
    assert_int_equal(hd.n, hm.n);
    assert_int_equal(hd.n, h8.n);
    /* the tip's bending against the beam's chord, every 10 steps: the
       geometric stiffness of the 2000 N compression lowers the first
       frequency by about 10 %. With every mode the difference is what the
       corotational beam's second-order terms in its end moments add (the
       frame path carries the axial force on the chord alone), measured at
       9e-7 of the largest bending; eight modes truncate it to 6e-5. */
    double big = 0, dall = 0, d8 = 0;
    for (size_t k = 0; k < hd.n; k++) {
        const double *ud = hd.u + k * hd.ndof, *um = hm.u + k * hd.ndof, *u8 = h8.u + k * hd.ndof;
        for (int c = 1; c <= 2; c++) {
            double bd = ud[60 + c] - ud[30 + c], bm = um[60 + c] - um[30 + c];
            double b8 = u8[60 + c] - u8[30 + c];
            big = fmax(big, fabs(bd));
            dall = fmax(dall, fabs(bm - bd));
            d8 = fmax(d8, fabs(b8 - bd));
        }
    }
    if (getenv("RF_VERBOSE"))
        fprintf(stderr, "bending %g: all modes %g, 8 modes %g\n", big, dall / big, d8 / big);
    assert_true(big > 1e-4);
    assert_true(dall < 1e-5 * big);
    assert_true(d8 < 3e-4 * big);
    rf_diags_free(&dg);
    hist_free(&hd), hist_free(&hm), hist_free(&h8);
}

static void test_modal_tumble(void **state)
{
    (void)state;
    static char deck[8192];
    double w = 1.0;
    double e[2];
    for (int r = 0; r < 2; r++) {
        int n = r ? 2000 : 1000;
        double dt = r ? 0.5e-3 : 1e-3;
        snprintf(deck, sizeof deck,
                 "SOL 129\nCEND\nTSTEPNL = 1\nIC = 1\nBEGIN BULK\nPARAM,LGDISP,1\n"
                 "PARAM,RFMODAL,12\nTSTEPNL,1,%d,%#.17g,%d,,,,,\n,1.-8,1.-10,1.-14\n",
                 n, dt, n);
        beam_cards(deck, sizeof deck, 10, -5.0, 10.0);
        size_t k = strlen(deck);
        for (int i = 0; i <= 10; i++)
            k += (size_t)snprintf(deck + k, sizeof deck - k,
                                  "TIC,1,%d,2,0.,%#.17g\nTIC,1,%d,6,0.,%#.17g\n", i + 1,
                                  w * (-5.0 + i), i + 1, w);
        strcat(deck, "ENDDATA\n");
        hist h;
        rf_diags dg;
        rf_diags_init(&dg, 100);
        int rc = run(deck, &h, &dg);
        if (rc) rf_diags_print(&dg, stderr, RF_NOTE);
        assert_int_equal(rc, 0);
        e[r] = h.emax;
        if (getenv("RF_VERBOSE")) fprintf(stderr, "tumble dt %g: energy %g\n", dt, h.emax);
        rf_diags_free(&dg);
        hist_free(&h);
    }
    /* the frame turns as a rigid body (material Newmark on the rotation
       group keeps a free spin's energy) and the centrifugal stretch rings in
       the axial modes with the trapezoidal rule's energy; the direct path's
       (w dt)^2 from its grids' large rotations is absent: measured 8e-12 and
       2e-11, round-off of 1000 and 2000 steps */
    assert_true(e[0] < 1e-9);
    assert_true(e[1] < 1e-9);
}

static void test_modal_errors(void **state)
{
    (void)state;
    static char deck[8192];
    const char *bad[] = {"PARAM,LGDISP,-1\n", "MPC,1,1,1,1.,2,1,-1.\n"};
    const char *why[] = {"needs PARAM,LGDISP,1", "MPCs are not supported"};
    for (int k = 0; k < 2; k++) {
        snprintf(deck, sizeof deck,
                 "SOL 129\nCEND\nTSTEPNL = 1\nDLOAD = 1\n%sBEGIN BULK\n%s%s"
                 "PARAM,RFMODAL,4\nTSTEPNL,1,10,1.-3,10\n"
                 "FORCE1,5,1,100.,1,2\nTLOAD1,1,5,,,7\nTABLED1,7\n,0.,1.,10.,1.,ENDT\n",
                 k ? "MPC = 1\n" : "", bad[k], k ? "PARAM,LGDISP,1\n" : "");
        beam_cards(deck, sizeof deck, 4, 0.0, 4.0);
        strcat(deck, "ENDDATA\n");
        hist h;
        rf_diags dg;
        rf_diags_init(&dg, 100);
        assert_int_not_equal(run(deck, &h, &dg), 0);
        int found = 0;
        for (size_t j = 0; j < dg.n; j++)
            if (dg.v[j].sev == RF_ERROR && strstr(dg.v[j].text, why[k]) &&
                strstr(dg.v[j].text, "PARAM,RFMODAL") && dg.v[j].line > 0)
                found = 1;
        if (!found) rf_diags_print(&dg, stderr, RF_NOTE);
        assert_true(found);
        rf_diags_free(&dg);
        hist_free(&h);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_modal_thrust),
        cmocka_unit_test(test_modal_matches_direct),
        cmocka_unit_test(test_modal_tumble),
        cmocka_unit_test(test_modal_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
