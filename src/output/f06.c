/* The .f06 listing, laid out like NASTRAN's so a user finds each table where
 * they look for it, and the CSV contract (docs/output.md): numbers in %.16e (17 digits:
 * they read back exactly), one header row, files written and flushed table by table. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../util/fs.h"
#include "out_impl.h"
#include "rflex/elem.h"
#include "rflex/loads.h"
#include "rflex/study.h"

#define RF_VERSION "0.1.0"

static void page(rf_out *o, const char *sub)
{
    const rf_subcase *s0 = o->deck->cc.nsub ? &o->deck->cc.sub[0] : NULL;
    fprintf(o->f06, "\f1    %-72s rflex %s   PAGE %5d\n", s0 ? s0->title : "", RF_VERSION,
            ++o->page);
    fprintf(o->f06, "     %-72s\n", s0 ? s0->subtitle : "");
    fprintf(o->f06, "0    %-72s\n\n", sub ? sub : "");
}

static FILE *csv_open(rf_out *o, const char *kind, rf_diags *diags)
{
    size_t n = strlen(o->base) + strlen(kind) + 8;
    char *path = malloc(n);
    if (!path) return NULL;
    snprintf(path, n, "%s.%s.csv", o->base, kind);
    FILE *fp = fopen(path, "w");
    if (!fp) rf_diag_add(diags, RF_ERROR, path, 0, "cannot write: %s", strerror(errno));
    free(path);
    return fp;
}

/* "dir/deck": the deck's path without its extension, in outdir when given */
static char *base_of(const char *deckpath, const char *outdir)
{
    const char *name = strrchr(deckpath, '/');
    name = name ? name + 1 : deckpath;
    size_t stem = strlen(name);
    const char *dot = strrchr(name, '.');
    if (dot && dot != name) stem = (size_t)(dot - name);
    size_t dirlen = outdir ? strlen(outdir) : (size_t)(name - deckpath);
    char *base = malloc(dirlen + stem + 2);
    if (!base) return NULL;
    if (outdir)
        snprintf(base, dirlen + stem + 2, "%s/%.*s", outdir, (int)stem, name);
    else
        snprintf(base, dirlen + stem + 2, "%.*s%.*s", (int)dirlen, deckpath, (int)stem, name);
    return base;
}

int rf_out_divergence(const char *deckpath, const char *outdir, const rf_divres *d, rf_diags *diags)
{
    if (outdir && rf_mkdirs(outdir)) {
        rf_diag_add(diags, RF_ERROR, outdir, 0, "cannot make the output directory: %s",
                    strerror(errno));
        return -1;
    }
    rf_out o = {.base = base_of(deckpath, outdir)};
    if (!o.base) return -1;
    FILE *c = csv_open(&o, "divergence", diags);
    free(o.base);
    if (!c) return -1;
    fprintf(c, "scale,speed,mach,q,spin,static_min,dynamic_max,frequency,static_stable,"
               "dynamic_stable\n");
    for (size_t i = 0; i < d->n; i++) {
        const rf_stabpoint *p = &d->pts[i];
        fprintf(c, "%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%d,%d\n", p->k, p->fl.V,
                p->fl.mach, p->fl.q, p->fl.omega, p->static_min, p->dynamic_max, p->freq,
                p->static_ok, p->dynamic_ok);
    }
    return fclose(c) ? -1 : 0;
}

int rf_out_open(rf_out **out, const rf_deck *deck, const char *deckpath, const char *outdir,
                rf_diags *diags)
{
    *out = NULL;
    if (outdir && rf_mkdirs(outdir)) {
        rf_diag_add(diags, RF_ERROR, outdir, 0, "cannot make the output directory: %s",
                    strerror(errno));
        return -1;
    }
    rf_out *o = calloc(1, sizeof *o);
    if (!o) return -1;
    o->deck = deck;
    o->base = base_of(deckpath, outdir);
    size_t n = o->base ? strlen(o->base) + 5 : 0;
    char *path = o->base ? malloc(n) : NULL;
    if (!path) goto fail;
    snprintf(path, n, "%s.f06", o->base);
    o->f06 = fopen(path, "w");
    if (!o->f06) rf_diag_add(diags, RF_ERROR, path, 0, "cannot write the listing");
    free(path);
    if (!o->f06) goto fail;
    page(o, "rflex: nonlinear transient and linear solutions for flexible rockets");
    fprintf(o->f06, "     deck %s, SOL %d, %zu bulk card(s), %zu subcase(s)\n\n", deckpath,
            deck->sol, deck->ncards, deck->cc.nsub);
    if (deck->cc.echo) { /* ECHO = SORT, UNSORT or BOTH: the bulk data as read, full precision */
        page(o, "");
        fprintf(o->f06, "                                 B U L K   D A T A   E C H O\n");
        rf_deck_write_bulk(deck, o->f06);
    }
    fflush(o->f06);
    *out = o;
    return 0;
fail:
    free(o->base);
    free(o);
    return -1;
}

void rf_out_diags(rf_out *o, const rf_diags *d)
{
    if (!o->f06 || !d->n) return;
    fprintf(o->f06, "\n *** MESSAGES\n");
    for (size_t j = 0; j < d->n; j++)
        fprintf(o->f06, " *** %s\n", d->v[j].text); /* information too, as NASTRAN's */
    fflush(o->f06);
}

