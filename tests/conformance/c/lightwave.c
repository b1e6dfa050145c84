/* The LightWave SDK's envelope.c (Ernie Wright), modelled in our own words: outgoing() and
 * incoming() take Δ/(t[i+1] - t[i-1]) of the chords weighted by (1-τ)(1±γ)(1±β): the span
 * rule. The first key, with no previous one, leaves along the next chord times (1-τ)(1-γ)(1-β)
 * alone, the last arrives along the previous one times (1-τ)(1-γ)(1+β): twice the duplicate
 * end's tangents. One envelope per channel, in float. */
#include "engine_common.h"

static int tcb_build(Spline *s) {
    int n = s->n, d = s->dim;
    if (allocate_tangents(s) != 0) return -1;
    for (int i = 0; i < n; i++) {
        real slack = 1 - s->tau[i], g = s->gam[i], b = s->bet[i];
        for (int k = 0; k < d; k++) {
            real here = s->P[i * d + k];
            if (i < n - 1) {
                real step = s->t[i + 1] - s->t[i], ahead = s->P[(i + 1) * d + k] - here;
                real out = slack * (1 - g) * (1 - b) * ahead;
                if (i > 0) {
                    real back = here - s->P[(i - 1) * d + k];
                    out = step / (s->t[i + 1] - s->t[i - 1]) * (slack * (1 + g) * (1 + b) * back + out);
                }
                s->tout[i * d + k] = out / step;
            }
            if (i > 0) {
                real step = s->t[i] - s->t[i - 1], back = here - s->P[(i - 1) * d + k];
                real in = slack * (1 - g) * (1 + b) * back;
                if (i < n - 1) {
                    real ahead = s->P[(i + 1) * d + k] - here;
                    in = step / (s->t[i + 1] - s->t[i - 1]) * (slack * (1 + g) * (1 - b) * ahead + in);
                }
                s->tin[i * d + k] = in / step;
            }
        }
    }
    return 0;
}
