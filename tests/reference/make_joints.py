"""Reference values for joints (issue 34), computed with SymPy 1.14's own
joints and System, the models written as SymPy's documentation and
test_joint.py write them (bodies with their own frames and mass centers,
the joints orienting and locating them):

* ``pin_chain``: two rods hung from a massless ground by PinJoints, the
  first at an offset of the ground's mass center about N.z, the second off
  the first's far end about an arbitrary axis (A.y + A.z) of the first
  rod's frame, each rod attached at an offset from its own mass center.
* ``cart_pendulum``: a cart on a PrismaticJoint along a slanted axis
  (N.x + N.y), a pendulum on a PinJoint whose parent interframe is a
  vector (aligned interframe, X along C.x + C.z) and whose child interframe
  is the pendulum's frame, about the interframe's X axis.
* ``welded``: a rod on a PinJoint about N.z with a block welded to it at an
  offset (a WeldJoint with a parent interframe given by a vector), the
  block's inertia off the rod's axes.

* ``cylindrical``: a sleeve on a CylindricalJoint along N.x + N.y,
  attached off its mass center.
* ``planar``: a block on a PlanarJoint whose parent interframe is aligned
  with N.z (the plane holds gravity), attached off its mass center.
* ``spherical_body_zxy``, ``spherical_space_123``: a bob on a
  SphericalJoint, body-fixed ZXY and space-fixed 123 rotations, attached
  at l * B.y, its inertia off its axes.

* ``four_bar``: SymPy's four-bar linkage tutorial, its loop closed by two
  holonomic constraints, with gravity; ``tutorial_static_forces`` is the
  tutorial's printed end-point force at q = pi/2 at rest, (0, -98.1).

For each, ``q`` and ``u`` as ``System`` orders them, the constants, and at
seeded states ``x'`` from ``mass_matrix_full`` and ``forcing_full`` (LU).

    python3 make_joints.py > joints.json

Floats are stored as their shortest round-trip text.
"""

import json
import random

import sympy
from sympy import symbols
from sympy.physics.mechanics import (CylindricalJoint, PinJoint, PlanarJoint, PrismaticJoint, RigidBody,
                                     SphericalJoint, System, WeldJoint, dynamicsymbols, inertia)

DIGITS = 30
rng = random.Random(20261222)


def num(x):
    return float(sympy.N(x, DIGITS))


def points(system, constants, count=4):
    q, u = list(system.q), list(system.u)
    out = []
    for _ in range(count):
        state = [rng.uniform(-1.0, 1.0) for _ in q + u]
        values = dict(zip(q + u, [sympy.Float(v, DIGITS) for v in state]))
        values.update({k: sympy.Float(v, DIGITS) for k, v in constants.items()})
        m = system.mass_matrix_full.xreplace(values).evalf(DIGITS)
        f = system.forcing_full.xreplace(values).evalf(DIGITS)
        xd = m.LUsolve(f)
        out.append({"state": [repr(v) for v in state], "rhs": [repr(num(v)) for v in xd]})
    return out


def result(system, constants):
    return {
        "q": [str(s).replace("(t)", "") for s in system.q],
        "u": [str(s).replace("(t)", "") for s in system.u],
        "constants": {str(k): v for k, v in constants.items()},
        "points": points(system, constants),
    }


def pin_chain():
    m1, m2, l1, l2, g, d = symbols("m1 m2 l1 l2 g d")
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    ground = RigidBody("ground")
    N = ground.frame
    rod1 = RigidBody("rod1", mass=m1)
    rod1.inertia = (inertia(rod1.frame, 0, m1 * l1**2 / 12, m1 * l1**2 / 12), rod1.masscenter)
    rod2 = RigidBody("rod2", mass=m2)
    rod2.inertia = (inertia(rod2.frame, m2 * l2**2 / 24, m2 * l2**2 / 12, m2 * l2**2 / 10), rod2.masscenter)
    A, B = rod1.frame, rod2.frame
    j1 = PinJoint("J1", ground, rod1, coordinates=q1, speeds=u1, parent_point=d * N.x,
                  child_point=-l1 / 2 * A.x, joint_axis=N.z)
    j2 = PinJoint("J2", rod1, rod2, coordinates=q2, speeds=u2, parent_point=l1 / 2 * A.x + d * A.y,
                  child_point=-l2 / 2 * B.x, joint_axis=A.y + A.z)
    system = System.from_newtonian(ground)
    system.add_bodies(rod1, rod2)
    system.add_joints(j1, j2)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m1: 1.3, m2: 0.7, l1: 0.9, l2: 0.6, g: 9.81, d: 0.15})


