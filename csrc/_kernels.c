/* bullet_search._kernels: small compiled kernels with a narrow interface (issue 31's rules).
 *
 * Each function here is a line-for-line port of a pure-Python reference that stays in the
 * package and is what runs when this extension is not built or BULLET_SEARCH_KERNELS=0
 * (bullet_search/kernels.py). The ports do the same IEEE double operations in the same order
 * (built with -ffp-contract=off, no fast-math), so their answers are bit-identical; the tests
 * compare them with the references on many seeded random inputs. An input a port does not
 * handle (a mask that is not a 2-d array of integer or bool cells, coordinates that are not
 * finite or beyond 1e15) is handed to the reference unchanged, so errors and corner cases stay
 * the reference's.
 *
 *   first_blocked_t(px, py, qx, qy, blocked, outside_blocked, stop_t=inf, max_pieces=0)
 *       bullet_search.navigation.cell_walks.first_blocked_t (positional arguments only).
 *   segment_blocked_m(a_m, b_m, blocked, cell_m)
 *       bullet_search.navigation.cell_walks.segment_blocked_m (its box check, then the walk).
 *   boundary_trace(blocked, outside_blocked, row, col, heading, left, gx, gy, d_min, limit,
 *                  budget, sensor_range)
 *       the loop of bullet_search.navigation.distance_bug._DistanceBug._trace_reference: one
 *       boundary following -> (points, leave (x, y) or None, reason, d_min, steps, walked).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#define SKIP_CELLS 8.0 /* navigation/cell_walks.py SKIP_CELLS */
#define COORD_LIMIT 1e15

static PyObject *first_blocked_reference = NULL; /* set by _set_reference */
static PyObject *segment_blocked_reference = NULL;
static PyObject *hypot_func = NULL;              /* math.hypot: the reference's own length */

typedef struct {
    const char *buf;
    Py_ssize_t rows, cols, s0, s1, item;
} Grid;

static inline int cell_set(const Grid *g, long long r, long long c)
{
    const char *p = g->buf + (Py_ssize_t)r * g->s0 + (Py_ssize_t)c * g->s1;
    for (Py_ssize_t k = 0; k < g->item; k++) {
        if (p[k]) {
            return 1;
        }
    }
    return 0;
}

/* Python's slice bound for step 1 (negative counts from the end, clipped to [0, n]). */
static inline long long slice_bound(long long i, long long n)
{
    if (i < 0) {
        i += n;
        return i < 0 ? 0 : i;
    }
    return i > n ? n : i;
}

/* blocked[r0:r1, c0:c1].any() with numpy's slicing rules. */
static int box_any(const Grid *g, long long r0, long long r1, long long c0, long long c1)
{
    long long rs = slice_bound(r0, g->rows), re = slice_bound(r1, g->rows);
    long long cs = slice_bound(c0, g->cols), ce = slice_bound(c1, g->cols);
    for (long long r = rs; r < re; r++) {
        for (long long c = cs; c < ce; c++) {
            if (cell_set(g, r, c)) {
                return 1;
            }
        }
    }
    return 0;
}

/* The grid lines one coordinate crosses: the next line a, the first line not crossed, the
 * direction s (0: not moving) and where the next one is crossed (t, inf: none left). */
typedef struct {
    long long a, stop;
    int s;
    double t;
} Lines;

static inline double lines_t(const Lines *L, double p, double u)
{
    return (L->a - L->stop) * L->s < 0 ? ((double)L->a - p) / u : INFINITY;
}

static inline void lines_init(Lines *L, double p, double q, double u)
{
    if (fabs(u) > 1e-12) {
        if (p <= q) {
            L->a = (long long)floor(p) + 1;
            L->stop = (long long)ceil(q);
            L->s = 1;
        }
        else {
            L->a = (long long)ceil(p) - 1;
            L->stop = (long long)floor(q);
            L->s = -1;
        }
        L->t = lines_t(L, p, u);
    }
    else {
        L->a = L->stop = 0;
        L->s = 0;
        L->t = INFINITY;
    }
}

/* navigation/cell_walks.py _skip_lines: pass the lines crossed at t <= b; the last crossing passed
 * (-inf when none) in *last_t. */
