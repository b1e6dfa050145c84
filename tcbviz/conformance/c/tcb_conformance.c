/*
 * tcb_conformance.c: a reference C implementation of Kochanek-Bartels (TCB) splines, run
 * against tcbviz's conformance vectors. Copy it as the start of your own engine's harness:
 * replace tcb_build() and tcb_eval() with calls into your code, keep the rest.
 *
 *   cc -std=c99 -O2 -Wall -Wextra -o tcb_conformance tcb_conformance.c -lcjson -lm
 *   tcbviz vectors --out vectors.json && ./tcb_conformance vectors.json
 *   ./tcb_conformance --rule span vectors.json     # a tool that always uses the span rule
 *   ./tcb_conformance --rules span --ends natural,tangents --global-dials --no-match-speed vectors.json
 *                    # what a tool supports (VTK's spline): the other cases are not applicable
 *   cc -std=c99 -O2 -DTCB_FLOAT32 -o tcb_conformance32 tcb_conformance.c -lcjson -lm
 *   ./tcb_conformance32 --precision float32 vectors.json
 *                    # a tool that computes in float32, judged by each case's float32 tolerance
 *   cc -std=c99 -O2 -DTCB_FLOAT32 -DTCB_IMPLEMENTATION='"my_engine.c"' -o mine tcb_conformance.c -lcjson -lm
 *                    # the same harness around your tcb_build, in its own file
 *   ./tcb_conformance --record what-it-gave.json vectors.json
 *                    # keep every output the tool gave, for `tcbviz vectors --diagnose FILE`
 *
 * When a case fails, the first line is a diagnosis: which known variant of TCB reproduces
 * what the tool gave (a rule, ends, a dial convention, float32). tcbviz computes it, from a
 * recording of the tool's outputs: the harness runs `tcbviz vectors --diagnose` (or the
 * command in the TCBVIZ environment variable, e.g. "python3 -m tcbviz"); --no-diagnosis
 * leaves it out.
 *
 * It checks every quantity of every case and prints one FAIL line per failing case (the case
 * id, the first quantity that differed and how many more did), the failures counted by
 * quantity, by key or segment and by end condition, and a summary; the exit status is 0
 * when every applicable case passes, 1 when one fails, 2 on bad input.
 * Numbers are read from the C99 hex floats of the file (strtod reads them exactly).
 *
 * The equations are those of D. Eberly, "Kochanek-Bartels Cubic Splines (TCB Splines)"
 * (2003): the chord weights of eqs (6)-(7), the rules for uneven key times (eqs 8-11 and
 * the two rules shipped by VTK and the splines package), eqs (12)-(13) and eq (1).
 */
#define _XOPEN_SOURCE 700 /* popen, mkstemp, realpath: the recording and the diagnosis */
#include <cjson/cJSON.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <tgmath.h> /* fabs, fmax, sqrt in the precision of their argument */
#include <unistd.h>

#define MAXD 3

/* The arithmetic of the implementation under test: -DTCB_FLOAT32 builds it in float, as
 * most game and SDK engines are (run it with --precision float32). */
#ifdef TCB_FLOAT32
typedef float real;
#else
typedef double real;
#endif

typedef struct {
    int n, dim, closed, match_speed;
    const char *rule, *ends;
    real *P, *t, *tau, *gam, *bet; /* P: n x dim; t: n (n + 1 when closed) */
    real given[2][MAXD];           /* end tangents, when ends is "tangents" */
    real *tin, *tout;              /* n x dim: incoming and outgoing tangents */
} Spline;

/* ---- the implementation under test ---------------------------------------------------- */

/* -DTCB_IMPLEMENTATION='"my_engine.c"' keeps this harness and takes tcb_build from your file:
 * it fills s->tin and s->tout (n x dim, dX/dt per unit of time) from the keys, with this
 * file's Spline and real; eq (1) below evaluates them. Without it, the reference below. */
#ifdef TCB_IMPLEMENTATION
#include TCB_IMPLEMENTATION
#else

