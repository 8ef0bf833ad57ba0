/* The closed loop's divergence check per substep, compiled: see biped9/sim/simulator.py.
 *
 * `divergence` is its Python twin `divergence_py` in simulator.py: the same comparisons of the
 * same doubles, so the same answer for every input, nan and inf included
 * (tests/sim/test_watch_kernel.py). Built with -ffp-contract=off like the others.
 */
#include "../_buffers.h"

/* A C-contiguous float64 vector of any length, its length in *n; or NULL. */
static const double *any_vector(Views *views, PyObject *obj, Py_ssize_t *n, const char *name) {
    Py_buffer *view = view_of(views, obj, PyBUF_C_CONTIGUOUS, "d", name);
    if (view == NULL) return NULL;
    if (view->ndim != 1) { /* the twin iterates a 1-D array's numbers */
        PyErr_Format(PyExc_ValueError, "%s: expected a 1-D array, got %d dimensions", name,
                     view->ndim);
        return NULL;
    }
    *n = view->len / 8;
    return (const double *)view->buf;
}

/* divergence(v, q, j, rate_limit, joint_limit): 1 if a rate is not within +-rate_limit (a nan
 * is not) or a coordinate of q is not finite, else 2 if an angle of j is beyond +-joint_limit
 * (a nan is not), else 0. */
static PyObject *py_divergence(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    Py_ssize_t nv = 0, nq = 0, nj = 0;
    if (check_nargs(nargs, 5, "divergence") < 0) goto fail;
    /* the scalars first: their __float__ may run Python code, which must not see our views */
    double rate_limit = PyFloat_AsDouble(args[3]);
    if (rate_limit == -1.0 && PyErr_Occurred()) goto fail;
    double joint_limit = PyFloat_AsDouble(args[4]);
    if (joint_limit == -1.0 && PyErr_Occurred()) goto fail;
    const double *v = any_vector(&views, args[0], &nv, "v");
    const double *q = v ? any_vector(&views, args[1], &nq, "q") : NULL;
    const double *j = q ? any_vector(&views, args[2], &nj, "j") : NULL;
    if (j == NULL) goto fail;
    long code = 0;
    for (Py_ssize_t i = 0; i < nv; i++)
        if (!(fabs(v[i]) <= rate_limit)) code = 1;
    for (Py_ssize_t i = 0; i < nq; i++)
        if (!isfinite(q[i])) code = 1;
    if (code == 0)
        for (Py_ssize_t i = 0; i < nj; i++)
            if (fabs(j[i]) > joint_limit) code = 2;
    release(&views);
    return PyLong_FromLong(code);
fail:
    release(&views);
    return NULL;
}

static PyMethodDef methods[] = {
    {"divergence", (PyCFunction)(void (*)(void))py_divergence, METH_FASTCALL,
     "divergence(v, q, j, rate_limit, joint_limit): see simulator.divergence_py."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_watch_kernel",
    "The compiled twin of biped9.sim.simulator's divergence check (see there).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__watch_kernel(void) { return PyModule_Create(&module); }