static inline void skip_lines(Lines *L, double p, double u, double b, double *last_t)
{
    long long a = L->a, stop = L->stop;
    int s = L->s;
    if (s == 0 || (a - stop) * s >= 0 || ((double)a - p) / u > b) {
        *last_t = -INFINITY;
        return;
    }
    long long last = stop - s;
    long long est = s > 0 ? (long long)floor(p + b * u) : (long long)ceil(p + b * u);
    if ((est - a) * s < 0) {
        est = a;
    }
    if ((est - last) * s > 0) {
        est = last;
    }
    while ((est - a) * s > 0 && ((double)est - p) / u > b) {
        est -= s;
    }
    while ((est - last) * s < 0 && ((double)(est + s) - p) / u <= b) {
        est += s;
    }
    L->a = est + s;
    *last_t = ((double)est - p) / u;
}

enum { ANSWER_NONE = 0, ANSWER_T = 1 };

/* One crossing further: the next crossing distance, clipped to [0, length]. */
static inline double next_crossing(Lines *X, Lines *Y, double px, double py, double ux,
                                   double uy, double length)
{
    double x;
    if (X->t <= Y->t) {
        if (X->t == INFINITY) {
            x = length;
        }
        else {
            x = X->t;
            X->a += X->s;
            X->t = lines_t(X, px, ux);
        }
    }
    else {
        x = Y->t;
        Y->a += Y->s;
        Y->t = lines_t(Y, py, uy);
    }
    x = x < 0.0 ? 0.0 : x;
    return length < x ? length : x;
}

/* Is the piece (prev, x) of the segment in a blocked cell (its midpoint's cell)? */
static inline int piece_blocked(const Grid *g, double px, double py, double ux, double uy,
                                double prev, double x, int outside_blocked)
{
    double mid = (prev + x) / 2.0;
    double row = floor(py + mid * uy);
    double col = floor(px + mid * ux);
    if (0 <= row && row < (double)g->rows && 0 <= col && col < (double)g->cols) {
        return cell_set(g, (long long)row, (long long)col);
    }
    return outside_blocked;
}

/* _first_blocked_by_arrays: traverse_cells' cells from the start, the first blocked one. */
static int by_arrays(const Grid *g, double px, double py, double qx, double qy, double length,
                     double ux, double uy, int outside_blocked, double stop_t, double *out)
{
    Lines X, Y;
    lines_init(&X, px, qx, ux);
    lines_init(&Y, py, qy, uy);
    double prev = 0.0;
    for (;;) {
        double x = next_crossing(&X, &Y, px, py, ux, uy, length);
        if (x - prev > 1e-9 && piece_blocked(g, px, py, ux, uy, prev, x, outside_blocked)) {
            *out = prev < stop_t ? prev : INFINITY;
            return ANSWER_T;
        }
        prev = x;
        if (X.t == INFINITY && Y.t == INFINITY && x == length) {
            return ANSWER_NONE;
        }
    }
}

