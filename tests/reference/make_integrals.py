#!/usr/bin/env python
"""SymPy 1.14's definite integrals of the integrands mass distributions give,
the reference for ``dyn-symbolic/tests/integrals.rs``.

Run with a Python that has ``sympy==1.14.0``::

    python3 -m venv target/venv-sympy
    target/venv-sympy/bin/pip install sympy==1.14.0
    target/venv-sympy/bin/python tests/reference/make_integrals.py

It writes ``integrals.json`` next to this script: for each case the
integrand and limits (innermost first) in rudy's syntax (``^`` for powers),
the values of the other symbols, SymPy's closed form (``integrate``, as
``sstr`` prints it) and its value at those values (``evalf(30)``, stored as
the ``repr`` of the nearest float).  ``closed_form`` is null where SymPy
finds none (or one that is not real at the values); the value is then
mpmath's iterated ``quad`` at 30 digits.
"""

import json
import os

import sympy as sm
from importlib.metadata import version

x, y, z, t, r, p, l = sm.symbols('x y z t r p l', real=True)
a, b, c, R, L = sm.symbols('a b c R L', positive=True)

values = {a: 1.3, b: 0.7, c: 1.9, R: 1.1, L: 2.3}

# (name, integrand, limits innermost first)
cases = [
    ('x sin x', x * sm.sin(x), [(x, 0, a)]),
    ('x^3 cos(2x + 1)', x**3 * sm.cos(2 * x + 1), [(x, 0, a)]),
    ('sin^3 cos^2', sm.sin(t)**3 * sm.cos(t)**2, [(t, 0, a)]),
    ('t sin 2t cos 3t', t * sm.sin(2 * t) * sm.cos(3 * t), [(t, 0, sm.pi)]),
    ('sin^4 of a shifted argument', sm.sin(b * t + c)**4, [(t, 0, a)]),
    ('half disc', sm.sqrt(1 - x**2), [(x, -1, 1)]),
    ('x^2 sqrt(4 - x^2)', x**2 * sm.sqrt(4 - x**2), [(x, 0, 2)]),
    ('x sqrt(2x - x^2)', x * sm.sqrt(2 * x - x**2), [(x, 0, 2)]),
    ('x / sqrt(1 - x^2)', x / sm.sqrt(1 - x**2), [(x, 0, sm.Rational(1, 2))]),
    ('(R^2 - x^2)^(3/2)', (R**2 - x**2)**sm.Rational(3, 2), [(x, 0, R / 2)]),
    ('x acos(1 - x)', x * sm.acos(1 - x), [(x, 0, 2)]),
    ('x^2 asin x', x**2 * sm.asin(x), [(x, 0, 1)]),
    ('x atan x', x * sm.atan(x), [(x, 0, 1)]),
    ('1 / (x + 1)', 1 / (x + 1), [(x, 0, 1)]),
    ('x^2 / (2x + 3)^2', x**2 / (2 * x + 3)**2, [(x, 0, 1)]),
    ('1 / (a x + b)', 1 / (a * x + b), [(x, 0, 1)]),
    ('sqrt x', sm.sqrt(x), [(x, 0, 4)]),
    ('x / sqrt(x + 1)', x / sm.sqrt(x + 1), [(x, 0, 3)]),
    ('cut cylinder surface, x', R * x, [(t, sm.acos(1 - x), 2 * sm.pi - sm.acos(1 - x)), (x, 0, 2)]),
    ('cut cylinder surface, y', R**2 * sm.cos(t), [(t, sm.acos(1 - x), 2 * sm.pi - sm.acos(1 - x)), (x, 0, 2)]),
    ('cut cylinder solid, volume', sm.Integer(1),
     [(z, -sm.sqrt(1 - y**2), sm.sqrt(1 - y**2)), (y, -1, 1 - x), (x, 0, 2)]),
    ('cut cylinder solid, x', x,
     [(z, -sm.sqrt(1 - y**2), sm.sqrt(1 - y**2)), (y, -1, 1 - x), (x, 0, 2)]),
    ('cut cylinder solid, y', y,
     [(z, -sm.sqrt(1 - y**2), sm.sqrt(1 - y**2)), (y, -1, 1 - x), (x, 0, 2)]),
    ('triangle, polar moment', x**2 + y**2, [(x, 0, b * (1 - y / c)), (y, 0, c)]),
    ('helix, l sin', l * sm.sin(2 * sm.pi * l / L), [(l, 0, L)]),
    ('ball, r^4 sin^3', r**4 * sm.sin(p)**3, [(r, 0, R), (p, 0, sm.pi), (t, 0, 2 * sm.pi)]),
    ('cone', r * (x**2 + r**2), [(r, 0, R * x / L), (x, 0, L)]),
    ('no closed form: exp(-x^2)', sm.exp(-x**2), [(x, 0, 1)]),
]


def rudy(e):
    return sm.sstr(e).replace('**', '^').replace('log', 'ln')


out = {'sympy': version('sympy'), 'values': {str(k): repr(v) for k, v in values.items()}, 'cases': []}
def closed_form(f, limits):
    """SymPy's closed form, or None: plain ``integrate``, then with
    ``meijerg=True`` (as the seed's exercise 5.1 does), kept only if it has
    no unevaluated integral and is real at ``values``."""
    for options in ({}, {'meijerg': True}):
        try:
            e = sm.integrate(f, *limits, **options)
        except Exception:
            continue
        if e.has(sm.Integral) or e.has(sm.erf):
            continue
        v = complex(e.subs(values).evalf(30))
        if abs(v.imag) < 1e-25:
            return e, v.real
    return None, float(nested_quad(f, limits))


def nested_quad(f, limits):
    """mpmath's tanh-sinh quadrature, iterated from the outermost variable
    in, at 30 digits."""
    import mpmath
    mpmath.mp.dps = 30
    f = f.subs(values)
    limits = [(v, sm.sympify(lo).subs(values), sm.sympify(hi).subs(values)) for v, lo, hi in limits]
    variables = [v for v, _, _ in limits]

    def level(k, bound):
        v, lo, hi = limits[k]
        lo_f = sm.lambdify(variables[k + 1:], lo, 'mpmath')
        hi_f = sm.lambdify(variables[k + 1:], hi, 'mpmath')
        outer = [bound[str(w)] for w in variables[k + 1:]]
        if k == 0:
            g = sm.lambdify(variables, f, 'mpmath')
            inner = lambda s: g(s, *outer)
        else:
            inner = lambda s: level(k - 1, {**bound, str(v): s})
        return mpmath.quad(inner, [lo_f(*outer), hi_f(*outer)])

    return mpmath.re(level(len(limits) - 1, {}))


for name, f, limits in cases:
    closed, value = closed_form(f, limits)
    exact = closed is not None
    out['cases'].append({
        'name': name,
        'integrand': rudy(f),
        'limits': [[rudy(v), rudy(lo), rudy(hi)] for v, lo, hi in limits],
        'closed_form': rudy(sm.simplify(closed)) if exact else None,
        'value': repr(float(value)),
        'how': 'integrate' if exact else 'mpmath.quad',
    })
    print(name, '->', out['cases'][-1]['closed_form'], out['cases'][-1]['value'])

with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'integrals.json'), 'w') as fh:
    json.dump(out, fh, indent=1)
    fh.write('\n')
