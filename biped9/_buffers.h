/* The buffer-protocol plumbing of biped9's C and C++ kernels (control/_smc_kernel.c,
 * control/_filter_kernel.c, hybrid/_rk4_kernel.c, sim/_watch_kernel.c, hybrid/_substep.cpp):
 * the views a call takes, released together, and checked vectors and strided matrices.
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


#define MAX_MATRIX 64 /* rows and columns of a matrix argument (the biped's: 3 to 11) */

/* A float64 matrix, any strides: element (i, j) at base + i s0 + j s1 (bytes). */
typedef struct {
    char *base;
    Py_ssize_t rows, columns, s0, s1;
} Matrix;

#define AT(m, i, j) (*(double *)((m).base + (i) * (m).s0 + (j) * (m).s1))

/* The 2-D float64 matrix obj (writable if asked) of at most MAX_MATRIX rows and columns, any
 * strides, or -1 with an exception set. */
static inline int matrix(Views *views, PyObject *obj, int writable, const char *name, Matrix *m) {
    int flags = PyBUF_STRIDES | (writable ? PyBUF_WRITABLE : 0);
    Py_buffer *view = view_of(views, obj, flags, "d", name);
    if (view == NULL) return -1;
    if (view->ndim != 2) {
        PyErr_Format(PyExc_ValueError, "%s: expected a matrix, got %d dimensions", name,
                     view->ndim);
        return -1;
    }
    if (view->shape[0] > MAX_MATRIX || view->shape[1] > MAX_MATRIX) {
        PyErr_Format(PyExc_ValueError, "%s: expected at most %d rows and columns, got (%zd, %zd)",
                     name, MAX_MATRIX, view->shape[0], view->shape[1]);
        return -1;
    }
    m->base = (char *)view->buf;
    m->rows = view->shape[0];
    m->columns = view->shape[1];
    m->s0 = view->strides[0];
    m->s1 = view->strides[1];
    return 0;
}

/* sum_k row_k x_k for k ascending from 0, one product added at a time: the fixed order of every
 * kernel's sums, which their Python twins repeat (`biped9.native.dot_in_order`). */
static inline double dot(const double *row, const double *x, Py_ssize_t n) {
    double acc = 0.0;
    for (Py_ssize_t k = 0; k < n; k++) acc += row[k] * x[k];
    return acc;
}

/* `dot` of row i of a strided matrix m (its columns) and x. */
static inline double row_dot(const Matrix *m, Py_ssize_t i, const double *x) {
    double acc = 0.0;
    for (Py_ssize_t k = 0; k < m->columns; k++) acc += AT(*m, i, k) * x[k];
    return acc;
}

/* 0 if m is (rows, columns), else -1 with a ValueError naming it. */
static inline int check_shape(const Matrix *m, Py_ssize_t rows, Py_ssize_t columns,
                              const char *name) {
    if (m->rows == rows && m->columns == columns) return 0;
    PyErr_Format(PyExc_ValueError, "%s: expected a (%zd, %zd) matrix, got (%zd, %zd)", name, rows,
                 columns, m->rows, m->columns);
    return -1;
}

static int check_nargs(Py_ssize_t nargs, Py_ssize_t expected, const char *name) {
    if (nargs == expected) return 0;
    PyErr_Format(PyExc_TypeError, "%s() takes %zd arguments (%zd given)", name, expected, nargs);
    return -1;
}

#endif
