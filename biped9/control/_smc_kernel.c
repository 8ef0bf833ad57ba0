/* The sliding-mode controller's arithmetic per tick, compiled: see biped9/control/smc_kernel.py.
 *
 * Each function here is its Python twin in smc_kernel.py, operation for operation and in the same
 * order, so that the two give the same bits (tests/control/test_smc_kernel.py): built with
 * -ffp-contract=off (no fused multiply-adds), without -ffast-math, and with cos and sin the C
 * library's functions, not merged into sincos (setup in pyproject.toml), as Python's math
 * module calls them.
 *
 * Arrays arrive through the buffer protocol: vectors are C-contiguous float64, matrices any
 * strided (nv, nv) float64, tables as `smc_kernel` packs them. An output may be the same array
 * as an input of the call (each element is read before it is written), except re and im of
 * bound_terms. Unlike numpy, no floating-point warning is raised.
 * Sizes and indices are checked on every call (a few hundred comparisons): a bad table raises
 * ValueError, it never reads outside its buffers.
 */
#include "../_buffers.h"

#define MAX_NV 64 /* the biped's chains have 7 or 8 joints */

/* The bound's tables (smc_kernel.pack_tables): sizes checked, indices checked where read. */
typedef struct {
    Py_ssize_t n, terms, nnz;
    const double *sign, *c_re, *c_im, *w;
    const int64_t *a, *b, *row, *col;
} Tables;

static int tables(Views *views, PyObject *floats, PyObject *ints, Tables *t) {
    Py_buffer *fv = view_of(views, floats, PyBUF_C_CONTIGUOUS, "d", "floats");
    if (fv == NULL) return -1;
    Py_buffer *iv = view_of(views, ints, PyBUF_C_CONTIGUOUS, "lq", "ints");
    if (iv == NULL) return -1;
    const int64_t *head = (const int64_t *)iv->buf;
    Py_ssize_t n_ints = iv->len / 8, n_floats = fv->len / 8;
    if (n_ints < 3) goto bad;
    t->n = (Py_ssize_t)head[0];
    t->terms = (Py_ssize_t)head[1];
    t->nnz = (Py_ssize_t)head[2];
    if (t->n < 1 || t->n > MAX_NV || t->terms < 0 || t->nnz < 0) goto bad;
    if (t->terms > n_ints || t->nnz > n_ints) goto bad; /* and the sums below cannot overflow */
    if (n_ints != 3 + 3 * t->terms + 1 + t->nnz) goto bad;
    if (n_floats != t->n + 2 * t->terms + t->nnz) goto bad;
    t->sign = (const double *)fv->buf;
    t->c_re = t->sign + t->n;
    t->c_im = t->c_re + t->terms;
    t->w = t->c_im + t->terms;
    t->a = head + 3;
    t->b = t->a + t->terms;
    t->row = t->b + t->terms;
    t->col = t->row + t->terms + 1;
    return 0;
bad:
    PyErr_SetString(PyExc_ValueError, "the bound's tables do not fit together");
    return -1;
}

/* re, im (n n + n each) = sum over terms of |Re p|, |Im p| times the term's weights, the two
 * (n, n) blocks symmetric (see smc_kernel.bound_terms). */
static int bound_terms(const Tables *t, const double *q, double *re, double *im) {
    const Py_ssize_t n = t->n, columns = n * n + n;
    double e_re[MAX_NV + 1], e_im[MAX_NV + 1], theta = 0.0;
    e_re[0] = 1.0;
    e_im[0] = 0.0;
    for (Py_ssize_t k = 1; k <= n; k++) {
        theta += t->sign[k - 1] * q[k - 1];
        e_re[k] = cos(theta);
        e_im[k] = sin(theta);
    }
    memset(re, 0, (size_t)columns * sizeof(double));
    memset(im, 0, (size_t)columns * sizeof(double));
    for (Py_ssize_t term = 0; term < t->terms; term++) {
        int64_t a = t->a[term], b = t->b[term], first = t->row[term], last = t->row[term + 1];
        if (a < 0 || a > n || b < 0 || b > n || first < 0 || last < first || last > t->nnz)
            goto bad;
        double u_re = e_re[a] * e_re[b] + e_im[a] * e_im[b];
        double u_im = e_re[a] * e_im[b] - e_im[a] * e_re[b];
        double p_re = fabs(t->c_re[term] * u_re - t->c_im[term] * u_im);
        double p_im = fabs(t->c_re[term] * u_im + t->c_im[term] * u_re);
        for (int64_t k = first; k < last; k++) {
            int64_t column = t->col[k];
            if (column < 0 || column >= columns) goto bad;
            re[column] += p_re * t->w[k];
            im[column] += p_im * t->w[k];
        }
    }
    for (Py_ssize_t i = 0; i < n; i++) { /* the symmetric blocks: the lower triangle mirrors */
        for (Py_ssize_t j = i + 1; j < n; j++) {
            re[j * n + i] = re[i * n + j];
            im[j * n + i] = im[i * n + j];
        }
    }
    return 0;
bad:
    PyErr_SetString(PyExc_ValueError, "the bound's tables index outside their arrays");
    return -1;
}