/* navigation/cell_walks.py first_blocked_t, from after its length (math.hypot). */
static int first_blocked(const Grid *g, double px, double py, double qx, double qy,
                         double length, int outside_blocked, double stop_t, long long max_pieces,
                         double *out)
{
    long long n_rows = g->rows, n_cols = g->cols;
    double dx = qx - px, dy = qy - py;
    if (length <= 1e-12) {
        double row = floor(py), col = floor(px);
        int inside = 0 <= row && row < (double)n_rows && 0 <= col && col < (double)n_cols;
        int hit = inside ? cell_set(g, (long long)row, (long long)col) : outside_blocked;
        *out = 0.0;
        return hit ? ANSWER_T : ANSWER_NONE;
    }
    double ux = dx / length, uy = dy / length;
    Lines X, Y;
    lines_init(&X, px, qx, ux);
    lines_init(&Y, py, qy, uy);
    double prev = 0.0, chunk = SKIP_CELLS, next_skip = 0.0;
    long long pieces = 0;
    for (;;) {
        if (prev >= stop_t) {
            *out = INFINITY;
            return ANSWER_T;
        }
        if (max_pieces) {
            pieces += 1;
            if (pieces > max_pieces) {
                return by_arrays(g, px, py, qx, qy, length, ux, uy, outside_blocked, stop_t, out);
            }
        }
        if (prev >= next_skip) {
            double b = prev + chunk;
            b = length < b ? length : b;
            double xa = px + prev * ux, xb = px + b * ux;
            double ya = py + prev * uy, yb = py + b * uy;
            long long c0, c1, r0, r1;
            if (!(xb < xa)) {
                c0 = (long long)floor(xa) - 1;
                c1 = (long long)floor(xb) + 2;
            }
            else {
                c0 = (long long)floor(xb) - 1;
                c1 = (long long)floor(xa) + 2;
            }
            if (!(yb < ya)) {
                r0 = (long long)floor(ya) - 1;
                r1 = (long long)floor(yb) + 2;
            }
            else {
                r0 = (long long)floor(yb) - 1;
                r1 = (long long)floor(ya) + 2;
            }
            int inside = c0 >= 0 && r0 >= 0 && c1 <= n_cols && r1 <= n_rows;
            if ((inside || !outside_blocked)
                && !box_any(g, r0 > 0 ? r0 : 0, r1, c0 > 0 ? c0 : 0, c1)) {
                if (b >= length) {
                    return ANSWER_NONE;
                }
                double last_x, last_y;
                skip_lines(&X, px, ux, b, &last_x);
                skip_lines(&Y, py, uy, b, &last_y);
                X.t = lines_t(&X, px, ux);
                Y.t = lines_t(&Y, py, uy);
                double lasts[2] = {last_x, last_y};
                for (int k = 0; k < 2; k++) {
                    double last = lasts[k];
                    last = last < 0.0 ? 0.0 : last;
                    last = length < last ? length : last;
                    prev = last > prev ? last : prev;
                }
                chunk *= 2.0;
                next_skip = prev;
                continue;
            }
            chunk = SKIP_CELLS;
            next_skip = b;
        }
        double x = next_crossing(&X, &Y, px, py, ux, uy, length);
        if (x - prev > 1e-9 && piece_blocked(g, px, py, ux, uy, prev, x, outside_blocked)) {
            *out = prev;
            return ANSWER_T;
        }
        prev = x;
        if (X.t == INFINITY && Y.t == INFINITY && x == length) {
            return ANSWER_NONE;
        }
    }
}

/* A 2-d buffer of one integer or bool per cell, any strides; 0 when not (error cleared). */
static int get_grid(PyObject *obj, Py_buffer *view, Grid *g)
{
    if (PyObject_GetBuffer(obj, view, PyBUF_RECORDS_RO) != 0) {
        PyErr_Clear();
        return 0;
    }
    const char *f = view->format ? view->format : "B";
    if (*f == '@' || *f == '=' || *f == '<' || *f == '>' || *f == '!') {
        f++;
    }
    if (view->ndim != 2 || f[0] == '\0' || f[1] != '\0' || !strchr("?bBhHiIlLqQ", f[0])
        || view->strides == NULL) {
        PyBuffer_Release(view);
        return 0;
    }
    g->buf = (const char *)view->buf;
    g->rows = view->shape[0];
    g->cols = view->shape[1];
    g->s0 = view->strides[0];
    g->s1 = view->strides[1];
    g->item = view->itemsize;
    return 1;
}

static inline int plain_coord(PyObject *o, double *v)
{
    *v = PyFloat_AsDouble(o);
    if (*v == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        return 0;
    }
    return isfinite(*v) && fabs(*v) <= COORD_LIMIT;
}

/* The reference's length: math.hypot(dx, dy) on the same doubles (CPython's own algorithm,
 * which need not round as the C library's hypot does). 0 or -1 with an exception set. */
