/* RK4's arithmetic between its stages, element by element: the one definition that
 * _rk4_kernel.c (the kernel of biped9.hybrid.integrator) and _substep.cpp (the compiled plant
 * substep) both compute with, in the order of its Python twins (integrator.rk4_stage_py,
 * rk4_combine_py). Built with -ffp-contract=off. An output may be an input's array: each element
 * is read before it is written.
 */
#ifndef BIPED9_RK4_H
#define BIPED9_RK4_H

#include <Python.h>

/* q_out = q + c w, v_out = v + c a. */
static void rk4_stage_into(Py_ssize_t n, const double *q, const double *v, const double *w,
                           const double *a, double c, double *q_out, double *v_out) {
    for (Py_ssize_t i = 0; i < n; i++) {
        double q_i = q[i] + c * w[i], v_i = v[i] + c * a[i];
        q_out[i] = q_i;
        v_out[i] = v_i;
    }
}

/* q_out = q + sixth (v + 2 (v2 + v3) + v4), v_out = v + sixth (a1 + 2 (a2 + a3) + a4). */
static void rk4_combine_into(Py_ssize_t n, const double *q, const double *v, const double *v2,
                             const double *v3, const double *v4, const double *a1,
                             const double *a2, const double *a3, const double *a4, double sixth,
                             double *q_out, double *v_out) {
    for (Py_ssize_t i = 0; i < n; i++) {
        double q_i = q[i] + sixth * ((v[i] + 2.0 * (v2[i] + v3[i])) + v4[i]);
        double v_i = v[i] + sixth * ((a1[i] + 2.0 * (a2[i] + a3[i])) + a4[i]);
        q_out[i] = q_i;
        v_out[i] = v_i;
    }
}

#endif
