/* What the writers of src/output share: the parts of an rf_out. */
#ifndef RFLEX_OUT_IMPL_H
#define RFLEX_OUT_IMPL_H

#include <stdio.h>

#include "rflex/output.h"

struct rf_out {
    char *base; /* owned: path prefix, "dir/deck" */
    FILE *f06;
    int page;
    const rf_deck *deck;
    FILE *csv_disp; /* SOL 101: one row per subcase, opened at the first */
    FILE *csv_spcf;
    rf_outreq disp_cols; /* the request whose grids are the columns */
    rf_outreq spcf_cols;
    FILE *csv_force; /* element forces, one row per subcase */
    rf_outreq force_cols;
    FILE *csv_stress; /* element stresses, one row per subcase */
    rf_outreq stress_cols;
    FILE *csv_velo, *csv_accel, *csv_oload, *csv_nlload; /* transient: a row per output time */
    rf_outreq velo_cols, accel_cols, oload_cols, nlload_cols;
    FILE *csv_nl;        /* SOL 129: DECK.nlstep.csv, one row per step */
    FILE *csv_aoa;       /* SOL 129 with RKMONIT: DECK.aoa.csv, one row per step */
    double flushed;      /* when the per-step logs were last flushed (monotonic seconds) */
    int aoa_head;        /* DECK.aoa.csv was opened (or tried) */
    int nl_head;         /* the .f06 convergence table header is written */
    struct rf_pch_hist { /* transient PUNCH requests, SORT2: the history until the
                            subcase ends (rf_out_transient_end) */
        size_t n, cap, ndof;
        double *t, *v; /* owned: n times, n g-set vectors */
    } ph[5];           /* DISPLACEMENT, VELOCITY, ACCELERATION, OLOAD, NLLOAD */
    FILE *pch;         /* DECK.pch, opened at the first PUNCH request */
    long pch_line;     /* punch line counter (columns 73-80) */
};

#endif