def cart_pendulum():
    mc, mp, l, g = symbols("mc mp l g")
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    ground = RigidBody("ground")
    N = ground.frame
    cart = RigidBody("cart", mass=mc)
    cart.inertia = (inertia(cart.frame, 1, 1, 1), cart.masscenter)
    pend = RigidBody("pend", mass=mp)
    pend.inertia = (inertia(pend.frame, mp * l**2 / 12, mp * l**2 / 6, mp * l**2 / 12), pend.masscenter)
    C, P = cart.frame, pend.frame
    slider = PrismaticJoint("slider", ground, cart, coordinates=q1, speeds=u1, joint_axis=N.x + N.y)
    pin = PinJoint("pin", cart, pend, coordinates=q2, speeds=u2, parent_interframe=C.x + C.z,
                   child_point=l / 2 * P.y)
    system = System.from_newtonian(ground)
    system.add_bodies(cart, pend)
    system.add_joints(slider, pin)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {mc: 2.0, mp: 0.5, l: 0.8, g: 9.81})


def welded():
    m, mb, l, g, a = symbols("m mb l g a")
    q, u = dynamicsymbols("q u")
    ground = RigidBody("ground")
    N = ground.frame
    rod = RigidBody("rod", mass=m)
    rod.inertia = (inertia(rod.frame, 0, m * l**2 / 12, m * l**2 / 12), rod.masscenter)
    block = RigidBody("block", mass=mb)
    block.inertia = (inertia(block.frame, 0.02, 0.03, 0.04, 0.005, 0, 0.01), block.masscenter)
    pin = PinJoint("pin", ground, rod, coordinates=q, speeds=u, child_point=-l / 2 * rod.frame.x,
                   joint_axis=N.z)
    weld = WeldJoint("weld", rod, block, parent_point=l / 2 * rod.frame.x + a * rod.frame.y,
                     parent_interframe=rod.frame.x + rod.frame.z, child_point=a * block.frame.z)
    system = System.from_newtonian(ground)
    system.add_bodies(rod, block)
    system.add_joints(pin, weld)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 1.1, mb: 0.4, l: 0.7, g: 9.81, a: 0.05})


def cylindrical():
    m, g, a = symbols("m g a")
    q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
    ground = RigidBody("ground")
    N = ground.frame
    sleeve = RigidBody("sleeve", mass=m)
    S = sleeve.frame
    sleeve.inertia = (inertia(S, 0.03, 0.05, 0.07, 0.01, 0, 0), sleeve.masscenter)
    joint = CylindricalJoint("rail", ground, sleeve, rotation_coordinate=q1, translation_coordinate=q2,
                             rotation_speed=u1, translation_speed=u2, joint_axis=N.x + N.y,
                             child_point=a * S.y + a * S.z)
    system = System.from_newtonian(ground)
    system.add_bodies(sleeve)
    system.add_joints(joint)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 0.8, g: 9.81, a: 0.2})


def planar():
    m, g, a = symbols("m g a")
    q1, q2, q3, u1, u2, u3 = dynamicsymbols("q1 q2 q3 u1 u2 u3")
    ground = RigidBody("ground")
    N = ground.frame
    block = RigidBody("block", mass=m)
    K = block.frame
    block.inertia = (inertia(K, 0.04, 0.06, 0.05), block.masscenter)
    joint = PlanarJoint("plane", ground, block, rotation_coordinate=q1, planar_coordinates=[q2, q3],
                        rotation_speed=u1, planar_speeds=[u2, u3], parent_interframe=N.z, child_point=a * K.y)
    system = System.from_newtonian(ground)
    system.add_bodies(block)
    system.add_joints(joint)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 1.5, g: 9.81, a: 0.3})


def spherical(rot_type, rot_order):
    m, g, l = symbols("m g l")
    q1, q2, q3, u1, u2, u3 = dynamicsymbols("q1 q2 q3 u1 u2 u3")
    ground = RigidBody("ground")
    N = ground.frame
    bob = RigidBody("bob", mass=m)
    B = bob.frame
    bob.inertia = (inertia(B, 0.02, 0.03, 0.04, 0.002, 0.001, 0.003), bob.masscenter)
    joint = SphericalJoint("ball", ground, bob, coordinates=[q1, q2, q3], speeds=[u1, u2, u3],
                           child_point=l * B.y, rot_type=rot_type, rot_order=rot_order)
    system = System.from_newtonian(ground)
    system.add_bodies(bob)
    system.add_joints(joint)
    system.apply_uniform_gravity(-g * N.y)
    system.form_eoms()
    return result(system, {m: 0.9, g: 9.81, l: 0.6})


