/* One substep of the hybrid plant in a mode without constraint rows, compiled around
 * Pinocchio's library: see biped9/hybrid/substep.py, whose Python twins it has.
 *
 * RK4 with ABA at its stages (the first given), then the guards' dynamics at the step's end:
 * ABA again, the heights and vertical rates of the points in the air (forward kinematics and
 * their frames), the air model's RNEA of the motion minus the joint torques (what the ground
 * gives, J_c^T lambda), and from it the contact forces lambda = (J J^T)^-1 J (RNEA - tau): the
 * mode's constant solver (LAPACK's, made once per mode in Python) times it, a sum in a fixed
 * order (`Plant.forces_of`'s loop; not BLAS, whose kernels, and so bits, depend on the CPU).
 * The twins make the same Pinocchio calls, with the same arguments, through its Python
 * bindings, and the same loop in Python floats. Forward kinematics and RNEA are then the same
 * compiled functions of libpinocchio_default (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: its
 * extern templates, called with the bindings' argument types); ABA and the frames' placement
 * and velocity are the same source compiled twice, in the bindings and here. Their bits agree
 * where both builds do the same operations (x86-64 without fused multiply-adds: this build has
 * -ffp-contract=off, the wheel's baseline has no FMA); substep.py compares each kernel's calls
 * with its twin until one has read every term, and falls back to the twins if they differ.
 * RK4's arithmetic is _rk4.h's, which _rk4_kernel.c computes with too.
 */
#include <climits>
#include <type_traits>
#include <vector>

#include <boost/python.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/config.hpp>
#include <pinocchio/multibody.hpp>

#include "../_buffers.h"
#include "_rk4.h"

/* Model and Data are shared with the bindings' objects: the layout must be theirs. A user's
 * -march (AVX) would align Eigen's fixed-size members to 32 bytes, not the wheel's 16. */
#if EIGEN_MAX_STATIC_ALIGN_BYTES != 16
#error "biped9's substep must be built with Eigen's 16-byte alignment (no -march with AVX)"
#endif
#if EIGEN_WORLD_VERSION != 3 || EIGEN_MAJOR_VERSION != 4
#error "biped9's substep is built against Eigen 3.4, as Pinocchio's wheel"
#endif

namespace bp = boost::python;
using Model = pinocchio::Model;
using Data = pinocchio::Data;
using Vector = Eigen::VectorXd;
using ConstRef = Eigen::Ref<const Vector>;
using ConstMap = Eigen::Map<const Vector>;

namespace {

/* The C++ object a Pinocchio Python object holds, or nullptr with a TypeError set. */
template <typename T>
T *held(PyObject *object, const char *name) {
    bp::extract<T &> extracted(object);
    if (!extracted.check()) {
        PyErr_Format(PyExc_TypeError, "%s is not a pinocchio %s", name,
                     std::is_same<T, Model>::value ? "Model" : "Data");
        return nullptr;
    }
    return &extracted();
}

/* Whether data was made for model (its per-joint and per-frame arrays have their sizes), else
 * a ValueError: another model's Data would be read past its ends. */
bool fits(const Model &model, const Data &data, const char *name) {
    if (static_cast<int>(data.oMi.size()) == model.njoints &&
        static_cast<int>(data.oMf.size()) == model.nframes && data.ddq.size() == model.nv)
        return true;
    PyErr_Format(PyExc_ValueError, "%s was not made by its model's createData()", name);
    return false;
}

/* The ints of tuple obj (named name), each in [0, bound), into out; else false with an
 * exception set that says which is not (what: "frame id", "slot"). */
template <typename Index>
bool indices(PyObject *obj, long bound, const char *name, const char *what,
             std::vector<Index> &out) {
    if (!PyTuple_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "%s must be a tuple of %ss", name, what);
        return false;
    }
    for (Py_ssize_t k = 0; k < PyTuple_GET_SIZE(obj); k++) {
        const long id = PyLong_AsLong(PyTuple_GET_ITEM(obj, k));
        if (id == -1 && PyErr_Occurred()) return false;
        if (id < 0 || id >= bound) {
            PyErr_Format(PyExc_ValueError, "%s %ld out of range", what, id);
            return false;
        }
        out.push_back(static_cast<Index>(id));
    }
    return true;
}

