/* lib3ds 2.0's pos_key_setup (lib3ds_track.c), modelled in our own words: fp = Δ₋/dt and
 * fn = Δ₊/dt with dt half the span, each moved toward 1 by c = |γ| (fp + c - c fp); the
 * incoming tangent ds is ½(1-τ)(1-γ)(1+β) fp times the previous chord plus ½(1-τ)(1+γ)(1-β) fp
 * times the next, the outgoing dd the same with (1+γ)(1+β), (1-γ)(1-β) and fn. An end key
 * copies its one chord to the missing side, fp = fn = 1; a smooth track wraps. In float. */
#include "engine_common.h"

static int tcb_build(Spline *s) {
    int n = s->n, d = s->dim;
    if (allocate_tangents(s) != 0) return -1;
    for (int i = 0; i < n; i++) {
        int has_prev = s->closed || i > 0, has_next = s->closed || i < n - 1;
        real tp = time_at(s, i - 1), t0 = time_at(s, i), tn = time_at(s, i + 1), fp = 1, fn = 1;
        if (has_prev && has_next) {
            real dt = (real)0.5 * (tn - tp), c = fabs(s->gam[i]);
            fp = (t0 - tp) / dt;
            fn = (tn - t0) / dt;
            fp = fp + c - c * fp;
            fn = fn + c - c * fn;
        }
        real cm = 1 - s->gam[i], tm = (real)0.5 * (1 - s->tau[i]), cp = 2 - cm, bm = 1 - s->bet[i], bp = 2 - bm;
        for (int k = 0; k < d; k++) {
            real back = has_prev ? value_at(s, i, k) - value_at(s, i - 1, k) : 0;
            real ahead = has_next ? value_at(s, i + 1, k) - value_at(s, i, k) : back;
            if (!has_prev) back = ahead;
            real ds = tm * cm * bp * fp * back + tm * cp * bm * fp * ahead;
            real dd = tm * cp * bp * fn * back + tm * cm * bm * fn * ahead;
            if (has_prev) s->tin[i * d + k] = ds / (t0 - tp); /* per segment, over its duration */
            if (has_next) s->tout[i * d + k] = dd / (tn - t0);
        }
    }
    return 0;
}
