/* Westwood's WWMath TCBSpline3DClass::Update_Tangents (tcbspline.cpp, C&C Generals source),
 * modelled in our own words: an inner key's incoming tangent weights the next chord by
 * ½(1-τ)(1-γ)(1-β) and the previous by ½(1-τ)(1+γ)(1+β), its outgoing the next by
 * ½(1-τ)(1+γ)(1-β) and the previous by ½(1-τ)(1-γ)(1+β) (eqs 6-7 with γ of the opposite sign),
 * times 2Δ/(t[i+1] - t[i-1]) of its side. An end tangent is the end chord times
 * ¼(1-τ)((1+γ)(1-β) + (1-γ)(1+β)) with key 0's dials at both ends, times twice its step over
 * the first plus the last step. In float. */
#include "engine_common.h"

static int tcb_build(Spline *s) {
    int n = s->n, d = s->dim, end = n - 1;
    if (allocate_tangents(s) != 0) return -1;
    real first = s->t[1] - s->t[0], last = s->t[end] - s->t[end - 1];
    real g0 = s->gam[0], b0 = s->bet[0];
    real weight = (real)0.25 * (1 - s->tau[0]) * ((1 + g0) * (1 - b0) + (1 - g0) * (1 + b0));
    for (int k = 0; k < d; k++) {
        real out0 = weight * (s->P[d + k] - s->P[k]) * (2 * first / (first + last));
        real in_end = weight * (s->P[end * d + k] - s->P[(end - 1) * d + k]) * (2 * last / (first + last));
        s->tout[k] = out0 / first;
        s->tin[end * d + k] = in_end / last;
    }
    for (int i = 1; i < end; i++) {
        real slack = 1 - s->tau[i], g = s->gam[i], b = s->bet[i];
        real k0 = (real)0.5 * slack * (1 - g) * (1 - b), k1 = (real)0.5 * slack * (1 + g) * (1 + b);
        real k2 = (real)0.5 * slack * (1 + g) * (1 - b), k3 = (real)0.5 * slack * (1 - g) * (1 + b);
        real before = s->t[i] - s->t[i - 1], after = s->t[i + 1] - s->t[i], total = s->t[i + 1] - s->t[i - 1];
        for (int k = 0; k < d; k++) {
            real back = s->P[i * d + k] - s->P[(i - 1) * d + k], ahead = s->P[(i + 1) * d + k] - s->P[i * d + k];
            s->tin[i * d + k] = (k0 * ahead + k1 * back) * (2 * before / total) / before;
            s->tout[i * d + k] = (k2 * ahead + k3 * back) * (2 * after / total) / after;
        }
    }
    return 0;
}