/* Pinocchio's ABA at (q, v, tau) into out, as `pin.aba` returns it (a copy of data.ddq). */
void aba(const Model &model, Data &data, const double *q, const double *v, const double *tau,
         double *out) {
    const Eigen::Index nv = model.nv;
    const Vector &a = pinocchio::aba(model, data, ConstRef(ConstMap(q, model.nq)),
                                     ConstRef(ConstMap(v, nv)), ConstRef(ConstMap(tau, nv)),
                                     pinocchio::Convention::LOCAL);
    for (Eigen::Index i = 0; i < nv; i++) out[i] = a[i];
}

/* What both entry points take: the models, the points, the state and torques, the outputs of
 * the guards' terms, the forces' solver and their output (arguments 0-16 of each, in
 * `guard_terms`' order; see substep.py). */
struct Call {
    Views views = {};
    Model *tree = nullptr, *air = nullptr;
    Data *tree_data = nullptr, *air_data = nullptr;
    std::vector<pinocchio::FrameIndex> frames;
    double x_base = 0.0;
    Py_ssize_t n = 0, n_air = 0;
    const double *q = nullptr, *v = nullptr, *tau = nullptr, *tau_air = nullptr;
    double *a = nullptr;
    /* the points' names (args[11], a tuple as long as frames) and their heights and rates,
     * returned as {name: value} dicts: built here, not zipped in Python at each call */
    PyObject *names = nullptr;
    std::vector<double> heights, rates;
    double *q_air = nullptr, *v_air = nullptr;
    /* the forces: forces[slots[r]] = solver row r . generalized, the other entries 0 */
    std::vector<Py_ssize_t> slots;
    const double *solver = nullptr;
    double *forces = nullptr;
    Py_ssize_t n_forces = 0;

    ~Call() { release(&views); }

    /* Reads arguments 0-16 (the scalars, the points and the slots before any view: their
     * conversions may run Python code). False with an exception set when one does not fit. */
    bool parse(PyObject *const *args) {
        tree = held<Model>(args[0], "tree_model");
        tree_data = tree ? held<Data>(args[1], "tree_data") : nullptr;
        if (tree_data == nullptr || !fits(*tree, *tree_data, "tree_data")) return false;
        if (args[6] != Py_None) {
            air = held<Model>(args[6], "air_model");
            air_data = air ? held<Data>(args[7], "air_data") : nullptr;
            if (air_data == nullptr || !fits(*air, *air_data, "air_data")) return false;
        }
        x_base = PyFloat_AsDouble(args[8]);
        if (x_base == -1.0 && PyErr_Occurred()) return false;
        if (!indices(args[5], static_cast<long>(tree->nframes), "points", "frame id", frames))
            return false;
        /* each slot is checked against the forces' length once their view gives it */
        if (air && !indices(args[14], LONG_MAX, "slots", "slot", slots)) return false;
        n = tree->nv;
        if (tree->nq != n || (air && (air->nq != air->nv || air->nv < n || air->nv < 8))) {
            PyErr_SetString(PyExc_ValueError, "the models must be planar trees (nq = nv), the "
                                              "air model the whole robot");
            return false;
        }
        names = args[11];
        if (!PyTuple_Check(names) ||
            PyTuple_GET_SIZE(names) != static_cast<Py_ssize_t>(frames.size())) {
            PyErr_SetString(PyExc_ValueError, "names must be a tuple with a name per point");
            return false;
        }
        heights.resize(frames.size());
        rates.resize(frames.size());
        if (!(q = vector(&views, args[2], n, 0, "q")) || !(v = vector(&views, args[3], n, 0, "v")) ||
            !(tau = vector(&views, args[4], n, 0, "tau")) ||
            !(a = vector(&views, args[10], n, 1, "a")))
            return false;
        if (air == nullptr) return true;
        n_air = air->nv;
        const Py_ssize_t rows = static_cast<Py_ssize_t>(slots.size());
        if (!(tau_air = vector(&views, args[9], 8, 0, "tau_air")) ||
            !(q_air = vector(&views, args[12], n_air, 1, "q_air")) ||
            !(v_air = vector(&views, args[13], n_air, 1, "v_air")))
            return false;
        const Py_buffer *matrix = view_of(&views, args[15], PyBUF_C_CONTIGUOUS, "d", "solver");
        if (matrix == nullptr) return false;
        if (matrix->ndim != 2 || matrix->shape[0] != rows || matrix->shape[1] != n_air) {
            PyErr_Format(PyExc_ValueError, "solver: expected a (%zd, %zd) matrix", rows, n_air);
            return false;
        }
        solver = static_cast<const double *>(matrix->buf);
        const Py_buffer *out = view_of(&views, args[16], PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE,
                                       "d", "forces");
        if (out == nullptr) return false;
        forces = static_cast<double *>(out->buf);
        n_forces = out->len / 8;
        for (const Py_ssize_t slot : slots)
            if (slot >= n_forces) {
                PyErr_Format(PyExc_ValueError, "slot %zd out of range of %zd forces", slot,
                             n_forces);
                return false;
            }
        return true;
    }

