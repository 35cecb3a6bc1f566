/* The elements' own checks on a built model (include/rflex/elem.h): what
 * only an element's formulation can tell, as NASTRAN's element matrix
 * generator does after the geometry is processed. */
#include "rflex/elem.h"

int rf_elem_check(const rf_model *m, rf_diags *dg)
{
    int bad = 0;
    for (size_t j = 0; j < m->nbeams; j++) {
        const rf_beam *e = &m->beams[j];
        if (!(e->pa || e->pb) || rf_beam_releases_ok(m, e)) continue;
        uint32_t line;
        const char *file = rf_model_where(m, e->card, &line);
        rf_diag_add(dg, RF_ERROR, file, line,
                    "%s %d: the pin flags PA = %d, PB = %d leave the element a mechanism",
                    e->bar ? "CBAR" : "CBEAM", e->id, e->pa, e->pb);
        bad = 1;
    }
    return bad ? -1 : 0;
}
