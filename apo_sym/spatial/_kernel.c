/*
 * Compiled kernel of the spatial float classifier (apo_sym.spatial.batch).
 *
 * The same decision as the reference decide_configuration in tolerance.py, operation
 * for operation: every floating-point value is computed by the same sequence of
 * IEEE-754 double operations (+, -, *, /, sqrt, frexp, ldexp, fabs, comparisons) in
 * the same order, so the results are bit-identical.  Built with -ffp-contract=off so
 * that no multiply-add is fused.  Each configuration is decided on its own (the
 * decision branches on the data, so there are no vector lanes); configurations are
 * split into contiguous ranges, one per worker thread, with the GIL released.
 *
 * decide(p, n, tol, band, table, workers)
 *   p, n      float64 (N, m, 3), C-contiguous; a contact with all six entries NaN is absent
 *   table     int8 (7, 7, 4, 4): signature -> state code (-1: not a state)
 *   returns   (codes int8 (N,), signatures int8 (N, 4), closed bool (N, m),
 *              closed_t bool (N, m)), code -1 for a configuration the floats leave
 *              undecided; or None if a contact is invalid (the caller validates and
 *              names it)
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_M 128
#define WOLFE_ETA 0.125      /* tolerance._WOLFE_ETA */
#define WOLFE_MAX_STEPS 64   /* tolerance._WOLFE_MAX_STEPS */
#define NEAR 0
#define FAR 1
#define STUCK 2

typedef struct {
    double tol2, band2;
} Limits;

static inline double dot(const double *u, const double *v, int d)
{
    double s = u[0] * v[0];
    for (int k = 1; k < d; k++) s = s + u[k] * v[k];
    return s;
}

/* y = v minus its components along the orthonormal basis (modified Gram-Schmidt) */
static inline void project(double *y, const double *v, const double (*basis)[6], int nb, int d)
{
    for (int k = 0; k < d; k++) y[k] = v[k];
    for (int b = 0; b < nb; b++) {
        double c = dot(y, basis[b], d);
        for (int k = 0; k < d; k++) y[k] = y[k] - c * basis[b][k];
    }
}

/* Pivoted Gram-Schmidt of the vectors idx[0..count) onto the basis (extended in place);
 * returns 1 if a pivot distance fell in the band.  A vector within tol of the span stays
 * there, so it is no longer updated (tolerance._extend). */
static int extend(double (*basis)[6], int *nb, const double (*vec)[6], const int *idx, int count,
                  int d, const Limits *lim)
{
    double res[MAX_M][6], n2[MAX_M];
    int active[MAX_M], na = 0, unsure = 0;
    for (int i = 0; i < count; i++) {
        project(res[i], vec[idx[i]], (const double(*)[6])basis, *nb, d);
        n2[i] = dot(res[i], res[i], d);
        if (n2[i] > lim->tol2) active[na++] = i;
    }
    while (*nb < d && na > 0) {
        int p = active[0];
        for (int a = 1; a < na; a++)
            if (n2[active[a]] > n2[p]) p = active[a];
        unsure = unsure || n2[p] <= lim->band2;
        double inv = 1.0 / sqrt(n2[p]);
        double *q = basis[*nb];
        for (int k = 0; k < d; k++) q[k] = res[p][k] * inv;
        *nb += 1;
        if (*nb == d) break;
        int kept = 0;
        for (int a = 0; a < na; a++) {
            int i = active[a];
            if (i == p) continue;
            double c = dot(res[i], q, d);
            for (int k = 0; k < d; k++) res[i][k] = res[i][k] - c * q[k];
            n2[i] = dot(res[i], res[i], d);
            if (n2[i] > lim->tol2) active[kept++] = i;
        }
        na = kept;
    }
    return unsure;
}

/* Barycentric coefficients of the point of the corral's affine hull nearest the origin;
 * 0 if the corral is degenerate. */
