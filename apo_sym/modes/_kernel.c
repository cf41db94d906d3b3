/* Compiled cs-mode step of apo_sym.modes (_lattice): the faces of a cone
 * A* = {y : N y >= 0}, exactly, in integer arithmetic.
 *
 *   rays(N)      the lines and extreme rays, by the double description method (lines
 *                first, each row that meets the lineality turns a line into a ray;
 *                then the usual step with the combinatorial adjacency test);
 *   faces(N)     every face: its equality mask over the rows, the rank of its rays
 *                (from the covers: the minimal joins of a face with one ray), and its
 *                witness, the primitive sum of its rays, checked against every row,
 *                in the order of Block.ordered; and the lines.
 *
 * Every product and sum is done in __int128 with overflow checks and every stored
 * entry fits in int64: any overflow, more than 64 rows or a size limit returns None,
 * and the caller takes the pure-Python route (cddlib).
 * A witness whose row values do not match its face raises RuntimeError (a bug).
 * Inputs: N as little-endian int64 bytes, row-major (m, d).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef __int128 i128;
#define MAX_ROWS 64
#define MAX_DIM 64
#define MAX_RAYS 65536
#define MAX_FACES 4000000

typedef struct {
    int d, n, cap;
    int64_t *v;  /* n vectors of d entries */
    uint64_t *z; /* zero mask of each over the rows processed */
} Vecs;

static int vecs_push(Vecs *s, const int64_t *x, uint64_t z) {
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 64;
        if (cap > MAX_RAYS) return 0;
        int64_t *v = realloc(s->v, sizeof(int64_t) * (size_t)cap * s->d);
        uint64_t *zz = realloc(s->z, sizeof(uint64_t) * (size_t)cap);
        if (!v || !zz) { free(v ? v : s->v); free(zz ? zz : s->z); s->v = NULL; s->z = NULL; return 0; }
        s->v = v; s->z = zz; s->cap = cap;
    }
    memcpy(s->v + (size_t)s->n * s->d, x, sizeof(int64_t) * s->d);
    s->z[s->n++] = z;
    return 1;
}

/* a . x in *out; 0 on overflow. */
static int dot(const int64_t *a, const int64_t *x, int d, i128 *out) {
    i128 s = 0, p;
    for (int j = 0; j < d; j++) {
        if (__builtin_mul_overflow((i128)a[j], (i128)x[j], &p)) return 0;
        if (__builtin_add_overflow(s, p, &s)) return 0;
    }
    *out = s;
    return 1;
}

static i128 gcd128(i128 a, i128 b) {
    if (a < 0) a = -a;
    if (b < 0) b = -b;
    while (b) { i128 t = a % b; a = b; b = t; }
    return a;
}

/* out = alpha x - beta y, made primitive; 0 on overflow or an entry beyond int64. */
static int combine(i128 alpha, const int64_t *x, i128 beta, const int64_t *y, int d, int64_t *out) {
    i128 w[MAX_DIM], p, q, g = 0;
    for (int j = 0; j < d; j++) {
        if (__builtin_mul_overflow(alpha, (i128)x[j], &p)) return 0;
        if (__builtin_mul_overflow(beta, (i128)y[j], &q)) return 0;
        if (__builtin_sub_overflow(p, q, &w[j])) return 0;
        g = gcd128(g, w[j]);
    }
    for (int j = 0; j < d; j++) {
        i128 v = g > 1 ? w[j] / g : w[j];
        if (v > INT64_MAX / 4 || v < -(INT64_MAX / 4)) return 0;
        out[j] = (int64_t)v;
    }
    return 1;
}

/* The lines and extreme rays (modulo the lines) of {y : N y >= 0}; 1 if done, 0 if the
 * caller must fall back.  *lines* is empty and initialised by the caller. */