static void mat_row(FILE *fp, const double *v, int n)
{
    fprintf(fp, "                      *");
    for (int i = 0; i < n; i++)
        fprintf(fp, " %13.6E", v[i]);
    fprintf(fp, " *\n");
}

void rf_out_gpsp(rf_out *o, const rf_subcase *sc, const rf_gpsp *t)
{
    if (!t->n) return;
    FILE *fp = o->f06;
    page(o, sc ? sc->label : "");
    fprintf(fp,
            "                           G R I D   P O I N T   S I N G U L A R I T Y   T A B L E\n");
    if (sc) fprintf(fp, "      SUBCASE %d\n", sc->id);
    fprintf(fp, "     POINT    TYPE   FAILED DIRECTION (CD components)          STIFFNESS     "
                "AUTOSPC\n"
                "        ID                                                       RATIO\n");
    for (size_t j = 0; j < t->n; j++) {
        const rf_gpsp_row *r = &t->v[j];
        fprintf(fp, "  %8d      %c    ", r->grid, r->scalar ? 'S' : 'G');
        if (r->scalar)
            fprintf(fp, "%-40s", "S");
        else
            fprintf(fp, "%c (%11.4E, %11.4E, %11.4E)   ", r->block ? 'R' : 'T', r->dir[0],
                    r->dir[1], r->dir[2]);
        fprintf(fp, "  %11.4E     ", r->ratio);
        if (r->comp < 0)
            fprintf(fp, "not constrained\n");
        else
            fprintf(fp, "component %d constrained\n", r->comp);
    }
    fflush(fp);
}

void rf_out_gpwg(rf_out *o, const rf_gpwg *g, rf_diags *diags)
{
    FILE *fp = o->f06;
    page(o, "");
    fprintf(fp, "                           O U T P U T   F R O M   G R I D   P O I N T   W E I G "
                "H T   G E N E R A T O R\n");
    fprintf(fp, "0                                                     REFERENCE POINT =  %8d\n",
            g->ref_id);
    fprintf(fp, "                                                                M O\n");
    for (int i = 0; i < 6; i++)
        mat_row(fp, g->MO + 6 * i, 6);
    fprintf(fp, "                                                                 S\n");
    static const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < 3; i++)
        mat_row(fp, id + 3 * i, 3);
    fprintf(fp, "                               DIRECTION\n");
    fprintf(fp, "                          MASS AXIS SYSTEM (S)     MASS              X-C.G.       "
                " Y-C.G.        Z-C.G.\n");
    static const char ax[3] = {'X', 'Y', 'Z'};
    for (int i = 0; i < 3; i++)
        fprintf(fp,
                "                                  %c          %13.6E     %13.6E %13.6E %13.6E\n",
                ax[i], g->MO[7 * i], g->cg[0], g->cg[1], g->cg[2]);
    fprintf(fp, "                                                                I(S)\n");
    for (int i = 0; i < 3; i++)
        mat_row(fp, g->inertia + 3 * i, 3);
    fprintf(fp, "                                                                I(Q)\n");
    for (int i = 0; i < 3; i++) {
        double r[3] = {0, 0, 0};
        r[i] = g->Ip[i];
        mat_row(fp, r, 3);
    }
    fprintf(fp, "                                                                 Q\n");
    for (int i = 0; i < 3; i++)
        mat_row(fp, g->Q + 3 * i, 3);
    fflush(fp);

    FILE *c = csv_open(o, "gpwg", diags);
    if (!c) return;
    const double *I = g->inertia;
    fprintf(c, "mass,cg_x,cg_y,cg_z,ixx,iyy,izz,ixy,ixz,iyz\n");
    fprintf(c, "%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e\n", g->mass, g->cg[0],
            g->cg[1], g->cg[2], I[0], I[4], I[8], I[1], I[2], I[5]);
    fclose(c);
}

static const char *comp_name[6] = {"T1", "T2", "T3", "R1", "R2", "R3"};

/* DECK.disp.csv of the mode shapes: one row per mode, columns <grid>.<T1..R3>
 * of the grids the DISPLACEMENT request selects. */
static int selected(const rf_deck *d, const rf_outreq *r, int32_t id)
{
    if (r->set == RF_OUT_ALL) return 1;
    for (size_t j = 0; j < d->cc.nsets; j++)
        if (d->cc.sets[j].id == r->set)
            for (size_t k = 0; k < d->cc.sets[j].nr; k++)
                if (id >= d->cc.sets[j].r[k].lo && id <= d->cc.sets[j].r[k].hi) return 1;
    return 0;
}

/* A CSV header: the label column, then <grid>.<T1..R3> (or <point>.S) of the
 * points the request selects; and a row of a g-set vector under it. */
static void csv_header(FILE *c, const rf_model *m, const rf_outreq *r, const char *label)
{
    fprintf(c, "%s", label);
    for (size_t g = 0; g < m->ngrids; g++) {
        if (!selected(m->deck, r, m->grids[g].id)) continue;
        if (m->grids[g].scalar)
            fprintf(c, ",%d.S", m->grids[g].id);
        else
            for (int k = 0; k < 6; k++)
                fprintf(c, ",%d.%s", m->grids[g].id, comp_name[k]);
    }
    fputc('\n', c);
}

