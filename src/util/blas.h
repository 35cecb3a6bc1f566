/* The BLAS set-up of rflex's runs (also declared in include/rflex/solve.h,
 * the public table of contents, for the callers that include it). */
#ifndef RFLEX_UTIL_BLAS_H
#define RFLEX_UTIL_BLAS_H

/* BLAS on one thread when the user has not chosen (OPENBLAS_NUM_THREADS or
 * OMP_NUM_THREADS unset) and the BLAS is OpenBLAS: rflex's matrices are small
 * (a factorization's fronts, a reduced model's products), where OpenBLAS's
 * threads cost more in hand-offs than they save, and studies run their cases
 * in parallel processes instead. Returns 1 when it set it. */
int rf_blas_serial(void);

#endif