static int double_description(const int64_t *N, int m, int d, Vecs *rays, Vecs *lines_out) {
    Vecs lines = *lines_out, next = {d, 0, 0, NULL, NULL};
    int64_t e[MAX_DIM], t[MAX_DIM];
    int ok = 1;
    for (int i = 0; i < d && ok; i++) {
        for (int j = 0; j < d; j++) e[j] = i == j;
        ok = vecs_push(&lines, e, 0);
    }
    i128 *val = NULL;
    for (int r = 0; r < m && ok; r++) {
        const int64_t *a = N + (size_t)r * d;
        uint64_t bit = (uint64_t)1 << r;
        int pivot = -1;
        i128 ap = 0, v;
        for (int l = 0; l < lines.n && ok; l++) {
            ok = dot(a, lines.v + (size_t)l * d, d, &v);
            if (ok && v != 0) { pivot = l; ap = v; break; }
        }
        if (!ok) break;
        if (pivot >= 0) { /* project lines and rays onto a.y = 0 along the pivot line */
            const int64_t *lp = lines.v + (size_t)pivot * d;
            if (ap < 0) { for (int j = 0; j < d; j++) t[j] = -lp[j]; ap = -ap; }
            else memcpy(t, lp, sizeof(int64_t) * d);
            next.n = 0;
            for (int l = 0; l < lines.n && ok; l++) {
                if (l == pivot) continue;
                ok = dot(a, lines.v + (size_t)l * d, d, &v) &&
                     combine(ap, lines.v + (size_t)l * d, v, t, d, e) && vecs_push(&next, e, 0);
            }
            Vecs swap = lines; lines = next; next = swap;
            for (int q = 0; q < rays->n && ok; q++) {
                int64_t *x = rays->v + (size_t)q * d;
                ok = dot(a, x, d, &v) && combine(ap, x, v, t, d, x);
                rays->z[q] |= bit;
            }
            if (ok) ok = vecs_push(rays, t, (uint64_t)(bit - 1)); /* tight on the rows before */
            continue;
        }
        /* a vanishes on the lineality: the double description step on the rays */
        free(val);
        val = malloc(sizeof(i128) * (size_t)(rays->n ? rays->n : 1));
        if (!val) { ok = 0; break; }
        int plus = 0, minus = 0;
        for (int q = 0; q < rays->n && ok; q++) {
            ok = dot(a, rays->v + (size_t)q * d, d, &val[q]);
            plus += val[q] > 0;
            minus += val[q] < 0;
        }
        if (!ok) break;
        if (!minus) {
            for (int q = 0; q < rays->n; q++) if (!val[q]) rays->z[q] |= bit;
            continue;
        }
        next.n = 0;
        int need = d - lines.n - 2; /* a common zero set of an adjacent pair has rank >= this */
        for (int q = 0; q < rays->n && ok; q++)
            if (val[q] >= 0) ok = vecs_push(&next, rays->v + (size_t)q * d, rays->z[q] | (val[q] ? 0 : bit));
        for (int p = 0; p < rays->n && ok; p++) {
            if (val[p] <= 0) continue;
            for (int q = 0; q < rays->n && ok; q++) {
                if (val[q] >= 0) continue;
                uint64_t common = rays->z[p] & rays->z[q];
                if (__builtin_popcountll(common) < need) continue;
                int adjacent = 1;
                for (int s = 0; s < rays->n && adjacent; s++)
                    if (s != p && s != q && (rays->z[s] & common) == common) adjacent = 0;
                if (!adjacent) continue;
                ok = combine(val[p], rays->v + (size_t)q * d, val[q], rays->v + (size_t)p * d, d, e) &&
                     vecs_push(&next, e, common | bit);
            }
        }
        Vecs swap = *rays; *rays = next; next = swap;
    }
    *lines_out = lines;
    free(val); free(next.v); free(next.z);
    return ok;
}

/* Face records: the equality mask, the ray bitset (w words), the dimension. */
typedef struct {
    int w, n, cap;
    uint64_t *e, *r;
    int *dim;
    /* an open-addressing set of equality masks -> face index */
    uint64_t *keys;
    int *index;
    size_t slots;
} Faces;