static int py_hypot(double dx, double dy, double *out)
{
    PyObject *hx = PyFloat_FromDouble(dx), *hy = hx ? PyFloat_FromDouble(dy) : NULL;
    if (hy == NULL) {
        Py_XDECREF(hx);
        return -1;
    }
    PyObject *hargs[2] = {hx, hy};
    PyObject *hres = PyObject_Vectorcall(hypot_func, hargs, 2, NULL);
    Py_DECREF(hx);
    Py_DECREF(hy);
    if (hres == NULL) {
        return -1;
    }
    *out = PyFloat_AsDouble(hres);
    Py_DECREF(hres);
    return 0;
}

static PyObject *call_reference(PyObject *func, const char *name, PyObject *const *args,
                                Py_ssize_t nargs)
{
    if (func == NULL) {
        PyErr_Format(PyExc_RuntimeError, "%s: no reference set", name);
        return NULL;
    }
    return PyObject_Vectorcall(func, args, (size_t)nargs, NULL);
}

static PyObject *defer(PyObject *const *args, Py_ssize_t nargs)
{
    return call_reference(first_blocked_reference, "first_blocked_t", args, nargs);
}

static PyObject *py_first_blocked_t(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    (void)self;
    if (nargs < 6 || nargs > 8) {
        return defer(args, nargs);
    }
    double px, py, qx, qy, stop_t = INFINITY;
    long long max_pieces = 0;
    if (!plain_coord(args[0], &px) || !plain_coord(args[1], &py) || !plain_coord(args[2], &qx)
        || !plain_coord(args[3], &qy)) {
        return defer(args, nargs);
    }
    if (nargs >= 7) {
        stop_t = PyFloat_AsDouble(args[6]);
        if (stop_t == -1.0 && PyErr_Occurred()) {
            PyErr_Clear();
            return defer(args, nargs);
        }
    }
    if (nargs == 8) {
        if (!PyLong_Check(args[7])) {
            return defer(args, nargs);
        }
        max_pieces = PyLong_AsLongLong(args[7]);
        if (max_pieces == -1 && PyErr_Occurred()) {
            PyErr_Clear();
            return defer(args, nargs);
        }
    }
    int outside_blocked = PyObject_IsTrue(args[5]);
    if (outside_blocked < 0) {
        PyErr_Clear();
        return defer(args, nargs);
    }
    double length;
    if (py_hypot(qx - px, qy - py, &length) < 0) {
        return NULL;
    }
    Py_buffer view;
    Grid g;
    if (!get_grid(args[4], &view, &g)) {
        return defer(args, nargs);
    }
    double t = 0.0;
    int answer = first_blocked(&g, px, py, qx, qy, length, outside_blocked, stop_t, max_pieces,
                               &t);
    PyBuffer_Release(&view);
    if (answer == ANSWER_NONE) {
        Py_RETURN_NONE;
    }
    return PyFloat_FromDouble(t);
}

/* float(seq[i]) / cell_m as the reference computes it; 0 when not plain (error cleared). */
static int coord_of(PyObject *seq, Py_ssize_t i, double cell_m, double *v)
{
    PyObject *item = PySequence_GetItem(seq, i);
    if (item == NULL) {
        PyErr_Clear();
        return 0;
    }
    double x = PyFloat_AsDouble(item);
    Py_DECREF(item);
    if (x == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        return 0;
    }
    *v = x / cell_m;
    return isfinite(x) && isfinite(*v) && fabs(*v) <= COORD_LIMIT;
}

/* navigation/cell_walks.py _box_has_blocked. */
static int box_has_blocked(const Grid *g, double x0, double x1, double y0, double y1)
{
    long long r0 = (long long)floor(y0 - 1e-9), r1 = (long long)floor(y1 + 1e-9) + 1;
    long long c0 = (long long)floor(x0 - 1e-9), c1 = (long long)floor(x1 + 1e-9) + 1;
    r0 = r0 > 0 ? r0 : 0;
    c0 = c0 > 0 ? c0 : 0;
    r1 = r1 < g->rows ? r1 : g->rows;
    c1 = c1 < g->cols ? c1 : g->cols;
    return r0 < r1 && c0 < c1 && box_any(g, r0, r1, c0, c1);
}