/* the largest-component-scaled Euclidean length: no overflow at 1e160, no underflow at 1e-160 */
static real length(const real *v, int dim) {
    real big = 0.0, sum = 0.0;
    for (int k = 0; k < dim; k++) big = fmax(big, fabs(v[k]));
    if (big == 0.0) return 0.0;
    for (int k = 0; k < dim; k++) sum += (v[k] / big) * (v[k] / big);
    return big * sqrt(sum);
}

/* Key i's neighbours: previous and next point and step, with the phantom keys of the ends. */
static void neighbours(const Spline *s, int i, real *prev, real *dp, real *next, real *dn) {
    int n = s->n, d = s->dim;
    const real *P = s->P, *t = s->t;
    if (s->closed) {
        memcpy(prev, P + ((i + n - 1) % n) * d, d * sizeof(real));
        memcpy(next, P + ((i + 1) % n) * d, d * sizeof(real));
        *dp = i > 0 ? t[i] - t[i - 1] : t[n] - t[n - 1];
        *dn = t[i + 1] - t[i];
        return;
    }
    int dup = strcmp(s->ends, "duplicate") == 0;
    if (i == 0) { /* phantom: the end point again, or its mirror 2 P0 - P1; other ends replace it */
        for (int k = 0; k < d; k++) prev[k] = dup ? P[k] : 2 * P[k] - P[d + k];
        memcpy(next, P + d, d * sizeof(real));
        *dp = *dn = t[1] - t[0];
    } else if (i == n - 1) {
        memcpy(prev, P + (n - 2) * d, d * sizeof(real));
        for (int k = 0; k < d; k++) next[k] = dup ? P[i * d + k] : 2 * P[i * d + k] - P[(n - 2) * d + k];
        *dp = *dn = t[n - 1] - t[n - 2];
    } else {
        memcpy(prev, P + (i - 1) * d, d * sizeof(real));
        memcpy(next, P + (i + 1) * d, d * sizeof(real));
        *dp = t[i] - t[i - 1];
        *dn = t[i + 1] - t[i];
    }
}

static int tcb_build(Spline *s) {
    int n = s->n, d = s->dim;
    s->tin = calloc((size_t)n * d, sizeof(real));
    s->tout = calloc((size_t)n * d, sizeof(real));
    if (!s->tin || !s->tout) return -1;
    for (int i = 0; i < n; i++) {
        real prev[MAXD], next[MAXD], dp, dn;
        neighbours(s, i, prev, &dp, next, &dn);
        real k1 = 1 - s->tau[i]; /* eqs (6)-(7): the chord weights a, b, c, d */
        real a = k1 * (1 + s->gam[i]) * (1 + s->bet[i]), b = k1 * (1 - s->gam[i]) * (1 - s->bet[i]);
        real c = k1 * (1 - s->gam[i]) * (1 + s->bet[i]), e = k1 * (1 + s->gam[i]) * (1 - s->bet[i]);
        real wp = dp / (dp + dn), wn = dn / (dp + dn); /* each step's share of the span */
        for (int k = 0; k < d; k++) {
            real cp = s->P[i * d + k] - prev[k], cn = next[k] - s->P[i * d + k];
            real vp = cp / dp, vn = cn / dn, *ti = s->tin + i * d + k, *to = s->tout + i * d + k;
            if (strcmp(s->rule, "eberly") == 0) { /* eqs (10)-(11) */
                *ti = (real)0.5 * (c * vp + e * vn);
                *to = (real)0.5 * (a * vp + b * vn);
            } else if (strcmp(s->rule, "kochanek-bartels") == 0) { /* eqs (8)-(9), per segment */
                *ti = wn * (c * vp + e * (dn / dp) * vn);
                *to = wp * (a * vp * (dp / dn) + b * vn);
            } else if (strcmp(s->rule, "span") == 0) { /* chords over the whole span */
                *ti = c * wp * vp + e * wn * vn;
                *to = a * wp * vp + b * wn * vn;
            } else if (strcmp(s->rule, "barry-goldman") == 0) {
                *ti = c * wn * vp + e * wp * vn;
                *to = a * wn * vp + b * wp * vn;
            } else {
                return -2;
            }
        }
        if (s->match_speed) { /* eqs (12)-(13): both sides to the harmonic mean of the lengths */
            real li = length(s->tin + i * d, d), lo = length(s->tout + i * d, d);
            real big = fmax(li, lo);
            if (big > 0.0) {
                real ri = li / big, ro = lo / big;
                for (int k = 0; k < d; k++) {
                    s->tin[i * d + k] *= 2 * ro / (ri + ro);
                    s->tout[i * d + k] *= 2 * ri / (ri + ro);
                }
            }
        }
    }
    if (strcmp(s->ends, "natural") == 0) { /* second derivative zero at both ends */
        for (int k = 0; k < d; k++) {
            real d0 = s->t[1] - s->t[0], d1 = s->t[n - 1] - s->t[n - 2];
            real c0 = s->P[d + k] - s->P[k], c1 = s->P[(n - 1) * d + k] - s->P[(n - 2) * d + k];
            if (n == 2) {
                s->tout[k] = s->tin[d + k] = c0 / d0;
            } else {
                s->tout[k] = (real)0.5 * (3 * c0 / d0 - s->tin[d + k]);
                s->tin[(n - 1) * d + k] = (real)0.5 * (3 * c1 / d1 - s->tout[(n - 2) * d + k]);
            }
        }
    } else if (strcmp(s->ends, "tangents") == 0) {
        for (int k = 0; k < d; k++) {
            s->tout[k] = s->given[0][k];
            s->tin[(n - 1) * d + k] = s->given[1][k];
        }
    }
    return 0;
}

