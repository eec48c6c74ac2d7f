/* The physics kernel's RK4 step (coquad_model.dynamics: eq. 12-16 of the paper with errata
 * 5-6, the full inertia tensor and the rotors' momentum), compiled.
 *
 * The same equations as the Python step of dynamics.make_rk4, the same IEEE double operations
 * in the same order (each Python float operation is one rounded double operation; built
 * with -ffp-contract=off and without -ffast-math, the compiler neither fuses nor reorders
 * them), so it returns the Python kernel's results bit for bit
 * (src/coquad_sim/test/test_physics_kernel.py holds both to it). Python's kernel is the
 * reference; this one is its speed: one call costs about what one Python float operation
 * costs per state, not 40 of them.
 *
 *   rk4 = rk4_kernel.Rk4(inv_m, gravity, inertia (9 floats), inertia_inv (9 floats))
 *   x_next = rk4(x, h, w0, wm, w1, force_ext_ned_n)   # list of 13 floats, not normalised
 *
 * A wrench is (U_F, (U_Mx, U_My, U_Mz), h_z, h_z_dot), as in dynamics.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

typedef struct {
    PyObject_HEAD
    double inv_m, grav;
    double i[9], j[9];
} Rk4;

typedef struct {
    double f, mx, my, mz, hz, hz_dot;
} Wrench;

/* d/dt of (v, q, w) at (q, w) under wrench u and external force fe: out[10] */
static void rates(const Rk4 *k, double qw, double qx, double qy, double qz, double p,
                  double q, double r, const Wrench *u, const double *fe, double *out)
{
    const double *i = k->i, *j = k->j;
    double t = -u->f;
    out[0] = (t * 2.0 * (qx * qz + qw * qy) + fe[0]) * k->inv_m;
    out[1] = (t * 2.0 * (qy * qz - qw * qx) + fe[1]) * k->inv_m;
    out[2] = (t * (1.0 - 2.0 * (qx * qx + qy * qy)) + fe[2]) * k->inv_m + k->grav;
    double lx = i[0] * p + i[1] * q + i[2] * r;
    double ly = i[3] * p + i[4] * q + i[5] * r;
    double lz = i[6] * p + i[7] * q + i[8] * r + u->hz;
    double mx = u->mx - (q * lz - r * ly);
    double my = u->my - (r * lx - p * lz);
    double mz = u->mz - u->hz_dot - (p * ly - q * lx);
    out[3] = 0.5 * (-qx * p - qy * q - qz * r);
    out[4] = 0.5 * (qw * p + qy * r - qz * q);
    out[5] = 0.5 * (qw * q + qz * p - qx * r);
    out[6] = 0.5 * (qw * r + qx * q - qy * p);
    out[7] = j[0] * mx + j[1] * my + j[2] * mz;
    out[8] = j[3] * mx + j[4] * my + j[5] * mz;
    out[9] = j[6] * mx + j[7] * my + j[8] * mz;
}