def four_bar():
    """SymPy's four-bar linkage tutorial (doc/src/tutorials/physics/mechanics/
    four_bar_linkage_example.rst) as written there, with its gravity; the
    states on the loop's constraints (q2, q3 by nsolve from pi/2, u2, u3
    from the constraints' time derivatives)."""
    from sympy import Matrix, nsolve, pi
    from sympy.physics.mechanics import Inertia, Point, ReferenceFrame
    q1, q2, q3, u1, u2, u3 = dynamicsymbols('q1:4, u1:4')
    l1, l2, l3, l4, rho, g = symbols('l1:5, rho, g')
    N = ReferenceFrame('N')
    mass_centers = [Point(f'mc{i}') for i in range(1, 5)]
    inertias = [Inertia.from_inertia_scalars(P, N, 0, 0, rho * l**3 / 12)
                for P, l in zip(mass_centers, (l1, l2, l3, l4))]
    link1 = RigidBody('Link1', frame=N, mass=rho * l1, masscenter=mass_centers[0], inertia=inertias[0])
    link2 = RigidBody('Link2', mass=rho * l2, masscenter=mass_centers[1], inertia=inertias[1])
    link3 = RigidBody('Link3', mass=rho * l3, masscenter=mass_centers[2], inertia=inertias[2])
    link4 = RigidBody('Link4', mass=rho * l4, masscenter=mass_centers[3], inertia=inertias[3])
    system = System.from_newtonian(link1)
    joint1 = PinJoint('J1', link1, link2, coordinates=q1, speeds=u1, parent_point=l1 / 2 * link1.x,
                      child_point=-l2 / 2 * link2.x, joint_axis=link1.z)
    joint2 = PinJoint('J2', link2, link3, coordinates=q2, speeds=u2, parent_point=l2 / 2 * link2.x,
                      child_point=-l3 / 2 * link3.x, joint_axis=link2.z)
    joint3 = PinJoint('J3', link3, link4, coordinates=q3, speeds=u3, parent_point=l3 / 2 * link3.x,
                      child_point=-l4 / 2 * link4.x, joint_axis=link3.z)
    system.add_joints(joint1, joint2, joint3)
    start_point = link1.masscenter.locatenew('start_point', -l1 / 2 * link1.x)
    end_point = link4.masscenter.locatenew('end_point', l4 / 2 * link4.x)
    loop = end_point.pos_from(start_point)
    system.add_holonomic_constraints(loop.dot(link1.x), loop.dot(link1.y))
    system.q_ind = [q1]
    system.u_ind = [u1]
    system.q_dep = [q2, q3]
    system.u_dep = [u2, u3]
    system.apply_uniform_gravity(-g * N.y)
    system.validate_system()
    system.form_eoms()
    constants = {l1: 2.0, l2: 1.0, l3: 2.0, l4: 1.0, rho: 5.0, g: 9.81}
    t = dynamicsymbols._t
    fh = Matrix([loop.dot(link1.x), loop.dot(link1.y)]).xreplace(constants)
    fhd = fh.diff(t).xreplace({q1.diff(t): u1, q2.diff(t): u2, q3.diff(t): u3})
    points = []
    for _ in range(4):
        a, w = rng.uniform(1.3, 1.8), rng.uniform(-1.0, 1.0)
        qd = nsolve(fh.xreplace({q1: a}), [q2, q3], [float(pi / 2), float(pi / 2)], prec=DIGITS)
        qs = {q1: sympy.Float(a, DIGITS), q2: qd[0], q3: qd[1]}
        ud = sympy.solve(fhd.xreplace(qs).xreplace({u1: sympy.Float(w, DIGITS)}), [u2, u3])
        values = dict(qs)
        values.update({u1: sympy.Float(w, DIGITS), u2: ud[u2], u3: ud[u3]})
        values.update({k: sympy.Float(v, DIGITS) for k, v in constants.items()})
        m = system.mass_matrix_full.xreplace(values).evalf(DIGITS)
        f = system.forcing_full.xreplace(values).evalf(DIGITS)
        xd = m.LUsolve(f)
        state = [values[s_] for s_ in (q1, q2, q3, u1, u2, u3)]
        points.append({"state": [repr(num(v)) for v in state], "rhs": [repr(num(v)) for v in xd]})
    return {
        "q": [str(s_).replace("(t)", "") for s_ in system.q],
        "u": [str(s_).replace("(t)", "") for s_ in system.u],
        "constants": {str(k): v for k, v in constants.items()},
        "points": points,
        "tutorial_static_forces": [0.0, -98.1],
    }


print(json.dumps({
    "provenance": f"tests/reference/make_joints.py, SymPy {sympy.__version__}",
    "pin_chain": pin_chain(),
    "cart_pendulum": cart_pendulum(),
    "welded": welded(),
    "cylindrical": cylindrical(),
    "planar": planar(),
    "spherical_body_zxy": spherical("BODY", "ZXY"),
    "spherical_space_123": spherical("SPACE", 123),
    "four_bar": four_bar(),
}, indent=1))
