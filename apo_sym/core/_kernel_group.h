/* The body of the numeric decision on one group of W configurations, included three
 * times by _kernel_lanes.h (itself included once per lane width W by _kernel.c):
 * the fast body with m a small compile-time constant (loops unrolled, work in
 * registers), the fast body for any m, and the general body (absent contacts,
 * validity, scales that need ldexp).  Defines GROUP_BODY(job, k0, valid, m, work)
 * from GROUP_BODY (its name), GROUP_CAP (the largest m), GROUP_FAST (1 for the fast
 * bodies) and UNROLL (a loop pragma). */

/* The decision for configurations k0 .. k0 + valid - 1 (valid <= W; the other lanes
 * repeat the last one).  Returns 0 if a contact is invalid (job->invalid is set). */
static ALWAYS_INLINE int GROUP_BODY(Job *job, npy_intp k0, int valid, const int m, Work w)
{
    const double tol = job->tol;
    const vd vt = (vd){0} + tol, vt2 = (vd){0} + tol * tol, vnt = (vd){0} - tol;
    const vd zero = (vd){0}, one = zero + 1.0;
    vd a[GROUP_CAP], b[GROUP_CAP], c[GROUP_CAP], px[GROUP_CAP], py[GROUP_CAP];
    vi here[GROUP_CAP];
    vi any_present = {0};
    vd big = zero;
#if GROUP_FAST
    /* every contact present, finite, with a non-zero normal and a plain scale (else
     * -1: the caller decides the group with the general body) */
    const double *pl[W], *nl[W];
    for (int l = 0; l < W; l++) {
        npy_intp k = k0 + (l < valid ? l : valid - 1);
        pl[l] = job->p + 2 * (npy_intp)m * k, nl[l] = job->n + 2 * (npy_intp)m * k;
    }
    vd xs[GROUP_CAP + 1], ys[GROUP_CAP + 1], us[GROUP_CAP + 1], vs[GROUP_CAP + 1];
    UNROLL
    for (int j = 0; j + 1 < m; j += 2) { /* two contacts: a 4 x 4 transpose per array */
        transpose_pairs(pl, j, &xs[j], &ys[j], &xs[j + 1], &ys[j + 1]);
        transpose_pairs(nl, j, &us[j], &vs[j], &us[j + 1], &vs[j + 1]);
    }
    if (m % 2) {
        for (int l = 0; l < W; l++) {
            xs[m - 1][l] = pl[l][2 * m - 2], ys[m - 1][l] = pl[l][2 * m - 1];
            us[m - 1][l] = nl[l][2 * m - 2], vs[m - 1][l] = nl[l][2 * m - 1];
        }
    }
    vd finite = zero; /* stays finite unless some coordinate is NaN or infinite */
    vi unusual = {0};
    any_present = ~(vi){0}; /* every contact is present here */
    UNROLL
    for (int j = 0; j < m; j++) {
        vd x = xs[j], y = ys[j], u = us[j], v = vs[j];
        finite += (x + y) + (u + v);
        here[j] = ~(vi){0};
        vd f = vmax(vabs(u), vabs(v));
        unusual |= (f < zero + DBL_MIN) | (f >= zero + 0x1p1022); /* zero, subnormal, huge */
        vd s = (vd)((2045 - ((vi)f >> 52)) << 52); /* 2^-e, e the exponent of frexp(f) */
        u = u * s, v = v * s;
        vd length = vsqrt(u * u + v * v);
        a[j] = u / length, b[j] = v / length;
        px[j] = x, py[j] = y;
        vd mx = vmax(vabs(x), vabs(y));
        big = vsel(mx > big, mx, big);
    }
    unusual |= ((big < zero + DBL_MIN) & (big != zero)) | (big >= zero + 0x1p1022);
    if (any(unusual | ((finite - finite) != zero))) return -1; /* overflow included */
#else
    const double *pl[W], *nl[W];
    const npy_bool *hl[W];
    for (int l = 0; l < W; l++) {
        npy_intp k = k0 + (l < valid ? l : valid - 1);
        pl[l] = job->p + 2 * (npy_intp)m * k, nl[l] = job->n + 2 * (npy_intp)m * k;
        hl[l] = job->present ? job->present + (npy_intp)m * k : NULL;
    }
    /* rows: gather, presence and validity, normals by a power of two then to unit length */
    vi invalid = {0};
    UNROLL
    for (int j = 0; j < m; j++) {
        vd x, y, u, v;
        for (int l = 0; l < W; l++) {
            x[l] = pl[l][2 * j], y[l] = pl[l][2 * j + 1];
            u[l] = nl[l][2 * j], v[l] = nl[l][2 * j + 1];
        }
        vi h;
        if (job->present) {
            for (int l = 0; l < W; l++) h[l] = -(int64_t)(hl[l][j] != 0);
        } else { /* all four NaN: absent; some NaN, an infinity or a zero normal: invalid */
            const vd inf = zero + INFINITY;
            vi nan = (x != x) + (y != y) + (u != u) + (v != v);
            h = nan == 0;
            vi bad = (vabs(x) == inf) | (vabs(y) == inf) | (vabs(u) == inf) | (vabs(v) == inf);
            bad |= (u == zero) & (v == zero);
            invalid |= (~h & (nan != -4)) | (h & bad);
        }
        here[j] = h;
        any_present |= h;
        x = vsel(h, x, zero), y = vsel(h, y, zero), u = vsel(h, u, one), v = vsel(h, v, zero);
        vd f = vmax(vabs(u), vabs(v));
        vi odd;
        vd s = scale_of(f, &odd);
        vd u0 = u, v0 = v;
        u = u * s, v = v * s;
        if (any(odd)) {
            u = vsel(odd, u0, u), v = vsel(odd, v0, v);
            scale_odd_lanes(&u, f, odd), scale_odd_lanes(&v, f, odd);
        }
        vd length = vsqrt(u * u + v * v);
        u = u / length, v = v / length;
        a[j] = vsel(h, u, zero);
        b[j] = v;
        px[j] = x, py[j] = y;
        vd mx = vmax(vabs(x), vabs(y));
        big = vsel(mx > big, mx, big);
    }
    if (any(invalid)) {
        job->invalid = 1;
        return 0;
    }
#endif
    /* points: by a power of two per configuration, then divided by ell */
    vi odd;
    vd s = scale_of(big, &odd);
    vd ell2 = zero;
    int odd_any = GROUP_FAST ? 0 : any(odd); /* the fast body has none */
    UNROLL
    for (int j = 0; j < m; j++) {
        vd x = px[j] * s, y = py[j] * s;
        if (odd_any) {
            x = vsel(odd, px[j], x), y = vsel(odd, py[j], y);
            scale_odd_lanes(&x, big, odd), scale_odd_lanes(&y, big, odd);
        }
        px[j] = x, py[j] = y;
        vd r2 = x * x + y * y;
        ell2 = vsel(r2 > ell2, r2, ell2);
    }
    vd ell = vsqrt(ell2);
    ell = vsel(ell == zero, one, ell);
    UNROLL
    for (int j = 0; j < m; j++) {
        vd qx = px[j] / ell, qy = py[j] / ell;
        c[j] = b[j] * qx - a[j] * qy;
    }
    /* pairs: parallel rows, opposite rows and normals */
    vi any_indep = {0}, all_pn = ~(vi){0}, unsure = {0};
    vu z = {0}, zn = {0};
    UNROLL
    for (int i = 0, q = 0; i < m; i++)
        UNROLL
        for (int j = i + 1; j < m; j++, q++) {
            vd ai = a[i], bi = b[i], ci = c[i], aj = a[j], bj = b[j], cj = c[j];
            vd X0 = bi * cj - ci * bj, X1 = ci * aj - ai * cj, X2 = ai * bj - bi * aj;
            vd ndot = ai * aj + bi * bj;
            vd sn = vabs(X2);
            vi pn = sn <= vt;
            vi ind = ~pn | (X0 * X0 + X1 * X1 > vt2);
            w.x0[q] = X0, w.x1[q] = X1, w.x2[q] = X2, w.sine[q] = sn;
            w.indep[q] = ind, w.pn[q] = pn;
            vi sg = (X2 < vnt) - (X2 > vt); /* comparisons give -1: this is sign within tol */
            w.nsign[q] = sg;
            w.pos[q] = (vu){0}, w.neg[q] = (vu){0};
            any_indep |= ind;
            all_pn &= pn; /* sg != 0 exactly where |X2| > tol */
            unsure |= pn & here[i] & here[j];
            uint64_t bits = (UINT64_C(1) << i) | (UINT64_C(1) << j);
            z |= (vu)(~ind & (ndot + ci * cj < zero)) & bits;
            zn |= (vu)(pn & (ndot < zero)) & bits;
        }
    vi any_nsign = ~all_pn;
    /* triples: the sign of D (0 when flat) into the bit sets, circuits of three */
    vi all_flat = ~(vi){0}, any_cand = {0}, any_circ3 = {0}, any_circ3n = {0};
    UNROLL
    for (int i = 0; i < m; i++)
        UNROLL
        for (int j = i + 1; j < m; j++)
            UNROLL
            for (int l = j + 1; l < m; l++) {
                int ij = pair_index(i, j, m), jk = pair_index(j, l, m), ik = pair_index(i, l, m);
                vd det = a[i] * w.x0[jk] + b[i] * w.x1[jk] + c[i] * w.x2[jk];
                vd smax = vmax(vmax(w.sine[ij], w.sine[jk]), w.sine[ik]);
                vi flat = (vabs(det) <= vt * smax) | (smax <= vt);
                uint64_t lbit = UINT64_C(1) << l;
                w.pos[ij] |= (vu)(~flat & (det > zero)) & lbit;
                w.neg[ij] |= (vu)(~flat & (det < zero)) & lbit;
                all_flat &= flat;
                unsure |= flat & here[i] & here[j] & here[l];
                uint64_t bits = (UINT64_C(1) << i) | (UINT64_C(1) << j) | lbit;
                any_cand |= flat & w.indep[ij] & w.indep[jk] & w.indep[ik];
                vi sij = w.nsign[ij]; /* non-zero where the pair's pn is clear */
                vi c3n = (sij == w.nsign[jk]) & (sij == -w.nsign[ik]) & ~w.pn[ij];
                zn |= (vu)c3n & bits;
                any_circ3n |= c3n;
            }
    vi any_notflat = ~all_flat;
    if (any(any_cand)) /* rare: flat triples of pairwise independent rows */
        UNROLL
        for (int i = 0; i < m; i++)
            UNROLL
            for (int j = i + 1; j < m; j++)
                UNROLL
                for (int l = j + 1; l < m; l++) {
                    int ij = pair_index(i, j, m), jk = pair_index(j, l, m), ik = pair_index(i, l, m);
                    vi flat = (((w.pos[ij] | w.neg[ij]) >> l) & 1) == 0;
                    vi cand = flat & w.indep[ij] & w.indep[jk] & w.indep[ik];
                    vd d1 = w.x0[ij] * w.x0[jk] + w.x1[ij] * w.x1[jk] + w.x2[ij] * w.x2[jk];
                    vd d2 = w.x0[jk] * w.x0[ik] + w.x1[jk] * w.x1[ik] + w.x2[jk] * w.x2[ik];
                    vd d3 = w.x0[ik] * w.x0[ij] + w.x1[ik] * w.x1[ij] + w.x2[ik] * w.x2[ij];
                    vi c3 = cand & (d1 > zero) & (d2 < zero) & (d3 < zero);
                    uint64_t bits = (UINT64_C(1) << i) | (UINT64_C(1) << j) | (UINT64_C(1) << l);
                    z |= (vu)c3 & bits;
                    any_circ3 |= c3;
                }
    /* quadruples i<j<l<h with D_jlh, -D_ilh, D_ijh, -D_ijl non-zero and of one sign:
     * for each triple, the h form an intersection of bit sets */
    vi any_circ4 = {0};
    UNROLL
    for (int i = 0; i < m; i++)
        UNROLL
        for (int j = i + 1; j < m; j++) {
            int ij = pair_index(i, j, m);
            vu pij = w.pos[ij], nij = w.neg[ij];
            UNROLL
            for (int l = j + 1; l + 1 < m; l++) {
                int jl = pair_index(j, l, m), il = pair_index(i, l, m);
                vu up = -((pij >> l) & 1), down = -((nij >> l) & 1);
                vu hs = (up & w.neg[jl] & w.pos[il] & nij) | (down & w.pos[jl] & w.neg[il] & pij);
                vi found = hs != 0;
                uint64_t bits = (UINT64_C(1) << i) | (UINT64_C(1) << j) | (UINT64_C(1) << l);
                z |= hs | ((vu)found & bits);
                any_circ4 |= found;
            }
        }
    zn |= z;
    /* the signature, as vectors: a chain of selects per component, then the index */
    vi z_triple = {0}, z_pair = {0}, zn_pair = {0};
    UNROLL
    for (int i = 0, q = 0; i < m; i++)
        UNROLL
        for (int j = i + 1; j < m; j++, q++) {
            uint64_t pb = (UINT64_C(1) << i) | (UINT64_C(1) << j);
            vi both = (z & pb) == pb, both_n = (zn & pb) == pb;
            z_triple |= both & (((w.pos[q] | w.neg[q]) & z) != 0);
            z_pair |= both & w.indep[q];
            zn_pair |= both_n & (w.nsign[q] != 0);
        }
    const vi i1 = {0}, i2 = i1 + 2, i3 = i1 + 3;
    vi present = any_present & 1;
    vi rank = vseli(any_notflat, i3, vseli(any_indep, i2, present));
    vi lin = vseli(any_circ4 | z_triple, i3, vseli(any_circ3 | z_pair, i2, (vi)(z != 0) & 1));
    vi rank_n = vseli(any_nsign, i2, present);
    vi lin_n = vseli(any_circ3n | zn_pair, i2, (vi)(zn != 0) & 1);
    vi index = ((rank * 4 + lin) * 3 + rank_n) * 3 + lin_n;
    for (int l = 0; l < valid; l++) {
        npy_intp k = k0 + l;
        job->codes[k] = job->table[index[l]];
        if (job->z) {
            npy_bool *zk = job->z + (npy_intp)m * k, *znk = job->zn + (npy_intp)m * k;
            UNROLL
            for (int j = 0; j < m; j++) {
                zk[j] = (npy_bool)((z[l] >> j) & 1);
                znk[j] = (npy_bool)((zn[l] >> j) & 1);
            }
        }
        if (job->unsure) job->unsure[k] = (npy_bool)(unsure[l] != 0);
    }
    return 1;
}
