/* What the engine models below share: the tangent arrays, and a key's neighbours the way the
 * engines reach them (written for tcbviz's tests; no engine's code). Included by each model,
 * which the harness includes with -DTCB_IMPLEMENTATION. */

static inline int allocate_tangents(Spline *s) {
    s->tin = calloc((size_t)s->n * s->dim, sizeof(real));
    s->tout = calloc((size_t)s->n * s->dim, sizeof(real));
    return s->tin && s->tout ? 0 : -1;
}

/* Coordinate k of key i, for i from -1 to n: a loop wraps, an open curve mirrors its end key
 * (P0 - (P1 - P0)), as Doom 3's ValueForIndex does. */
static inline real value_at(const Spline *s, int i, int k) {
    int n = s->n, d = s->dim;
    if (s->closed) return s->P[((i % n + n) % n) * d + k];
    if (i < 0) return 2 * s->P[k] - s->P[d + k];
    if (i > n - 1) return 2 * s->P[(n - 1) * d + k] - s->P[(n - 2) * d + k];
    return s->P[i * d + k];
}

/* The time of key i, for i from -1 to n (n + 1 when closed): a loop repeats its period, an open
 * curve steps back (forward) by its first (last) step, as Doom 3's TimeForIndex does. */
static inline real time_at(const Spline *s, int i) {
    int n = s->n;
    const real *t = s->t;
    int last = s->closed ? n : n - 1; /* a loop's times run to its return, t[n] */
    if (i < 0) return s->closed ? t[n - 1] - (t[n] - t[0]) : t[0] - (t[1] - t[0]);
    if (i > last) return s->closed ? t[1] + (t[n] - t[0]) : t[n - 1] + (t[n - 1] - t[n - 2]);
    return t[i];
}