/* The selected values of a g-set vector after the row's label, and the end of the row. */
static void csv_values(FILE *c, const rf_model *m, const rf_outreq *r, const double *v)
{
    for (size_t g = 0; g < m->ngrids; g++) {
        if (!selected(m->deck, r, m->grids[g].id)) continue;
        int nd = m->grids[g].scalar ? 1 : 6;
        for (int k = 0; k < nd; k++)
            fprintf(c, ",%.16e", v[m->grids[g].dof + k]);
    }
    fputc('\n', c);
    fflush(c);
}

static void csv_row(FILE *c, const rf_model *m, const rf_outreq *r, long label, const double *v)
{
    fprintf(c, "%ld", label);
    csv_values(c, m, r, v);
}

/* ---- .pch: NASTRAN punch, 72 columns and a line number in 73-80 --------- */

static void pch_put(rf_out *o, const char *text)
{
    fprintf(o->pch, "%-72.72s%8ld\n", text, ++o->pch_line);
}

static int pch_open(rf_out *o, rf_diags *diags)
{
    if (o->pch) return 0;
    size_t n = strlen(o->base) + 5;
    char *path = malloc(n);
    if (!path) return -1;
    snprintf(path, n, "%s.pch", o->base);
    o->pch = fopen(path, "w");
    if (!o->pch) rf_diag_add(diags, RF_ERROR, path, 0, "cannot write: %s", strerror(errno));
    free(path);
    return o->pch ? 0 : -1;
}

/* A block's head: title lines, the table name, real output, the subcase */
static void pch_head(rf_out *o, const rf_subcase *sc, const char *table)
{
    char t[160];
    snprintf(t, sizeof t, "$TITLE   = %s", sc->title);
    pch_put(o, t);
    snprintf(t, sizeof t, "$SUBTITLE= %s", sc->subtitle);
    pch_put(o, t);
    snprintf(t, sizeof t, "$LABEL   = %s", sc->label);
    pch_put(o, t);
    pch_put(o, table);
    pch_put(o, "$REAL OUTPUT");
    snprintf(t, sizeof t, "$SUBCASE ID = %11d", sc->id);
    pch_put(o, t);
}

/* A block: title lines, the table name, the subcase, then each point
 * "ID G/S T1 T2 T3" and "-CONT- R1 R2 R3" (SORT1, real). */
static void pch_block(rf_out *o, const rf_model *m, const rf_subcase *sc, const rf_outreq *r,
                      const char *table, const char *extra, const double *v, rf_diags *diags)
{
    if (!(r->media & RF_OUT_PUNCH) || pch_open(o, diags)) return;
    char t[160];
    pch_head(o, sc, table);
    if (extra) pch_put(o, extra);
    for (size_t g = 0; g < m->ngrids; g++) {
        const rf_grid *gr = &m->grids[g];
        if (!selected(m->deck, r, gr->id)) continue;
        const double *x = v + gr->dof;
        if (gr->scalar) {
            snprintf(t, sizeof t, "%10d       S%18.6E", gr->id, x[0]);
            pch_put(o, t);
            continue;
        }
        snprintf(t, sizeof t, "%10d       G%18.6E%18.6E%18.6E", gr->id, x[0], x[1], x[2]);
        pch_put(o, t);
        snprintf(t, sizeof t, "-CONT-            %18.6E%18.6E%18.6E", x[3], x[4], x[5]);
        pch_put(o, t);
    }
    fflush(o->pch);
}

/* DECK.disp.csv of the mode shapes: one row per mode. */
static void mode_shapes(rf_out *o, const rf_model *m, const rf_subcase *sc, const rf_modes *md,
                        rf_diags *diags)
{
    const rf_outreq *r = &sc->out[RF_OUT_DISPLACEMENT];
    if (!r->given || r->set == RF_OUT_NONE) return;
    FILE *c = csv_open(o, "disp", diags);
    if (!c) return;
    csv_header(c, m, r, "mode");
    for (size_t q = 0; q < md->n; q++)
        csv_row(c, m, r, (long)q + 1, md->phi + q * md->ndof);
    fclose(c);
}

void rf_out_modes(rf_out *o, const rf_model *m, const rf_subcase *sc, const rf_modes *md,
                  rf_diags *diags)
{
    FILE *fp = o->f06;
    page(o, sc->label);
    fprintf(fp, "                                              R E A L   E I G E N V A L U E S\n");
    fprintf(fp, "   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES       "
                "     GENERALIZED         GENERALIZED\n");
    fprintf(fp, "    NO.       ORDER                                                               "
                "        MASS              STIFFNESS\n");
    FILE *c = csv_open(o, "eig", diags);
    if (c) fprintf(c, "mode,eigenvalue,radians,cycles,genmass\n");
    for (size_t q = 0; q < md->n; q++) {
        double l = md->lambda[q], rad = sqrt(fabs(l)), cyc = rad / (2.0 * M_PI);
        fprintf(fp,
                " %8zu  %8zu       %13.6E       %13.6E       %13.6E       %13.6E       %13.6E\n",
                q + 1, q + 1, l, rad, cyc, md->mgen[q], md->kgen[q]);
        if (c) fprintf(c, "%zu,%.16e,%.16e,%.16e,%.16e\n", q + 1, l, rad, cyc, md->mgen[q]);
    }
    if (c) fclose(c);
    fflush(fp);
    mode_shapes(o, m, sc, md, diags);
}

