/* Tokens of pbrt-like scene text, scanned in C: the compiled fast path of transpiler/readers/pbrt_tokens.py.
 *
 * scan(text, pos, edge, base, limit) hands out, from character offset `pos` of an ASCII `text`, up to `limit`
 * tokens as the Lexer's regex path would (pbrt_tokens._TOKEN_RE and Lexer._bracket), and stops, leaving the
 * token to that path, at anything it does not take itself:
 *   - a string holding a backslash (its escapes are the reader's dialect), or one a newline or the end of the
 *     text cuts off (an error, located by that path);
 *   - a `[` with no `]` after it in the text (the window moves on, or the error is raised there);
 *   - a token that ends at or past `edge` (the end of a window that the file goes on beyond);
 *   - the end of the text.
 * It returns (tokens in reverse order, for list.pop(), and the offset after the last), or None for a text that
 * is not ASCII, which the regex path reads. A bracket body longer than BIG_BODY ends the batch, so a
 * mesh-heavy file's bodies are not held many at a time. The token type and the kind strings are the Lexer's
 * own (setup()), so a token from here and one from the regex path are the same value. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#define BIG_BODY 1024

static PyTypeObject *token_type = NULL;
static PyObject *k_word = NULL, *k_string = NULL, *k_lbracket = NULL, *k_rbracket = NULL, *k_body = NULL;

static PyObject *setup(PyObject *self, PyObject *args) {
    PyObject *type, *word, *string, *lbracket, *rbracket, *body;
    if (!PyArg_ParseTuple(args, "O!UUUUU", &PyType_Type, &type, &word, &string, &lbracket, &rbracket, &body))
        return NULL;
    if (!PyType_IsSubtype((PyTypeObject *)type, &PyTuple_Type)) {
        PyErr_SetString(PyExc_TypeError, "the token type must be a tuple subclass");
        return NULL;
    }
    Py_INCREF(type);
    Py_XSETREF(token_type, (PyTypeObject *)type);
    Py_INCREF(word);
    Py_XSETREF(k_word, word);
    Py_INCREF(string);
    Py_XSETREF(k_string, string);
    Py_INCREF(lbracket);
    Py_XSETREF(k_lbracket, lbracket);
    Py_INCREF(rbracket);
    Py_XSETREF(k_rbracket, rbracket);
    Py_INCREF(body);
    Py_XSETREF(k_body, body);
    Py_RETURN_NONE;
}

/* _TOKEN_RE's blanks: space, tab, CR and LF only (a form feed is part of a bare token). */
static inline int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
/* What ends a bare token: a blank, `"`, `[`, `]` or `#`. */
static inline int ends_word(char c) { return is_blank(c) || c == '"' || c == '[' || c == ']' || c == '#'; }

static PyObject *ascii_slice(const char *s, Py_ssize_t start, Py_ssize_t end) {
    PyObject *out = PyUnicode_New(end - start, 127);
    if (out != NULL) memcpy(PyUnicode_DATA(out), s + start, (size_t)(end - start));
    return out;
}

/* A token (kind, value, pos) of the Lexer's type; steals `value`. */
static PyObject *make_token(PyObject *kind, PyObject *value, Py_ssize_t pos) {
    if (value == NULL) return NULL;
    PyObject *offset = PyLong_FromSsize_t(pos);
    if (offset == NULL) {
        Py_DECREF(value);
        return NULL;
    }
    PyObject *tok = token_type->tp_alloc(token_type, 3);
    if (tok == NULL) {
        Py_DECREF(value);
        Py_DECREF(offset);
        return NULL;
    }
    Py_INCREF(kind);
    PyTuple_SET_ITEM(tok, 0, kind);
    PyTuple_SET_ITEM(tok, 1, value);
    PyTuple_SET_ITEM(tok, 2, offset);
    return tok;
}

