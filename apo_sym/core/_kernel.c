/*
 * Compiled kernel of the numeric classifier (apo_sym.core.numeric).
 *
 * The same decision as the NumPy reference (_rows and _decide_block in numeric.py),
 * operation for operation: every floating-point value is computed by the same
 * sequence of IEEE-754 double operations (+, -, *, /, sqrt, frexp, ldexp, fabs,
 * comparisons), so the results are bit-identical.  Built with -ffp-contract=off so
 * that no multiply-add is fused; no -march flag, so one build runs everywhere.
 *
 * decide(p, n, present, tol, table, want_masks, want_unsure, workers)
 *   p, n      float64 (N, m, 2), C-contiguous; present bool (N, m)
 *   table     int8 (4, 4, 3, 3): signature -> state code (-1: undecided)
 *   returns   (codes int8 (N,), z bool (N, m) or None, zn bool (N, m) or None,
 *              unsure bool (N,) or None)
 * Configurations are split into contiguous ranges, one per worker thread; the GIL
 * is released while they run.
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

#define MAX_M 32

typedef struct {
    int m, npairs, ntriples;
    int pair_at[MAX_M][MAX_M];
    int triple_at[MAX_M][MAX_M][MAX_M];
    int pi[MAX_M * (MAX_M - 1) / 2], pj[MAX_M * (MAX_M - 1) / 2];
} Plan;

typedef struct {
    const Plan *plan;
    const double *p, *n;
    const npy_bool *present;
    double tol;
    const int8_t *table;
    int8_t *codes;
    npy_bool *z, *zn, *unsure;
    npy_intp start, stop;
    int failed, invalid;
} Job;

static inline int sgn_tol(double x, double tol) { return (x > tol) - (x < -tol); }

/* Contact j of a configuration when no presence mask is given: 1 present, 0 absent
 * (all four coordinates NaN), -1 invalid (some NaN, an infinity, a zero normal): the
 * caller then validates in Python, which names the error. */
static inline int contact_state(const double *pk, const double *nk, int j)
{
    double v[4] = {pk[2 * j], pk[2 * j + 1], nk[2 * j], nk[2 * j + 1]};
    int nan = isnan(v[0]) + isnan(v[1]) + isnan(v[2]) + isnan(v[3]);
    if (nan == 4) return 0;
    if (nan) return -1;
    if (isinf(v[0]) || isinf(v[1]) || isinf(v[2]) || isinf(v[3])) return -1;
    if (v[2] == 0.0 && v[3] == 0.0) return -1;
    return 1;
}

/* the presence of every contact of configuration k (into here[]); 0 if one is invalid */
static int presence(const Job *job, npy_intp k, int m, npy_bool *here)
{
    const double *pk = job->p + 2 * (npy_intp)m * k, *nk = job->n + 2 * (npy_intp)m * k;
    if (job->present) {
        memcpy(here, job->present + (npy_intp)m * k, (size_t)m * sizeof(npy_bool));
        return 1;
    }
    for (int j = 0; j < m; j++) {
        int state = contact_state(pk, nk, j);
        if (state < 0) return 0;
        here[j] = (npy_bool)state;
    }
    return 1;
}

/* The exponent frexp gives (x = f * 2^e, 0.5 <= |f| < 1), from the bits when x is normal. */
static inline int exponent_of(double x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int biased = (int)((bits >> 52) & 0x7ff);
    if (biased == 0) { /* zero or subnormal */
        int e = 0;
        frexp(x, &e);
        return e;
    }
    return biased - 1022;
}

/* ldexp(x, k): one multiplication by 2^k when 2^k is a normal double (the product is
 * then rounded once, as ldexp rounds), otherwise the library call. */
static inline double times_power_of_two(double x, int k)
{
    if (k < -1022 || k > 1023) return ldexp(x, k);
    uint64_t bits = (uint64_t)(k + 1023) << 52;
    double scale;
    memcpy(&scale, &bits, sizeof scale);
    return x * scale;
}