/* A g-set vector as a NASTRAN table: POINT ID, TYPE (G grid, S scalar), six
 * components in the point's CD system. Only the requested points; rows that
 * are all zero are left out of SPC-force tables, as NASTRAN does. */
static void vector_table(rf_out *o, const rf_model *m, const rf_outreq *r, const char *title,
                         const double *v, int skip_zero)
{
    FILE *fp = o->f06;
    fprintf(fp, "\n%s\n", title);
    fprintf(fp, "      POINT ID.   TYPE          T1             T2             T3             R1   "
                "          R2             R3\n");
    for (size_t g = 0; g < m->ngrids; g++) {
        const rf_grid *gr = &m->grids[g];
        if (!selected(m->deck, r, gr->id)) continue;
        int nd = gr->scalar ? 1 : 6, nz = 0;
        for (int k = 0; k < nd; k++)
            nz |= v[gr->dof + k] != 0.0;
        if (skip_zero && !nz) continue;
        fprintf(fp, "%14d      %c  ", gr->id, gr->scalar ? 'S' : 'G');
        for (int k = 0; k < nd; k++)
            fprintf(fp, " %14.6E", v[gr->dof + k]);
        fputc('\n', fp);
    }
}

/* The CSV of a SOL 101 kind, opened at its first subcase with the columns of
 * that subcase's request; later subcases add rows under the same columns. */
static FILE *row_csv(rf_out *o, const rf_model *m, const rf_outreq *r, const char *kind,
                     FILE **keep, rf_outreq *cols, rf_diags *diags)
{
    if (*keep) return *keep;
    FILE *c = csv_open(o, kind, diags);
    if (!c) return NULL;
    *cols = *r;
    csv_header(c, m, r, "subcase");
    *keep = c;
    return c;
}

/* Element results of one kind, for the selected beams and rods: an .f06
 * table each and a row of DECK.<kind>.csv with columns <eid>.<name>, the
 * columns fixed by the first subcase's request. The values are the
 * element library's (src/elem/recover.c). */
typedef struct elem_kind {
    int req;         /* RF_OUT_FORCE or RF_OUT_STRESS */
    const char *csv; /* "force", "stress" */
    const char *beam_title, *rod_title, *beam_head, *rod_head;
    int nb; /* values per beam */
    const char *const *bname;
    const char *const *rname; /* two values per rod */
    void (*beam)(const rf_model *m, size_t j, const double *u, const double *ef, double *v);
    void (*rod)(const rf_model *m, size_t j, const double *u, const double *ef, double v[2]);
    int (*station)(const rf_model *m, const rf_beam *e, int st, const double f[RF_BEAM_NF],
                   double *v);
} elem_kind;

static const char *const force_b[] = {"M1A", "M2A", "M1B", "M2B", "V1", "V2", "F", "T"};
static const char *const force_r[] = {"F", "T"};
static const char *const stress_b[] = {"SA1", "SA2", "SA3",   "SA4",   "SB1",   "SB2",  "SB3",
                                       "SB4", "AX",  "SAMAX", "SAMIN", "SBMAX", "SBMIN"};
static const char *const stress_r[] = {"AX", "TORS"};

static const elem_kind kinds[2] = {
    {RF_OUT_FORCE, "force",
     "                                 F O R C E S   I N   B A R   E L E M E N T S         ( C B A "
     "R / C B E A M )",
     "                                 F O R C E S   I N   R O D   E L E M E N T S     ( C R O D / "
     "C O N R O D )",
     "  ELEMENT    BEND-MOMENT A PLANE 1, 2      BEND-MOMENT B PLANE 1, 2        SHEAR PLANE 1, 2  "
     "        AXIAL FORCE, TORQUE",
     "  ELEMENT     AXIAL FORCE         TORQUE", RF_BEAM_NF, force_b, force_r,
     rf_beam_recover_forces, rf_rod_recover_forces, rf_beam_station_recover_forces},
    {RF_OUT_STRESS, "stress",
     "                               S T R E S S E S   I N   B A R   E L E M E N T S       ( C B A "
     "R / C B E A M )",
     "                               S T R E S S E S   I N   R O D   E L E M E N T S   ( C R O D / "
     "C O N R O D )",
     "  ELEMENT   SA1-SA4, SB1-SB4 (points C, D, E, F at ends A and B), AXIAL, SA-MAX, SA-MIN, "
     "SB-MAX, SB-MIN",
     "  ELEMENT    AXIAL STRESS   TORSIONAL STRESS", RF_BEAM_NS, stress_b, stress_r,
     rf_beam_recover_stresses, rf_rod_recover_stresses, rf_beam_station_recover_stresses},
};

static const char *const stf_name[] = {"XB", "M1", "M2", "V1", "V2", "F", "T"};
static const char *const sts_name[] = {"XB", "S1", "S2", "S3", "S4", "SMAX", "SMIN"};

/* The CBEAM station table (tapered CBEAMs with intermediate stations), as
 * NASTRAN's CBEAM output: a row per station, ends included, with its X/XB */