    /* {point's name: value} of values (heights or rates): a new dict, or nullptr with an
     * exception set. */
    PyObject *by_name(const std::vector<double> &values) const {
        PyObject *dict = PyDict_New();
        for (size_t k = 0; dict != nullptr && k < values.size(); k++) {
            PyObject *value = PyFloat_FromDouble(values[k]);
            if (value == nullptr || PyDict_SetItem(dict, PyTuple_GET_ITEM(names, k), value) < 0)
                Py_CLEAR(dict);
            Py_XDECREF(value);
        }
        return dict;
    }

    /* The (heights, rates) dicts `guard_terms` returns, or nullptr with an exception set. */
    PyObject *heights_and_rates() const {
        PyObject *pair = PyTuple_New(2);
        for (Py_ssize_t i = 0; pair != nullptr && i < 2; i++) {
            PyObject *dict = by_name(i == 0 ? heights : rates);
            if (dict == nullptr) Py_CLEAR(pair);
            else PyTuple_SET_ITEM(pair, i, dict);
        }
        return pair;
    }

    /* The guards' terms at (qs, vs): `substep.guard_terms_py`'s Pinocchio calls in its order. */
    void guard_terms(const double *qs, const double *vs) {
        aba(*tree, *tree_data, qs, vs, tau, a);
        if (!frames.empty()) {
            pinocchio::forwardKinematics(*tree, *tree_data, ConstRef(ConstMap(qs, n)),
                                         ConstRef(ConstMap(vs, n)));
            for (size_t k = 0; k < frames.size(); k++) {
                heights[k] =
                    pinocchio::updateFramePlacement(*tree, *tree_data, frames[k]).translation()[2];
                rates[k] = pinocchio::getFrameVelocity(*tree, *tree_data, frames[k],
                                                       pinocchio::LOCAL_WORLD_ALIGNED)
                               .linear()[2];
            }
        }
        if (air == nullptr) return;
        /* a fixed-base tree's joints are the air model's last, its root at (x_base, 0, 0)
         * (Plant._own_air); an air mode's tree is the air model itself */
        const Py_ssize_t head = n_air - n;
        Vector qa = Vector::Zero(n_air), va = Vector::Zero(n_air), aa = Vector::Zero(n_air);
        for (Py_ssize_t i = 0; i < n; i++) {
            qa[head + i] = qs[i];
            va[head + i] = vs[i];
            aa[head + i] = a[i];
        }
        if (head > 0) qa[0] = x_base;
        /* what the ground gives, J_c^T lambda = RNEA - tau (a copy, as `pin.rnea` returns) */
        Vector generalized =
            pinocchio::rnea(*air, *air_data, ConstRef(qa), ConstRef(va), ConstRef(aa));
        for (Py_ssize_t i = 0; i < n_air; i++) {
            q_air[i] = qa[i];
            v_air[i] = va[i];
        }
        for (Py_ssize_t i = 0; i < 8; i++) generalized[n_air - 8 + i] -= tau_air[i];
        for (Py_ssize_t i = 0; i < n_forces; i++) forces[i] = 0.0;
        for (size_t r = 0; r < slots.size(); r++)
            forces[slots[r]] = dot(solver + r * n_air, generalized.data(), n_air);
    }
};

