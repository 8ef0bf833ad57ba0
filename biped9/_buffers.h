/* The buffer-protocol plumbing of biped9's C kernels (control/_smc_kernel.c,
 * hybrid/_rk4_kernel.c, sim/_watch_kernel.c): the views a call takes, released together, and
 * checked vectors.
 */
#ifndef BIPED9_BUFFERS_H
#define BIPED9_BUFFERS_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define MAX_VIEWS 16

typedef struct {
    Py_buffer views[MAX_VIEWS];
    int count;
} Views;

static void release(Views *views) {
    for (int i = 0; i < views->count; i++) PyBuffer_Release(&views->views[i]);
    views->count = 0;
}

/* A view of obj with itemsize 8 and a format in `formats`, or NULL with an exception set. */
static Py_buffer *view_of(Views *views, PyObject *obj, int flags, const char *formats,
                          const char *name) {
    if (views->count == MAX_VIEWS) {
        PyErr_SetString(PyExc_RuntimeError, "biped9 kernel: too many buffers (MAX_VIEWS)");
        return NULL;
    }
    Py_buffer *view = &views->views[views->count];
    if (PyObject_GetBuffer(obj, view, flags | PyBUF_FORMAT) < 0) return NULL;
    views->count++;
    const char *format = view->format != NULL ? view->format : "B";
    if (format[0] == '<' || format[0] == '=' || format[0] == '@') format++;
    if (view->itemsize != 8 || strlen(format) != 1 || strchr(formats, format[0]) == NULL) {
        PyErr_Format(PyExc_ValueError, "%s: expected an array of %s, got format %s", name,
                     formats[0] == 'd' ? "float64" : "int64", format);
        return NULL;
    }
    return view;
}

/* A C-contiguous float64 vector of length n (writable if asked), or NULL. */
static double *vector(Views *views, PyObject *obj, Py_ssize_t n, int writable, const char *name) {
    int flags = PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0);
    Py_buffer *view = view_of(views, obj, flags, "d", name);
    if (view == NULL) return NULL;
    if (view->len != n * 8) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values, got %zd", name, n,
                     view->len / 8);
        return NULL;
    }
    return (double *)view->buf;
}


static int check_nargs(Py_ssize_t nargs, Py_ssize_t expected, const char *name) {
    if (nargs == expected) return 0;
    PyErr_Format(PyExc_TypeError, "%s() takes %zd arguments (%zd given)", name, expected, nargs);
    return -1;
}

#endif
