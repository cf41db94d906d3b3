/*
 * Compiled kernel of the numeric classifier (apo_sym.core.numeric).
 *
 * The same decision as the NumPy reference (_rows and _decide_block in numeric.py),
 * operation for operation: every floating-point value is computed by the same
 * sequence of IEEE-754 double operations (+, -, *, /, sqrt, frexp, ldexp, fabs,
 * comparisons), so the results are bit-identical.  Built with -ffp-contract=off so
 * that no multiply-add is fused; no -march flag, so one build runs everywhere (an
 * AVX2 clone of the hot functions is chosen at run time).
 *
 * W configurations are decided at once, one per vector lane.  The body of that
 * decision is in _kernel_group.h, instantiated three times: every contact present
 * and ordinary with m <= SMALL_LIMIT a compile-time constant (loops unrolled), the
 * same for any m, and a general body (absent contacts, validity, scales that need
 * ldexp).  The quadruples are not enumerated: for each triple, the fourth contacts
 * completing a positive circuit are an intersection of bit sets (m <= 64).
 *
 * decide(p, n, present, tol, table, want_masks, want_unsure, workers)
 *   p, n      float64 (N, m, 2), C-contiguous; present bool (N, m) or None
 *   table     int8 (4, 4, 3, 3): signature -> state code (-1: undecided)
 *   returns   (codes int8 (N,), z bool (N, m) or None, zn bool (N, m) or None,
 *              unsure bool (N,) or None), or None if a contact is invalid (the
 *              caller validates and names it)
 * Configurations are split into contiguous ranges, one per worker thread; the GIL
 * is released while they run.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#pragma GCC diagnostic ignored "-Wpsabi" /* vector arguments of inlined helpers only */

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_M 64

/* ---- vectors of W configurations, one per lane (portable GCC vector extensions) ----
 *
 * Lanes are independent: each IEEE-754 operation on a lane is the operation the
 * NumPy reference performs on that configuration, so lane-parallel evaluation keeps
 * the results bit-identical.  Subsets of contacts are uint64 bit sets (m <= 64). */

#define W 4
typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vi __attribute__((vector_size(8 * W)));
typedef uint64_t vu __attribute__((vector_size(8 * W)));

typedef struct {
    const double *p, *n;
    const npy_bool *present;
    double tol;
    const int8_t *table;
    int8_t *codes;
    npy_bool *z, *zn, *unsure;
    npy_intp start, stop;
    int m, failed, invalid;
} Job;

/* Per-pair work of one group of W configurations (allocated once per thread). */
typedef struct {
    vd *x0, *x1, *x2, *sine;
    vi *indep, *nsign, *pn;
    vu *pos, *neg; /* pos[ij]: bit l set when the triple i<j<l has D > 0 (not flat) */
} Work;

#define ALWAYS_INLINE inline __attribute__((always_inline))

static ALWAYS_INLINE vd vsel(vi mask, vd x, vd y) { return (vd)(((vi)x & mask) | ((vi)y & ~mask)); }
static ALWAYS_INLINE vi vseli(vi mask, vi x, vi y) { return (x & mask) | (y & ~mask); }
static ALWAYS_INLINE vd vabs(vd x) { return (vd)((vi)x & INT64_MAX); }
static ALWAYS_INLINE vd vmax(vd x, vd y) { return vsel(x >= y, x, y); }
static ALWAYS_INLINE int any(vi x)
{
    int64_t r = 0;
    for (int l = 0; l < W; l++) r |= x[l];
    return r != 0;
}
static ALWAYS_INLINE vd vsqrt(vd x)
{
    vd r;
    for (int l = 0; l < W; l++) r[l] = __builtin_sqrt(x[l]);
    return r;
}
/* index of the pair i < j among the pairs of m contacts in lexicographic order */
static ALWAYS_INLINE int pair_index(int i, int j, int m) { return i * (2 * m - i - 1) / 2 + j - i - 1; }

/* The factor 2^-e with e the exponent frexp gives for f (f = g 2^e, 1/2 <= |g| < 1;
 * e = 0 for f = 0), so that multiplying by it is numpy.ldexp(x, -e).  Lanes where
 * 2^-e is not a normal double, or f is subnormal, are set in *odd: the caller
 * applies ldexp there, as the reference does. */