static PyObject *py_segment_blocked_m(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    (void)self;
    PyObject *ref = segment_blocked_reference;
    if (nargs != 4) {
        return call_reference(ref, "segment_blocked_m", args, nargs);
    }
    double cell_m = PyFloat_AsDouble(args[3]);
    if (cell_m == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        return call_reference(ref, "segment_blocked_m", args, nargs);
    }
    double ax, ay, bx, by;
    if (cell_m == 0.0 || !isfinite(cell_m) || !coord_of(args[0], 0, cell_m, &ax)
        || !coord_of(args[0], 1, cell_m, &ay) || !coord_of(args[1], 0, cell_m, &bx)
        || !coord_of(args[1], 1, cell_m, &by)) {
        return call_reference(ref, "segment_blocked_m", args, nargs);
    }
    Py_buffer view;
    Grid g;
    if (!get_grid(args[2], &view, &g)) {
        return call_reference(ref, "segment_blocked_m", args, nargs);
    }
    /* min / max as Python's: the first argument unless the second is smaller (larger) */
    double xlo = bx < ax ? bx : ax, xhi = bx > ax ? bx : ax;
    double ylo = by < ay ? by : ay, yhi = by > ay ? by : ay;
    int blocked = 0;
    if (box_has_blocked(&g, xlo, xhi, ylo, yhi)) {
        double length, t = 0.0;
        if (py_hypot(bx - ax, by - ay, &length) < 0) {
            PyBuffer_Release(&view);
            return NULL;
        }
        blocked = first_blocked(&g, ax, ay, bx, by, length, 0, INFINITY, 0, &t) == ANSWER_T;
    }
    PyBuffer_Release(&view);
    return PyBool_FromLong(blocked);
}

/* ---- Distance Bug's boundary following (navigation/distance_bug.py) ------------------- */

static const int DIRS[8][2] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};
static const int ORDER_LEFT[8] = {2, 1, 0, -1, -2, -3, 4, 3};
static const int ORDER_RIGHT[8] = {-2, -1, 0, 1, 2, 3, 4, -3};
static const double NEAR_F[3] = {0.35, 0.7, 1.0};
#define BUG_EPS 1e-9

/* BugGrid.cell_blocked */
static inline int bug_blocked(const Grid *g, long long r, long long c, int outside_blocked)
{
    if (0 <= r && r < g->rows && 0 <= c && c < g->cols) {
        return cell_set(g, r, c);
    }
    return outside_blocked;
}

static inline long long floor_ll(double v) { return (long long)floor(v); }

/* _next_heading: -1 when enclosed */
static int next_heading(const Grid *g, int ob, long long row, long long col, int heading,
                        const int *order)
{
    for (int i = 0; i < 8; i++) {
        int k = ((heading + order[i]) % 8 + 8) % 8;
        int dr = DIRS[k][0], dc = DIRS[k][1];
        if (bug_blocked(g, row + dr, col + dc, ob)) {
            continue;
        }
        if (dr && dc && (bug_blocked(g, row + dr, col, ob) || bug_blocked(g, row, col + dc, ob))) {
            continue;
        }
        return k;
    }
    return -1;
}

/* BugGrid.free_range_xy; 0 or -1 with an exception set. */
static int free_range_xy(const Grid *g, int ob, double px, double py, double gx, double gy,
                         double max_len, double enough, double *out)
{
    double dx = gx - px, dy = gy - py;
    double dist = hypot(dx, dy); /* np.hypot: the C library's */
    double length = dist < max_len ? dist : max_len;
    if (length <= BUG_EPS) {
        *out = 0.0;
        return 0;
    }
    double scale = length / dist;
    double qx = px + dx * scale, qy = py + dy * scale, seg, t = 0.0;
    if (py_hypot(qx - px, qy - py, &seg) < 0) {
        return -1;
    }
    int answer = first_blocked(g, px, py, qx, qy, seg, ob, enough, 64 /* LONG_WALK_PIECES */, &t);
    if (answer == ANSWER_NONE) {
        *out = length;
    }
    else if (t == INFINITY) {
        *out = INFINITY;
    }
    else {
        double v = t - 1e-6;
        *out = v > 0.0 ? v : 0.0;
    }
    return 0;
}

/* The states (row, col, heading) one following has been in: open addressing, grown at half. */
typedef struct {
    long long r, c;
    int h; /* -1: empty */
} State;