#endif /* TCB_IMPLEMENTATION */

/* Eq (1) on segment i at time x: position, velocity and acceleration (order 0, 1, 2). */
static void tcb_eval(const Spline *s, int i, real x, int order, double *out) {
    int d = s->dim, j = (i + 1) % s->n;
    real t0 = s->t[i], delta = s->t[i + 1] - t0, u = (x - t0) / delta;
    for (int k = 0; k < d; k++) {
        real p0 = s->P[i * d + k], chord = s->P[j * d + k] - p0;
        real B = delta * s->tout[i * d + k], E = delta * s->tin[j * d + k];
        real C = 3 * chord - 2 * B - E, D = -2 * chord + B + E;
        if (order == 0) out[k] = p0 + u * (B + u * (C + u * D));
        else if (order == 1) out[k] = (B + u * (2 * C + 3 * u * D)) / delta;
        else out[k] = (2 * C + 6 * u * D) / (delta * delta);
    }
}

/* ---- reading the vectors and comparing ------------------------------------------------- */

static int bad_input = 0;

static double num(const cJSON *pair) { /* [decimal, hex]: the hex float, read exactly */
    const cJSON *hex = cJSON_GetArrayItem(pair, 1);
    if (!cJSON_IsString(hex)) { bad_input = 1; return NAN; }
    return strtod(hex->valuestring, NULL);
}

static double *nums(const cJSON *array, int *count) {
    int m = cJSON_GetArraySize(array);
    double *out = calloc(m ? (size_t)m : 1, sizeof(double));
    if (!out) { bad_input = 1; return NULL; }
    for (int i = 0; i < m; i++) out[i] = num(cJSON_GetArrayItem(array, i));
    if (count) *count = m;
    return out;
}

/* The same numbers as the tool reads them: rounded to its precision. */
static real *reals(const cJSON *array) {
    int m = cJSON_GetArraySize(array);
    real *out = calloc(m ? (size_t)m : 1, sizeof(real));
    if (!out) { bad_input = 1; return NULL; }
    for (int i = 0; i < m; i++) out[i] = (real)num(cJSON_GetArrayItem(array, i));
    return out;
}

static const char *text(const cJSON *obj, const char *key) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsString(v)) { bad_input = 1; return ""; }
    return v->valuestring;
}

