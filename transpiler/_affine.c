/* The product of two 4x4 float64 matrices, for transpiler/transforms.py `compose`.
 *
 * mul4(a, b, out) writes a @ b into out (three C-contiguous float64 buffers of 16 values; out may be a or b).
 * Each entry is the fused multiply-add chain over k = 0..3 from +0.0, acc = fma(a[i][k], b[k][j], acc): the
 * values numpy's `a @ b` gives where it calls OpenBLAS's x86-64 dgemm kernels (checked on 200,000 random
 * pairs), at a third of the cost of numpy's call for one small product. fma() is correctly rounded on every
 * platform (C99), so the result is the same wherever it runs; that is not true of numpy's, which follows the
 * BLAS it was built with. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

static int matrix(PyObject *obj, Py_buffer *view, int writable) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    if (view->len != 16 * (Py_ssize_t)sizeof(double) || view->itemsize != sizeof(double) || view->format == NULL ||
        strcmp(view->format, "d") != 0) {
        PyBuffer_Release(view);
        PyErr_SetString(PyExc_TypeError, "a 4x4 float64 matrix is needed");
        return -1;
    }
    return 0;
}

static PyObject *mul4(PyObject *self, PyObject *args) {
    PyObject *a_obj, *b_obj, *out_obj;
    if (!PyArg_ParseTuple(args, "OOO", &a_obj, &b_obj, &out_obj)) return NULL;
    Py_buffer a, b, out;
    if (matrix(a_obj, &a, 0) < 0) return NULL;
    if (matrix(b_obj, &b, 0) < 0) {
        PyBuffer_Release(&a);
        return NULL;
    }
    if (matrix(out_obj, &out, 1) < 0) {
        PyBuffer_Release(&a);
        PyBuffer_Release(&b);
        return NULL;
    }
    const double *x = (const double *)a.buf, *y = (const double *)b.buf;
    double r[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double acc = 0.0;
            for (int k = 0; k < 4; k++) acc = fma(x[4 * i + k], y[4 * k + j], acc);
            r[4 * i + j] = acc;
        }
    memcpy(out.buf, r, sizeof r);
    PyBuffer_Release(&a);
    PyBuffer_Release(&b);
    PyBuffer_Release(&out);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"mul4", mul4, METH_VARARGS, "mul4(a, b, out): out = a @ b for 4x4 float64 matrices (fused multiply-adds)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_affine", "4x4 matrix products for transpiler.transforms",
                                    -1, methods};

PyMODINIT_FUNC PyInit__affine(void) { return PyModule_Create(&module); }
