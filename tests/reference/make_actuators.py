"""Reference values for actuators and pathways (issue 34), computed with
SymPy 1.14's own ``LinearPathway``, ``LinearSpring``, ``LinearDamper``,
``DuffingSpring``, ``CoulombKineticFriction`` and ``TorqueActuator`` on
joint-based models (``System``):

* ``spring_pendulum``: a rod on a PinJoint about N.z, its tip tied by a
  LinearSpring (equilibrium length l0) and a LinearDamper to a ground point
  off the pivot; the pathway's length and extension velocity too.
* ``duffing``: a block on a PrismaticJoint along N.x, held by a
  DuffingSpring (linear and cubic stiffness, equilibrium length) to a
  ground point at a distance, driven by a ForceActuator of a specified F.
* ``friction_block``: a block sliding on a PrismaticJoint, pulled back by
  CoulombKineticFriction with Stribeck and viscous terms along a pathway to
  a ground point ahead of it, and a LinearSpring.
* ``motor``: two rods on PinJoints, a TorqueActuator of a specified T
  between them (target the second, reaction the first).

* ``bead_cylinder``, ``bead_sphere``: a bead on a cylinder's (a sphere's)
  surface tied to a fixed point of the surface by a LinearSpring along a
  WrappingPathway, by KanesMethod.
* ``obstacles``: a rod's tip tied over a fixed peg to a ground point by a
  LinearSpring along an ObstacleSetPathway.

At seeded states (speeds away from zero, so that the friction's sign is
defined) ``x'`` from ``mass_matrix_full`` and ``forcing_full`` (LU), and
the pathways' length and extension velocity.

    python3 make_actuators.py > actuators.json

Floats are stored as their shortest round-trip text.
"""

import json
import random

import sympy
from sympy import symbols
from sympy.physics.mechanics import (CoulombKineticFriction, DuffingSpring, ForceActuator, KanesMethod,
                                     LinearDamper, LinearPathway, LinearSpring, ObstacleSetPathway, Particle,
                                     PinJoint, Point, PrismaticJoint, ReferenceFrame, RigidBody, System,
                                     TorqueActuator, WrappingCylinder, WrappingPathway, WrappingSphere,
                                     dynamicsymbols, inertia)

DIGITS = 30
rng = random.Random(20261222)


def num(x):
    return float(sympy.N(x, DIGITS))


def result(system, constants, specifieds=None, pathways=(), count=4, positive=False):
    specifieds = specifieds or {}
    q, u = list(system.q), list(system.u)
    points = []
    for _ in range(count):
        low = 0.2 if positive else -1.0
        state = [rng.uniform(low, 1.0) for _ in q] + [rng.choice([-1, 1]) * rng.uniform(0.2, 1.0) for _ in u]
        values = dict(zip(q + u, [sympy.Float(v, DIGITS) for v in state]))
        values.update({k: sympy.Float(v, DIGITS) for k, v in constants.items()})
        values.update({k: sympy.Float(v, DIGITS) for k, v in specifieds.items()})
        m = system.mass_matrix_full.xreplace(values).evalf(DIGITS)
        f = system.forcing_full.xreplace(values).evalf(DIGITS)
        xd = m.LUsolve(f)
        t = dynamicsymbols._t
        rates = {qi.diff(t): values[ui] for qi, ui in zip(q, u)}
        geometry = [[repr(num(p.length.xreplace(values))),
                     repr(num(p.extension_velocity.xreplace(rates).xreplace(values)))] for p in pathways]
        points.append({"state": [repr(v) for v in state], "rhs": [repr(num(v)) for v in xd], "pathways": geometry})
    return {
        "q": [str(s).replace("(t)", "") for s in q],
        "u": [str(s).replace("(t)", "") for s in u],
        "constants": {str(k): v for k, v in constants.items()},
        "specifieds": {str(k).replace("(t)", ""): v for k, v in specifieds.items()},
        "points": points,
    }


def ground_body():
    ground = RigidBody("ground")
    return ground, ground.frame, ground.masscenter