static int affine(const double (*ys)[6], const int *corral, int k, int d, double *mu)
{
    if (k == 1) {
        mu[0] = 1.0;
        return 1;
    }
    const double *y0 = ys[corral[0]];
    double qs[7][6], r[7][7], t[7], v[6];
    for (int c = 1; c < k; c++) {
        for (int e = 0; e < d; e++) v[e] = ys[corral[c]][e] - y0[e];
        for (int j = 0; j < c - 1; j++) {
            r[j][c - 1] = dot(qs[j], v, d);
            for (int e = 0; e < d; e++) v[e] = v[e] - r[j][c - 1] * qs[j][e];
        }
        double rr = dot(v, v, d);
        if (!(rr > 0x1p-100)) return 0;
        double s = sqrt(rr), inv;
        r[c - 1][c - 1] = s;
        inv = 1.0 / s;
        for (int e = 0; e < d; e++) qs[c - 1][e] = v[e] * inv;
    }
    for (int j = k - 2; j >= 0; j--) {
        double s = -dot(qs[j], y0, d);
        for (int i = j + 1; i < k - 1; i++) s = s - r[j][i] * t[i];
        t[j] = s / r[j][j];
    }
    double first = 1.0;
    for (int i = 0; i < k - 1; i++) first = first - t[i];
    mu[0] = first;
    for (int i = 0; i < k - 1; i++) mu[i + 1] = t[i];
    for (int i = 0; i < k; i++)
        if (!isfinite(mu[i])) return 0;
    return 1;
}

/* Wolfe's nearest point of conv(ys), stopped at a point within tol (tolerance._wolfe). */
static int wolfe(const double (*ys)[6], const double *n2, int n, int d, const Limits *lim,
                 int *corral, double *lam, int *nc_out, int *band)
{
    int i0 = 0;
    for (int i = 1; i < n; i++)
        if (n2[i] < n2[i0]) i0 = i;
    int nc = 1;
    corral[0] = i0, lam[0] = 1.0;
    double x[6], xx = n2[i0], mu[8];
    for (int e = 0; e < d; e++) x[e] = ys[i0][e];
    *band = 0;
    for (int step = 0; step < WOLFE_MAX_STEPS; step++) {
        *nc_out = nc;
        if (xx <= lim->tol2) return NEAR;
        int j = 0;
        double g = dot(x, ys[0], d);
        for (int i = 1; i < n; i++) {
            double gi = dot(x, ys[i], d);
            if (gi < g) j = i, g = gi;
        }
        if (xx - g <= WOLFE_ETA * xx) {
            *band = xx <= lim->band2;
            return FAR;
        }
        for (int c = 0; c < nc; c++)
            if (corral[c] == j) return STUCK;
        if (nc == d + 1) return STUCK; /* cannot happen: the corral is affinely independent */
        corral[nc] = j, lam[nc] = 0.0, nc++;
        *nc_out = nc;
        int limit = nc + 1, accepted = 0;
        for (int minor = 0; minor < limit; minor++) {
            if (!affine(ys, corral, nc, d, mu)) return STUCK;
            int positive = 1;
            for (int c = 0; c < nc; c++) positive = positive && mu[c] > 0.0;
            if (positive) {
                for (int c = 0; c < nc; c++) lam[c] = mu[c];
                accepted = 1;
                break;
            }
            double theta = 1.0;
            int drop = -1;
            for (int c = 0; c < nc; c++) {
                if (mu[c] <= 0.0) {
                    double gap = lam[c] - mu[c];
                    double tc = gap > 0.0 ? lam[c] / gap : 0.0;
                    if (tc < theta) theta = tc, drop = c;
                }
            }
            for (int c = 0; c < nc; c++) lam[c] = lam[c] + theta * (mu[c] - lam[c]);
            int kept = 0;
            for (int c = 0; c < nc; c++) {
                if (c != drop && lam[c] > 0.0) {
                    corral[kept] = corral[c], lam[kept] = lam[c];
                    kept++;
                }
            }
            nc = kept;
            *nc_out = nc;
        }
        if (!accepted) return STUCK;
        for (int e = 0; e < d; e++) x[e] = 0.0;
        for (int c = 0; c < nc; c++)
            for (int e = 0; e < d; e++) x[e] = x[e] + lam[c] * ys[corral[c]][e];
        xx = dot(x, x, d);
    }
    return STUCK;
}

/* The corral members whose share lam_i |y_i| exceeds tol, in corral order; returns 1 if a
 * share fell in the band (tolerance._shares). */
static int shares(const int *corral, const double *lam, int nc, const double *n2,
                  const Limits *lim, int *kept, int *nk)
{
    int unsure = 0;
    *nk = 0;
    for (int c = 0; c < nc; c++) {
        double share = lam[c] * lam[c] * n2[corral[c]];
        if (share > lim->tol2) {
            kept[(*nk)++] = corral[c];
            unsure = unsure || share <= lim->band2;
        }
    }
    return unsure;
}

/* A circuit inside the nearly positively dependent members (tolerance._circuit): while
 * dropping one member leaves a dependent set, the near positive dependence inside it. */
