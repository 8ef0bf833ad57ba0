/* RK4's arithmetic between its stages, compiled: see biped9/hybrid/integrator.py.
 *
 * Each function is its Python twin in integrator.py (`rk4_stage_py`, `rk4_combine_py`), which
 * do numpy's element-wise operations in numpy's order: the same bits as the numpy expressions
 * `rk4_step` was written in (tests/hybrid/test_rk4_kernel.py). Built with -ffp-contract=off. An
 * output may be the same array as an input (each element is read before it is written). Unlike
 * numpy, no floating-point warning is raised (an overflow gives inf, as numpy's does).
 */
#include "../_buffers.h"
#include "_rk4.h"

/* rk4_stage(q, v, w, a, c, q_out, v_out): q_out = q + c w, v_out = v + c a. */
static PyObject *py_rk4_stage(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    if (check_nargs(nargs, 7, "rk4_stage") < 0) goto fail;
    /* the scalar first: its __float__ may run Python code, which must not see our views */
    double c = PyFloat_AsDouble(args[4]);
    if (c == -1.0 && PyErr_Occurred()) goto fail;
    Py_buffer *first = view_of(&views, args[0], PyBUF_C_CONTIGUOUS, "d", "q");
    if (first == NULL) goto fail;
    const Py_ssize_t n = first->len / 8;
    const double *q = (const double *)first->buf;
    const double *v = vector(&views, args[1], n, 0, "v");
    const double *w = v ? vector(&views, args[2], n, 0, "w") : NULL;
    const double *a = w ? vector(&views, args[3], n, 0, "a") : NULL;
    if (a == NULL) goto fail;
    double *q_out = vector(&views, args[5], n, 1, "q_out");
    double *v_out = q_out ? vector(&views, args[6], n, 1, "v_out") : NULL;
    if (v_out == NULL) goto fail;
    rk4_stage_into(n, q, v, w, a, c, q_out, v_out);
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

/* rk4_combine(q, v, v2, v3, v4, a1, a2, a3, a4, sixth, q_out, v_out):
 * q_out = q + sixth (v + 2 (v2 + v3) + v4), v_out = v + sixth (a1 + 2 (a2 + a3) + a4). */
static PyObject *py_rk4_combine(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Views views = {.count = 0};
    static const char *names[9] = {"q", "v", "v2", "v3", "v4", "a1", "a2", "a3", "a4"};
    const double *in[9];
    if (check_nargs(nargs, 12, "rk4_combine") < 0) goto fail;
    double sixth = PyFloat_AsDouble(args[9]); /* before the views, as in rk4_stage */
    if (sixth == -1.0 && PyErr_Occurred()) goto fail;
    Py_buffer *first = view_of(&views, args[0], PyBUF_C_CONTIGUOUS, "d", "q");
    if (first == NULL) goto fail;
    const Py_ssize_t n = first->len / 8;
    in[0] = (const double *)first->buf;
    for (int k = 1; k < 9; k++)
        if ((in[k] = vector(&views, args[k], n, 0, names[k])) == NULL) goto fail;
    double *q_out = vector(&views, args[10], n, 1, "q_out");
    double *v_out = q_out ? vector(&views, args[11], n, 1, "v_out") : NULL;
    if (v_out == NULL) goto fail;
    rk4_combine_into(n, in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], sixth,
                     q_out, v_out);
    release(&views);
    Py_RETURN_NONE;
fail:
    release(&views);
    return NULL;
}

static PyMethodDef methods[] = {
    {"rk4_stage", (PyCFunction)(void (*)(void))py_rk4_stage, METH_FASTCALL,
     "rk4_stage(q, v, w, a, c, q_out, v_out): see integrator.rk4_stage_py."},
    {"rk4_combine", (PyCFunction)(void (*)(void))py_rk4_combine, METH_FASTCALL,
     "rk4_combine(q, v, v2, v3, v4, a1, a2, a3, a4, sixth, q_out, v_out): see "
     "integrator.rk4_combine_py."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_rk4_kernel",
    "The compiled twin of biped9.hybrid.integrator's RK4 arithmetic (see there).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__rk4_kernel(void) { return PyModule_Create(&module); }