static const cJSON *item(const cJSON *obj, const char *key) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!v) bad_input = 1;
    return v;
}

/* ---- the report: every failure, counted by what it is ---- */

static const char *QUANTITY[5] = {"incoming tangent", "outgoing tangent", "position", "velocity", "acceleration"};
static const char *ENDS[5] = {"natural", "duplicate", "reflect", "closed", "tangents"};
#define PLACES 64 /* keys and segments counted one by one; beyond, together */
static long by_quantity[5], by_key[PLACES + 1], by_segment[PLACES + 1], by_ends[5];
static int case_failures; /* the failures of the case being run */

static int index_of(const char *name, const char **names, int count) {
    for (int i = 0; i < count; i++)
        if (strcmp(name, names[i]) == 0) return i;
    return -1;
}

/* Whether got is within rtol * scale of the expected vector (null: nothing to compare); a
 * failure is counted under its quantity and place, and the first one of a case is kept in why. */
static int close_to(const double *got, const cJSON *want, int dim, double scale, double rtol,
                    char *why, size_t size, const char *what, int quantity, int place, int is_key) {
    if (cJSON_IsNull(want)) return 1;
    for (int k = 0; k < dim; k++) {
        double w = num(cJSON_GetArrayItem(want, k));
        if (!(fabs(got[k] - w) <= rtol * scale)) {
            if (case_failures++ == 0)
                snprintf(why, size, "%s: coordinate %d is %.17g, expected %.17g", what, k, got[k], w);
            by_quantity[quantity]++;
            (is_key ? by_key : by_segment)[place < PLACES ? place : PLACES]++;
            return 0;
        }
    }
    return 1;
}

/* ---- what the tool declares it supports: the other cases are not applicable ---- */

static const char *only_rules, *only_ends; /* comma-separated lists, or NULL: every one */
static int global_dials_only, no_match_speed;

static int listed(const char *list, const char *name) {
    size_t len = strlen(name);
    for (const char *at = list; (at = strstr(at, name)) != NULL; at += len)
        if ((at == list || at[-1] == ',') && (at[len] == ',' || at[len] == '\0')) return 1;
    return 0;
}

static int same_everywhere(const cJSON *values) {
    const cJSON *first = cJSON_GetArrayItem(values, 0), *v;
    cJSON_ArrayForEach(v, values)
        if (num(v) != num(first)) return 0;
    return 1;
}

/* Why the declared tool cannot express case c, or NULL when it can. */
static const char *refused(const cJSON *c) {
    if (only_rules && !listed(only_rules, text(c, "rule"))) return "rule not declared";
    if (only_ends && !listed(only_ends, text(c, "ends"))) return "end condition not declared";
    if (no_match_speed && cJSON_IsTrue(item(c, "match_speed"))) return "speed matching not declared";
    if (global_dials_only && !(same_everywhere(item(c, "tension")) && same_everywhere(item(c, "continuity")) &&
                               same_everywhere(item(c, "bias"))))
        return "per-key dials not declared";
    return NULL;
}

/* ---- the recording of what the tool gave, for tcbviz's diagnosis ---- */

static cJSON *recorded; /* case id -> outputs, or NULL when nothing is recorded */

static cJSON *number(double x) { /* JSON has no infinities or NaN: those become strings */
    if (isfinite(x)) return cJSON_CreateNumber(x);
    return cJSON_CreateString(isnan(x) ? "NaN" : x > 0 ? "Infinity" : "-Infinity");
}

static cJSON *vector(const double *v, int dim) {
    cJSON *out = cJSON_CreateArray();
    for (int k = 0; k < dim; k++) cJSON_AddItemToArray(out, number(v[k]));
    return out;
}

/* The case's tolerance per quantity (tangent, position, velocity, acceleration) under the
 * chosen precision, or why the case cannot be judged in it (NULL when it can). float32 uses
 * the case's own float32.rtol: the file's rtol scaled by float32's epsilon, plus twice what
 * rounding the inputs to float32 does to this case. */