static void station_table(FILE *fp, const elem_kind *k, const rf_model *m, const rf_outreq *r,
                          const double *u, const double *ef)
{
    int any = 0;
    for (size_t j = 0; j < m->nbeams; j++) {
        const rf_beam *e = &m->beams[j];
        int n = rf_beam_nstations(e);
        if (!n || !selected(m->deck, r, e->id)) continue;
        if (!any++)
            fprintf(fp, "\n%s\n%s\n",
                    k->req == RF_OUT_FORCE
                        ? "                     F O R C E S   I N   B E A M   E L E M E N T S   "
                          "A T   S T A T I O N S        ( C B E A M )"
                        : "                   S T R E S S E S   I N   B E A M   E L E M E N T S   "
                          "A T   S T A T I O N S      ( C B E A M )",
                    k->req == RF_OUT_FORCE
                        ? "  ELEMENT    GRID   STAT DIST/   - BENDING MOMENTS -          - WEB  "
                          "SHEARS -           AXIAL          TOTAL\n"
                          "                      LENGTH     PLANE 1        PLANE 2        PLANE 1 "
                          "       PLANE 2        FORCE          TORQUE"
                        : "  ELEMENT    GRID   STAT DIST/   SXC            SXD            SXE      "
                          "      SXF            S-MAX          S-MIN\n"
                          "                      LENGTH");
        double f[RF_BEAM_NF], v[RF_BEAM_NSTF];
        rf_beam_recover_forces(m, j, u, ef, f);
        for (int st = 0; st <= n + 1; st++) {
            int32_t g = st == 0 ? m->grids[e->ga].id : st == n + 1 ? m->grids[e->gb].id : 0;
            if (st == 0)
                fprintf(fp, "%10d", e->id);
            else
                fprintf(fp, "%10s", "");
            if (g)
                fprintf(fp, "%8d", g);
            else
                fprintf(fp, "%8s", "");
            if (!k->station(m, e, st, f, v)) {
                fprintf(fp, "     %7.3f   (SO = NO: no stress output)\n",
                        m->stations[(e->st + (size_t)st) * RF_STATION_N]);
                continue;
            }
            fprintf(fp, "     %7.3f", v[0]);
            for (int q = 1; q < RF_BEAM_NSTF; q++)
                fprintf(fp, " %14.6E", v[q]);
            fputc('\n', fp);
        }
    }
}

/* The FORCE or STRESS tables and a CSV row: first column the subcase (ts
 * NULL) or the time of the transient state ts */
static void element_results(rf_out *o, const rf_model *m, const rf_subcase *sc, const double *u,
                            const rf_tstate *ts, const elem_kind *k, FILE **keep, rf_outreq *cols,
                            rf_diags *diags)
{
    const double *ef = ts ? ts->ef : NULL;
    const rf_outreq *r = &sc->out[k->req];
    if (!r->given || r->set == RF_OUT_NONE) return;
    FILE *fp = o->f06;
    double v[RF_BEAM_NS];
    if (m->nbeams) {
        fprintf(fp, "\n%s\n%s\n", k->beam_title, k->beam_head);
        for (size_t j = 0; j < m->nbeams; j++) {
            if (!selected(m->deck, r, m->beams[j].id)) continue;
            k->beam(m, j, u, ef, v);
            fprintf(fp, "%10d", m->beams[j].id);
            for (int q = 0; q < k->nb; q++)
                fprintf(fp, "%s %13.6E", q && q % 8 == 0 ? "\n          " : "", v[q]);
            fputc('\n', fp);
        }
        station_table(fp, k, m, r, u, ef);
    }
    if (m->nrods) {
        fprintf(fp, "\n%s\n%s\n", k->rod_title, k->rod_head);
        for (size_t j = 0; j < m->nrods; j++) {
            if (!selected(m->deck, r, m->rods[j].id)) continue;
            k->rod(m, j, u, ef, v);
            fprintf(fp, "%10d  %14.6E  %14.6E\n", m->rods[j].id, v[0], v[1]);
        }
    }
    if (!*keep) {
        *keep = csv_open(o, k->csv, diags);
        if (!*keep) return;
        *cols = *r;
        fprintf(*keep, ts ? "time" : "subcase");
        for (size_t j = 0; j < m->nbeams; j++)
            if (selected(m->deck, r, m->beams[j].id))
                for (int q = 0; q < k->nb; q++)
                    fprintf(*keep, ",%d.%s", m->beams[j].id, k->bname[q]);
        for (size_t j = 0; j < m->nrods; j++)
            if (selected(m->deck, r, m->rods[j].id))
                fprintf(*keep, ",%d.%s,%d.%s", m->rods[j].id, k->rname[0], m->rods[j].id,
                        k->rname[1]);
        /* after every other column: the intermediate stations of tapered CBEAMs */
        for (size_t j = 0; j < m->nbeams; j++) {
            const rf_beam *e = &m->beams[j];
            if (!selected(m->deck, r, e->id)) continue;
            for (int st = 1; st <= rf_beam_nstations(e); st++) {
                if (k->req == RF_OUT_STRESS && !rf_beam_station_has_stresses(m, e, st)) continue;
                for (int q = 0; q < RF_BEAM_NSTF; q++)
                    fprintf(*keep, ",%d.ST%d.%s", e->id, st,
                            k->req == RF_OUT_FORCE ? stf_name[q] : sts_name[q]);
            }
        }
        fputc('\n', *keep);
    }
    FILE *c = *keep;
    if (ts)
        fprintf(c, "%.16e", ts->t);
    else
        fprintf(c, "%d", sc->id);
    for (size_t j = 0; j < m->nbeams; j++)
        if (selected(m->deck, cols, m->beams[j].id)) {
            k->beam(m, j, u, ef, v);
            for (int q = 0; q < k->nb; q++)
                fprintf(c, ",%.16e", v[q]);
        }
    for (size_t j = 0; j < m->nrods; j++)
        if (selected(m->deck, cols, m->rods[j].id)) {
            k->rod(m, j, u, ef, v);
            fprintf(c, ",%.16e,%.16e", v[0], v[1]);
        }
    for (size_t j = 0; j < m->nbeams; j++) {
        const rf_beam *e = &m->beams[j];
        if (!rf_beam_nstations(e) || !selected(m->deck, cols, e->id)) continue;
        double f[RF_BEAM_NF];
        rf_beam_recover_forces(m, j, u, ef, f);
        for (int st = 1; st <= rf_beam_nstations(e); st++)
            if (k->station(m, e, st, f, v))
                for (int q = 0; q < RF_BEAM_NSTF; q++)
                    fprintf(c, ",%.16e", v[q]);
    }
    fputc('\n', c);
    fflush(c);
}

