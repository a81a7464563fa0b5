/* Whitespace-separated numbers of a text, parsed in C: the compiled fast path of transpiler/numtext.py.
 *
 * parse(text, integer) returns ("q", bytearray of int64) or ("d", bytearray of float64), or None when the
 * text holds anything outside the plain decimal grammar [+-](digits[.digits]|.digits)[(e|E)[+-]digits]
 * separated by C-locale whitespace; the caller then uses numpy's own parser, so every text this module
 * accepts gives the values np.fromstring(text, sep=" ") gives.
 *
 * Floats are correctly rounded, as numpy's are (numpy/_core/src/multiarray/numpyos.c: NumPyOS_ascii_strtod
 * hands every number that is not nan or inf to NumPyOS_ascii_strtod_plain, which is CPython's
 * PyOS_string_to_double, David Gay's dtoa): a mantissa of at most 2^53 scaled by 10^k,
 * |k| <= 22, is one IEEE multiplication or division of two exact doubles (Clinger's fast path); any other
 * number (more than 19 digits, leading zeros included, or a larger mantissa or exponent) goes to
 * PyOS_string_to_double itself. Integers are parsed exactly up to 18 digits; longer ones
 * (numpy saturates them) send the text back to numpy. An integer request that meets a non-integer number
 * parses the whole text as floats, as the numpy path does (int64 fromstring fails, then float64). A number
 * beyond the double range (1e309) also goes back to numpy, so every array this module returns is finite. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

static const double POW10[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

enum { OK = 0, NOT_PLAIN = 1, NOT_INTEGER = 2, PY_ERROR = 3 };

static inline int is_space(unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }
static inline int is_digit(unsigned char c) { return c >= '0' && c <= '9'; }

/* The number of whitespace-separated items: the starts of runs of non-space bytes. With SSE2 (every x86-64),
 * 16 bytes at a time: a bit mask of the spaces, and the non-space bytes whose predecessor is a space. */
static Py_ssize_t count_tokens(const unsigned char *s, Py_ssize_t n) {
    Py_ssize_t count = 0;
    int in_space = 1;
    Py_ssize_t i = 0;
#ifdef __SSE2__
    const __m128i blank = _mm_set1_epi8(' '), tab = _mm_set1_epi8('\t'), four = _mm_set1_epi8(4);
    unsigned carry = 1; /* whether the byte before the block is a space (or the text starts there) */
    for (; i + 16 <= n; i += 16) {
        __m128i v = _mm_loadu_si128((const __m128i *)(s + i));
        __m128i shifted = _mm_sub_epi8(v, tab); /* '\t'..'\r' -> 0..4, unsigned */
        __m128i control = _mm_cmpeq_epi8(_mm_min_epu8(shifted, four), shifted);
        __m128i space = _mm_or_si128(_mm_cmpeq_epi8(v, blank), control);
        unsigned mask = (unsigned)_mm_movemask_epi8(space);
        unsigned before = ((mask << 1) | carry) & 0xFFFFu;
        count += __builtin_popcount(~mask & before & 0xFFFFu);
        carry = mask >> 15;
    }
    in_space = (int)carry;
#endif
    for (; i < n; i++) {
        int sp = is_space(s[i]);
        count += in_space & !sp;
        in_space = sp;
    }
    return count;
}

/* A number the fast path cannot take, by CPython's correctly rounded parser. */
static int slow_double(const unsigned char *start, const unsigned char *end, double *out) {
    char local[128];
    Py_ssize_t len = end - start;
    char *buf = len < (Py_ssize_t)sizeof local ? local : (char *)malloc((size_t)len + 1);
    if (buf == NULL) {
        PyErr_NoMemory();
        return PY_ERROR;
    }
    memcpy(buf, start, (size_t)len);
    buf[len] = '\0';
    char *stop = NULL;
    double v = PyOS_string_to_double(buf, &stop, NULL);
    int status = OK;
    if (PyErr_Occurred()) {
        PyErr_Clear();
        status = NOT_PLAIN;
    } else if (stop != buf + len) {
        status = NOT_PLAIN;
    }
    if (buf != local) free(buf);
    *out = v;
    return status;
}

