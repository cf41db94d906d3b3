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
 * decide(p, n, present, tol, table, want_masks, want_unsure, workers[, lanes])
 *   p, n      float64 (N, m, 2), C-contiguous; present bool (N, m) or None
 *   table     int8 (4, 4, 3, 3): signature -> state code (-1: undecided)
 *   returns   (codes int8 (N,), z bool (N, m) or None, zn bool (N, m) or None,
 *              unsure bool (N,) or None), or None if a contact is invalid (the
 *              caller validates and names it)
 *   lanes     configurations per vector: 0 (default) the widest this CPU runs
 *             (LANES: 8 with AVX-512, else 4), or 4 or LANES explicitly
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

typedef struct {
    const double *p, *n;
    const npy_bool *present;
    double tol;
    const int8_t *table;
    int8_t *codes;
    npy_bool *z, *zn, *unsure;
    npy_intp start, stop;
    int m, lanes, failed, invalid;
} Job;

#define ALWAYS_INLINE inline __attribute__((always_inline))
#define SMALL_LIMIT 5 /* larger m: unrolling costs minutes of compilation */
#define CAT_(a, b) a##_##b
#define CAT(a, b) CAT_(a, b)
#define LANES(name) CAT(name, W)

/* index of the pair i < j among the pairs of m contacts in lexicographic order */
#define pair_index(i, j, m) ((i) * (2 * (m) - (i) - 1) / 2 + (j) - (i) - 1)

/* Four lanes: AVX2 or SSE2, a clone of each hot function chosen at run time */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define MULTIVERSION __attribute__((target_clones("avx2", "default")))
#define WIDE_LANES 1
#else
#define MULTIVERSION
#define WIDE_LANES 0
#endif
#define W 4
#include "_kernel_lanes.h"
#undef W
#undef MULTIVERSION

/* Eight lanes where the CPU has AVX-512: one 512-bit register per vector */
#if WIDE_LANES
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
#define MULTIVERSION
#define W 8
#include "_kernel_lanes.h"
#undef W
#undef MULTIVERSION
#pragma GCC pop_options
#endif

/* The widest lane count this CPU runs (set when the module is imported). */
static int widest_lanes = 4;

static void detect_lanes(void)
{
#if WIDE_LANES
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw"))
        widest_lanes = 8;
#endif
}

static void decide_range(Job *job)
{
#if WIDE_LANES
    if (job->lanes == 8) {
        decide_range_8(job);
        return;
    }
#endif
    decide_range_4(job);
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
    int want_masks, want_unsure, workers, lanes = 0;
    if (!PyArg_ParseTuple(args, "OOOdOppi|i", &p_obj, &n_obj, &present_obj, &tol, &table_obj,
                          &want_masks, &want_unsure, &workers, &lanes))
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
    if (lanes == 0) lanes = widest_lanes;
    if (lanes != 4 && (lanes != 8 || widest_lanes < 8)) {
        PyErr_Format(PyExc_ValueError, "decide: lanes must be 0 (the widest), 4 or %d",
                     widest_lanes);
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
        job->m = (int)m, job->lanes = lanes;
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
    /* A value without the attributes is no ratio (the caller decides in Python); any
     * other error (MemoryError, an exception raised by a property) is the caller's. */
    if (PyErr_Occurred() && PyErr_ExceptionMatches(PyExc_AttributeError)) PyErr_Clear();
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
     "decide(p, n, present, tol, table, want_masks, want_unsure, workers[, lanes]) -> "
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
    detect_lanes();
    if (mod) PyModule_AddIntConstant(mod, "MAX_M", MAX_M);
    if (mod) PyModule_AddIntConstant(mod, "LANES", widest_lanes);
    if (mod) PyModule_AddIntConstant(mod, "EXACT_MAX_M", EXACT_MAX_M);
    return mod;
}