static int circuit(const double (*ys)[6], const double *n2, int *mem, int *nmem, int d,
                   const Limits *lim)
{
    int unsure = 0;
    for (;;) {
        int dependent = 0, reduced = 0;
        for (int a = 0; a < *nmem && !reduced; a++) {
            double basis[6][6], sy[8][6], sn[8], lam[8];
            int rest[8], nr = 0, nb = 0, corral[8], kept[8], nc, nk, band;
            for (int b = 0; b < *nmem; b++)
                if (b != a) rest[nr++] = mem[b];
            unsure = extend(basis, &nb, ys, rest, nr, d, lim) || unsure;
            if (nb == nr) continue;
            dependent = 1;
            for (int r = 0; r < nr; r++) {
                for (int e = 0; e < d; e++) sy[r][e] = ys[rest[r]][e];
                sn[r] = n2[rest[r]];
            }
            int status = wolfe((const double(*)[6])sy, sn, nr, d, lim, corral, lam, &nc, &band);
            if (status != NEAR) {
                unsure = unsure || status == STUCK;
                continue;
            }
            int u = shares(corral, lam, nc, sn, lim, kept, &nk);
            unsure = unsure || u || nk == 0;
            if (nk > 0) {
                for (int k = 0; k < nk; k++) mem[k] = rest[kept[k]];
                *nmem = nk;
                reduced = 1;
            }
        }
        if (!reduced) return unsure || dependent;
    }
}

/* Closed vectors by rounds (tolerance._closed); returns 1 if undecided. */
static int closed_set(const double (*vec)[6], int n, int d, unsigned char *closed, int *rank,
                      const Limits *lim)
{
    double basis[6][6], ys[MAX_M][6], yr[MAX_M][6], n2[MAX_M], lam[8];
    int nb = 0, idx[MAX_M], rest[MAX_M], corral[8], fresh[8], nc, nf, band, unsure;
    int count = 0;
    for (int i = 0; i < n; i++)
        if (closed[i]) idx[count++] = i;
    unsure = extend(basis, &nb, vec, idx, count, d, lim);
    for (;;) {
        int nr = 0;
        for (int i = 0; i < n; i++) {
            if (closed[i]) continue;
            project(ys[nr], vec[i], (const double(*)[6])basis, nb, d);
            double q = dot(ys[nr], ys[nr], d);
            if (q <= lim->tol2) {
                closed[i] = 1;
            } else {
                n2[nr] = q, rest[nr] = i;
                nr++;
            }
        }
        *rank = nb;
        if (nr == 0) return unsure;
        int status = wolfe((const double(*)[6])ys, n2, nr, d, lim, corral, lam, &nc, &band);
        if (status == FAR) return unsure || band;
        if (status == STUCK) return 1;
        int u = shares(corral, lam, nc, n2, lim, fresh, &nf);
        if (nf == 0) return 1;
        int u2 = circuit((const double(*)[6])ys, n2, fresh, &nf, d, lim);
        unsure = unsure || u || u2;
        for (int f = 0; f < nf; f++) {
            closed[rest[fresh[f]]] = 1;
            for (int e = 0; e < d; e++) yr[f][e] = ys[fresh[f]][e];
            idx[f] = f;
        }
        unsure = extend(basis, &nb, (const double(*)[6])yr, idx, nf, d, lim) || unsure;
    }
}

/* x * 2^-e as math.ldexp(x, -e) computes it: both are the correctly rounded x * 2^-e,
 * and 2^-e is a double unless e < -1023 (subnormal input), where ldexp itself is used. */
static inline void scale3(double *out, const double *v, int e)
{
    if (e >= -1023) {
        double f = ldexp(1.0, -e);
        out[0] = v[0] * f, out[1] = v[1] * f, out[2] = v[2] * f;
    } else {
        out[0] = ldexp(v[0], -e), out[1] = ldexp(v[1], -e), out[2] = ldexp(v[2], -e);
    }
}

