/* id Software's Doom 3, idCurve_KochanekBartelsSpline (neo/idlib/math/Curve.h), modelled in
 * our own words: TangentsForIndex weights the previous chord by ½ adj (1-τ)(1+γ)(1+β) and the
 * next by ½ adj (1-τ)(1-γ)(1-β) leaving a key, (1-γ)(1+β) and (1+γ)(1-β) arriving, with
 * adj = 2Δ/(t[i+1] - t[i-1]) of that side's segment: the span rule, in float. Beyond the ends
 * the mirrored key one step away (BT_FREE); a loop wraps (BT_CLOSED). */
#include "engine_common.h"

static int tcb_build(Spline *s) {
    if (allocate_tangents(s) != 0) return -1;
    for (int i = 0; i < s->n; i++) {
        real tp = time_at(s, i - 1), t0 = time_at(s, i), tn = time_at(s, i + 1);
        real slack = 1 - s->tau[i], g = s->gam[i], b = s->bet[i];
        real adj_out = 2 * (tn - t0) / (tn - tp), adj_in = 2 * (t0 - tp) / (tn - tp);
        for (int k = 0; k < s->dim; k++) {
            real back = value_at(s, i, k) - value_at(s, i - 1, k), ahead = value_at(s, i + 1, k) - value_at(s, i, k);
            real out = (real)0.5 * adj_out * slack * ((1 - g) * (1 - b) * ahead + (1 + g) * (1 + b) * back);
            real in = (real)0.5 * adj_in * slack * ((1 + g) * (1 - b) * ahead + (1 - g) * (1 + b) * back);
            s->tout[i * s->dim + k] = out / (tn - t0); /* per segment, over its duration: dX/dt */
            s->tin[i * s->dim + k] = in / (t0 - tp);
        }
    }
    return 0;
}