static ALWAYS_INLINE vd scale_of(vd f, vi *odd)
{
    vi bits = (vi)f;
    vi biased = (bits >> 52) & 0x7ff;
    vi zero = f == 0.0;
    vi e = (biased - 1022) & ~zero;
    *odd = ((biased == 0) & ~zero) | (e > 1022);
    return (vd)((1023 - e) << 52);
}
/* ldexp(x, -e(f)) lane by lane, for the lanes in odd */
static void scale_odd_lanes(vd *x, vd f, vi odd)
{
    for (int l = 0; l < W; l++)
        if (odd[l]) {
            int e = 0;
            frexp(f[l], &e);
            (*x)[l] = ldexp((*x)[l], -e);
        }
}

#define SMALL_LIMIT 5 /* larger m: unrolling costs minutes of compilation */

/* Contacts j and j + 1 of the W configurations at rows[0..W-1]: the 4 x 4 transpose
 * of their coordinates (x_j, y_j, x_j+1, y_j+1), one vector per coordinate. */
static ALWAYS_INLINE void transpose_pairs(const double *const rows[W], int j, vd *c0, vd *c1,
                                          vd *c2, vd *c3)
{
#if W == 4
    vd r[4];
    typedef double vd_unaligned __attribute__((vector_size(8 * W), aligned(8)));
    for (int l = 0; l < 4; l++) r[l] = *(const vd_unaligned *)(rows[l] + 2 * j);
    vd t0 = __builtin_shuffle(r[0], r[1], (vi){0, 4, 2, 6});
    vd t1 = __builtin_shuffle(r[0], r[1], (vi){1, 5, 3, 7});
    vd t2 = __builtin_shuffle(r[2], r[3], (vi){0, 4, 2, 6});
    vd t3 = __builtin_shuffle(r[2], r[3], (vi){1, 5, 3, 7});
    *c0 = __builtin_shuffle(t0, t2, (vi){0, 1, 4, 5});
    *c1 = __builtin_shuffle(t1, t3, (vi){0, 1, 4, 5});
    *c2 = __builtin_shuffle(t0, t2, (vi){2, 3, 6, 7});
    *c3 = __builtin_shuffle(t1, t3, (vi){2, 3, 6, 7});
#else
    for (int l = 0; l < W; l++) {
        (*c0)[l] = rows[l][2 * j], (*c1)[l] = rows[l][2 * j + 1];
        (*c2)[l] = rows[l][2 * j + 2], (*c3)[l] = rows[l][2 * j + 3];
    }
#endif
}

/* Three instances of the group body: (fast) every contact present and ordinary, m a
 * small constant; (fast) any m; (general) absent contacts, validity, odd scales. */
#define GROUP_BODY group_fast_small
#define GROUP_CAP SMALL_LIMIT
#define GROUP_FAST 1
#define UNROLL _Pragma("GCC unroll 64")
#include "_kernel_group.h"
#undef GROUP_BODY
#undef GROUP_CAP
#undef UNROLL
#define GROUP_BODY group_fast_any
#define GROUP_CAP MAX_M
#define UNROLL
#include "_kernel_group.h"
#undef GROUP_BODY
#undef GROUP_FAST
#define GROUP_BODY group_general
#define GROUP_FAST 0
#include "_kernel_group.h"
#undef GROUP_BODY
#undef GROUP_CAP
#undef GROUP_FAST
#undef UNROLL

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define MULTIVERSION __attribute__((target_clones("avx2", "default")))
#else
#define MULTIVERSION
#endif

/* A group with m a compile-time constant: the loops unroll and the work stays in
 * registers and on the stack. */
#define SMALL_M(M)                                                                           \
    MULTIVERSION static int group_##M(Job *job, npy_intp k0, int valid)                      \
    {                                                                                        \
        enum { NP = M * (M - 1) / 2 + 1 };                                                   \
        vd x0[NP], x1[NP], x2[NP], sine[NP];                                                 \
        vi indep[NP], nsign[NP], pn[NP];                                                     \
        vu pos[NP], neg[NP];                                                                 \
        Work w = {x0, x1, x2, sine, indep, nsign, pn, pos, neg};                               \
        return group_fast_small(job, k0, valid, M, w);                                       \
    }
SMALL_M(1)
SMALL_M(2)
SMALL_M(3)
SMALL_M(4)
SMALL_M(5)

MULTIVERSION static int group_fast(Job *job, npy_intp k0, int valid, Work w)
{
    return group_fast_any(job, k0, valid, job->m, w);
}