static int faces_find(Faces *f, uint64_t key) {
    size_t h = (size_t)(key * 0x9E3779B97F4A7C15ull) & (f->slots - 1);
    while (f->index[h] >= 0) {
        if (f->keys[h] == key) return f->index[h];
        h = (h + 1) & (f->slots - 1);
    }
    return -1 - (int)h;
}

static int faces_grow_set(Faces *f) {
    size_t slots = f->slots ? 2 * f->slots : 256;
    uint64_t *keys = malloc(sizeof(uint64_t) * slots);
    int *index = malloc(sizeof(int) * slots);
    if (!keys || !index) { free(keys); free(index); return 0; }
    for (size_t h = 0; h < slots; h++) index[h] = -1;
    uint64_t *ok = f->keys; int *oi = f->index; size_t os = f->slots;
    f->keys = keys; f->index = index; f->slots = slots;
    for (size_t h = 0; h < os; h++)
        if (oi[h] >= 0) { int at = -1 - faces_find(f, ok[h]); keys[at] = ok[h]; index[at] = oi[h]; }
    free(ok); free(oi);
    return 1;
}

/* Add a face (its closure computed here); its index, or -1 on a limit. */
static int faces_add(Faces *f, uint64_t e, const Vecs *rays, int dim) {
    if (2 * (size_t)(f->n + 1) > f->slots && !faces_grow_set(f)) return -1;
    if (f->n == f->cap) {
        int cap = f->cap ? 2 * f->cap : 256;
        if (cap > MAX_FACES) return -1;
        uint64_t *ee = realloc(f->e, sizeof(uint64_t) * cap);
        if (ee) f->e = ee;
        uint64_t *rr = realloc(f->r, sizeof(uint64_t) * (size_t)cap * f->w);
        if (rr) f->r = rr;
        int *dd = realloc(f->dim, sizeof(int) * cap);
        if (dd) f->dim = dd;
        if (!ee || !rr || !dd) return -1;
        f->cap = cap;
    }
    uint64_t *r = f->r + (size_t)f->n * f->w;
    memset(r, 0, sizeof(uint64_t) * f->w);
    for (int h = 0; h < rays->n; h++)
        if ((rays->z[h] & e) == e) r[h >> 6] |= (uint64_t)1 << (h & 63);
    f->e[f->n] = e;
    f->dim[f->n] = dim;
    int at = -1 - faces_find(f, e);
    f->keys[at] = e;
    f->index[at] = f->n;
    return f->n++;
}

/* Every face, from the apex up by covers: the covers of a face are its minimal joins
 * with one ray (maximal equality masks), one dimension higher; the face lattice is
 * graded, so every face is reached this way.  1 if done. */
static int face_lattice(const Vecs *rays, int m, int max_faces, Faces *f) {
    uint64_t full = m == 64 ? ~(uint64_t)0 : (((uint64_t)1 << m) - 1);
    uint64_t *join = malloc(sizeof(uint64_t) * (size_t)(rays->n ? rays->n : 1));
    if (!join || faces_add(f, full, rays, 0) < 0) { free(join); return 0; }
    for (int g = 0; g < f->n; g++) {
        const uint64_t *r = f->r + (size_t)g * f->w;
        uint64_t e = f->e[g];
        int count = 0;
        for (int j = 0; j < rays->n; j++) {
            if (r[j >> 6] >> (j & 63) & 1) continue;
            uint64_t e2 = e & rays->z[j];
            int seen = 0;
            for (int c = 0; c < count && !seen; c++) seen = join[c] == e2;
            if (!seen) join[count++] = e2;
        }
        for (int c = 0; c < count; c++) {
            int cover = 1; /* a cover: no other join has a larger mask (a smaller face) */
            for (int o = 0; o < count && cover; o++)
                if (o != c && (join[o] & join[c]) == join[c]) cover = 0;
            if (!cover || faces_find(f, join[c]) >= 0) continue;
            if (f->n >= max_faces || faces_add(f, join[c], rays, f->dim[g] + 1) < 0) {
                free(join);
                return 0;
            }
            r = f->r + (size_t)g * f->w; /* the records may have moved */
        }
    }
    free(join);
    return 1;
}