/* bound_terms(floats, ints, q, re, im) */
static PyObject *py_bound_terms(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Tables t;
    if (check_nargs(nargs, 5, "bound_terms") < 0 || tables(&views, args[0], args[1], &t) < 0)
        goto fail;
    const Py_ssize_t columns = t.n * t.n + t.n;
    const double *q = vector(&views, args[2], t.n, 0, "q");
    double *re = q ? vector(&views, args[3], columns, 1, "re") : NULL;
    double *im = re ? vector(&views, args[4], columns, 1, "im") : NULL;
    if (im != NULL && re < im + columns && im < re + columns) {
        PyErr_SetString(PyExc_ValueError, "re and im overlap");
        goto fail;
    }
    if (im == NULL || bound_terms(&t, q, re, im) < 0) goto fail;
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* torque_error(floats, ints, q, v, qd_r, qdd_r, margin, out): out = the bound of eq. (18) plus
 * the margin. */
static PyObject *py_torque_error(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Tables t;
    if (check_nargs(nargs, 8, "torque_error") < 0 || tables(&views, args[0], args[1], &t) < 0)
        goto fail;
    const Py_ssize_t n = t.n, nn = n * n;
    const double *q = vector(&views, args[2], n, 0, "q");
    const double *v = q ? vector(&views, args[3], n, 0, "v") : NULL;
    const double *w = v ? vector(&views, args[4], n, 0, "qd_r") : NULL;
    const double *a = w ? vector(&views, args[5], n, 0, "qdd_r") : NULL;
    const double *margin = a ? vector(&views, args[6], n, 0, "margin") : NULL;
    double *out = margin ? vector(&views, args[7], n, 1, "out") : NULL;
    double re[MAX_NV * MAX_NV + MAX_NV], im[MAX_NV * MAX_NV + MAX_NV];
    if (out == NULL || bound_terms(&t, q, re, im) < 0) goto fail;
    const double *dD = re, *dDp = im, *dG = re + nn;
    double abs_v[MAX_NV], abs_w[MAX_NV], abs_a[MAX_NV], x[MAX_NV];
    double sum_v = 0.0, sum_w = 0.0, w_dDp_v = 0.0;
    for (Py_ssize_t j = 0; j < n; j++) {
        abs_v[j] = fabs(v[j]);
        abs_w[j] = fabs(w[j]);
        abs_a[j] = fabs(a[j]);
        sum_v += abs_v[j];
        sum_w += abs_w[j];
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        double dDp_v = 0.0; /* (dD' |v|)_i */
        for (Py_ssize_t j = 0; j < n; j++) dDp_v += dDp[i * n + j] * abs_v[j];
        w_dDp_v += abs_w[i] * dDp_v;
    }
    for (Py_ssize_t j = 0; j < n; j++) x[j] = sum_v * abs_w[j] + sum_w * abs_v[j];
    for (Py_ssize_t i = 0; i < n; i++) {
        double coriolis = 0.0, inertial = 0.0;
        for (Py_ssize_t j = 0; j < n; j++) {
            coriolis += dDp[i * n + j] * x[j];
            inertial += dD[i * n + j] * abs_a[j];
        }
        out[i] = ((inertial + 0.5 * (coriolis + w_dDp_v)) + dG[i]) + margin[i];
    }
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* reference_motion(q, v, q_d, qd_d, qdd_d, lambda, qd_r, qdd_r, s): eqs. (10)-(13). */
static PyObject *py_reference_motion(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    if (check_nargs(nargs, 9, "reference_motion") < 0) goto fail;
    Py_buffer *first = view_of(&views, args[0], PyBUF_C_CONTIGUOUS, "d", "q");
    if (first == NULL) goto fail;
    const Py_ssize_t n = first->len / 8;
    const double *q = (const double *)first->buf;
    const double *v = vector(&views, args[1], n, 0, "v");
    const double *q_d = v ? vector(&views, args[2], n, 0, "q_d") : NULL;
    const double *qd_d = q_d ? vector(&views, args[3], n, 0, "qd_d") : NULL;
    const double *qdd_d = qd_d ? vector(&views, args[4], n, 0, "qdd_d") : NULL;
    const double *lam = qdd_d ? vector(&views, args[5], n, 0, "lambda") : NULL;
    double *qd_r = lam ? vector(&views, args[6], n, 1, "qd_r") : NULL;
    double *qdd_r = qd_r ? vector(&views, args[7], n, 1, "qdd_r") : NULL;
    double *s = qdd_r ? vector(&views, args[8], n, 1, "s") : NULL;
    if (s == NULL) goto fail;
    for (Py_ssize_t i = 0; i < n; i++) { /* every input read before an output is written */
        double q_err = q[i] - q_d[i], v_err = v[i] - qd_d[i], lam_i = lam[i];
        double w = qd_d[i] - lam_i * q_err, a = qdd_d[i] - lam_i * v_err;
        qd_r[i] = w;
        qdd_r[i] = a;
        s[i] = v_err + lam_i * q_err;
    }
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* reference_torque(rnea, C, v, qd_r, out): out = rnea - C (v - qd_r), eq. (17) (see
 * sliding_mode.reference_torque); each row's sum in the columns' order, from 0. */
static PyObject *py_reference_torque(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Matrix C;
    if (check_nargs(nargs, 5, "reference_torque") < 0) goto fail;
    Py_buffer *first = view_of(&views, args[0], PyBUF_C_CONTIGUOUS, "d", "rnea");
    if (first == NULL) goto fail;
    const Py_ssize_t n = first->len / 8;
    if (n > MAX_NV) {
        PyErr_Format(PyExc_ValueError, "reference_torque: at most %d joints", MAX_NV);
        goto fail;
    }
    const double *rnea = (const double *)first->buf;
    if (matrix(&views, args[1], 0, "C", &C) < 0 || check_shape(&C, n, n, "C") < 0) goto fail;
    const double *v = vector(&views, args[2], n, 0, "v");
    const double *qd_r = v ? vector(&views, args[3], n, 0, "qd_r") : NULL;
    double *out = qd_r ? vector(&views, args[4], n, 1, "out") : NULL;
    if (out == NULL) goto fail;
    double w[MAX_NV], row[MAX_NV]; /* every input read before out is written */
    for (Py_ssize_t k = 0; k < n; k++) w[k] = v[k] - qd_r[k];
    for (Py_ssize_t i = 0; i < n; i++) row[i] = rnea[i] - row_dot(&C, i, w);
    memcpy(out, row, n * sizeof(double));
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* numpy's maximum and minimum: a NaN first argument wins, the second wins ties (+0 and -0). */
static double maximum(double x, double y) { return (x > y || isnan(x)) ? x : y; }
static double minimum(double x, double y) { return (x < y || isnan(x)) ? x : y; }

/* balanced_law(tau_hat, K, s, Minv, lambda, light_lambda, light_inertia, tau): eq. (21) with
 * the balanced boundary layer (sliding_mode.SlidingModeController). */
static PyObject *py_balanced_law(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Matrix Minv;
    if (check_nargs(nargs, 8, "balanced_law") < 0) goto fail;
    /* the scalar first: its __float__ may run Python code, which must not see our views */
    double light_inertia = PyFloat_AsDouble(args[6]);
    if (light_inertia == -1.0 && PyErr_Occurred()) goto fail;
    Py_buffer *first = view_of(&views, args[0], PyBUF_C_CONTIGUOUS, "d", "tau_hat");
    if (first == NULL) goto fail;
    const Py_ssize_t n = first->len / 8;
    const double *tau_hat = (const double *)first->buf;
    const double *K = vector(&views, args[1], n, 0, "K");
    const double *s = K ? vector(&views, args[2], n, 0, "s") : NULL;
    if (s == NULL || matrix(&views, args[3], 0, "Minv", &Minv) < 0 ||
        check_shape(&Minv, n, n, "Minv") < 0)
        goto fail;
    const double *lam = vector(&views, args[4], n, 0, "lambda");
    const double *light = lam ? vector(&views, args[5], n, 0, "light_lambda") : NULL;
    if (light == NULL) goto fail;
    double *tau = vector(&views, args[7], n, 1, "tau");
    if (tau == NULL) goto fail;
    for (Py_ssize_t i = 0; i < n; i++) {
        double inertia = 1.0 / AT(Minv, i, i);
        double bandwidth = inertia < light_inertia ? light[i] : lam[i];
        double layer = bandwidth * inertia * s[i];
        tau[i] = tau_hat[i] - minimum(maximum(layer, -K[i]), K[i]);
    }
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

static PyMethodDef methods[] = {
    {"bound_terms", (PyCFunction)(void (*)(void))py_bound_terms, METH_FASTCALL,
     "bound_terms(floats, ints, q, re, im): see smc_kernel.bound_terms_py."},
    {"torque_error", (PyCFunction)(void (*)(void))py_torque_error, METH_FASTCALL,
     "torque_error(floats, ints, q, v, qd_r, qdd_r, margin, out): see smc_kernel.torque_error_py."},
    {"reference_motion", (PyCFunction)(void (*)(void))py_reference_motion, METH_FASTCALL,
     "reference_motion(q, v, q_d, qd_d, qdd_d, lambda, qd_r, qdd_r, s): see "
     "smc_kernel.reference_motion_py."},
    {"reference_torque", (PyCFunction)(void (*)(void))py_reference_torque, METH_FASTCALL,
     "reference_torque(rnea, C, v, qd_r, out): see smc_kernel.reference_torque_py."},
    {"balanced_law", (PyCFunction)(void (*)(void))py_balanced_law, METH_FASTCALL,
     "balanced_law(tau_hat, K, s, Minv, lambda, light_lambda, light_inertia, tau): see "
     "smc_kernel.balanced_law_py."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_smc_kernel",
    "The compiled twin of biped9.control.smc_kernel (see there).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__smc_kernel(void) { return PyModule_Create(&module); }