/* Runs body(call) on the parsed call and returns the points' (heights, rates); Python's
 * exception on failure. */
template <typename Body>
PyObject *run(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t expected, const char *name,
              Body body) {
    if (check_nargs(nargs, expected, name) < 0) return nullptr;
    try {
        Call call;
        if (!call.parse(args) || !body(call)) return nullptr;
        return call.heights_and_rates();
    } catch (const bp::error_already_set &) {
        return nullptr;
    } catch (const std::exception &error) {
        PyErr_Format(PyExc_RuntimeError, "%s: %s", name, error.what());
        return nullptr;
    }
}

/* guard_terms(tree_model, tree_data, q, v, tau, points, air_model, air_data, x_base, tau_air,
 *             a, names, q_air, v_air, slots, solver, forces) -> (heights, rates): see
 * `substep.guard_terms_py`. */
PyObject *py_guard_terms(PyObject *, PyObject *const *args, Py_ssize_t nargs) {
    return run(args, nargs, 17, "guard_terms", [](Call &call) {
        call.guard_terms(call.q, call.v);
        return true;
    });
}

/* substep(<guard_terms' 17 arguments>, a1, h, q_end, v_end) -> (heights, rates): RK4 over h
 * from (q, v) with the first stage a1, then the guards' terms at its end; see
 * `substep.substep_py`. */
PyObject *py_substep(PyObject *, PyObject *const *args, Py_ssize_t nargs) {
    if (check_nargs(nargs, 21, "substep") < 0) return nullptr;
    const double h = PyFloat_AsDouble(args[18]); /* before any view, as `Call::parse`'s */
    if (h == -1.0 && PyErr_Occurred()) return nullptr;
    return run(args, nargs, 21, "substep", [args, h](Call &call) {
        const Py_ssize_t n = call.n;
        const double *a1 = vector(&call.views, args[17], n, 0, "a1");
        double *q_end = a1 ? vector(&call.views, args[19], n, 1, "q_end") : nullptr;
        double *v_end = q_end ? vector(&call.views, args[20], n, 1, "v_end") : nullptr;
        if (v_end == nullptr) return false;
        const double *q = call.q, *v = call.v, *tau = call.tau;
        const double half = 0.5 * h, sixth = h / 6.0;
        std::vector<double> work(9 * n);
        double *q2 = work.data(), *v2 = q2 + n, *q3 = v2 + n, *v3 = q3 + n, *q4 = v3 + n;
        double *v4 = q4 + n, *a2 = v4 + n, *a3 = a2 + n, *a4 = a3 + n;
        rk4_stage_into(n, q, v, v, a1, half, q2, v2);
        aba(*call.tree, *call.tree_data, q2, v2, tau, a2);
        rk4_stage_into(n, q, v, v2, a2, half, q3, v3);
        aba(*call.tree, *call.tree_data, q3, v3, tau, a3);
        rk4_stage_into(n, q, v, v3, a3, h, q4, v4);
        aba(*call.tree, *call.tree_data, q4, v4, tau, a4);
        rk4_combine_into(n, q, v, v2, v3, v4, a1, a2, a3, a4, sixth, q_end, v_end);
        call.guard_terms(q_end, v_end);
        return true;
    });
}

PyMethodDef methods[] = {
    {"guard_terms", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(py_guard_terms)),
     METH_FASTCALL, "guard_terms(...): see biped9.hybrid.substep.guard_terms_py."},
    {"substep", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(py_substep)),
     METH_FASTCALL, "substep(...): see biped9.hybrid.substep.substep_py."},
    {nullptr, nullptr, 0, nullptr},
};

PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_substep",
    "The compiled twin of biped9.hybrid.substep's plant substep (see there).", -1, methods,
    nullptr, nullptr, nullptr, nullptr,
};

}  // namespace

PyMODINIT_FUNC PyInit__substep(void) {
    PyObject *m = PyModule_Create(&module);
    /* the Pinocchio it was compiled against: substep.py compares it with the one imported */
    if (m != nullptr && PyModule_AddStringConstant(m, "PINOCCHIO_VERSION", PINOCCHIO_VERSION) < 0) {
        Py_DECREF(m);
        return nullptr;
    }
    return m;
}