static const char *case_tolerance(const cJSON *c, const cJSON *rtol, int float32, double tol[4]) {
    static const char *names[4] = {"tangent", "position", "velocity", "acceleration"};
    if (!float32) {
        for (int q = 0; q < 4; q++) tol[q] = num(item(rtol, names[q]));
        return NULL;
    }
    const cJSON *profile = item(c, "float32");
    if (!profile) return NULL; /* malformed: bad_input is set */
    const cJSON *own = cJSON_GetObjectItemCaseSensitive(profile, "rtol");
    if (!own) return text(profile, "not_applicable");
    for (int q = 0; q < 4; q++) tol[q] = num(own);
    return NULL;
}

static void free_spline(Spline *s) {
    free(s->P); free(s->t); free(s->tau); free(s->gam); free(s->bet); free(s->tin); free(s->tout);
}

static int run_case(const cJSON *c, const double tol[4], const char *forced_rule, char *why, size_t size) {
    Spline s = {0};
    int ok = 1, nt = 0;
    const cJSON *points = item(c, "points");
    s.n = cJSON_GetArraySize(points);
    s.dim = (int)item(c, "dim")->valuedouble;
    if (s.dim < 1 || s.dim > MAXD || s.n < 2) { bad_input = 1; return 0; }
    s.rule = forced_rule ? forced_rule : text(c, "rule");
    s.ends = text(c, "ends");
    s.closed = strcmp(s.ends, "closed") == 0;
    s.match_speed = cJSON_IsTrue(item(c, "match_speed"));
    s.P = calloc((size_t)s.n * s.dim, sizeof(real));
    double *times = nums(item(c, "times"), &nt); /* the file's times, for the scales */
    if (!s.P || !times) { bad_input = 1; free(times); free_spline(&s); return 0; }
    for (int i = 0; i < s.n; i++)
        for (int k = 0; k < s.dim; k++)
            s.P[i * s.dim + k] = (real)num(cJSON_GetArrayItem(cJSON_GetArrayItem(points, i), k));
    s.t = reals(item(c, "times"));
    s.tau = reals(item(c, "tension"));
    s.gam = reals(item(c, "continuity"));
    s.bet = reals(item(c, "bias"));
    if (strcmp(s.ends, "tangents") == 0) {
        const cJSON *given = item(c, "end_tangents");
        for (int e = 0; e < 2; e++)
            for (int k = 0; k < s.dim; k++)
                s.given[e][k] = (real)num(cJSON_GetArrayItem(cJSON_GetArrayItem(given, e), k));
    }
    if (bad_input || tcb_build(&s) != 0) { bad_input = 1; ok = 0; goto done; }

    cJSON *record = NULL, *incoming = NULL, *outgoing = NULL, *samples = NULL;
    if (recorded) {
        record = cJSON_AddObjectToObject(recorded, text(c, "id"));
        incoming = cJSON_AddArrayToObject(record, "incoming");
        outgoing = cJSON_AddArrayToObject(record, "outgoing");
        samples = cJSON_AddArrayToObject(record, "samples");
    }
    const cJSON *key;
    cJSON_ArrayForEach(key, item(c, "keys")) {
        int i = (int)item(key, "index")->valuedouble;
        double scale = num(item(key, "scale")), tin[MAXD], tout[MAXD];
        for (int k = 0; k < s.dim; k++) tin[k] = s.tin[i * s.dim + k], tout[k] = s.tout[i * s.dim + k];
        if (record) {
            cJSON_AddItemToArray(incoming, vector(tin, s.dim));
            cJSON_AddItemToArray(outgoing, vector(tout, s.dim));
        }
        char what[64];
        snprintf(what, sizeof what, "incoming tangent of key %d", i);
        ok &= close_to(tin, item(key, "incoming"), s.dim, scale, tol[0], why, size, what, 0, i, 1);
        snprintf(what, sizeof what, "outgoing tangent of key %d", i);
        ok &= close_to(tout, item(key, "outgoing"), s.dim, scale, tol[0], why, size, what, 1, i, 1);
    }
    static const char *quantity[3] = {"position", "velocity", "acceleration"};
    const cJSON *sample;
    cJSON_ArrayForEach(sample, item(c, "samples")) {
        int i = (int)item(sample, "segment")->valuedouble;
        double x = num(item(sample, "t")), delta = times[i + 1] - times[i];
        double scale = num(item(cJSON_GetArrayItem(item(c, "segments"), i), "scale"));
        cJSON *orders = record ? cJSON_CreateArray() : NULL;
        if (record) cJSON_AddItemToArray(samples, orders);
        for (int order = 0; order < 3; order++) {
            double got[MAXD];
            char what[128];
            tcb_eval(&s, i, (real)x, order, got);
            if (record) cJSON_AddItemToArray(orders, vector(got, s.dim));
            snprintf(what, sizeof what, "%s of segment %d at t=%.17g (%s)", quantity[order], i, x, text(sample, "where"));
            ok &= close_to(got, item(sample, quantity[order]), s.dim, scale / pow(delta, order), tol[1 + order],
                           why, size, what, 2 + order, i, 0);
        }
    }
done:
    free(times);
    free_spline(&s);
    return ok;
}