static PyObject *scan(PyObject *self, PyObject *args) {
    PyObject *text;
    Py_ssize_t pos, edge, base, limit;
    if (!PyArg_ParseTuple(args, "Unnnn", &text, &pos, &edge, &base, &limit)) return NULL;
    if (token_type == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "_pbrtscan.setup() was not called");
        return NULL;
    }
    if (!PyUnicode_IS_ASCII(text)) Py_RETURN_NONE;
    const char *s = (const char *)PyUnicode_DATA(text);
    Py_ssize_t n = PyUnicode_GET_LENGTH(text);
    if (pos < 0 || pos > n) {
        PyErr_SetString(PyExc_ValueError, "scan position outside the text");
        return NULL;
    }
    PyObject *out = PyList_New(0);
    if (out == NULL) return NULL;
    Py_ssize_t count = 0;
    while (count < limit) {
        Py_ssize_t p = pos;
        for (;;) { /* blanks and comments; a comment ends before its newline */
            while (p < n && is_blank(s[p])) p++;
            if (p < n && s[p] == '#') {
                const char *nl = memchr(s + p, '\n', (size_t)(n - p));
                p = nl ? nl - s : n;
                continue;
            }
            break;
        }
        if (p >= n) break;
        PyObject *tok;
        Py_ssize_t next;
        int stop_after = 0;
        char c = s[p];
        if (c == '"') {
            Py_ssize_t q = p + 1;
            while (q < n && s[q] != '"' && s[q] != '\\' && s[q] != '\n') q++;
            if (q >= n || s[q] != '"' || q + 1 >= edge) break;
            next = q + 1;
            tok = make_token(k_string, ascii_slice(s, p + 1, q), base + p);
        } else if (c == ']') {
            if (p + 1 >= edge) break;
            next = p + 1;
            Py_INCREF(k_rbracket);
            tok = make_token(k_rbracket, k_rbracket, base + p);
        } else if (c == '[') {
            if (p + 1 >= edge) break;
            const char *close = memchr(s + p + 1, ']', (size_t)(n - p - 1));
            if (close == NULL) break;
            Py_ssize_t q = close - s;
            /* three memchr calls (each many bytes a cycle) cost less than one loop over a mesh's long body */
            size_t len = (size_t)(q - p - 1);
            int plain = !memchr(s + p + 1, '"', len) && !memchr(s + p + 1, '#', len) && !memchr(s + p + 1, '[', len);
            if (plain) {
                next = q + 1;
                stop_after = q - p - 1 > BIG_BODY;
                tok = make_token(k_body, ascii_slice(s, p + 1, q), base + p);
            } else { /* its items are read one by one */
                next = p + 1;
                Py_INCREF(k_lbracket);
                tok = make_token(k_lbracket, k_lbracket, base + p);
            }
        } else {
            Py_ssize_t q = p + 1;
            while (q < n && !ends_word(s[q])) q++;
            if (q >= edge) break;
            next = q;
            tok = make_token(k_word, ascii_slice(s, p, q), base + p);
        }
        if (tok == NULL || PyList_Append(out, tok) < 0) {
            Py_XDECREF(tok);
            Py_DECREF(out);
            return NULL;
        }
        Py_DECREF(tok);
        pos = next;
        count++;
        if (stop_after) break;
    }
    if (PyList_Reverse(out) < 0) {
        Py_DECREF(out);
        return NULL;
    }
    return Py_BuildValue("(Nn)", out, pos);
}

/* newlines(text, start, end) -> (count, offset of the last one or -1): the newlines of text[start:end] of an
 * ASCII text, 16 bytes at a time with SSE2 (str.count walks them one by one); None for a text that is not
 * ASCII. What Lexer.loc counts between two locations. */
static PyObject *newlines(PyObject *self, PyObject *args) {
    PyObject *text;
    Py_ssize_t start, end;
    if (!PyArg_ParseTuple(args, "Unn", &text, &start, &end)) return NULL;
    if (!PyUnicode_IS_ASCII(text)) Py_RETURN_NONE;
    const char *s = (const char *)PyUnicode_DATA(text);
    Py_ssize_t n = PyUnicode_GET_LENGTH(text);
    if (start < 0) start = 0;
    if (end > n) end = n;
    Py_ssize_t count = 0, last = -1, i = start;
#ifdef __SSE2__
    const __m128i nl = _mm_set1_epi8('\n');
    for (; i + 16 <= end; i += 16) {
        unsigned mask = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128((const __m128i *)(s + i)), nl));
        if (mask) {
            count += __builtin_popcount(mask);
            last = i + 31 - __builtin_clz(mask);
        }
    }
#endif
    for (; i < end; i++) {
        if (s[i] == '\n') {
            count++;
            last = i;
        }
    }
    return Py_BuildValue("(nn)", count, last);
}

static PyMethodDef methods[] = {
    {"setup", setup, METH_VARARGS, "setup(Token, WORD, STRING, LBRACKET, RBRACKET, BODY): the token type and kinds"},
    {"scan", scan, METH_VARARGS,
     "scan(text, pos, edge, base, limit) -> (tokens reversed, new pos) or None for a text that is not ASCII"},
    {"newlines", newlines, METH_VARARGS, "newlines(text, start, end) -> (count, last offset or -1) or None"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_pbrtscan",
                                    "Compiled token scanner of transpiler/readers/pbrt_tokens.py", -1, methods};

PyMODINIT_FUNC PyInit__pbrtscan(void) { return PyModule_Create(&module); }