def spring_pendulum():
    m, l, g, k, c, l0, d = symbols("m l g k c l0 d")
    q, u = dynamicsymbols("q u")
    ground, N, O = ground_body()
    rod = RigidBody("rod", mass=m)
    A = rod.frame
    rod.inertia = (inertia(A, 0, m * l**2 / 12, m * l**2 / 12), rod.masscenter)
    pin = PinJoint("pin", ground, rod, coordinates=q, speeds=u, child_point=-l / 2 * A.x, joint_axis=N.z)
    anchor = O.locatenew("anchor", d * N.x + d * N.y)
    tip = rod.masscenter.locatenew("tip", l / 2 * A.x)
    tip.v2pt_theory(rod.masscenter, N, A)
    anchor.set_vel(N, 0)
    path = LinearPathway(anchor, tip)
    system = System.from_newtonian(ground)
    system.add_bodies(rod)
    system.add_joints(pin)
    system.add_actuators(LinearSpring(k, path, l0), LinearDamper(c, path))
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 1.2, l: 0.9, g: 9.81, k: 40.0, c: 1.5, l0: 0.4, d: 0.5}, pathways=[path])


def duffing():
    m, g, k1, k3, l0, d = symbols("m g k1 k3 l0 d")
    F = dynamicsymbols("F")
    q, u = dynamicsymbols("q u")
    ground, N, O = ground_body()
    block = RigidBody("block", mass=m)
    block.inertia = (inertia(block.frame, 1, 1, 1), block.masscenter)
    slider = PrismaticJoint("slider", ground, block, coordinates=q, speeds=u, parent_point=d * N.x, joint_axis=N.x)
    path = LinearPathway(O, block.masscenter)
    system = System.from_newtonian(ground)
    system.add_bodies(block)
    system.add_joints(slider)
    system.add_actuators(DuffingSpring(k1, k3, path, l0), ForceActuator(F, path))
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 0.7, g: 9.81, k1: 12.0, k3: 30.0, l0: 1.5, d: 2.0}, {F: 0.8}, pathways=[path])


def friction_block():
    m, g, mu_k, mu_s, v_s, sigma, f_n, k, d = symbols("m g mu_k mu_s v_s sigma f_n k d")
    q, u = dynamicsymbols("q u")
    ground, N, O = ground_body()
    block = RigidBody("block", mass=m)
    block.inertia = (inertia(block.frame, 1, 1, 1), block.masscenter)
    slider = PrismaticJoint("slider", ground, block, coordinates=q, speeds=u, joint_axis=N.x)
    ahead = O.locatenew("ahead", d * N.x)
    ahead.set_vel(N, 0)
    path = LinearPathway(block.masscenter, ahead)
    friction = CoulombKineticFriction(mu_k, f_n, path, v_s=v_s, sigma=sigma, mu_s=mu_s)
    system = System.from_newtonian(ground)
    system.add_bodies(block)
    system.add_joints(slider)
    system.add_actuators(friction, LinearSpring(k, path))
    system.form_eoms()
    constants = {m: 1.0, g: 9.81, mu_k: 0.3, mu_s: 0.5, v_s: 0.1, sigma: 0.2, f_n: 9.81, k: 5.0, d: 3.0}
    return result(system, constants, pathways=[path])


def motor():
    m, l, g = symbols("m l g")
    T = dynamicsymbols("T")
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    ground, N, O = ground_body()
    rods = []
    for name in ["rod1", "rod2"]:
        rod = RigidBody(name, mass=m)
        rod.inertia = (inertia(rod.frame, 0, m * l**2 / 12, m * l**2 / 12), rod.masscenter)
        rods.append(rod)
    A, B = rods[0].frame, rods[1].frame
    j1 = PinJoint("J1", ground, rods[0], coordinates=q1, speeds=u1, child_point=-l / 2 * A.x, joint_axis=N.z)
    j2 = PinJoint("J2", rods[0], rods[1], coordinates=q2, speeds=u2, parent_point=l / 2 * A.x,
                  child_point=-l / 2 * B.x, joint_axis=A.z)
    system = System.from_newtonian(ground)
    system.add_bodies(*rods)
    system.add_joints(j1, j2)
    system.add_actuators(TorqueActuator(T, A.z, rods[1], rods[0]))
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 1.0, l: 0.8, g: 9.81}, {T: 0.6})