static void decide_scalar(Job *job, npy_intp first, npy_intp last)
{
    const Plan *plan = job->plan;
    const int m = plan->m, np_ = plan->npairs, nt = plan->ntriples;
    const double tol = job->tol, tol2 = tol * tol;
    double a[MAX_M], b[MAX_M], c[MAX_M], px[MAX_M], py[MAX_M];
    double *x0 = malloc(sizeof(double) * (size_t)(4 * np_ + 1));
    int8_t *flags = malloc((size_t)(5 * np_ + 1));
    int8_t *tri = malloc((size_t)(2 * nt + 1));
    if (!x0 || !flags || !tri) {
        free(x0), free(flags), free(tri);
        job->failed = 1;
        return;
    }
    double *x1 = x0 + np_, *x2 = x1 + np_, *sine = x2 + np_;
    int8_t *indep = flags, *nsign = flags + np_, *circ2 = flags + 2 * np_;
    int8_t *circ2n = flags + 3 * np_;
    int8_t *tflat = tri, *dsign = tri + nt;
    for (npy_intp k = first; k < last; k++) {
        const double *pk = job->p + 2 * (npy_intp)m * k, *nk = job->n + 2 * (npy_intp)m * k;
        npy_bool here[MAX_M];
        if (!presence(job, k, m, here)) {
            job->invalid = 1;
            break;
        }
        int any_present = 0, e;
        double big = 0.0, ell2 = 0.0;
        /* rows: normals by a power of two, then to unit length */
        for (int j = 0; j < m; j++) {
            double x = 0.0, y = 0.0, u = 1.0, v = 0.0;
            if (here[j]) {
                x = pk[2 * j], y = pk[2 * j + 1], u = nk[2 * j], v = nk[2 * j + 1];
                any_present = 1;
            }
            double au = fabs(u), av = fabs(v);
            e = exponent_of(au >= av ? au : av);
            u = times_power_of_two(u, -e), v = times_power_of_two(v, -e);
            double length = sqrt(u * u + v * v);
            u = u / length, v = v / length;
            a[j] = here[j] ? u : 0.0;
            b[j] = v;
            px[j] = x, py[j] = y;
            double ax = fabs(x), ay = fabs(y);
            double mx = ax >= ay ? ax : ay;
            if (mx > big) big = mx;
        }
        /* points: by a power of two per configuration, then divided by ell */
        e = exponent_of(big);
        for (int j = 0; j < m; j++) {
            px[j] = times_power_of_two(px[j], -e), py[j] = times_power_of_two(py[j], -e);
            double r2 = px[j] * px[j] + py[j] * py[j];
            if (r2 > ell2) ell2 = r2;
        }
        double ell = sqrt(ell2);
        if (ell == 0.0) ell = 1.0;
        for (int j = 0; j < m; j++) {
            double qx = px[j] / ell, qy = py[j] / ell;
            c[j] = b[j] * qx - a[j] * qy;
        }
        /* pairs */
        int any_indep = 0, any_nsign = 0, unsure = 0;
        uint32_t z = 0, zn = 0;
        for (int q = 0; q < np_; q++) {
            int i = plan->pi[q], j = plan->pj[q];
            double ai = a[i], bi = b[i], ci = c[i], aj = a[j], bj = b[j], cj = c[j];
            double X0 = bi * cj - ci * bj, X1 = ci * aj - ai * cj, X2 = ai * bj - bi * aj;
            double ndot = ai * aj + bi * bj;
            double s = fabs(X2);
            int pn = s <= tol;
            int ind = !pn || (X0 * X0 + X1 * X1 > tol2);
            x0[q] = X0, x1[q] = X1, x2[q] = X2, sine[q] = s;
            indep[q] = (int8_t)ind;
            circ2[q] = (int8_t)(!ind && (ndot + ci * cj < 0));
            circ2n[q] = (int8_t)(pn && (ndot < 0));
            nsign[q] = (int8_t)sgn_tol(X2, tol);
            any_indep |= ind;
            any_nsign |= nsign[q] != 0;
            if (pn && here[i] && here[j]) unsure = 1;
            if (circ2[q]) z |= (1u << i) | (1u << j);
            if (circ2n[q]) zn |= (1u << i) | (1u << j);
        }
        /* triples */
        int any_notflat = 0, any_circ3 = 0, any_circ3n = 0, t = 0;
        for (int i = 0; i < m; i++)
            for (int j = i + 1; j < m; j++)
                for (int l = j + 1; l < m; l++, t++) {
                    int ij = plan->pair_at[i][j], jk = plan->pair_at[j][l];
                    int ik = plan->pair_at[i][l];
                    double det = a[i] * x0[jk] + b[i] * x1[jk] + c[i] * x2[jk];
                    double s1 = sine[ij], s2 = sine[jk], s3 = sine[ik];
                    double smax = s1 >= s2 ? s1 : s2;
                    smax = smax >= s3 ? smax : s3;
                    int flat = (fabs(det) <= tol * smax) || (smax <= tol);
                    tflat[t] = (int8_t)flat;
                    dsign[t] = flat ? 0 : (int8_t)((det > 0) - (det < 0));
                    any_notflat |= !flat;
                    if (flat && here[i] && here[j] && here[l]) unsure = 1;
                    if (flat && indep[ij] && indep[jk] && indep[ik]) {
                        double d1 = x0[ij] * x0[jk] + x1[ij] * x1[jk] + x2[ij] * x2[jk];
                        double d2 = x0[jk] * x0[ik] + x1[jk] * x1[ik] + x2[jk] * x2[ik];
                        double d3 = x0[ik] * x0[ij] + x1[ik] * x1[ij] + x2[ik] * x2[ij];
                        if (d1 > 0 && d2 < 0 && d3 < 0) {
                            z |= (1u << i) | (1u << j) | (1u << l);
                            any_circ3 = 1;
                        }
                    }
                    int sij = nsign[ij];
                    if (sij != 0 && sij == nsign[jk] && sij == -nsign[ik]) {
                        zn |= (1u << i) | (1u << j) | (1u << l);
                        any_circ3n = 1;
                    }
                }
        /* quadruples: D_jkl, -D_ikl, D_ijl, -D_ijk non-zero and of one sign */
        int any_circ4 = 0;
        for (int i = 0; i < m; i++)
            for (int j = i + 1; j < m; j++)
                for (int l = j + 1; l < m; l++)
                    for (int h = l + 1; h < m; h++) {
                        int s0 = dsign[plan->triple_at[j][l][h]];
                        if (s0 && s0 == -dsign[plan->triple_at[i][l][h]] &&
                            s0 == dsign[plan->triple_at[i][j][h]] &&
                            s0 == -dsign[plan->triple_at[i][j][l]]) {
                            z |= (1u << i) | (1u << j) | (1u << l) | (1u << h);
                            any_circ4 = 1;
                        }
                    }
        zn |= z;
        /* signature */
        int rank = any_notflat ? 3 : any_indep ? 2 : any_present;
        int lin;
        int z_triple = 0;
        if (!any_circ4) {
            t = 0;
            for (int i = 0; i < m && !z_triple; i++)
                for (int j = i + 1; j < m && !z_triple; j++)
                    for (int l = j + 1; l < m; l++)
                        if (((z >> i) & (z >> j) & (z >> l) & 1u) &&
                            !tflat[plan->triple_at[i][j][l]]) {
                            z_triple = 1;
                            break;
                        }
        }
        if (any_circ4 || z_triple) {
            lin = 3;
        } else {
            int z_pair = 0;
            for (int q = 0; q < np_ && !z_pair; q++)
                z_pair = ((z >> plan->pi[q]) & (z >> plan->pj[q]) & 1u) && indep[q];
            lin = (any_circ3 || z_pair) ? 2 : (z != 0);
        }
        int rank_n = any_nsign ? 2 : any_present;
        int zn_pair = 0;
        for (int q = 0; q < np_ && !zn_pair; q++)
            zn_pair = ((zn >> plan->pi[q]) & (zn >> plan->pj[q]) & 1u) && nsign[q] != 0;
        int lin_n = (any_circ3n || zn_pair) ? 2 : (zn != 0);
        job->codes[k] = job->table[((rank * 4 + lin) * 3 + rank_n) * 3 + lin_n];
        if (job->z) {
            npy_bool *zk = job->z + (npy_intp)m * k, *znk = job->zn + (npy_intp)m * k;
            for (int j = 0; j < m; j++) {
                zk[j] = (npy_bool)((z >> j) & 1u);
                znk[j] = (npy_bool)((zn >> j) & 1u);
            }
        }
        if (job->unsure) job->unsure[k] = (npy_bool)unsure;
    }
    free(x0), free(flags), free(tri);
}

