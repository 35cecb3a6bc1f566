/* Geometry cards: GRID, GRDSET, CORD2R, CORD1R, SPOINT, EPOINT. */
#include "cards.h"

static const rf_fspec grid_f[] = {
    [RF_GRID_ID] = F_I("ID", FF_REQ | FF_POS, 0),
    [RF_GRID_CP] = F_I("CP", FF_DEFER | FF_NNEG, 0),
    [RF_GRID_X1] = F_R("X1", 0, 0.0),
    [RF_GRID_X2] = F_R("X2", 0, 0.0),
    [RF_GRID_X3] = F_R("X3", 0, 0.0),
    [RF_GRID_CD] = F_I("CD", FF_DEFER, 0),
    [RF_GRID_PS] = F_C("PS", FF_DEFER),
    [RF_GRID_SEID] = F_I("SEID", FF_DEFER | FF_NNEG, 0),
};

static int grid_check(rf_cardin *c)
{
    if (c->k[RF_GRID_CD] == RF_INT && c->v[RF_GRID_CD].i < -1)
        rf_in_err(c, RF_GRID_CD, "must be >= -1, got %lld", (long long)c->v[RF_GRID_CD].i);
    return 0;
}

const rf_cardspec rf_spec_GRID = {
    .name = "GRID",
    .idspace = ID_GRID,
    .nf = NF_N(grid_f),
    .f = grid_f,
    .check = grid_check,
    .doc = "grid point: location in CP, displacement system CD",
};

static const rf_fspec grdset_f[] = {
    F_X,
    [RF_GRDSET_CP] = F_IB("CP", FF_NNEG),
    F_X,
    F_X,
    F_X,
    [RF_GRDSET_CD] = F_IB("CD", 0),
    [RF_GRDSET_PS] = F_C("PS", 0),
    [RF_GRDSET_SEID] = F_IB("SEID", FF_NNEG),
};
const rf_cardspec rf_spec_GRDSET = {
    .name = "GRDSET",
    .idspace = ID_ONCE,
    .nf = NF_N(grdset_f),
    .f = grdset_f,
    .doc = "defaults for blank GRID CP, CD, PS, SEID (one per deck)",
};

static const rf_fspec cord2r_f[] = {
    [RF_CORD2R_CID] = F_I("CID", FF_REQ | FF_POS, 0),
    [RF_CORD2R_RID] = F_I("RID", FF_NNEG, 0),
    [RF_CORD2R_A1] = F_R("A1", 0, 0.0),
    [RF_CORD2R_A2] = F_R("A2", 0, 0.0),
    [RF_CORD2R_A3] = F_R("A3", 0, 0.0),
    [RF_CORD2R_B1] = F_R("B1", 0, 0.0),
    [RF_CORD2R_B2] = F_R("B2", 0, 0.0),
    [RF_CORD2R_B3] = F_R("B3", 0, 0.0),
    [RF_CORD2R_C1] = F_R("C1", 0, 0.0),
    [RF_CORD2R_C2] = F_R("C2", 0, 0.0),
    [RF_CORD2R_C3] = F_R("C3", 0, 0.0),
};

static int cord2r_check(rf_cardin *c)
{
    if (c->k[RF_CORD2R_RID] == RF_INT && c->v[RF_CORD2R_RID].i == c->v[RF_CORD2R_CID].i)
        rf_in_err(c, RF_CORD2R_RID, "a system cannot be defined in itself (RID = CID = %lld)",
                  (long long)c->v[RF_CORD2R_CID].i);
    return 0;
}
const rf_cardspec rf_spec_CORD2R = {
    .name = "CORD2R",
    .idspace = ID_CORD,
    .nf = NF_N(cord2r_f),
    .f = cord2r_f,
    .check = cord2r_check,
    .doc = "rectangular system from origin A, z-axis point B, xz-plane point C, given in RID",
};

static const rf_fspec cord1r_f[] = {
    [RF_CORD1R_CIDA] = F_I("CIDA", FF_REQ | FF_POS, 0),
    [RF_CORD1R_G1A] = F_I("G1A", FF_REQ | FF_POS, 0),
    [RF_CORD1R_G2A] = F_I("G2A", FF_REQ | FF_POS, 0),
    [RF_CORD1R_G3A] = F_I("G3A", FF_REQ | FF_POS, 0),
    [RF_CORD1R_CIDB] = F_IB("CIDB", FF_POS),
    [RF_CORD1R_G1B] = F_IB("G1B", FF_POS),
    [RF_CORD1R_G2B] = F_IB("G2B", FF_POS),
    [RF_CORD1R_G3B] = F_IB("G3B", FF_POS),
};

