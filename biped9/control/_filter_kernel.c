/* The contact filter's products per tick, compiled: see biped9/control/filter_kernel.py.
 *
 * Each function here is its Python twin in filter_kernel.py, operation for operation and in
 * the same order, so that the two give the same bits (tests/control/test_filter_kernel.py):
 * every sum is acc = 0; acc += a_k b_k in k's order, built with -ffp-contract=off (no fused
 * multiply-adds) and without -ffast-math (setup.py).
 *
 * Arrays arrive through the buffer protocol: vectors are C-contiguous float64, matrices any
 * strided float64 (a slice of Pinocchio's CRBA, a block of the QP's condition matrix). The
 * sizes come from the matrices and are checked on every call. Results are made in local
 * buffers and written out after every input is read: an output may overlap an input.
 * Unlike numpy, no floating-point warning is raised.
 */
#include "../_buffers.h"

#define MAX_N MAX_MATRIX /* the local buffers' rows and columns (_buffers.h) */

static void store(const Matrix *m, const double *values) {
    for (Py_ssize_t i = 0; i < m->rows; i++)
        for (Py_ssize_t j = 0; j < m->columns; j++) AT(*m, i, j) = values[i * m->columns + j];
}

/* wrench_map(W, Dinv, w0, h, S, c): S = W D^-1 (D^-1's upper triangle mirrored),
 * c = w0 - S h. */
static PyObject *py_wrench_map(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Matrix W, Dinv, S;
    if (check_nargs(nargs, 6, "wrench_map") < 0 || matrix(&views, args[0], 0, "W", &W) < 0 ||
        matrix(&views, args[1], 0, "Dinv", &Dinv) < 0 ||
        check_shape(&Dinv, W.columns, W.columns, "Dinv") < 0)
        goto fail;
    const Py_ssize_t m = W.rows, n = W.columns;
    const double *w0 = vector(&views, args[2], m, 0, "w0");
    const double *h = w0 ? vector(&views, args[3], n, 0, "h") : NULL;
    if (h == NULL || matrix(&views, args[4], 1, "S", &S) < 0 || check_shape(&S, m, n, "S") < 0)
        goto fail;
    double *c = vector(&views, args[5], m, 1, "c");
    if (c == NULL) goto fail;
    double S_[MAX_N * MAX_N], c_[MAX_N];
    for (Py_ssize_t i = 0; i < m; i++) {
        double *S_i = S_ + i * n;
        for (Py_ssize_t k = 0; k < n; k++) {
            double acc = 0.0;
            for (Py_ssize_t j = 0; j < n; j++)
                acc += AT(W, i, j) * (j <= k ? AT(Dinv, j, k) : AT(Dinv, k, j));
            S_i[k] = acc;
        }
        c_[i] = w0[i] - dot(S_i, h, n);
    }
    store(&S, S_);
    memcpy(c, c_, (size_t)m * sizeof(double));
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* affine(M, x, c, out): out = M x + c. */
static PyObject *py_affine(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Matrix M;
    if (check_nargs(nargs, 4, "affine") < 0 || matrix(&views, args[0], 0, "M", &M) < 0) goto fail;
    const double *x = vector(&views, args[1], M.columns, 0, "x");
    const double *c = x ? vector(&views, args[2], M.rows, 0, "c") : NULL;
    double *out = c ? vector(&views, args[3], M.rows, 1, "out") : NULL;
    if (out == NULL) goto fail;
    double out_[MAX_N];
    for (Py_ssize_t i = 0; i < M.rows; i++) out_[i] = row_dot(&M, i, x) + c[i];
    memcpy(out, out_, (size_t)M.rows * sizeof(double));
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* conditions(G, h, S, c, x, A, slack): A = G S, slack = b - A x with b = h - G c. */
static PyObject *py_conditions(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Matrix G, S, A;
    if (check_nargs(nargs, 7, "conditions") < 0 || matrix(&views, args[0], 0, "G", &G) < 0)
        goto fail;
    const Py_ssize_t m = G.rows, r = G.columns;
    const double *h = vector(&views, args[1], m, 0, "h");
    if (h == NULL || matrix(&views, args[2], 0, "S", &S) < 0 ||
        check_shape(&S, r, S.columns, "S") < 0)
        goto fail;
    const Py_ssize_t n = S.columns;
    const double *c = vector(&views, args[3], r, 0, "c");
    const double *x = c ? vector(&views, args[4], n, 0, "x") : NULL;
    if (x == NULL || matrix(&views, args[5], 1, "A", &A) < 0 || check_shape(&A, m, n, "A") < 0)
        goto fail;
    double *slack = vector(&views, args[6], m, 1, "slack");
    if (slack == NULL) goto fail;
    double A_[MAX_N * MAX_N], slack_[MAX_N];
    for (Py_ssize_t i = 0; i < m; i++) {
        double *A_i = A_ + i * n;
        for (Py_ssize_t j = 0; j < n; j++) {
            double acc = 0.0;
            for (Py_ssize_t k = 0; k < r; k++) acc += AT(G, i, k) * AT(S, k, j);
            A_i[j] = acc;
        }
        double b_i = h[i] - row_dot(&G, i, c);
        slack_[i] = b_i - dot(A_i, x, n);
    }
    store(&A, A_);
    memcpy(slack, slack_, (size_t)m * sizeof(double));
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

static PyMethodDef methods[] = {
    {"wrench_map", (PyCFunction)(void (*)(void))py_wrench_map, METH_FASTCALL,
     "wrench_map(W, Dinv, w0, h, S, c): see filter_kernel.wrench_map_py."},
    {"affine", (PyCFunction)(void (*)(void))py_affine, METH_FASTCALL,
     "affine(M, x, c, out): see filter_kernel.affine_py."},
    {"conditions", (PyCFunction)(void (*)(void))py_conditions, METH_FASTCALL,
     "conditions(G, h, S, c, x, A, slack): see filter_kernel.conditions_py."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_filter_kernel",
    "The compiled twin of biped9.control.filter_kernel (see there).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__filter_kernel(void) { return PyModule_Create(&module); }