MULTIVERSION static int group_any(Job *job, npy_intp k0, int valid, Work w)
{
    return group_general(job, k0, valid, job->m, w);
}

static void decide_range(Job *job)
{
    typedef int (*small_group)(Job *, npy_intp, int);
    static const small_group small[SMALL_LIMIT + 1] = {
        NULL, group_1, group_2, group_3, group_4, group_5};
    const int m = job->m;
    size_t np_ = (size_t)m * (size_t)(m > 0 ? m - 1 : 0) / 2 + 1;
    void *block = aligned_alloc(64, sizeof(vd) * 9 * np_);
    if (!block) {
        job->failed = 1;
        return;
    }
    vd *d = block;
    vi *i = (vi *)(d + 4 * np_);
    vu *u = (vu *)(i + 3 * np_);
    Work w = {d, d + np_, d + 2 * np_, d + 3 * np_, i, i + np_, i + 2 * np_, u, u + np_};
    for (npy_intp k = job->start; k < job->stop; k += W) {
        int valid = job->stop - k < W ? (int)(job->stop - k) : W;
        int done = -1; /* the fast bodies need every contact present and ordinary */
        if (m > 0 && !job->present)
            done = m <= SMALL_LIMIT ? small[m](job, k, valid) : group_fast(job, k, valid, w);
        if (done < 0) done = group_any(job, k, valid, w);
        if (!done) break;
    }
    free(block);
}

static void *run_job(void *arg)
{
    decide_range((Job *)arg);
    return NULL;
}

static PyObject *kernel_decide(PyObject *self, PyObject *args)
{
    PyObject *p_obj, *n_obj, *present_obj, *table_obj;
    double tol;
    int want_masks, want_unsure, workers;
    if (!PyArg_ParseTuple(args, "OOOdOppi", &p_obj, &n_obj, &present_obj, &tol, &table_obj,
                          &want_masks, &want_unsure, &workers))
        return NULL;
    PyArrayObject *p = (PyArrayObject *)PyArray_FROMANY(p_obj, NPY_DOUBLE, 3, 3,
                                                        NPY_ARRAY_IN_ARRAY);
    PyArrayObject *n = (PyArrayObject *)PyArray_FROMANY(n_obj, NPY_DOUBLE, 3, 3,
                                                        NPY_ARRAY_IN_ARRAY);
    PyArrayObject *present = NULL; /* None: presence and validity from the values */
    if (present_obj != Py_None)
        present = (PyArrayObject *)PyArray_FROMANY(present_obj, NPY_BOOL, 2, 2,
                                                   NPY_ARRAY_IN_ARRAY);
    PyArrayObject *table = (PyArrayObject *)PyArray_FROMANY(table_obj, NPY_INT8, 4, 4,
                                                            NPY_ARRAY_IN_ARRAY);
    PyArrayObject *codes = NULL, *z = NULL, *zn = NULL, *unsure = NULL;
    Job *jobs = NULL;
    pthread_t *threads = NULL;
    PyObject *result = NULL;
    if (!p || !n || (present_obj != Py_None && !present) || !table) goto done;
    npy_intp count = PyArray_DIM(p, 0), m = PyArray_DIM(p, 1);
    if (PyArray_DIM(p, 2) != 2 || PyArray_DIM(n, 0) != count || PyArray_DIM(n, 1) != m ||
        PyArray_DIM(n, 2) != 2 ||
        (present && (PyArray_DIM(present, 0) != count || PyArray_DIM(present, 1) != m)) ||
        PyArray_SIZE(table) != 4 * 4 * 3 * 3) {
        PyErr_SetString(PyExc_ValueError, "decide: inconsistent array shapes");
        goto done;
    }
    if (m > MAX_M) {
        PyErr_Format(PyExc_ValueError, "decide: at most %d contact slots", MAX_M);
        goto done;
    }
    if (workers < 1) {
        PyErr_SetString(PyExc_ValueError, "decide: workers must be at least 1");
        goto done;
    }
    npy_intp dims[2] = {count, m};
    codes = (PyArrayObject *)PyArray_SimpleNew(1, dims, NPY_INT8);
    if (want_masks) {
        z = (PyArrayObject *)PyArray_ZEROS(2, dims, NPY_BOOL, 0);
        zn = (PyArrayObject *)PyArray_ZEROS(2, dims, NPY_BOOL, 0);
    }
    if (want_unsure) unsure = (PyArrayObject *)PyArray_ZEROS(1, dims, NPY_BOOL, 0);
    if (!codes || (want_masks && (!z || !zn)) || (want_unsure && !unsure)) goto done;
    if (count > 0 && (npy_intp)workers > count) workers = (int)count;
    if (count == 0) workers = 1;
    jobs = calloc((size_t)workers, sizeof(Job));
    threads = calloc((size_t)workers, sizeof(pthread_t));
    if (!jobs || !threads) {
        PyErr_NoMemory();
        goto done;
    }
    for (int w = 0; w < workers; w++) {
        Job *job = &jobs[w];
        job->m = (int)m;
        job->p = (const double *)PyArray_DATA(p);
        job->n = (const double *)PyArray_DATA(n);
        job->present = present ? (const npy_bool *)PyArray_DATA(present) : NULL;
        job->tol = tol;
        job->table = (const int8_t *)PyArray_DATA(table);
        job->codes = (int8_t *)PyArray_DATA(codes);
        job->z = z ? (npy_bool *)PyArray_DATA(z) : NULL;
        job->zn = zn ? (npy_bool *)PyArray_DATA(zn) : NULL;
        job->unsure = unsure ? (npy_bool *)PyArray_DATA(unsure) : NULL;
        job->start = count * w / workers;
        job->stop = count * (w + 1) / workers;
    }
    int started = 0, failed = 0;
    Py_BEGIN_ALLOW_THREADS
    for (int w = 1; w < workers; w++) {
        if (pthread_create(&threads[w], NULL, run_job, &jobs[w]) != 0) break;
        started = w;
    }
    for (int w = started + 1; w < workers; w++) decide_range(&jobs[w]); /* not started */
    decide_range(&jobs[0]);
    for (int w = 1; w <= started; w++) pthread_join(threads[w], NULL);
    Py_END_ALLOW_THREADS
    int invalid = 0;
    for (int w = 0; w < workers; w++) failed |= jobs[w].failed, invalid |= jobs[w].invalid;
    if (failed) {
        PyErr_NoMemory();
        goto done;
    }
    if (invalid) { /* an invalid contact: the caller validates and names it */
        result = Py_None;
        Py_INCREF(result);
        goto done;
    }
    result = Py_BuildValue("(OOOO)", (PyObject *)codes, z ? (PyObject *)z : Py_None,
                           zn ? (PyObject *)zn : Py_None,
                           unsure ? (PyObject *)unsure : Py_None);
done:
    Py_XDECREF(p), Py_XDECREF(n), Py_XDECREF(present), Py_XDECREF(table);
    Py_XDECREF(codes), Py_XDECREF(z), Py_XDECREF(zn), Py_XDECREF(unsure);
    free(jobs), free(threads);
    return result;
}