/* One configuration of n present contacts (tolerance.decide_configuration). */
static int decide_one(const double *p, const double *nm, int n, const Limits *lim, int8_t *sig,
                      unsigned char *closed, unsigned char *closed_t)
{
    double rows[MAX_M][6], units[MAX_M][6], scaled[MAX_M][3], basis[6][6], w[3];
    int idx[MAX_M], nb_rows = 0, nb_units = 0, e, lin = 0, lin_t = 0, u1 = 0, u2 = 0, any = 0;
    for (int i = 0; i < n; i++) {
        const double *v = nm + 3 * i;
        double big = fabs(v[0]);
        if (fabs(v[1]) > big) big = fabs(v[1]);
        if (fabs(v[2]) > big) big = fabs(v[2]);
        frexp(big, &e);
        scale3(w, v, e);
        double inv = 1.0 / sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        units[i][0] = w[0] * inv, units[i][1] = w[1] * inv, units[i][2] = w[2] * inv;
    }
    double big = 0.0;
    for (int i = 0; i < 3 * n; i++)
        if (fabs(p[i]) > big) big = fabs(p[i]);
    frexp(big, &e);
    double ell2 = 0.0;
    for (int i = 0; i < n; i++) {
        scale3(scaled[i], p + 3 * i, e);
        double r2 = scaled[i][0] * scaled[i][0] + scaled[i][1] * scaled[i][1] +
                    scaled[i][2] * scaled[i][2];
        if (r2 > ell2) ell2 = r2;
    }
    double inv = ell2 > 0.0 ? 1.0 / sqrt(ell2) : 1.0;
    for (int i = 0; i < n; i++) {
        double qx = scaled[i][0] * inv, qy = scaled[i][1] * inv, qz = scaled[i][2] * inv;
        double ux = units[i][0], uy = units[i][1], uz = units[i][2];
        rows[i][0] = ux, rows[i][1] = uy, rows[i][2] = uz;
        rows[i][3] = qy * uz - qz * uy;
        rows[i][4] = qz * ux - qx * uz;
        rows[i][5] = qx * uy - qy * ux;
        idx[i] = i;
        closed[i] = 0;
    }
    int unsure = extend(basis, &nb_rows, (const double(*)[6])rows, idx, n, 6, lim);
    unsure = extend(basis, &nb_units, (const double(*)[6])units, idx, n, 3, lim) || unsure;
    if (nb_rows < n) /* independent rows have no dependence: none is closed */
        u1 = closed_set((const double(*)[6])rows, n, 6, closed, &lin, lim);
    for (int i = 0; i < n; i++) closed_t[i] = closed[i], any = any || closed[i];
    if (nb_units < n || any)
        u2 = closed_set((const double(*)[6])units, n, 3, closed_t, &lin_t, lim);
    sig[0] = (int8_t)nb_rows, sig[1] = (int8_t)lin, sig[2] = (int8_t)nb_units;
    sig[3] = (int8_t)lin_t;
    return unsure || u1 || u2;
}

typedef struct {
    const double *p, *n;
    const int8_t *table;
    Limits lim;
    int8_t *codes, *sig;
    npy_bool *z, *zn;
    npy_intp start, stop;
    int m, invalid;
} Job;

/* 1 if slot j of a configuration is present, 0 if absent (all six NaN), -1 if invalid
 * (NaN in only some coordinates, an infinite coordinate or a zero normal). */
static inline int slot_state(const double *p, const double *n)
{
    int nan = 0, inf = 0;
    for (int k = 0; k < 3; k++) {
        nan += isnan(p[k]) + isnan(n[k]);
        inf += isinf(p[k]) || isinf(n[k]);
    }
    if (nan == 6) return 0;
    if (nan > 0 || inf > 0 || (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0)) return -1;
    return 1;
}

static void decide_range(Job *job)
{
    double p[3 * MAX_M], nm[3 * MAX_M];
    unsigned char closed[MAX_M], closed_t[MAX_M];
    int slot[MAX_M], m = job->m;
    for (npy_intp k = job->start; k < job->stop; k++) {
        int n = 0;
        for (int j = 0; j < m; j++) {
            const double *pj = job->p + (k * m + j) * 3, *nj = job->n + (k * m + j) * 3;
            int state = slot_state(pj, nj);
            if (state < 0) {
                job->invalid = 1; /* the caller validates and names the contact */
                return;
            }
            if (!state) continue;
            memcpy(p + 3 * n, pj, 3 * sizeof(double));
            memcpy(nm + 3 * n, nj, 3 * sizeof(double));
            slot[n++] = j;
        }
        int8_t *sig = job->sig + 4 * k;
        int undecided = decide_one(p, nm, n, &job->lim, sig, closed, closed_t);
        job->codes[k] = undecided ? -1 : job->table[((sig[0] * 7 + sig[1]) * 4 + sig[2]) * 4 + sig[3]];
        for (int i = 0; i < n; i++) {
            job->z[k * m + slot[i]] = closed[i];
            job->zn[k * m + slot[i]] = closed_t[i];
        }
    }
}