typedef struct {
    State *slots;
    size_t cap, n;
} Seen;

static inline size_t state_hash(long long r, long long c, int h)
{
    unsigned long long x = (unsigned long long)r * 0x9E3779B97F4A7C15ULL;
    x ^= (unsigned long long)c * 0xC2B2AE3D27D4EB4FULL + (unsigned long long)h;
    x ^= x >> 29;
    x *= 0xBF58476D1CE4E5B9ULL;
    return (size_t)(x ^ (x >> 32));
}

/* 1: added, 0: was there, -1: no memory */
static int seen_add(Seen *S, long long r, long long c, int h)
{
    if (2 * (S->n + 1) > S->cap) {
        size_t cap = S->cap ? 2 * S->cap : 256;
        State *slots = PyMem_Malloc(cap * sizeof(State));
        if (slots == NULL) {
            return -1;
        }
        for (size_t i = 0; i < cap; i++) {
            slots[i].h = -1;
        }
        for (size_t i = 0; i < S->cap; i++) {
            if (S->slots[i].h >= 0) {
                size_t j = state_hash(S->slots[i].r, S->slots[i].c, S->slots[i].h) & (cap - 1);
                while (slots[j].h >= 0) {
                    j = (j + 1) & (cap - 1);
                }
                slots[j] = S->slots[i];
            }
        }
        PyMem_Free(S->slots);
        S->slots = slots;
        S->cap = cap;
    }
    size_t j = state_hash(r, c, h) & (S->cap - 1);
    while (S->slots[j].h >= 0) {
        if (S->slots[j].r == r && S->slots[j].c == c && S->slots[j].h == h) {
            return 0;
        }
        j = (j + 1) & (S->cap - 1);
    }
    S->slots[j].r = r;
    S->slots[j].c = c;
    S->slots[j].h = h;
    S->n++;
    return 1;
}

static PyObject *trace_result(PyObject *points, PyObject *leave, const char *reason,
                              double d_min, long long steps, double walked)
{
    PyObject *out = Py_BuildValue("(OOsdLd)", points, leave, reason, d_min, steps, walked);
    Py_DECREF(points);
    Py_DECREF(leave);
    return out;
}

static PyObject *py_boundary_trace(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *blocked_obj;
    int ob, left;
    long long row, col, limit;
    int heading;
    double gx, gy, d_min, budget, sensor_range;
    if (!PyArg_ParseTuple(args, "OpLLipdddLdd", &blocked_obj, &ob, &row, &col, &heading, &left,
                          &gx, &gy, &d_min, &limit, &budget, &sensor_range)) {
        return NULL;
    }
    Py_buffer view;
    Grid g;
    if (!get_grid(blocked_obj, &view, &g)) {
        PyErr_SetString(PyExc_TypeError, "boundary_trace: a 2-d array of bool or integer cells");
        return NULL;
    }
    const int *order = left ? ORDER_LEFT : ORDER_RIGHT;
    int bounded = budget != INFINITY;
    double walked = 0.0, diagonal = sqrt(2.0);
    Seen seen = {NULL, 0, 0};
    PyObject *points = PyList_New(0), *leave = NULL;
    const char *reason = "limit";
    long long step, steps = limit;
    if (points == NULL) {
        goto fail;
    }
    for (step = 1; step <= limit; step++) {
        int k = next_heading(&g, ob, row, col, heading, order);
        if (k < 0) {
            reason = "enclosed";
            steps = step;
            break;
        }
        row += DIRS[k][0];
        col += DIRS[k][1];
        heading = k;
        if (bounded) {
            walked += k % 2 ? diagonal : 1.0;
            if (walked > budget) {
                reason = "length";
                steps = step;
                break;
            }
        }
        int added = seen_add(&seen, row, col, heading);
        if (added < 0) {
            PyErr_NoMemory();
            goto fail;
        }
        if (added == 0) {
            reason = "unreachable";
            steps = step;
            break;
        }
        double x = (double)col + 0.5, y = (double)row + 0.5;
        PyObject *pt = Py_BuildValue("(dd)", x, y);
        if (pt == NULL || PyList_Append(points, pt) < 0) {
            Py_XDECREF(pt);
            goto fail;
        }
        Py_DECREF(pt);
        double d = hypot(gx - x, gy - y); /* np.hypot */
        d_min = d < d_min ? d : d_min;
        if (d > 1.0) {
            double ux = (gx - x) / d, uy = (gy - y) / d;
            int near = 0;
            for (int i = 0; i < 3 && !near; i++) {
                double s = NEAR_F[i];
                near = bug_blocked(&g, floor_ll(y + s * uy), floor_ll(x + s * ux), ob);
            }
            if (near) {
                continue;
            }
        }
        double a = d - BUG_EPS, b = d - d_min + 1.0;
        double enough = (b < a ? b : a) + 1e-5;
        double max_len = d < sensor_range ? d : sensor_range, free;
        if (free_range_xy(&g, ob, x, y, gx, gy, max_len, enough, &free) < 0) {
            goto fail;
        }
        if (free == INFINITY || free >= d - BUG_EPS || d - free <= d_min - 1.0) {
            leave = Py_BuildValue("(dd)", x, y);
            if (leave == NULL) {
                goto fail;
            }
            reason = "leave";
            steps = step;
            break;
        }
    }
    PyMem_Free(seen.slots);
    PyBuffer_Release(&view);
    if (leave == NULL) {
        leave = Py_NewRef(Py_None);
    }
    return trace_result(points, leave, reason, d_min, steps, walked);
fail:
    PyMem_Free(seen.slots);
    PyBuffer_Release(&view);
    Py_XDECREF(points);
    return NULL;
}