/* Parse n bytes of s into out (count slots of int64 or double). */
static int parse_all(const unsigned char *s, Py_ssize_t n, int integer, void *out, Py_ssize_t count) {
    const unsigned char *p = s, *end = s + n;
    int64_t *iout = (int64_t *)out;
    double *dout = (double *)out;
    Py_ssize_t k = 0;
    while (1) {
        while (p < end && is_space(*p)) p++;
        if (p == end) break;
        if (k >= count) return NOT_PLAIN;
        const unsigned char *start = p;
        int negative = 0;
        if (*p == '+' || *p == '-') {
            negative = *p == '-';
            p++;
        }
        /* Digits go into the mantissa in two tight loops (integer part, fraction); with more than 19 of them
         * (leading zeros included) it may have overflowed, and the number takes the slow path. */
        uint64_t mantissa = 0;
        const unsigned char *q = p;
        while (p < end && is_digit(*p)) mantissa = mantissa * 10 + (unsigned)(*p++ - '0');
        Py_ssize_t digits = p - q, fraction = 0;
        int point = 0;
        if (p < end && *p == '.') {
            point = 1;
            q = ++p;
            while (p < end && is_digit(*p)) mantissa = mantissa * 10 + (unsigned)(*p++ - '0');
            fraction = p - q;
            digits += fraction;
        }
        if (digits == 0) return NOT_PLAIN;
        int truncated = digits > 19;
        int scale = truncated ? 0 : -(int)fraction; /* power of ten the mantissa is multiplied by */
        int exponent = 0, has_exponent = 0;
        if (p < end && (*p == 'e' || *p == 'E')) {
            p++;
            int eneg = 0;
            if (p < end && (*p == '+' || *p == '-')) {
                eneg = *p == '-';
                p++;
            }
            if (p == end || !is_digit(*p)) return NOT_PLAIN;
            for (; p < end && is_digit(*p); p++)
                if (exponent < 100000) exponent = exponent * 10 + (*p - '0');
            if (eneg) exponent = -exponent;
            has_exponent = 1;
        }
        if (p < end && !is_space(*p)) return NOT_PLAIN;
        if (integer) {
            if (point || has_exponent) return NOT_INTEGER;
            if (digits > 18) return NOT_PLAIN; /* perhaps beyond int64, which numpy saturates */
            iout[k++] = negative ? -(int64_t)mantissa : (int64_t)mantissa;
            continue;
        }
        int e10 = scale + exponent;
        double v;
        if (!truncated && mantissa == 0) {
            v = 0.0;
        } else if (!truncated && mantissa <= (UINT64_C(1) << 53) && e10 >= -22 && e10 <= 22) {
            v = e10 >= 0 ? (double)mantissa * POW10[e10] : (double)mantissa / POW10[-e10];
        } else {
            int status = slow_double(start, p, &v);
            if (status != OK) return status;
            if (!isfinite(v)) return NOT_PLAIN; /* beyond the double range: numpy's path says so */
            dout[k++] = v; /* the sign was part of the text */
            continue;
        }
        dout[k++] = negative ? -v : v;
    }
    return k == count ? OK : NOT_PLAIN;
}

static PyObject *numtext_parse(PyObject *self, PyObject *args) {
    PyObject *text;
    int integer;
    if (!PyArg_ParseTuple(args, "Op", &text, &integer)) return NULL;
    const unsigned char *s;
    Py_ssize_t n;
    Py_buffer view = {0};
    int have_view = 0;
    if (PyUnicode_Check(text)) {
        if (!PyUnicode_IS_ASCII(text)) Py_RETURN_NONE;
        s = (const unsigned char *)PyUnicode_DATA(text);
        n = PyUnicode_GET_LENGTH(text);
    } else {
        if (PyObject_GetBuffer(text, &view, PyBUF_SIMPLE) < 0) return NULL;
        have_view = 1;
        s = (const unsigned char *)view.buf;
        n = view.len;
    }
    Py_ssize_t count = count_tokens(s, n);
    PyObject *out = PyByteArray_FromStringAndSize(NULL, count * 8);
    if (out == NULL) goto fail;
    int status = parse_all(s, n, integer, PyByteArray_AS_STRING(out), count);
    if (status == NOT_INTEGER) {
        integer = 0;
        status = parse_all(s, n, 0, PyByteArray_AS_STRING(out), count);
    }
    if (have_view) PyBuffer_Release(&view);
    if (status == PY_ERROR) {
        Py_DECREF(out);
        return NULL;
    }
    if (status != OK) {
        Py_DECREF(out);
        Py_RETURN_NONE;
    }
    PyObject *result = Py_BuildValue("(sN)", integer ? "q" : "d", out);
    return result;
fail:
    if (have_view) PyBuffer_Release(&view);
    return NULL;
}

static PyMethodDef methods[] = {
    {"parse", numtext_parse, METH_VARARGS,
     "parse(text, integer) -> (typecode, bytearray) | None: the whitespace-separated numbers of text."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_numtext",
                                    "Compiled number parsing for transpiler.numtext.", -1, methods};

PyMODINIT_FUNC PyInit__numtext(void) { return PyModule_Create(&module); }