static void faces_free(Faces *f) { free(f->e); free(f->r); free(f->dim); free(f->keys); free(f->index); }

static int read_matrix(Py_buffer *buf, int m, int d) {
    if (m < 1 || d < 1 || m > MAX_ROWS || d > MAX_DIM) return 0;
    if (buf->len != (Py_ssize_t)sizeof(int64_t) * m * d) return -1;
    const int64_t *N = buf->buf;
    for (Py_ssize_t i = 0; i < (Py_ssize_t)m * d; i++)
        if (N[i] > INT64_MAX / 4 || N[i] < -(INT64_MAX / 4)) return 0;
    return 1;
}

static PyObject *py_rays(PyObject *self, PyObject *args) {
    Py_buffer buf;
    int m, d;
    if (!PyArg_ParseTuple(args, "y*ii", &buf, &m, &d)) return NULL;
    int state = read_matrix(&buf, m, d);
    if (state < 0) { PyBuffer_Release(&buf); PyErr_SetString(PyExc_ValueError, "N is not (m, d) int64"); return NULL; }
    Vecs rays = {d, 0, 0, NULL, NULL}, lines = {d, 0, 0, NULL, NULL};
    int ok = state && double_description(buf.buf, m, d, &rays, &lines);
    PyBuffer_Release(&buf);
    PyObject *out = ok ? Py_BuildValue("(y#y#)", (char *)lines.v, (Py_ssize_t)(sizeof(int64_t) * lines.n * d),
                                       (char *)rays.v, (Py_ssize_t)(sizeof(int64_t) * rays.n * d))
                       : Py_NewRef(Py_None);
    free(rays.v); free(rays.z); free(lines.v); free(lines.z);
    return out;
}

/* The order of Block.ordered: rank, then separating rows, then the separating rows as
 * a number whose most significant bit is row 0; the records are permuted to it. */
typedef struct {
    int dim, kept, index;
    uint64_t separating;
} FaceKey;

static int face_order(const void *a, const void *b) {
    const FaceKey *x = a, *y = b;
    if (x->dim != y->dim) return x->dim < y->dim ? -1 : 1;
    if (x->kept != y->kept) return x->kept > y->kept ? -1 : 1;
    return x->separating < y->separating ? -1 : x->separating > y->separating;
}

static int sort_faces(Faces *f, int m) {
    size_t n = f->n > 0 ? (size_t)f->n : 1;
    FaceKey *key = malloc(sizeof(FaceKey) * n);
    uint64_t *e = malloc(sizeof(uint64_t) * n), *r = malloc(sizeof(uint64_t) * n * f->w);
    int *dim = malloc(sizeof(int) * n);
    if (!key || !e || !r || !dim) { free(key); free(e); free(r); free(dim); return 0; }
    for (int g = 0; g < f->n; g++) {
        uint64_t number = 0;
        for (int i = 0; i < m; i++) number = number << 1 | (~f->e[g] >> i & 1);
        key[g] = (FaceKey){f->dim[g], __builtin_popcountll(f->e[g]), g, number};
    }
    qsort(key, f->n, sizeof(FaceKey), face_order); /* masks are distinct: a total order */
    for (int g = 0; g < f->n; g++) {
        int from = key[g].index;
        e[g] = f->e[from];
        dim[g] = f->dim[from];
        memcpy(r + (size_t)g * f->w, f->r + (size_t)from * f->w, sizeof(uint64_t) * f->w);
    }
    free(f->e); free(f->r); free(f->dim); free(key);
    f->e = e; f->r = r; f->dim = dim; /* the mask set is not used any more */
    return 1;
}

