/* Qt's QEasingCurve TCB segments (src/corelib/tools/qeasingcurve.cpp, tcbToBezier), modelled
 * in our own words: each segment's Bezier handles are eqs (6)-(7) with uniform steps, in the
 * segment's own 0..1 parameter, ½(1-τ)((1+β)(1+γ) c₋ + (1-β)(1-γ) c₊) leaving a key and
 * ½(1-τ)((1+β)(1-γ) c₋ + (1-β)(1+γ) c₊) arriving; the first point takes β = -1 and the last
 * β = +1, so their missing chord drops out. In qreal (double); the path toCubicSpline() holds. */
#include "engine_common.h"

static int tcb_build(Spline *s) {
    int n = s->n, d = s->dim;
    if (allocate_tangents(s) != 0) return -1;
    for (int i = 0; i < n; i++) {
        real slack = 1 - s->tau[i], g = s->gam[i], b = i == 0 ? -1 : i == n - 1 ? 1 : s->bet[i];
        for (int k = 0; k < d; k++) {
            real back = i > 0 ? s->P[i * d + k] - s->P[(i - 1) * d + k] : 0;
            real ahead = i < n - 1 ? s->P[(i + 1) * d + k] - s->P[i * d + k] : 0;
            real out = (real)0.5 * slack * ((1 + b) * (1 + g) * back + (1 - b) * (1 - g) * ahead);
            real in = (real)0.5 * slack * ((1 + b) * (1 - g) * back + (1 - b) * (1 + g) * ahead);
            if (i < n - 1) s->tout[i * d + k] = out / (s->t[i + 1] - s->t[i]); /* stretched */
            if (i > 0) s->tin[i * d + k] = in / (s->t[i] - s->t[i - 1]);
        }
    }
    return 0;
}
