/* Sparse linear systems behind one interface: CHOLMOD for symmetric positive
 * definite matrices (upper triangle given), UMFPACK for unsymmetric ones
 * (whole matrix). The symbolic analysis is done at the first factorisation
 * and reused by every later one of the same pattern, as a Newton iteration
 * needs. */
#include <stdlib.h>
#include <string.h>
#include <suitesparse/cholmod.h>
#include <suitesparse/umfpack.h>

#include "rflex/solve.h"

struct rf_linsys {
    int kind;
    size_t n;
    /* CHOLMOD */
    cholmod_common cc;
    cholmod_factor *L;
    /* UMFPACK */
    void *sym, *num;
    const rf_csc *A; /* the matrix of the last factorisation (UMFPACK solves with it) */
};

int rf_linsys_create(int kind, rf_linsys **out)
{
    rf_linsys *ls = calloc(1, sizeof *ls);
    if (!ls) return -1;
    ls->kind = kind;
    if (kind == RF_LS_CHOLMOD) {
        cholmod_start(&ls->cc);
        ls->cc.print = 0;
        ls->cc.error_handler = NULL;
    }
    *out = ls;
    return 0;
}

void rf_linsys_destroy(rf_linsys **pls)
{
    if (!pls || !*pls) return;
    rf_linsys *ls = *pls;
    if (ls->kind == RF_LS_CHOLMOD) {
        if (ls->L) cholmod_free_factor(&ls->L, &ls->cc);
        cholmod_finish(&ls->cc);
    } else {
        if (ls->sym) umfpack_di_free_symbolic(&ls->sym);
        if (ls->num) umfpack_di_free_numeric(&ls->num);
    }
    free(ls);
    *pls = NULL;
}

/* A view of the CSC arrays as a CHOLMOD matrix (no copy). */
static cholmod_sparse view(const rf_csc *A)
{
    cholmod_sparse s;
    memset(&s, 0, sizeof s);
    s.nrow = s.ncol = A->n;
    s.nzmax = A->nnz;
    s.p = A->p;
    s.i = A->i;
    s.x = A->x;
    s.stype = A->upper ? 1 : 0;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
}

int rf_linsys_factor(rf_linsys *ls, const rf_csc *A, long *bad)
{
    *bad = -1;
    ls->n = A->n;
    ls->A = A;
    if (ls->kind == RF_LS_CHOLMOD) {
        cholmod_sparse s = view(A);
        if (!ls->L) ls->L = cholmod_analyze(&s, &ls->cc);
        if (!ls->L) return -1;
        cholmod_factorize(&s, ls->L, &ls->cc);
        if (ls->cc.status == CHOLMOD_NOT_POSDEF) {
            /* the column where the factorisation broke down, in the input order */
            long k = (long)ls->L->minor;
            const int *perm = ls->L->Perm;
            *bad = (perm && k < (long)A->n) ? perm[k] : k;
            return 1;
        }
        return ls->cc.status < 0 ? -1 : 0;
    }
    double ctrl[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_di_defaults(ctrl);
    int st;
    if (!ls->sym) {
        st = umfpack_di_symbolic((int)A->n, (int)A->n, A->p, A->i, A->x, &ls->sym, ctrl, info);
        if (st != UMFPACK_OK) return -1;
    }
    if (ls->num) umfpack_di_free_numeric(&ls->num);
    st = umfpack_di_numeric(A->p, A->i, A->x, ls->sym, &ls->num, ctrl, info);
    if (st == UMFPACK_WARNING_singular_matrix) return 1;
    return st == UMFPACK_OK ? 0 : -1;
}

int rf_linsys_solve(rf_linsys *ls, const double *b, double *x)
{
    size_t n = ls->n;
    if (ls->kind == RF_LS_CHOLMOD) {
        cholmod_dense B;
        memset(&B, 0, sizeof B);
        B.nrow = n;
        B.ncol = 1;
        B.nzmax = n;
        B.d = n;
        B.x = (void *)b;
        B.xtype = CHOLMOD_REAL;
        B.dtype = CHOLMOD_DOUBLE;
        cholmod_dense *X = cholmod_solve(CHOLMOD_A, ls->L, &B, &ls->cc);
        if (!X) return -1;
        memcpy(x, X->x, n * sizeof *x);
        cholmod_free_dense(&X, &ls->cc);
        return 0;
    }
    /* no iterative refinement: each Newton iteration corrects its own solve,
       and refinement would cost two more solves and a product per call */
    double ctrl[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_di_defaults(ctrl);
    ctrl[UMFPACK_IRSTEP] = 0;
    int st = umfpack_di_solve(UMFPACK_A, ls->A->p, ls->A->i, ls->A->x, x, b, ls->num, ctrl, info);
    return st == UMFPACK_OK ? 0 : -1;
}