/* n floats of the sequence obj into out; 0, or -1 with an exception set */
static int floats(PyObject *obj, double *out, Py_ssize_t n, const char *what)
{
    PyObject *seq = PySequence_Fast(obj, what);
    if (seq == NULL)
        return -1;
    if (PySequence_Fast_GET_SIZE(seq) != n) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values, got %zd", what, n,
                     PySequence_Fast_GET_SIZE(seq));
        Py_DECREF(seq);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t m = 0; m < n; m++) {
        out[m] = PyFloat_AsDouble(items[m]);
        if (out[m] == -1.0 && PyErr_Occurred()) {
            PyErr_Format(PyExc_TypeError, "%s: value %zd is not a number (%s)", what, m,
                         Py_TYPE(items[m])->tp_name);
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return 0;
}

static int wrench(PyObject *obj, Wrench *u)
{
    PyObject *seq = PySequence_Fast(obj, "a wrench (U_F, (U_Mx, U_My, U_Mz), h_z, h_z_dot)");
    if (seq == NULL)
        return -1;
    int rc = -1;
    if (PySequence_Fast_GET_SIZE(seq) != 4) {
        PyErr_SetString(PyExc_ValueError,
                        "a wrench is (U_F, (U_Mx, U_My, U_Mz), h_z, h_z_dot)");
        goto done;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    double m[3];
    if (floats(items[1], m, 3, "a wrench's moment (U_Mx, U_My, U_Mz)") < 0)
        goto done;
    u->mx = m[0];
    u->my = m[1];
    u->mz = m[2];
    u->f = PyFloat_AsDouble(items[0]);
    u->hz = PyFloat_AsDouble(items[2]);
    u->hz_dot = PyFloat_AsDouble(items[3]);
    if (PyErr_Occurred()) {
        PyErr_SetString(PyExc_TypeError, "a wrench's U_F, h_z and h_z_dot are numbers");
        goto done;
    }
    rc = 0;
done:
    Py_DECREF(seq);
    return rc;
}

static PyObject *Rk4_call(PyObject *self, PyObject *args, PyObject *kwargs)
{
    const Rk4 *k = (const Rk4 *)self;
    PyObject *xo, *w0o, *wmo, *w1o, *feo;
    double h;
    if (kwargs != NULL && PyDict_GET_SIZE(kwargs) != 0) {
        PyErr_SetString(PyExc_TypeError, "rk4(x, h, w0, wm, w1, force_ext_ned_n) takes no "
                        "keyword arguments");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "OdOOOO:rk4", &xo, &h, &w0o, &wmo, &w1o, &feo))
        return NULL;
    double x[13], fe[3];
    Wrench w0, wm, w1;
    if (floats(xo, x, 13, "the state x (13 floats)") < 0 || wrench(w0o, &w0) < 0
        || wrench(wmo, &wm) < 0 || wrench(w1o, &w1) < 0
        || floats(feo, fe, 3, "the external force (3 floats)") < 0)
        return NULL;

    const double vx = x[3], vy = x[4], vz = x[5];
    const double qw = x[6], qx = x[7], qy = x[8], qz = x[9], p = x[10], q = x[11], r = x[12];
    const double hh = 0.5 * h;
    double a[10], b[10], c[10], d[10];
    rates(k, qw, qx, qy, qz, p, q, r, &w0, fe, a);
    double v2x = vx + hh * a[0], v2y = vy + hh * a[1], v2z = vz + hh * a[2];
    rates(k, qw + hh * a[3], qx + hh * a[4], qy + hh * a[5], qz + hh * a[6],
          p + hh * a[7], q + hh * a[8], r + hh * a[9], &wm, fe, b);
    double v3x = vx + hh * b[0], v3y = vy + hh * b[1], v3z = vz + hh * b[2];
    rates(k, qw + hh * b[3], qx + hh * b[4], qy + hh * b[5], qz + hh * b[6],
          p + hh * b[7], q + hh * b[8], r + hh * b[9], &wm, fe, c);
    double v4x = vx + h * c[0], v4y = vy + h * c[1], v4z = vz + h * c[2];
    rates(k, qw + h * c[3], qx + h * c[4], qy + h * c[5], qz + h * c[6],
          p + h * c[7], q + h * c[8], r + h * c[9], &w1, fe, d);
    const double h6 = h / 6.0;
    double out[13];
    out[0] = x[0] + h6 * (vx + 2.0 * (v2x + v3x) + v4x);
    out[1] = x[1] + h6 * (vy + 2.0 * (v2y + v3y) + v4y);
    out[2] = x[2] + h6 * (vz + 2.0 * (v2z + v3z) + v4z);
    for (int m = 0; m < 10; m++)
        out[3 + m] = x[3 + m] + h6 * (a[m] + 2.0 * (b[m] + c[m]) + d[m]);

    PyObject *list = PyList_New(13);
    if (list == NULL)
        return NULL;
    for (int m = 0; m < 13; m++) {
        PyObject *v = PyFloat_FromDouble(out[m]);
        if (v == NULL) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, m, v);
    }
    return list;
}

static int Rk4_init(PyObject *self, PyObject *args, PyObject *kwargs)
{
    Rk4 *k = (Rk4 *)self;
    PyObject *io, *jo;
    static char *names[] = {"inv_m", "gravity", "inertia", "inertia_inv", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "ddOO:Rk4", names, &k->inv_m, &k->grav,
                                     &io, &jo))
        return -1;
    if (floats(io, k->i, 9, "inertia (9 floats, row-major)") < 0
        || floats(jo, k->j, 9, "inertia_inv (9 floats, row-major)") < 0)
        return -1;
    return 0;
}

static PyTypeObject Rk4Type = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "coquad_model.rk4_kernel.Rk4",
    .tp_doc = PyDoc_STR("Rk4(inv_m, gravity, inertia, inertia_inv): the compiled RK4 step; "
                        "rk4(x, h, w0, wm, w1, force_ext_ned_n) -> list of 13 floats"),
    .tp_basicsize = sizeof(Rk4),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = Rk4_init,
    .tp_call = Rk4_call,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "rk4_kernel",
    .m_doc = "The physics kernel's RK4 step, compiled (coquad_model.dynamics).",
    .m_size = -1,
};

PyMODINIT_FUNC PyInit_rk4_kernel(void)
{
    if (PyType_Ready(&Rk4Type) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&Rk4Type);
    if (PyModule_AddObject(m, "Rk4", (PyObject *)&Rk4Type) < 0) {
        Py_DECREF(&Rk4Type);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