void rf_out_statics(rf_out *o, const rf_model *m, const rf_subcase *sc, const rf_statics *st,
                    rf_diags *diags)
{
    page(o, sc->label);
    fprintf(o->f06, "      SUBCASE %d\n", sc->id);
    const rf_outreq *d = &sc->out[RF_OUT_DISPLACEMENT], *s = &sc->out[RF_OUT_SPCFORCES],
                    *l = &sc->out[RF_OUT_OLOAD];
    if (d->given && d->set != RF_OUT_NONE) {
        vector_table(
            o, m, d,
            "                                             D I S P L A C E M E N T   V E C T O R",
            st->u, 0);
        FILE *c = row_csv(o, m, d, "disp", &o->csv_disp, &o->disp_cols, diags);
        if (c) csv_row(c, m, &o->disp_cols, sc->id, st->u);
        pch_block(o, m, sc, d, "$DISPLACEMENTS", NULL, st->u, diags);
    }
    if (l->given && l->set != RF_OUT_NONE) {
        pch_block(o, m, sc, l, "$OLOAD", NULL, st->p, diags);
        vector_table(o, m, l,
                     "                                               L O A D   V E C T O R", st->p,
                     1);
    }
    if (s->given && s->set != RF_OUT_NONE) {
        vector_table(o, m, s,
                     "                               F O R C E S   O F   S I N G L E - P O I N T   "
                     "C O N S T R A I N T",
                     st->spcf, 1);
        FILE *c = row_csv(o, m, s, "spcf", &o->csv_spcf, &o->spcf_cols, diags);
        if (c) csv_row(c, m, &o->spcf_cols, sc->id, st->spcf);
        pch_block(o, m, sc, s, "$SPCF", NULL, st->spcf, diags);
    }
    element_results(o, m, sc, st->u, NULL, &kinds[0], &o->csv_force, &o->force_cols, diags);
    element_results(o, m, sc, st->u, NULL, &kinds[1], &o->csv_stress, &o->stress_cols, diags);
    fflush(o->f06);
}

/* A row of a time-history CSV: time, then the selected values */
static void csv_time_row(FILE *c, const rf_model *m, const rf_outreq *r, double t, const double *v)
{
    fprintf(c, "%.16e", t);
    csv_values(c, m, r, v);
}

static const char *const pch_table[5] = {"$DISPLACEMENTS", "$VELOCITY", "$ACCELERATION", "$OLOAD",
                                         "$NLLOAD"};

void rf_out_transient_end(rf_out *o, const rf_model *m, const rf_subcase *sc, rf_diags *diags)
{
    static const int req[5] = {RF_OUT_DISPLACEMENT, RF_OUT_VELOCITY, RF_OUT_ACCELERATION,
                               RF_OUT_OLOAD, RF_OUT_NLLOAD};
    for (int q = 0; q < 5; q++) {
        struct rf_pch_hist *h = &o->ph[q];
        const rf_outreq *r = &sc->out[req[q]];
        if (h->n && !pch_open(o, diags)) {
            char t[160];
            for (size_t g = 0; g < m->ngrids; g++) {
                const rf_grid *gr = &m->grids[g];
                if (!selected(m->deck, r, gr->id)) continue;
                pch_head(o, sc, pch_table[q]);
                snprintf(t, sizeof t, "$POINT ID = %10d  IDENTIFIED BY TIME", gr->id);
                pch_put(o, t);
                for (size_t k = 0; k < h->n; k++) {
                    const double *x = h->v + k * h->ndof + gr->dof;
                    if (gr->scalar) {
                        snprintf(t, sizeof t, "%14.6E   S%18.6E", h->t[k], x[0]);
                        pch_put(o, t);
                        continue;
                    }
                    snprintf(t, sizeof t, "%14.6E   G%18.6E%18.6E%18.6E", h->t[k], x[0], x[1],
                             x[2]);
                    pch_put(o, t);
                    snprintf(t, sizeof t, "-CONT-            %18.6E%18.6E%18.6E", x[3], x[4], x[5]);
                    pch_put(o, t);
                }
            }
            fflush(o->pch);
        }
        free(h->t), free(h->v);
        memset(h, 0, sizeof *h);
    }
}

