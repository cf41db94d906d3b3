/* The lane-parallel decision for one vector width W, included by _kernel.c once per
 * width: vector types, helpers, the three instances of the group body
 * (_kernel_group.h) and decide_range.  Every name is suffixed by LANES(name). */

#define vd LANES(vd)
#define vi LANES(vi)
#define vu LANES(vu)
#define Work LANES(Work)
#define vsel LANES(vsel)
#define vseli LANES(vseli)
#define vabs LANES(vabs)
#define vmax LANES(vmax)
#define any LANES(any)
#define vsqrt LANES(vsqrt)
#define scale_of LANES(scale_of)
#define scale_odd_lanes LANES(scale_odd_lanes)
#define transpose_pairs LANES(transpose_pairs)
#define group_fast_small LANES(group_fast_small)
#define group_fast_any LANES(group_fast_any)
#define group_general LANES(group_general)
#define group_fast LANES(group_fast)
#define group_any LANES(group_any)
#define decide_range LANES(decide_range)
#define group_1 LANES(group_1)
#define group_2 LANES(group_2)
#define group_3 LANES(group_3)
#define group_4 LANES(group_4)
#define group_5 LANES(group_5)

typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vi __attribute__((vector_size(8 * W)));
typedef uint64_t vu __attribute__((vector_size(8 * W)));

/* Per-pair work of one group of W configurations (allocated once per thread). */
typedef struct {
    vd *x0, *x1, *x2, *sine;
    vi *indep, *nsign, *pn;
    vu *pos, *neg; /* pos[ij]: bit l set when the triple i<j<l has D > 0 (not flat) */
} Work;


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
    /* C11 aligned_alloc needs a size that is a multiple of the alignment */
    size_t bytes = (sizeof(vd) * 9 * np_ + 63) / 64 * 64;
    void *block = aligned_alloc(64, bytes);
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

#undef vd
#undef vi
#undef vu
#undef Work
#undef vsel
#undef vseli
#undef vabs
#undef vmax
#undef any
#undef vsqrt
#undef scale_of
#undef scale_odd_lanes
#undef transpose_pairs
#undef group_fast_small
#undef group_fast_any
#undef group_general
#undef group_fast
#undef group_any
#undef decide_range
#undef group_1
#undef group_2
#undef group_3
#undef group_4
#undef group_5