def kane_result(kane, q, u, constants, pathways, count=4, positive=False):
    """As ``result``, for a KanesMethod with ``q`` and ``u``."""
    class Holder:
        pass
    h = Holder()
    h.q, h.u = q, u
    h.mass_matrix_full, h.forcing_full = kane.mass_matrix_full, kane.forcing_full
    return result(h, constants, pathways=pathways, count=count, positive=positive)


def bead(geometry_kind):
    """A bead on a cylinder's (or a sphere's) surface, its coordinates the
    surface's, tied to a fixed point on the surface by a spring along the
    wrapping pathway (the geodesic), with gravity."""
    m, g, k, l0 = symbols("m g k l0")
    r = symbols("r", positive=True)
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    if geometry_kind == "cylinder":
        geometry = WrappingCylinder(r, O, N.z)
        A = O.locatenew("A", r * N.x)
        B = O.locatenew("B", r * sympy.cos(q1) * N.x + r * sympy.sin(q1) * N.y + q2 * N.z)
    else:
        geometry = WrappingSphere(r, O)
        A = O.locatenew("A", r * N.x)
        C = N.orientnew("C", "Body", (q2, q1, 0), "ZYX")
        B = O.locatenew("B", r * C.z)
    A.set_vel(N, 0)
    t = dynamicsymbols._t
    B.set_vel(N, B.pos_from(O).dt(N).xreplace({q1.diff(t): u1, q2.diff(t): u2}))
    path = WrappingPathway(A, B, geometry)
    spring = LinearSpring(k, path, l0)
    loads = spring.to_loads() + [(B, -m * g * N.z)]
    kane = KanesMethod(N, [q1, q2], [u1, u2], kd_eqs=[q1.diff(t) - u1, q2.diff(t) - u2])
    kane.kanes_equations([Particle("bead", B, m)], loads)
    constants = {m: 0.5, g: 9.81, r: 0.4, k: 8.0, l0: 0.1}
    # On the cylinder, angles in (0, 2 pi): SymPy's geodesic there takes the
    # angle from tan(q1) (q1 itself, unwrapped), rudy's the directional one
    # in [0, 2 pi); they agree where q1 is in it.
    return kane_result(kane, [q1, q2], [u1, u2], constants, [path], positive=geometry_kind == "cylinder")


def obstacles():
    """A bob on a pin, a rope from a ground point over a fixed peg to the
    bob: a LinearSpring along an ObstacleSetPathway."""
    m, l, g, k, l0 = symbols("m l g k l0")
    q, u = dynamicsymbols("q u")
    ground, N, O = ground_body()
    rod = RigidBody("rod", mass=m)
    A = rod.frame
    rod.inertia = (inertia(A, 0, m * l**2 / 12, m * l**2 / 12), rod.masscenter)
    pin = PinJoint("pin", ground, rod, coordinates=q, speeds=u, child_point=-l / 2 * A.x, joint_axis=N.z)
    anchor = O.locatenew("anchor", -0.6 * N.x)
    peg = O.locatenew("peg", 0.3 * N.x + 0.5 * N.y)
    anchor.set_vel(N, 0)
    peg.set_vel(N, 0)
    tip = rod.masscenter.locatenew("tip", l / 2 * A.x)
    tip.v2pt_theory(rod.masscenter, N, A)
    path = ObstacleSetPathway(anchor, peg, tip)
    system = System.from_newtonian(ground)
    system.add_bodies(rod)
    system.add_joints(pin)
    system.add_actuators(LinearSpring(k, path, l0))
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 1.0, l: 0.8, g: 9.81, k: 30.0, l0: 0.5}, pathways=[path])


print(json.dumps({
    "provenance": f"tests/reference/make_actuators.py, SymPy {sympy.__version__}",
    "spring_pendulum": spring_pendulum(),
    "duffing": duffing(),
    "friction_block": friction_block(),
    "motor": motor(),
    "bead_cylinder": bead("cylinder"),
    "bead_sphere": bead("sphere"),
    "obstacles": obstacles(),
}, indent=1))