void rf_out_transient(rf_out *o, const rf_model *m, const rf_subcase *sc, const rf_tstate *s,
                      rf_diags *diags)
{
    static const char *const title[5] = {
        "                                             D I S P L A C E M E N T   V E C T O R",
        "                                                 V E L O C I T Y   V E C T O R",
        "                                             A C C E L E R A T I O N   V E C T O R",
        "                                               L O A D   V E C T O R",
        "                                 N O N - L I N E A R - F O R C E   V E C T O R"};
    static const char *const kind[5] = {"disp", "velo", "accel", "oload", "nlload"};
    static const int req[5] = {RF_OUT_DISPLACEMENT, RF_OUT_VELOCITY, RF_OUT_ACCELERATION,
                               RF_OUT_OLOAD, RF_OUT_NLLOAD};
    FILE **keep[5] = {&o->csv_disp, &o->csv_velo, &o->csv_accel, &o->csv_oload, &o->csv_nlload};
    rf_outreq *cols[5] = {&o->disp_cols, &o->velo_cols, &o->accel_cols, &o->oload_cols,
                          &o->nlload_cols}; /* the first request's */
    double *zero = NULL;
    if (!s->pnl && sc->out[RF_OUT_NLLOAD].given) /* no nonlinear loads: they are zero */
        zero = calloc(m->ndof ? m->ndof : 1, sizeof *zero);
    const double *val[5] = {s->u, s->v, s->a, s->p, s->pnl ? s->pnl : zero};
    size_t step = s->step;
    double t = s->t;
    int any = 0;
    for (int q = 0; q < 5; q++) {
        if (!val[q]) continue;
        const rf_outreq *r = &sc->out[req[q]];
        if (!r->given || r->set == RF_OUT_NONE) continue;
        if (!any) {
            fprintf(o->f06, "\n      SUBCASE %d      TIME = %14.6E   (STEP %zu)\n", sc->id, t,
                    step);
            any = 1;
        }
        vector_table(o, m, r, title[q], val[q], q >= 3);
        if (!*keep[q]) {
            FILE *c = csv_open(o, kind[q], diags);
            if (!c) continue;
            csv_header(c, m, r, "time");
            *keep[q] = c;
            *cols[q] = *r;
        }
        csv_time_row(*keep[q], m, cols[q], t, val[q]);
        if (!(r->media & RF_OUT_PUNCH)) continue;
        if (r->sort == 1) { /* SORT1 asked for: a block per time */
            char extra[40];
            snprintf(extra, sizeof extra, "$TIME = %13.6E", t);
            pch_block(o, m, sc, r, pch_table[q], extra, val[q], diags);
            continue;
        }
        struct rf_pch_hist *h = &o->ph[q];
        if (h->n == h->cap) {
            size_t cap = h->cap ? 2 * h->cap : 64;
            double *nt = realloc(h->t, cap * sizeof *nt);
            if (nt) h->t = nt;
            double *nv = nt ? realloc(h->v, cap * m->ndof * sizeof *nv) : NULL;
            if (!nt || !nv) {
                rf_diag_add(diags, RF_ERROR, NULL, 0, "out of memory for the punch history");
                continue;
            }
            h->v = nv, h->cap = cap;
        }
        h->ndof = m->ndof;
        h->t[h->n] = t;
        memcpy(h->v + h->n * m->ndof, val[q], m->ndof * sizeof *h->v);
        h->n++;
    }
    for (int q = 0; q < 2; q++) {
        const rf_outreq *r = &sc->out[kinds[q].req];
        if (!r->given || r->set == RF_OUT_NONE) continue;
        if (!any) {
            fprintf(o->f06, "\n      SUBCASE %d      TIME = %14.6E   (STEP %zu)\n", sc->id, t,
                    step);
            any = 1;
        }
        element_results(o, m, sc, s->u, s, &kinds[q], q ? &o->csv_stress : &o->csv_force,
                        q ? &o->stress_cols : &o->force_cols, diags);
    }
    free(zero);
    fflush(o->f06);
    if (o->csv_nl) fflush(o->csv_nl); /* the per-step logs up to this output time */
    if (o->csv_aoa) fflush(o->csv_aoa);
}

static void aoa_row(rf_out *o, const rf_nlstep *s, rf_diags *diags)
{
    size_t nm = rf_rocket_nmonitors(s->rk);
    if (!o->aoa_head) {
        o->aoa_head = 1;
        o->csv_aoa = csv_open(o, "aoa", diags);
        if (o->csv_aoa) {
            fprintf(o->csv_aoa, "time,speed,mach,q");
            for (size_t k = 0; k < nm; k++)
                fprintf(o->csv_aoa, ",%s", rf_rocket_monitor(s->rk, k, NULL));
            fprintf(o->csv_aoa, "\n");
        }
    }
    if (o->csv_aoa) {
        rf_flight fl;
        rf_rocket_flight(s->rk, s->t, &fl);
        fprintf(o->csv_aoa, "%.16e,%.16e,%.16e,%.16e", s->t, fl.V, fl.mach, fl.q);
        for (size_t k = 0; k < nm; k++)
            fprintf(o->csv_aoa, ",%.16e", s->alpha[k]);
        fprintf(o->csv_aoa, "\n");
    }
}