/* ---- the exact decision (apo_sym.core.decision.decide_rows) for small integer rows ----
 *
 * decide_exact(coordinates) with coordinates a list of m <= 10 tuples (px, py, nx, ny) of
 * Python ints or Fractions.  Each row is cleared of denominators exactly as
 * integer_row_function does; if every entry is below 2^30 in magnitude all minors
 * and their dot products fit in 128-bit integers and the decision is computed here,
 * returning (R, L, P, Lambda, maintained mask, maintained-by-translations mask);
 * otherwise None (the caller uses the Python integers). */

#define EXACT_MAX_M 10
#define ENTRY_LIMIT ((int64_t)1 << 30)
typedef __int128 i128;

static inline int sgn128(i128 x) { return (x > 0) - (x < 0); }

/* numerator and denominator of an int or a Fraction that fit in int64; 0 if not */
static int ratio_of(PyObject *v, int64_t *num, int64_t *den)
{
    int overflow = 0;
    if (PyLong_CheckExact(v)) {
        *num = PyLong_AsLongLongAndOverflow(v, &overflow);
        *den = 1;
        return !overflow && !(*num == -1 && PyErr_Occurred());
    }
    /* fractions.Fraction keeps its terms in slots; other rationals by the properties */
    static PyObject *s_num = NULL, *s_den = NULL, *s_pnum = NULL, *s_pden = NULL;
    if (!s_num) {
        s_num = PyUnicode_InternFromString("_numerator");
        s_den = PyUnicode_InternFromString("_denominator");
        s_pnum = PyUnicode_InternFromString("numerator");
        s_pden = PyUnicode_InternFromString("denominator");
        if (!s_num || !s_den || !s_pnum || !s_pden) return 0;
    }
    int slots = strcmp(Py_TYPE(v)->tp_name, "Fraction") == 0;
    PyObject *n = PyObject_GetAttr(v, slots ? s_num : s_pnum);
    PyObject *d = n ? PyObject_GetAttr(v, slots ? s_den : s_pden) : NULL;
    int ok = n && d && PyLong_Check(n) && PyLong_Check(d);
    if (ok) {
        *num = PyLong_AsLongLongAndOverflow(n, &overflow);
        ok = !overflow && !(*num == -1 && PyErr_Occurred());
    }
    if (ok) {
        *den = PyLong_AsLongLongAndOverflow(d, &overflow);
        ok = !overflow && !(*den == -1 && PyErr_Occurred()) && *den > 0;
    }
    Py_XDECREF(n), Py_XDECREF(d);
    PyErr_Clear();
    return ok;
}