static void *run_job(void *arg)
{
    decide_range((Job *)arg);
    return NULL;
}

static PyObject *kernel_decide(PyObject *self, PyObject *args)
{
    PyObject *p_obj, *n_obj, *table_obj;
    double tol, band;
    int workers;
    if (!PyArg_ParseTuple(args, "OOddOi", &p_obj, &n_obj, &tol, &band, &table_obj, &workers))
        return NULL;
    PyArrayObject *p = (PyArrayObject *)PyArray_FROMANY(p_obj, NPY_DOUBLE, 3, 3,
                                                        NPY_ARRAY_IN_ARRAY);
    PyArrayObject *n = (PyArrayObject *)PyArray_FROMANY(n_obj, NPY_DOUBLE, 3, 3,
                                                        NPY_ARRAY_IN_ARRAY);
    PyArrayObject *table = (PyArrayObject *)PyArray_FROMANY(table_obj, NPY_INT8, 4, 4,
                                                            NPY_ARRAY_IN_ARRAY);
    PyArrayObject *codes = NULL, *sig = NULL, *z = NULL, *zn = NULL;
    Job *jobs = NULL;
    pthread_t *threads = NULL;
    PyObject *result = NULL;
    if (!p || !n || !table) goto done;
    npy_intp count = PyArray_DIM(p, 0), m = PyArray_DIM(p, 1);
    if (PyArray_DIM(p, 2) != 3 || PyArray_DIM(n, 0) != count || PyArray_DIM(n, 1) != m ||
        PyArray_DIM(n, 2) != 3 || PyArray_SIZE(table) != 7 * 7 * 4 * 4) {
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
    npy_intp dims[2] = {count, 4}, mdims[2] = {count, m};
    codes = (PyArrayObject *)PyArray_ZEROS(1, dims, NPY_INT8, 0);
    sig = (PyArrayObject *)PyArray_ZEROS(2, dims, NPY_INT8, 0);
    z = (PyArrayObject *)PyArray_ZEROS(2, mdims, NPY_BOOL, 0);
    zn = (PyArrayObject *)PyArray_ZEROS(2, mdims, NPY_BOOL, 0);
    if (!codes || !sig || !z || !zn) goto done;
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
        job->table = (const int8_t *)PyArray_DATA(table);
        job->lim.tol2 = tol * tol;
        job->lim.band2 = (band * tol) * (band * tol);
        job->codes = (int8_t *)PyArray_DATA(codes);
        job->sig = (int8_t *)PyArray_DATA(sig);
        job->z = (npy_bool *)PyArray_DATA(z);
        job->zn = (npy_bool *)PyArray_DATA(zn);
        job->start = count * w / workers;
        job->stop = count * (w + 1) / workers;
    }
    int started = 0, invalid = 0;
    Py_BEGIN_ALLOW_THREADS
    for (int w = 1; w < workers; w++) {
        if (pthread_create(&threads[w], NULL, run_job, &jobs[w]) != 0) break;
        started = w;
    }
    for (int w = started + 1; w < workers; w++) decide_range(&jobs[w]); /* not started */
    decide_range(&jobs[0]);
    for (int w = 1; w <= started; w++) pthread_join(threads[w], NULL);
    Py_END_ALLOW_THREADS
    for (int w = 0; w < workers; w++) invalid |= jobs[w].invalid;
    if (invalid) { /* an invalid contact: the caller validates and names it */
        result = Py_None;
        Py_INCREF(result);
        goto done;
    }
    result = Py_BuildValue("(OOOO)", (PyObject *)codes, (PyObject *)sig, (PyObject *)z,
                           (PyObject *)zn);
done:
    Py_XDECREF(p), Py_XDECREF(n), Py_XDECREF(table);
    Py_XDECREF(codes), Py_XDECREF(sig), Py_XDECREF(z), Py_XDECREF(zn);
    free(jobs), free(threads);
    return result;
}

static PyMethodDef methods[] = {
    {"decide", kernel_decide, METH_VARARGS,
     "decide(p, n, tol, band, table, workers) -> (codes, signatures, closed, closed_t) or None"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernel",
                                    "Compiled kernel of apo_sym.spatial.batch.", -1, methods};

PyMODINIT_FUNC PyInit__kernel(void)
{
    import_array();
    PyObject *mod = PyModule_Create(&module);
    if (mod) PyModule_AddIntConstant(mod, "MAX_M", MAX_M);
    return mod;
}
