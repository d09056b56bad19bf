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
 *       bullet_search.navigation.grid.first_blocked_t (positional arguments only).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#define SKIP_CELLS 8.0 /* navigation/grid.py SKIP_CELLS */
#define COORD_LIMIT 1e15

static PyObject *first_blocked_reference = NULL; /* set by _set_reference */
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

/* navigation/grid.py _skip_lines: pass the lines crossed at t <= b; the last crossing passed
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

/* navigation/grid.py first_blocked_t, from after its length (math.hypot). */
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

static PyObject *defer(PyObject *const *args, Py_ssize_t nargs)
{
    if (first_blocked_reference == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "first_blocked_t: no reference set");
        return NULL;
    }
    return PyObject_Vectorcall(first_blocked_reference, args, (size_t)nargs, NULL);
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
    /* the reference's length: math.hypot(qx - px, qy - py) on the same doubles */
    PyObject *hx = PyFloat_FromDouble(qx - px), *hy = hx ? PyFloat_FromDouble(qy - py) : NULL;
    if (hy == NULL) {
        Py_XDECREF(hx);
        return NULL;
    }
    PyObject *hargs[2] = {hx, hy};
    PyObject *hres = PyObject_Vectorcall(hypot_func, hargs, 2, NULL);
    Py_DECREF(hx);
    Py_DECREF(hy);
    if (hres == NULL) {
        return NULL;
    }
    double length = PyFloat_AsDouble(hres);
    Py_DECREF(hres);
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

static PyObject *py_set_reference(PyObject *self, PyObject *func)
{
    (void)self;
    if (!PyCallable_Check(func)) {
        PyErr_SetString(PyExc_TypeError, "_set_reference: a callable is needed");
        return NULL;
    }
    Py_INCREF(func);
    Py_XSETREF(first_blocked_reference, func);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"first_blocked_t", (PyCFunction)(void (*)(void))py_first_blocked_t, METH_FASTCALL,
     "first_blocked_t(px, py, qx, qy, blocked, outside_blocked, stop_t=inf, max_pieces=0)\n"
     "--\n\n"
     "bullet_search.navigation.grid.first_blocked_t, compiled (positional arguments)."},
    {"_set_reference", py_set_reference, METH_O,
     "The pure-Python first_blocked_t, called for inputs this kernel does not handle."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernels",
    "Compiled kernels of bullet-search; pure-Python references in the package.", -1, methods,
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