/* The faces' witnesses, checked: zero exactly on the face's rows, positive elsewhere. */
static int witnesses(const int64_t *N, int m, int d, const Vecs *rays, const Faces *f, int64_t *y, int *bad) {
    i128 w[MAX_DIM], v;
    for (int g = 0; g < f->n; g++) {
        const uint64_t *r = f->r + (size_t)g * f->w;
        i128 gg = 0;
        for (int j = 0; j < d; j++) w[j] = 0;
        for (int h = 0; h < rays->n; h++) {
            if (!(r[h >> 6] >> (h & 63) & 1)) continue;
            for (int j = 0; j < d; j++)
                if (__builtin_add_overflow(w[j], (i128)rays->v[(size_t)h * d + j], &w[j])) return 0;
        }
        for (int j = 0; j < d; j++) gg = gcd128(gg, w[j]);
        for (int j = 0; j < d; j++) {
            i128 x = gg > 1 ? w[j] / gg : w[j];
            if (x > INT64_MAX / 4 || x < -(INT64_MAX / 4)) return 0;
            y[(size_t)g * d + j] = (int64_t)x;
        }
        for (int i = 0; i < m; i++) {
            if (!dot(N + (size_t)i * d, y + (size_t)g * d, d, &v)) return 0;
            int tight = f->e[g] >> i & 1;
            if (v < 0 || (v == 0) != tight) { *bad = g; return 0; }
        }
    }
    return 1;
}

static PyObject *py_faces(PyObject *self, PyObject *args) {
    Py_buffer buf;
    int m, d, max_faces;
    if (!PyArg_ParseTuple(args, "y*iii", &buf, &m, &d, &max_faces)) return NULL;
    int state = read_matrix(&buf, m, d);
    if (state < 0) { PyBuffer_Release(&buf); PyErr_SetString(PyExc_ValueError, "N is not (m, d) int64"); return NULL; }
    const int64_t *N = buf.buf;
    Vecs rays = {d, 0, 0, NULL, NULL}, lines = {d, 0, 0, NULL, NULL};
    Faces f = {0};
    int64_t *y = NULL;
    int bad = -1, ok = state && double_description(N, m, d, &rays, &lines);
    if (ok) {
        f.w = rays.n / 64 + 1;
        ok = face_lattice(&rays, m, max_faces, &f) && sort_faces(&f, m);
    }
    if (ok) {
        y = malloc(sizeof(int64_t) * (size_t)f.n * d);
        ok = y && witnesses(N, m, d, &rays, &f, y, &bad);
    }
    PyBuffer_Release(&buf);
    PyObject *out;
    if (bad >= 0) {
        PyErr_Format(PyExc_RuntimeError, "the witness of face %d does not realise its mode", bad);
        out = NULL;
    } else if (!ok) {
        out = Py_NewRef(Py_None);
    } else {
        int64_t *dims = malloc(sizeof(int64_t) * (f.n > 0 ? (size_t)f.n : 1));
        for (int g = 0; dims && g < f.n; g++) dims[g] = f.dim[g];
        out = !dims ? PyErr_NoMemory() :
              Py_BuildValue("(y#y#y#y#)", (char *)f.e, (Py_ssize_t)(sizeof(uint64_t) * f.n),
                            (char *)dims, (Py_ssize_t)(sizeof(int64_t) * f.n),
                            (char *)y, (Py_ssize_t)(sizeof(int64_t) * f.n * d),
                            (char *)lines.v, (Py_ssize_t)(sizeof(int64_t) * lines.n * d));
        free(dims);
    }
    free(y); faces_free(&f); free(rays.v); free(rays.z); free(lines.v); free(lines.z);
    return out;
}

static PyMethodDef methods[] = {
    {"rays", py_rays, METH_VARARGS, "rays(N_bytes, m, d) -> (lines, rays) as int64 bytes, or None"},
    {"faces", py_faces, METH_VARARGS,
     "faces(N_bytes, m, d, max_faces) -> (equality masks uint64, ray ranks int64, witnesses int64,\n"
     "lines int64) as bytes, or None"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernel", "Compiled cs modes (apo_sym.modes).", -1, methods};

PyMODINIT_FUNC PyInit__kernel(void) {
    PyObject *mod = PyModule_Create(&module);
    if (mod && (PyModule_AddIntConstant(mod, "MAX_ROWS", MAX_ROWS) < 0 ||
                PyModule_AddIntConstant(mod, "MAX_DIM", MAX_DIM) < 0)) {
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