static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 20, len = 0, got;
    char *buf = malloc(cap + 1);
    while (buf && (got = fread(buf + len, 1, cap - len, f)) > 0) {
        len += got;
        if (len == cap) {
            char *bigger = realloc(buf, 2 * cap + 1);
            if (!bigger) { free(buf); buf = NULL; break; }
            buf = bigger;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) buf[len] = '\0';
    return buf;
}

static FILE *out; /* the report, held back so that the diagnosis can come first */

static void print_counts(const char *what, const long *counts, const char **names, int count) {
    int any = 0;
    for (int i = 0; i < count; i++) any |= counts[i] != 0;
    if (!any) return;
    fprintf(out, "  by %s:", what);
    for (int i = 0, first = 1; i < count; i++)
        if (counts[i]) { fprintf(out, "%s %s %ld", first ? "" : ",", names[i], counts[i]); first = 0; }
    fprintf(out, "\n");
}

static void print_places(const char *what, const long *counts) {
    char names[PLACES + 1][32];
    const char *pointers[PLACES + 1];
    for (int i = 0; i <= PLACES; i++) {
        if (i < PLACES) snprintf(names[i], sizeof names[i], "%s %d", what, i);
        else snprintf(names[i], sizeof names[i], "%ss %d and on", what, PLACES);
        pointers[i] = names[i];
    }
    print_counts(what, counts, pointers, PLACES + 1);
}

/* Print tcbviz's one-sentence diagnosis of the recording at path, or why there is none. */
static void print_diagnosis(const char *path) {
    const char *tcbviz = getenv("TCBVIZ");
    char command[PATH_MAX + 2048], line[2048] = "";
    if (!tcbviz || !*tcbviz) tcbviz = "tcbviz";
    if (strchr(path, '\'')) {
        printf("diagnosis: unavailable: the recording's path holds a quote; run `%s vectors --diagnose FILE`\n", tcbviz);
        return;
    }
    if (snprintf(command, sizeof command, "%s vectors --diagnose '%s' 2>&1", tcbviz, path) >= (int)sizeof command) {
        printf("diagnosis: unavailable: the command to run tcbviz is too long; run `%s vectors --diagnose FILE`\n", tcbviz);
        return;
    }
    fflush(stdout);
    FILE *p = popen(command, "r");
    if (p && !fgets(line, sizeof line, p)) line[0] = '\0';
    int status = p ? pclose(p) : -1;
    line[strcspn(line, "\n")] = '\0';
    if (status == 0 && strncmp(line, "diagnosis: ", 11) == 0) {
        printf("%s\n", line);
    } else {
        printf("diagnosis: unavailable: `%s vectors --diagnose` did not run (%s); set TCBVIZ to "
               "tcbviz's command, e.g. TCBVIZ=\"python3 -m tcbviz\", or keep --record FILE for later\n",
               tcbviz, line[0] ? line : "no output");
    }
}

