/* The rules of SOL 129's (and SOL 106's) Newton iterations that both of its
 * systems follow, the direct one (nltran.c) and the floating frame
 * (nlmodal.c): when a step has converged, and what the next iteration does
 * (see src/solve/nl_impl.h). */
#include <math.h>
#include <stdio.h>

#include "nl_impl.h"

/* TSTEPNL's tests on the norms of one iteration (Simcenter Nastran's
 * definitions, in the system's own unknowns):
 *   E_U = |d| / |D|                  the last correction against the step's increment
 *   E_P = |r| / |forces|             the residual against the forces' magnitudes
 *   E_W = |d . r| / sum |D_k f_k|    the correction's work against the increment's
 * each against EPSU, EPSP, EPSW when CONV names it. At the round-off floor a
 * step has converged too: a residual at 1e-13 of the forces (or zero), or a
 * correction at 1e-13 of the coordinates' size that no longer halves the
 * residual. A norm that is not a number never converges: the step is
 * bisected, then stopped, and the result never reported as converged. */
int rf_nl_converged(const rf_nlctl *c, const nl_norms *n, nl_stepinfo *si)
{
    si->eu = n->Dn > 0 ? n->dn / n->Dn : 0.0;
    si->ep = n->ref > 0 ? n->rn / n->ref : 0.0;
    si->ew = n->wD > 0 ? n->wd / n->wD : 0.0;
    if (!isfinite(n->rn) || !isfinite(n->ref) || !isfinite(si->eu) || !isfinite(si->ew)) return 0;
    int ok = (!(c->conv & RF_CONV_U) || si->eu <= c->epsu) &&
             (!(c->conv & RF_CONV_P) || si->ep <= c->epsp) &&
             (!(c->conv & RF_CONV_W) || si->ew <= c->epsw);
    if (n->rn == 0.0 || n->rn <= 1e-13 * n->ref) ok = 1; /* at round-off */
    /* at the floor of double precision: the correction is round-off of the
       coordinates and the residual no longer falls */
    if (n->rn > 0.5 * n->rold && n->dmax <= 1e-13 * n->xsize) ok = 1;
    return ok;
}

int rf_nl_newton_next(const rf_nlctl *c, int lg, int it, int maxit, double rn, double rold,
                      int fresh, int *ndiv, int *want, nl_stepinfo *si)
{
    /* a residual that grew: a divergence when the tangent was fresh (MAXDIV of
       them stop the step), else first a fresh tangent */
    if (rn > rold) {
        if (fresh || !lg) {
            if (++*ndiv >= c->maxdiv) {
                snprintf(si->why, sizeof si->why, "the residual grew in %d iterations", *ndiv);
                si->iters = it;
                return 1;
            }
        } else {
            *want = 1;
        }
    }
    if (it >= maxit) {
        snprintf(si->why, sizeof si->why, "no convergence in %d iterations", maxit);
        si->iters = it;
        return 1;
    }
    /* AUTO and ADAPT: a fresh tangent when the residual falls slowly, by less
       than half, or by less than 10x from the third iteration on (TSTEP keeps
       its tangent through the step unless it diverges) */
    double rate = rn / rold;
    if (lg && c->method != RF_NL_TSTEP && (rate > 0.5 || (it >= 3 && rate > 0.1))) *want = 1;
    return 0;
}
