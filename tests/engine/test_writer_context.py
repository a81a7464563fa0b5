"""The writers' Jinja context: a shorter way through template calls, with Jinja's meaning kept."""
import jinja2

from transpiler.writers.common import _Context, environment


def test_template_calls_keep_jinjas_meaning():
    """The writers' context calls a plain function, bound method or dict method directly; a function marked
    pass_context still gets the context, a macro still runs, and a StopIteration is still an undefined value."""
    env = environment().overlay()
    assert env.context_class is _Context

    class Helper:
        def twice(self, x):
            return x * 2

    @jinja2.pass_context
    def seen(ctx, name):
        return ctx[name]

    def stop():
        raise StopIteration

    source = ("{% macro m(v) %}<{{ v }}>{% endmacro %}{{ h.twice(3) }} {{ d.get('k') }} {{ seen('who') }} {{ m(1) }} "
              "{% set x = 5 %}{{ seen('x') }} {% for i in [1, 2] %}{{ h.twice(i) }}{% endfor %} {{ stop() is undefined }}")
    values = dict(h=Helper(), d={"k": "v"}, seen=seen, who="me", stop=stop)
    out = env.from_string(source).render(**values)
    assert out == "6 v me <1> 5 24 True"
    assert out == jinja2.Environment().from_string(source).render(**values)  # Jinja's own context says the same