/* Where the recording goes: what a link at path names, or path itself when nothing is there
 * yet; NULL (said on stderr) when something other than a regular file is there, a folder, a
 * FIFO or a device, which the harness never replaces. */
static const char *record_target(const char *path, char *resolved) {
    struct stat info;
    if (stat(path, &info) != 0) return path;
    if (!S_ISREG(info.st_mode)) {
        fprintf(stderr, "tcb_conformance: cannot write the recording %s: it is not a regular file (a folder, a "
                        "FIFO or a device), and the harness replaces only regular files\n", path);
        return NULL;
    }
    return realpath(path, resolved) ? resolved : path;
}

/* Whether text went whole into f, which is then closed (f may be NULL: nothing opened). */
static int write_whole(FILE *f, const char *text) {
    int written = f && fputs(text, f) != EOF;
    if (f && fclose(f) != 0) written = 0;
    return written;
}

/* Write the recording of what the tool gave: to record_path (whole, or not at all), or to a
 * temporary file for the diagnosis, which is then printed first. 0 when it cannot be written. */
static int finish_recording(const char *record_path, int diagnose, int float32, const cJSON *doc) {
    cJSON *top = cJSON_CreateObject();
    const cJSON *version = cJSON_GetObjectItemCaseSensitive(doc, "version");
    cJSON_AddStringToObject(top, "format", "tcbviz-conformance-recording");
    cJSON_AddNumberToObject(top, "version", 1);
    cJSON_AddNumberToObject(top, "vectors_version", cJSON_IsNumber(version) ? version->valuedouble : 0);
    cJSON_AddStringToObject(top, "precision", float32 ? "float32" : "float64");
    cJSON_AddItemToObject(top, "cases", recorded);
    recorded = NULL;
    char *json = cJSON_PrintUnformatted(top), partial[PATH_MAX + 16], temporary[] = "/tmp/tcb_conformance-XXXXXX";
    cJSON_Delete(top);
    if (!json) return 0;
    int ok = 1;
    if (record_path) { /* a partial file beside it, renamed once whole */
        int fits = snprintf(partial, sizeof partial, "%s.partial", record_path) < (int)sizeof partial;
        if (!fits || !write_whole(fopen(partial, "w"), json) || rename(partial, record_path) != 0) {
            fprintf(stderr, "tcb_conformance: cannot write the recording %s\n", record_path);
            if (fits) remove(partial);
            ok = 0;
        }
    }
    if (diagnose && ok) {
        const char *path = record_path;
        if (!path) {
            int fd = mkstemp(temporary);
            path = write_whole(fd >= 0 ? fdopen(fd, "w") : NULL, json) ? temporary : NULL;
        }
        if (path) print_diagnosis(path);
        else printf("diagnosis: unavailable: no temporary file for the recording\n");
        if (!record_path) remove(temporary);
    }
    free(json);
    return ok;
}