void rf_out_nlstep(rf_out *o, const rf_nlstep *s, rf_diags *diags)
{
    if (!o->nl_head) {
        fprintf(o->f06, "\n   N O N L I N E A R   T R A N S I E N T   S T E P S\n"
                        "\n      STEP      TIME          DT   ITER FACT   LS CUTS     E-U       "
                        "E-P       E-W     KINETIC      STRAIN    EXT WORK   DAMP WORK\n");
        o->nl_head = 1;
    }
    fprintf(o->f06,
            " %9zu %13.6E %10.3E %4d %4d %4d %4d %9.2E %9.2E %9.2E %11.4E %11.4E %11.4E %11.4E\n",
            s->step, s->t, s->dt, s->iters, s->factors, s->searches, s->cuts, s->eu, s->ep, s->ew,
            s->ekin, s->estrain, s->wext, s->wdamp);
    if (!o->csv_nl) {
        o->csv_nl = csv_open(o, "nlstep", diags);
        if (!o->csv_nl) return;
        fprintf(o->csv_nl, "step,time,dt,iterations,factorizations,bisections,eu,ep,ew,kinetic,"
                           "strain,external_work,damping_work,line_searches\n");
    }
    fprintf(o->csv_nl, "%zu,%.16e,%.16e,%d,%d,%d,%.6e,%.6e,%.6e,%.16e,%.16e,%.16e,%.16e,%d\n",
            s->step, s->t, s->dt, s->iters, s->factors, s->cuts, s->eu, s->ep, s->ew, s->ekin,
            s->estrain, s->wext, s->wdamp, s->searches);
    if (s->rk && s->alpha) aoa_row(o, s, diags);
    /* the per-step rows reach the files at least every half second (and with
       every output time's tables, and at the end): a flush per step would
       cost a system call each, more than the step itself */
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double now = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    if (now - o->flushed >= 0.5 || s->step == 0) {
        fflush(o->csv_nl);
        if (o->csv_aoa) fflush(o->csv_aoa);
        fflush(o->f06);
        o->flushed = now;
    }
}

int rf_out_cutoff(rf_out *o, const rf_aoasum *a, double scale, rf_diags *diags)
{
    FILE *c = csv_open(o, "cutoff", diags);
    if (!c) return -1;
    fprintf(c, "exceeded,time,speed,mach,monitor,max_alpha_deg,time_of_max,scale\n");
    if (a->exceeded)
        fprintf(c, "1,%.16e,%.16e,%.16e,%s,", a->t_exc, a->v_exc, a->mach_exc, a->mon_exc);
    else
        fprintf(c, "0,,,,%s,", a->mon_max);
    fprintf(c, "%.16e,%.16e,%.16e\n", a->max_alpha, a->t_max, scale);
    return fclose(c) ? -1 : 0;
}

void rf_out_aoa_summary(rf_out *o, const rf_aoasum *a)
{
    if (!a->have || !o->f06) return;
    fprintf(o->f06, "\n   A N G L E   O F   A T T A C K   S U M M A R Y\n\n");
    if (a->exceeded)
        fprintf(o->f06,
                "      LIMIT EXCEEDED by monitor %s at t = %.6E: speed %.6E, Mach %.4f\n"
                "      (the cut-off velocity of this flight)\n",
                a->mon_exc, a->t_exc, a->v_exc, a->mach_exc);
    else
        fprintf(o->f06, "      NO MONITOR REACHED ITS LIMIT\n");
    fprintf(o->f06,
            "      largest angle: %.6E deg (monitor %s, limit %.4g deg, %.1f%% of it) at t = "
            "%.6E\n",
            a->max_alpha, a->mon_max, a->limit_max,
            a->limit_max > 0 ? 100.0 * a->max_alpha / a->limit_max : 0.0, a->t_max);
}

void rf_out_close(rf_out **out, int status, const char *summary)
{
    rf_out *o = *out;
    if (!o) return;
    if (o->csv_nl) fclose(o->csv_nl);
    if (o->csv_aoa) fclose(o->csv_aoa);
    if (o->csv_velo) fclose(o->csv_velo);
    if (o->csv_accel) fclose(o->csv_accel);
    if (o->csv_oload) fclose(o->csv_oload);
    if (o->csv_nlload) fclose(o->csv_nlload);
    for (int q = 0; q < 5; q++)
        free(o->ph[q].t), free(o->ph[q].v);
    if (o->csv_disp) fclose(o->csv_disp);
    if (o->csv_spcf) fclose(o->csv_spcf);
    if (o->csv_force) fclose(o->csv_force);
    if (o->csv_stress) fclose(o->csv_stress);
    if (o->pch) fclose(o->pch);
    if (o->f06) {
        fprintf(o->f06, "\n *** %s: %s\n", status ? "RUN STOPPED" : "END OF JOB", summary);
        fclose(o->f06);
    }
    free(o->base);
    free(o);
    *out = NULL;
}