/* ---- the same decision on W configurations at once (portable GCC vector code) ---- */

#define W 4
typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vi __attribute__((vector_size(8 * W)));

static inline vd vsel(vi mask, vd x, vd y) { return (vd)(((vi)x & mask) | ((vi)y & ~mask)); }
static inline vd vabs(vd x) { return (vd)((vi)x & (vi){0} + INT64_MAX); }
static inline vd vmax(vd x, vd y) { return vsel(x >= y, x, y); }
static inline vd vsqrt(vd x)
{
    vd r;
    for (int l = 0; l < W; l++) r[l] = sqrt(x[l]);
    return r;
}
/* exponent of frexp and the factor 2^-e, for lanes where both are plain (a normal
 * or zero x, 2^-e normal); *ok is cleared otherwise */
static inline vd vscale_of(vd x, int *ok)
{
    vi bits = (vi)x;
    vi biased = (bits >> 52) & 0x7ff;
    vi zero = x == (vd){0};
    vi e = (biased - 1022) & ~zero; /* frexp(0) gives 0 */
    vi bad = (biased == 0) & ~zero; /* subnormal */
    bad |= e > 1022;
    for (int l = 0; l < W; l++)
        if (bad[l]) *ok = 0;
    return (vd)((1023 - e) << 52); /* 2^-e */
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define MULTIVERSION __attribute__((target_clones("avx2", "default")))
#else
#define MULTIVERSION
#endif

MULTIVERSION static int decide_group(Job *job, npy_intp k0, vd *x0, vi *flags, vi *tri)
{
    const Plan *plan = job->plan;
    const int m = plan->m, np_ = plan->npairs, nt = plan->ntriples;
    const double tol = job->tol;
    const vd vt = (vd){0} + tol, vt2 = (vd){0} + tol * tol, vnt = (vd){0} - tol;
    const vd zero = (vd){0}, one = zero + 1.0;
    vd a[MAX_M], b[MAX_M], c[MAX_M], px[MAX_M], py[MAX_M];
    vi here[MAX_M];
    int ok = 1;
    vi any_present = {0};
    vd big = zero;
    npy_bool lanes[W][MAX_M];
    for (int l = 0; l < W; l++)
        if (!presence(job, k0 + l, m, lanes[l])) {
            job->invalid = 1;
            return 1;
        }
    for (int j = 0; j < m; j++) {
        vd x, y, u, v;
        vi h;
        for (int l = 0; l < W; l++) {
            npy_intp k = k0 + l;
            const double *pk = job->p + 2 * (npy_intp)m * k, *nk = job->n + 2 * (npy_intp)m * k;
            int present = lanes[l][j] != 0;
            h[l] = -(int64_t)present;
            x[l] = present ? pk[2 * j] : 0.0, y[l] = present ? pk[2 * j + 1] : 0.0;
            u[l] = present ? nk[2 * j] : 1.0, v[l] = present ? nk[2 * j + 1] : 0.0;
        }
        here[j] = h;
        any_present |= h;
        vd s = vscale_of(vmax(vabs(u), vabs(v)), &ok);
        u = u * s, v = v * s;
        vd length = vsqrt(u * u + v * v);
        u = u / length, v = v / length;
        a[j] = vsel(h, u, zero);
        b[j] = v;
        px[j] = x, py[j] = y;
        vd mx = vmax(vabs(x), vabs(y));
        big = vsel(mx > big, mx, big);
    }
    vd s = vscale_of(big, &ok);
    if (!ok) return 0;
    vd ell2 = zero;
    for (int j = 0; j < m; j++) {
        px[j] = px[j] * s, py[j] = py[j] * s;
        vd r2 = px[j] * px[j] + py[j] * py[j];
        ell2 = vsel(r2 > ell2, r2, ell2);
    }
    vd ell = vsqrt(ell2);
    ell = vsel(ell == zero, one, ell);
    for (int j = 0; j < m; j++) {
        vd qx = px[j] / ell, qy = py[j] / ell;
        c[j] = b[j] * qx - a[j] * qy;
    }
    vd *x1 = x0 + np_, *x2 = x1 + np_, *sine = x2 + np_;
    vi *indep = flags;
    vd *nsign = (vd *)(flags + np_); /* signs as -1.0, 0.0, 1.0: compared as doubles */
    vi *tflat = tri;
    vd *dsign = (vd *)(tri + nt);
    vi any_indep = {0}, any_nsign = {0}, unsure = {0}, z = {0}, zn = {0};
    for (int q = 0; q < np_; q++) {
        int i = plan->pi[q], j = plan->pj[q];
        vd ai = a[i], bi = b[i], ci = c[i], aj = a[j], bj = b[j], cj = c[j];
        vd X0 = bi * cj - ci * bj, X1 = ci * aj - ai * cj, X2 = ai * bj - bi * aj;
        vd ndot = ai * aj + bi * bj;
        vd sn = vabs(X2);
        vi pn = sn <= vt;
        vi ind = ~pn | (X0 * X0 + X1 * X1 > vt2);
        x0[q] = X0, x1[q] = X1, x2[q] = X2, sine[q] = sn;
        indep[q] = ind;
        vi c2 = ~ind & (ndot + ci * cj < zero);
        vi c2n = pn & (ndot < zero);
        vd sg = vsel(X2 > vt, one, zero) - vsel(X2 < vnt, one, zero);
        nsign[q] = sg;
        any_indep |= ind;
        any_nsign |= sg != zero;
        unsure |= pn & here[i] & here[j];
        vi bits = ((vi){0} + 1) << i | ((vi){0} + 1) << j;
        z |= c2 & bits;
        zn |= c2n & bits;
    }
    vi any_notflat = {0}, any_circ3 = {0}, any_circ3n = {0};
    int t = 0;
    for (int i = 0; i < m; i++)
        for (int j = i + 1; j < m; j++)
            for (int l = j + 1; l < m; l++, t++) {
                int ij = plan->pair_at[i][j], jk = plan->pair_at[j][l], ik = plan->pair_at[i][l];
                vd det = a[i] * x0[jk] + b[i] * x1[jk] + c[i] * x2[jk];
                vd smax = vmax(vmax(sine[ij], sine[jk]), sine[ik]);
                vi flat = (vabs(det) <= vt * smax) | (smax <= vt);
                tflat[t] = flat;
                dsign[t] = vsel(~flat, vsel(det > zero, one, zero) - vsel(det < zero, one, zero),
                                zero);
                any_notflat |= ~flat;
                unsure |= flat & here[i] & here[j] & here[l];
                vd d1 = x0[ij] * x0[jk] + x1[ij] * x1[jk] + x2[ij] * x2[jk];
                vd d2 = x0[jk] * x0[ik] + x1[jk] * x1[ik] + x2[jk] * x2[ik];
                vd d3 = x0[ik] * x0[ij] + x1[ik] * x1[ij] + x2[ik] * x2[ij];
                vi c3 = flat & indep[ij] & indep[jk] & indep[ik] & (d1 > zero) & (d2 < zero) &
                        (d3 < zero);
                vi bits = ((vi){0} + 1) << i | ((vi){0} + 1) << j | ((vi){0} + 1) << l;
                z |= c3 & bits;
                any_circ3 |= c3;
                vd sij = nsign[ij];
                vi c3n = (sij != zero) & (sij == nsign[jk]) & (sij == -nsign[ik]);
                zn |= c3n & bits;
                any_circ3n |= c3n;
            }
    vi any_circ4 = {0};
    for (int i = 0; i < m; i++)
        for (int j = i + 1; j < m; j++)
            for (int l = j + 1; l < m; l++)
                for (int h = l + 1; h < m; h++) {
                    vd s0 = dsign[plan->triple_at[j][l][h]];
                    vi c4 = (s0 != zero) & (s0 == -dsign[plan->triple_at[i][l][h]]) &
                            (s0 == dsign[plan->triple_at[i][j][h]]) &
                            (s0 == -dsign[plan->triple_at[i][j][l]]);
                    vi bits = ((vi){0} + 1) << i | ((vi){0} + 1) << j | ((vi){0} + 1) << l |
                              ((vi){0} + 1) << h;
                    z |= c4 & bits;
                    any_circ4 |= c4;
                }
    zn |= z;
    vi z_triple = {0};
    t = 0;
    for (int i = 0; i < m; i++)
        for (int j = i + 1; j < m; j++)
            for (int l = j + 1; l < m; l++, t++)
                z_triple |= -((z >> i) & (z >> j) & (z >> l) & 1) & ~tflat[t];
    vi z_pair = {0}, zn_pair = {0};
    for (int q = 0; q < np_; q++) {
        vi both = (z >> plan->pi[q]) & (z >> plan->pj[q]) & 1;
        vi both_n = (zn >> plan->pi[q]) & (zn >> plan->pj[q]) & 1;
        z_pair |= -both & indep[q];
        zn_pair |= -both_n & (nsign[q] != zero);
    }
    for (int l = 0; l < W; l++) {
        npy_intp k = k0 + l;
        int present = any_present[l] != 0;
        int rank = any_notflat[l] ? 3 : any_indep[l] ? 2 : present;
        int lin = (any_circ4[l] || z_triple[l]) ? 3
                  : (any_circ3[l] || z_pair[l]) ? 2
                                                : (z[l] != 0);
        int rank_n = any_nsign[l] ? 2 : present;
        int lin_n = (any_circ3n[l] || zn_pair[l]) ? 2 : (zn[l] != 0);
        job->codes[k] = job->table[((rank * 4 + lin) * 3 + rank_n) * 3 + lin_n];
        if (job->z) {
            npy_bool *zk = job->z + (npy_intp)m * k, *znk = job->zn + (npy_intp)m * k;
            for (int j = 0; j < m; j++) {
                zk[j] = (npy_bool)((z[l] >> j) & 1);
                znk[j] = (npy_bool)((zn[l] >> j) & 1);
            }
        }
        if (job->unsure) job->unsure[k] = (npy_bool)(unsure[l] != 0);
    }
    return 1;
}

static void decide_range(Job *job)
{
    const Plan *plan = job->plan;
    /* vector work arrays: aligned for the widest vector loads */
    vd *x0 = aligned_alloc(64, sizeof(vd) * (size_t)(4 * plan->npairs + 2));
    vi *flags = aligned_alloc(64, sizeof(vi) * (size_t)(2 * plan->npairs + 2));
    vi *tri = aligned_alloc(64, sizeof(vi) * (size_t)(2 * plan->ntriples + 2));
    if (!x0 || !flags || !tri) {
        free(x0), free(flags), free(tri);
        job->failed = 1;
        return;
    }
    npy_intp k = job->start;
    for (; k + W <= job->stop && !job->invalid; k += W)
        if (!decide_group(job, k, x0, flags, tri)) decide_scalar(job, k, k + W);
    if (!job->invalid) decide_scalar(job, k, job->stop);
    free(x0), free(flags), free(tri);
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
    Plan *plan = NULL;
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
    plan = calloc(1, sizeof(Plan));
    if (!plan) {
        PyErr_NoMemory();
        goto done;
    }
    plan->m = (int)m;
    for (int i = 0, q = 0; i < m; i++)
        for (int j = i + 1; j < m; j++, q++) {
            plan->pair_at[i][j] = q, plan->pi[q] = i, plan->pj[q] = j;
            plan->npairs = q + 1;
        }
    for (int i = 0, t = 0; i < m; i++)
        for (int j = i + 1; j < m; j++)
            for (int l = j + 1; l < m; l++, t++) {
                plan->triple_at[i][j][l] = t;
                plan->ntriples = t + 1;
            }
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
        job->plan = plan;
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
    free(plan), free(jobs), free(threads);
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