static PyObject *py_set_reference(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    (void)self;
    if (nargs != 2 || !PyUnicode_Check(args[0]) || !PyCallable_Check(args[1])) {
        PyErr_SetString(PyExc_TypeError, "_set_reference(name, function)");
        return NULL;
    }
    PyObject **slot = NULL;
    if (PyUnicode_CompareWithASCIIString(args[0], "first_blocked_t") == 0) {
        slot = &first_blocked_reference;
    }
    else if (PyUnicode_CompareWithASCIIString(args[0], "segment_blocked_m") == 0) {
        slot = &segment_blocked_reference;
    }
    else {
        PyErr_SetString(PyExc_ValueError, "_set_reference: no such kernel");
        return NULL;
    }
    Py_INCREF(args[1]);
    Py_XSETREF(*slot, args[1]);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"first_blocked_t", (PyCFunction)(void (*)(void))py_first_blocked_t, METH_FASTCALL,
     "first_blocked_t(px, py, qx, qy, blocked, outside_blocked, stop_t=inf, max_pieces=0)\n"
     "--\n\n"
     "bullet_search.navigation.cell_walks.first_blocked_t, compiled (positional arguments)."},
    {"segment_blocked_m", (PyCFunction)(void (*)(void))py_segment_blocked_m, METH_FASTCALL,
     "segment_blocked_m(a_m, b_m, blocked, cell_m)\n--\n\n"
     "bullet_search.navigation.cell_walks.segment_blocked_m, compiled (positional arguments)."},
    {"boundary_trace", py_boundary_trace, METH_VARARGS,
     "boundary_trace(blocked, outside_blocked, row, col, heading, left, gx, gy, d_min, limit, "
     "budget, sensor_range)\n--\n\n"
     "Distance Bug's boundary following, compiled: (points, leave, reason, d_min, steps, "
     "walked)."},
    {"_set_reference", (PyCFunction)(void (*)(void))py_set_reference, METH_FASTCALL,
     "_set_reference(name, function): the pure-Python function a kernel hands the inputs "
     "it does not handle to."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernels",
    "Compiled kernels of bullet-search; pure-Python references in the package.", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__kernels(void)
{
    PyObject *math = PyImport_ImportModule("math");
    if (math == NULL) {
        return NULL;
    }
    hypot_func = PyObject_GetAttrString(math, "hypot");
    Py_DECREF(math);
    if (hypot_func == NULL) {
        return NULL;
    }
    return PyModule_Create(&module);
}