static int mul4(int64_t a, int64_t b, int64_t c, int64_t d, int64_t *out)
{
    int64_t x, y;
    if (__builtin_mul_overflow(a, b, &x) || __builtin_mul_overflow(x, c, &y) ||
        __builtin_mul_overflow(y, d, out))
        return 0;
    return 1;
}

static inline int small(int64_t x) { return x < ENTRY_LIMIT && x > -ENTRY_LIMIT; }

static PyObject *kernel_decide_exact(PyObject *self, PyObject *arg)
{
    PyObject *seq = PySequence_Fast(arg, "decide_exact: expected a sequence of contacts");
    if (!seq) return NULL;
    Py_ssize_t m = PySequence_Fast_GET_SIZE(seq);
    int64_t r[EXACT_MAX_M][3];
    if (m > EXACT_MAX_M) goto fallback;
    for (Py_ssize_t i = 0; i < m; i++) {
        PyObject *item = PySequence_Fast_GET_ITEM(seq, i);
        if (!PyTuple_Check(item) || PyTuple_GET_SIZE(item) != 4) goto fallback;
        int64_t num[4], den[4];
        for (int k = 0; k < 4; k++)
            if (!ratio_of(PyTuple_GET_ITEM(item, k), &num[k], &den[k])) goto fallback;
        /* p = (p1/e1, p2/e2), n = (n1/d1, n2/d2):
         * (n1 e1 e2 d2, n2 e1 e2 d1, p1 e2 n2 d1 - p2 e1 n1 d2) */
        int64_t p1 = num[0], e1 = den[0], p2 = num[1], e2 = den[1];
        int64_t n1 = num[2], d1 = den[2], n2 = num[3], d2 = den[3], u, v;
        if (!mul4(n1, e1, e2, d2, &r[i][0]) || !mul4(n2, e1, e2, d1, &r[i][1]) ||
            !mul4(p1, e2, n2, d1, &u) || !mul4(p2, e1, n1, d2, &v) ||
            __builtin_sub_overflow(u, v, &r[i][2]))
            goto fallback;
        if (!small(r[i][0]) || !small(r[i][1]) || !small(r[i][2])) goto fallback;
    }
    Py_DECREF(seq);
    {
        int pair_at[EXACT_MAX_M][EXACT_MAX_M], np_ = 0;
        i128 X[EXACT_MAX_M * (EXACT_MAX_M - 1) / 2][3];
        int nsign[EXACT_MAX_M * (EXACT_MAX_M - 1) / 2], parallel[EXACT_MAX_M * (EXACT_MAX_M - 1) / 2];
        int det[EXACT_MAX_M][EXACT_MAX_M][EXACT_MAX_M];
        unsigned circ = 0, circ_n = 0;
        int all_parallel = 1, any_nsign = 0;
        for (int i = 0; i < m; i++)
            for (int j = i + 1; j < m; j++, np_++) {
                i128 a0 = r[i][0], a1 = r[i][1], a2 = r[i][2];
                i128 b0 = r[j][0], b1 = r[j][1], b2 = r[j][2];
                i128 *x = X[np_];
                x[0] = a1 * b2 - a2 * b1, x[1] = a2 * b0 - a0 * b2, x[2] = a0 * b1 - a1 * b0;
                pair_at[i][j] = np_;
                nsign[np_] = sgn128(x[2]);
                any_nsign |= nsign[np_] != 0;
                int zero = 0;
                if (x[2] == 0) {
                    i128 ndot = a0 * b0 + a1 * b1;
                    if (ndot < 0) circ_n |= (1u << i) | (1u << j);
                    if (x[0] == 0 && x[1] == 0) {
                        zero = 1;
                        if (ndot + a2 * b2 < 0) circ |= (1u << i) | (1u << j);
                    }
                }
                parallel[np_] = zero;
                all_parallel &= zero;
            }
        int any_det = 0, big = 0, big_n = 0;
#define XDOT(u, v) (X[u][0] * X[v][0] + X[u][1] * X[v][1] + X[u][2] * X[v][2])
        for (int i = 0; i < m; i++)
            for (int j = i + 1; j < m; j++)
                for (int k = j + 1; k < m; k++) {
                    int ij = pair_at[i][j], jk = pair_at[j][k], ik = pair_at[i][k];
                    i128 d = r[i][0] * X[jk][0] + r[i][1] * X[jk][1] + r[i][2] * X[jk][2];
                    int s = sgn128(d);
                    det[i][j][k] = s;
                    any_det |= s != 0;
                    if (d == 0 && !(parallel[ij] || parallel[jk] || parallel[ik]) &&
                        XDOT(ij, jk) > 0 && XDOT(jk, ik) < 0 && XDOT(ik, ij) < 0) {
                        circ |= (1u << i) | (1u << j) | (1u << k);
                        big = 1;
                    }
                    int t = nsign[ij];
                    if (t && t == nsign[jk] && t == -nsign[ik]) {
                        circ_n |= (1u << i) | (1u << j) | (1u << k);
                        big_n = 1;
                    }
                }
#undef XDOT
        int rank = any_det ? 3 : !all_parallel ? 2 : (m > 0);
        int full = 0;
        if (rank == 3)
            for (int i = 0; i < m; i++)
                for (int j = i + 1; j < m; j++)
                    for (int k = j + 1; k < m; k++)
                        for (int h = k + 1; h < m; h++) {
                            int s = det[j][k][h];
                            if (s && s == -det[i][k][h] && s == det[i][j][h] &&
                                s == -det[i][j][k]) {
                                circ |= (1u << i) | (1u << j) | (1u << k) | (1u << h);
                                full = 1;
                            }
                        }
        int nkeep = __builtin_popcount(circ), nkeep_n = __builtin_popcount(circ_n);
        int lin;
        int rank3 = 0, rank2 = 0, rank2_n = 0;
        for (int i = 0; i < m; i++)
            for (int j = i + 1; j < m; j++) {
                int both = ((circ >> i) & (circ >> j) & 1u) != 0;
                if (both && !parallel[pair_at[i][j]]) rank2 = 1;
                if (((circ_n >> i) & (circ_n >> j) & 1u) && nsign[pair_at[i][j]]) rank2_n = 1;
                if (both)
                    for (int k = j + 1; k < m; k++)
                        if (((circ >> k) & 1u) && det[i][j][k]) rank3 = 1;
            }
        if (full || (nkeep >= 3 && rank3))
            lin = 3;
        else if (big || (nkeep >= 2 && rank2))
            lin = 2;
        else
            lin = nkeep < 1 ? nkeep : 1;
        int rank_n = any_nsign ? 2 : (m > 0);
        int lin_n = (big_n || (nkeep_n >= 2 && rank2_n)) ? 2 : (nkeep_n < 1 ? nkeep_n : 1);
        return Py_BuildValue("(iiiiII)", rank, lin, rank_n, lin_n, circ, circ_n);
    }
fallback:
    Py_DECREF(seq);
    if (PyErr_Occurred()) return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"decide", kernel_decide, METH_VARARGS,
     "decide(p, n, present, tol, table, want_masks, want_unsure, workers) -> "
     "(codes, z, zn, unsure)"},
    {"decide_exact", kernel_decide_exact, METH_O,
     "decide_exact(coordinates) -> (R, L, P, Lambda, maintained, maintained_t) or None"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernel",
                                    "Compiled kernel of apo_sym.core.numeric.", -1, methods};

PyMODINIT_FUNC PyInit__kernel(void)
{
    import_array();
    PyObject *mod = PyModule_Create(&module);
    if (mod) PyModule_AddIntConstant(mod, "MAX_M", MAX_M);
    if (mod) PyModule_AddIntConstant(mod, "EXACT_MAX_M", EXACT_MAX_M);
    return mod;
}