static int cord1r_check(rf_cardin *c)
{
    for (int b = 0; b < 2; b++) {
        int s = b * 4;
        if (b == 1 && c->k[RF_CORD1R_CIDB] == RF_BLANK) {
            for (int j = 1; j < 4; j++)
                if (c->k[s + j] != RF_BLANK) rf_in_err(c, (uint32_t)(s + j), "given without CIDB");
            break;
        }
        for (int j = 1; j < 4; j++) {
            if (c->k[s + j] == RF_BLANK) rf_in_err(c, (uint32_t)(s + j), "required field is blank");
            for (int q = j + 1; q < 4; q++)
                if (c->k[s + j] == RF_INT && c->v[s + j].i == c->v[s + q].i)
                    rf_in_err(c, (uint32_t)(s + q), "the three grids must differ, got %lld twice",
                              (long long)c->v[s + q].i);
        }
        if (b == 1) rf_in_id(c, ID_CORD, c->v[s].i, c->v[s].i);
    }
    return 0;
}
const rf_cardspec rf_spec_CORD1R = {
    .name = "CORD1R",
    .idspace = ID_CORD,
    .nf = NF_N(cord1r_f),
    .f = cord1r_f,
    .check = cord1r_check,
    .doc = "one or two rectangular systems from three grids each",
};

/* SPOINT/EPOINT: ID1 ID2 ... (any number of lines) or ID1 THRU ID2. */
static int points_parse(rf_cardin *c)
{
    static const rf_fspec id = F_I("ID", FF_POS, 0);
    static const rf_fspec any = F_T("ID", FT_IS, 0);
    uint32_t last = 0;
    for (uint32_t s = 0; s < c->nf; s++)
        if (!rf_in_blank(c, s)) last = s + 1;
    if (last == 0) {
        rf_in_err(c, 0, "required field is blank");
        return -1;
    }
    if (rf_in_reserve(c, last)) return -1;
    for (uint32_t s = 0; s < last; s++) {
        if (rf_in_blank(c, s)) continue;
        if (rf_in_get(c, s, &any)) continue;
        if (c->k[s] == RF_STR) {
            rf_in_err(c, s, "expected an ID or ID1 THRU ID2, got \"%.8s\"", c->v[s].s);
            continue;
        }
        if (rf_in_get(c, s, &id)) continue;
        int64_t lo = c->v[s].i, hi = lo;
        if (s + 1 < last && !rf_in_get(c, s + 1, &any) && rf_in_is_str(c, s + 1, "THRU")) {
            if (s + 2 >= last || rf_in_get(c, s + 2, &id)) {
                if (s + 2 >= last) rf_in_err(c, s + 1, "THRU without an upper ID");
                s += 2;
                continue;
            }
            hi = c->v[s + 2].i;
            if (hi < lo) {
                rf_in_err(c, s + 2, "THRU range goes backwards: %lld THRU %lld", (long long)lo,
                          (long long)hi);
                s += 2;
                continue;
            }
            s += 2;
        }
        rf_in_id(c, ID_GRID, lo, hi);
    }
    return 0;
}
const rf_cardspec rf_spec_SPOINT = {
    .name = "SPOINT",
    .idspace = ID_NONE,
    .parse = points_parse,
    .doc = "scalar points: ID list or ID1 THRU ID2",
    .layout = "`SPOINT ID1 ID2 ... ID8` (any number of continuation lines) or `SPOINT ID1 THRU "
              "ID2`; IDs > 0, shared with GRID IDs",
};
const rf_cardspec rf_spec_EPOINT = {
    .name = "EPOINT",
    .idspace = ID_NONE,
    .parse = points_parse,
    .doc = "extra points (dynamic analysis): ID list or ID1 THRU ID2",
    .layout = "`EPOINT ID1 ID2 ... ID8` (any number of continuation lines) or `EPOINT ID1 THRU "
              "ID2`; IDs > 0, shared with GRID IDs",
};