int main(int argc, char **argv) {
    const char *forced_rule = NULL, *path = NULL, *record_path = NULL;
    int float32 = 0, diagnosis = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--rule") == 0 && i + 1 < argc) forced_rule = argv[++i];
        else if (strcmp(argv[i], "--record") == 0 && i + 1 < argc) record_path = argv[++i];
        else if (strcmp(argv[i], "--no-diagnosis") == 0) diagnosis = 0;
        else if (strcmp(argv[i], "--precision") == 0 && i + 1 < argc && strcmp(argv[i + 1], "float64") == 0) i++;
        else if (strcmp(argv[i], "--precision") == 0 && i + 1 < argc && strcmp(argv[i + 1], "float32") == 0)
            float32 = 1, i++;
        else if (strcmp(argv[i], "--rules") == 0 && i + 1 < argc) only_rules = argv[++i];
        else if (strcmp(argv[i], "--ends") == 0 && i + 1 < argc) only_ends = argv[++i];
        else if (strcmp(argv[i], "--global-dials") == 0) global_dials_only = 1;
        else if (strcmp(argv[i], "--no-match-speed") == 0) no_match_speed = 1;
        else if (argv[i][0] == '-') { path = NULL; break; } /* an unknown option: the usage */
        else path = argv[i];
    }
    if (!path) {
        fprintf(stderr, "usage: %s [--rule RULE] [--rules R1,R2] [--ends E1,E2] [--global-dials] "
                        "[--no-match-speed] [--precision float64|float32] [--record FILE] [--no-diagnosis] "
                        "VECTORS.json\n", argv[0]);
        return 2;
    }
    char resolved[PATH_MAX];
    if (record_path && !(record_path = record_target(record_path, resolved))) return 2;
    char *body = slurp(path);
    if (!body) { fprintf(stderr, "tcb_conformance: cannot read %s\n", path); return 2; }
    cJSON *doc = cJSON_Parse(body);
    free(body);
    if (!doc) { fprintf(stderr, "tcb_conformance: %s is not JSON\n", path); return 2; }
    const cJSON *rtol = item(item(doc, "tolerance"), "rtol"), *cases = item(doc, "cases"), *c;
    int passed = 0, failed = 0, not_applicable = 0;
    out = tmpfile();
    if (!out) { fprintf(stderr, "tcb_conformance: cannot hold the report (tmpfile)\n"); cJSON_Delete(doc); return 2; }
    if (record_path || diagnosis) recorded = cJSON_CreateObject();
    if (bad_input || !cJSON_IsArray(cases) || cJSON_GetArraySize(cases) == 0) {
        fprintf(stderr, "tcb_conformance: %s holds no conformance vectors (no tolerance or no cases)\n", path);
        cJSON_Delete(doc);
        return 2;
    }
    cJSON_ArrayForEach(c, cases) {
        char why[512] = "";
        double tol[4];
        case_failures = 0;
        const char *outside = case_tolerance(c, rtol, float32, tol);
        if (outside || refused(c)) {
            not_applicable++;
        } else if (run_case(c, tol, forced_rule, why, sizeof why)) {
            passed++;
        } else {
            failed++;
            int ends = index_of(text(c, "ends"), ENDS, 5);
            if (ends >= 0) by_ends[ends]++;
            if (case_failures > 1) fprintf(out, "FAIL %s: %s (and %d more)\n", text(c, "id"), why, case_failures - 1);
            else fprintf(out, "FAIL %s: %s\n", text(c, "id"), why);
        }
        if (bad_input) {
            fprintf(stderr, "tcb_conformance: case %s of %s is malformed\n", text(c, "id"), path);
            cJSON_Delete(doc);
            return 2;
        }
    }
    if (passed + failed == 0) { /* nothing was run: no pass to report */
        fprintf(stderr, "tcb_conformance: no case is applicable to what was declared; rules are eberly, "
                        "kochanek-bartels, span, barry-goldman; ends natural, duplicate, reflect, closed, tangents\n");
        cJSON_Delete(doc);
        return 2;
    }
    if (failed) {
        fprintf(out, "failures by what they are (count of failing quantities, or of cases):\n");
        print_counts("quantity", by_quantity, QUANTITY, 5);
        print_places("key", by_key);
        print_places("segment", by_segment);
        print_counts("ends", by_ends, ENDS, 5);
    }
    fprintf(out, "%d passed, %d failed, %d not applicable, of %d cases%s\n", passed, failed, not_applicable,
            passed + failed + not_applicable, float32 ? " (the float32 profile)" : "");
    int status = failed ? 1 : 0;
    if (recorded && !finish_recording(record_path, failed && diagnosis, float32, doc)) status = 2;
    char buffer[4096];
    size_t got;
    rewind(out);
    while ((got = fread(buffer, 1, sizeof buffer, out)) > 0) fwrite(buffer, 1, got, stdout);
    fclose(out);
    cJSON_Delete(doc);
    return status;
}
