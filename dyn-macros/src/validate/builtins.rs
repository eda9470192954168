//! The model language's builtins, each declared once (egg's
//! `define_language!` habit): a [`Builtin`] is what it is called on, its
//! name, the argument counts it accepts with the usage text shown when the
//! count is wrong, and the function that runs it. Dispatch, argument
//! checking, usage messages and "did you mean" hints all read [`BUILTINS`].

use super::{shapes, Interp, Reported, Value, R};
use crate::mech::{rotation_axes, Body, BodyKind, FrameId, Load, Orientation, PointId, Vector};
use crate::sym::{Func, Id};
use proc_macro2::TokenStream;
use quote::ToTokens;
use syn::Expr;

/// What a builtin is called on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum On {
    /// `ReferenceFrame::newtonian()`, `Particle::new(..)`.
    Constructor,
    /// `sin(x)`, `load(P, F)`.
    Function,
    Frame,
    Point,
    Vector,
    Scalar,
    Dyadic,
    /// A list built in the model (`Vec::new()`, `[x; n]`, `[a, b]`).
    Array,
}

impl On {
    fn what(self) -> &'static str {
        match self {
            On::Constructor => "constructor",
            On::Function => "function",
            On::Frame => "a frame",
            On::Point => "a point",
            On::Vector => "a vector",
            On::Scalar => "a scalar",
            On::Dyadic => "a dyadic",
            On::Array => "an array",
        }
    }
}

/// One call of a builtin: the whole call (for errors that span it), its
/// name, the receiver of a method, and the evaluated arguments.
pub struct Call<'a> {
    pub at: TokenStream,
    pub name: &'a str,
    pub receiver: Value,
    pub args: Vec<(Expr, Value)>,
}

pub struct Builtin {
    pub on: On,
    pub name: &'static str,
    /// The argument counts accepted, checked before `run`; empty when `run`
    /// checks them itself (an optional leading name, flattened angles).
    pub arity: &'static [usize],
    pub usage: &'static str,
    pub run: fn(&mut Interp, &Call) -> R<Value>,
}

const fn b(
    on: On,
    name: &'static str,
    arity: &'static [usize],
    usage: &'static str,
    run: fn(&mut Interp, &Call) -> R<Value>,
) -> Builtin {
    Builtin { on, name, arity, usage, run }
}

const NONE: &str = "no arguments";
const ONE: &str = "one argument";
const A_FRAME: &str = "one argument (a frame)";
const A_VECTOR: &str = "one argument (a vector)";

/// Every builtin. Within each kind of receiver the order is the order of
/// the "did you mean" candidates (the first of equally close names wins).
pub static BUILTINS: &[Builtin] = &[
    b(On::Constructor, "ReferenceFrame::newtonian", &[0], NONE, newtonian),
    b(On::Constructor, "ReferenceFrame::new", &[0], NONE, new_frame),
    b(On::Constructor, "Point::new", &[0], NONE, new_point),
    b(On::Constructor, "Point::fixed_in", &[1], A_FRAME, fixed_point),
    b(On::Constructor, "Vec::new", &[0], NONE, new_list),
    b(On::Constructor, "Particle::new", &[], "(point, mass), optionally after a name", body),
    b(On::Constructor, "RigidBody::new", &[], "(mass center, frame, mass, inertia), optionally after a name", body),
    b(On::Constructor, "RigidBody::from_curve", &[], shapes::SHAPE_USAGE, shapes::unevaluated),
    b(On::Constructor, "RigidBody::from_surface", &[], shapes::SHAPE_USAGE, shapes::unevaluated),
    b(On::Constructor, "RigidBody::from_solid", &[], shapes::SHAPE_USAGE, shapes::unevaluated),
    b(On::Constructor, "Rotor::new", &[4], "(center, frame, spin inertia, spin axis)", rotor),
    b(On::Function, "sin", &[1], ONE, math),
    b(On::Function, "cos", &[1], ONE, math),
    b(On::Function, "tan", &[1], ONE, math),
    b(On::Function, "asin", &[1], ONE, math),
    b(On::Function, "acos", &[1], ONE, math),
    b(On::Function, "atan", &[1], ONE, math),
    b(On::Function, "atan2", &[2], "two arguments (y, x)", atan2),
    b(On::Function, "exp", &[1], ONE, math),
    b(On::Function, "ln", &[1], ONE, math),
    b(On::Function, "sqrt", &[1], ONE, math),
    b(On::Function, "abs", &[1], ONE, math),
    b(On::Function, "sign", &[1], ONE, math),
    b(On::Function, "heaviside", &[1], ONE, math),
    b(On::Function, "dot", &[2], "two arguments", vector_function),
    b(On::Function, "cross", &[2], "two arguments", vector_function),
    b(On::Function, "magnitude", &[1], "one argument (a vector)", vector_function),
    b(On::Function, "normalize", &[1], "one argument (a vector)", vector_function),
    b(On::Function, "express", &[2], "two arguments", vector_function),
    b(On::Function, "inertia", &[4, 7], "(frame, ixx, iyy, izz) or (frame, ixx, iyy, izz, ixy, iyz, izx)", inertia),
    b(On::Function, "inertia_of_point_mass", &[3], "(mass, position, frame)", inertia_of_point_mass),
    b(On::Function, "load", &[2], "(point, force) or (frame, torque)", load),
    b(On::Function, "gravity", &[1], "one argument (the gravitational acceleration vector)", gravity),
    b(On::Function, "thrust", &[2], "(point, velocity of the ejected material relative to the body)", thrust),
    b(On::Function, "kinetic_energy", &[1], "one argument (the frame of the velocities)", kinetic_energy),
    b(
        On::Function,
        "potential_energy",
        &[1],
        "one argument (the point the heights are measured from)",
        potential_energy,
    ),
    b(On::Function, "signum", &[1], ONE, math),
    b(
        On::Function,
        "lagrangian",
        &[1],
        "one argument (the Lagrangian: `kinetic_energy(N) - potential_energy(O)`)",
        lagrangian,
    ),
    b(On::Function, "multipliers", &[0], NONE, multipliers),
    b(On::Frame, "x", &[0], NONE, basis),
    b(On::Frame, "y", &[0], NONE, basis),
    b(On::Frame, "z", &[0], NONE, basis),
    b(On::Frame, "orientnew_axis", &[], "an angle and an axis vector", orientnew),
    b(On::Frame, "orientnew_body", &[], "three angles and a rotation order such as \"xyz\"", orientnew),
    b(On::Frame, "orientnew_body_fixed", &[], "three angles and a rotation order such as \"xyz\"", orientnew),
    b(On::Frame, "orientnew_space", &[], "three angles and a rotation order such as \"xyz\"", orientnew),
    b(On::Frame, "orientnew_space_fixed", &[], "three angles and a rotation order such as \"xyz\"", orientnew),
    b(On::Frame, "orientnew_quaternion", &[], "four quaternion components (q0 scalar first)", orientnew),
    b(On::Frame, "orientnew_dcm", &[], DCM, orientnew),
    b(On::Frame, "orientnew_explicit", &[], DCM, orientnew),
    b(On::Frame, "orient_axis", &[], "the parent frame, an angle and an axis vector", orient),
    b(On::Frame, "orient_body_fixed", &[], "the parent frame, three angles and a rotation order", orient),
    b(On::Frame, "orient_space_fixed", &[], "the parent frame, three angles and a rotation order", orient),
    b(On::Frame, "orient_quaternion", &[], "the parent frame and four quaternion components", orient),
    b(On::Frame, "orient_explicit", &[], "the parent frame and a 3x3 array", orient),
    b(On::Frame, "set_ang_vel", &[2], "(frame, angular velocity)", set_ang_vel),
    b(On::Frame, "ang_vel_in", &[1], A_FRAME, ang_vel_in),
    b(On::Frame, "ang_acc_in", &[1], A_FRAME, ang_acc_in),
    b(On::Point, "locatenew", &[1], "one argument (the position vector)", locatenew),
    b(On::Point, "set_pos", &[2], "(point, position vector)", set_pos),
    b(On::Point, "pos_from", &[1], "one argument (a point)", pos_from),
    b(On::Point, "set_vel", &[2], "(frame, velocity)", set_vel),
    b(On::Point, "vel", &[1], A_FRAME, vel),
    b(On::Point, "v2pt_theory", &[3], THEORY, theory),
    b(On::Point, "v1pt_theory", &[3], THEORY, theory),
    b(On::Point, "acc", &[1], A_FRAME, acc),
    b(On::Point, "a2pt_theory", &[3], THEORY, acc_theory),
    b(On::Point, "a1pt_theory", &[3], THEORY, acc_theory),
    b(On::Vector, "dot", &[1], A_VECTOR, vector_method),
    b(On::Vector, "cross", &[1], A_VECTOR, vector_method),
    b(On::Vector, "magnitude", &[0], NONE, vector_method),
    b(On::Vector, "normalize", &[0], NONE, vector_method),
    b(On::Vector, "express", &[1], A_FRAME, vector_method),
    b(On::Vector, "dt", &[1], A_FRAME, vector_method),
    b(On::Scalar, "sin", &[0], NONE, math),
    b(On::Scalar, "cos", &[0], NONE, math),
    b(On::Scalar, "tan", &[0], NONE, math),
    b(On::Scalar, "asin", &[0], NONE, math),
    b(On::Scalar, "acos", &[0], NONE, math),
    b(On::Scalar, "atan", &[0], NONE, math),
    b(On::Scalar, "atan2", &[1], "one argument (x, as in `y.atan2(x)`)", atan2),
    b(On::Scalar, "exp", &[0], NONE, math),
    b(On::Scalar, "ln", &[0], NONE, math),
    b(On::Scalar, "sqrt", &[0], NONE, math),
    b(On::Scalar, "abs", &[0], NONE, math),
    b(On::Scalar, "sign", &[0], NONE, math),
    b(On::Scalar, "heaviside", &[0], NONE, math),
    b(On::Scalar, "signum", &[0], NONE, math),
    b(On::Scalar, "powi", &[1], "one argument (the exponent)", power),
    b(On::Scalar, "powf", &[1], "one argument (the exponent)", power),
    b(On::Scalar, "dt", &[0], NONE, scalar_dt),
    b(On::Dyadic, "dot", &[1], A_VECTOR, dyadic_dot),
    // `push` changes its array's binding: `Interp::push` runs it before
    // dispatch; the entry gives its usage and hints.
    b(On::Array, "push", &[1], "one value to append", new_list),
    b(On::Array, "len", &[0], NONE, len),
];

const DCM: &str = "one 3x3 array `[[..], [..], [..]]` (parent components from child components)";
const THEORY: &str = "(other point, frame of the velocity, frame the points are fixed in)";

/// The builtin `name` on `on`.
pub fn find(on: On, name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.on == on && b.name == name)
}

/// Whether some value has a method `name` (a receiver that failed
/// still tells a misspelt method).
pub fn is_method(name: &str) -> bool {
    BUILTINS.iter().any(|b| !matches!(b.on, On::Constructor | On::Function) && b.name == name)
}

/// `; did you mean `x`?` for the method of any value closest to `name`.
pub fn method_hint(name: &str) -> String {
    let known: Vec<&str> =
        BUILTINS.iter().filter(|b| !matches!(b.on, On::Constructor | On::Function)).map(|b| b.name).collect();
    suggest(name, &known)
}

/// `; did you mean `x`?` for the builtin on `on` closest to `name`, or
/// nothing.
pub fn hint(on: On, name: &str) -> String {
    let known: Vec<&str> = BUILTINS.iter().filter(|b| b.on == on).map(|b| b.name).collect();
    suggest(name, &known)
}

/// The closest known name, for "did you mean" hints.
fn closest<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1];
            for (j, cb) in b.iter().enumerate() {
                let sub = prev[j] + usize::from(ca != *cb);
                cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
            }
            prev = cur;
        }
        prev[b.len()]
    }
    known
        .iter()
        .map(|k| (distance(name, k), *k))
        .filter(|(d, k)| *d <= (k.len().max(name.len()) / 2).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

pub fn suggest(name: &str, known: &[&str]) -> String {
    match closest(name, known) {
        Some(k) => format!("; did you mean `{k}`?"),
        None => String::new(),
    }
}

impl Interp {
    /// Runs builtin `name` on `on`, or reports that there is none (with the
    /// closest name) at `name_at`.
    pub(super) fn builtin(&mut self, on: On, name_at: impl ToTokens, call: Call) -> R<Value> {
        let Some(builtin) = find(on, call.name) else {
            let name = call.name;
            let message = match on {
                On::Constructor => format!("unknown constructor `{name}`{}", hint(on, name)),
                On::Function => format!("unknown function `{name}`{}", hint(on, name)),
                On::Dyadic if hint(on, name).is_empty() => format!("a dyadic has no method `{name}`; it has `dot`"),
                // SymPy's `q.diff()` is the time derivative.
                On::Scalar if name == "diff" => {
                    "a scalar has no method `diff`: its time derivative (SymPy's `q.diff()`) is `q.dt()`".to_string()
                }
                On::Vector if name == "diff" => {
                    "a vector has no method `diff`: its time derivative in a frame (SymPy's `v.diff(t, N)`) is `v.dt(N)`"
                        .to_string()
                }
                _ => format!("{} has no method `{name}`{}", on.what(), hint(on, name)),
            };
            return Err(self.err(name_at, message));
        };
        if !builtin.arity.is_empty() {
            self.arity(&call.at, call.name, &call.args, builtin.arity, builtin.usage)?;
        }
        (builtin.run)(self, &call)
    }

    /// The usage of the builtin `name` on `on` (for arity checks inside a
    /// builtin's `run`).
    fn usage(on: On, name: &str) -> &'static str {
        find(on, name).map_or("its arguments", |b| b.usage)
    }
}

// ----- constructors -----

fn newtonian(it: &mut Interp, c: &Call) -> R<Value> {
    let name = it.fresh_name("frame");
    let f = it.m.new_frame(&name);
    if it.m.newtonian.is_some() {
        return Err(it.err(&c.at, "a model has one Newtonian frame, and it is already declared"));
    }
    it.m.newtonian = Some(f);
    Ok(Value::Frame(f))
}

fn new_frame(it: &mut Interp, _: &Call) -> R<Value> {
    let name = it.fresh_name("frame");
    Ok(Value::Frame(it.m.new_frame(&name)))
}

fn new_list(_: &mut Interp, _: &Call) -> R<Value> {
    Ok(Value::Array(Vec::new()))
}

fn len(_: &mut Interp, c: &Call) -> R<Value> {
    match &c.receiver {
        Value::Array(items) => Ok(Value::Int(items.len() as i64)),
        _ => Err(Reported),
    }
}

fn new_point(it: &mut Interp, _: &Call) -> R<Value> {
    let name = it.fresh_name("point");
    Ok(Value::Point(it.m.new_point(&name)))
}

fn fixed_point(it: &mut Interp, c: &Call) -> R<Value> {
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let name = it.fresh_name("point");
    let p = it.m.new_point(&name);
    let r = it.m.set_vel(p, f, Vector::zero());
    it.mech(&c.at, r)?;
    Ok(Value::Point(p))
}

/// `Particle::new([name,] point, mass)`, `RigidBody::new([name,] point,
/// frame, mass, inertia)` (the inertia about the mass center, or `(inertia,
/// about)` about another point).
fn body(it: &mut Interp, c: &Call) -> R<Value> {
    let mut args = c.args.clone();
    let label = match args.first() {
        Some((_, Value::Str(s))) => {
            let s = s.clone();
            args.remove(0);
            Some(s)
        }
        _ => None,
    };
    let rigid = c.name == "RigidBody::new";
    it.arity(&c.at, c.name, &args, if rigid { &[4] } else { &[2] }, Interp::usage(On::Constructor, c.name))?;
    let point = it.point(&args[0].0, args[0].1.clone())?;
    let mass_at = if rigid { 2 } else { 1 };
    let mass = it.scalar(&args[mass_at].0, args[mass_at].1.clone())?;
    let label = match label.or_else(|| it.hint.take()) {
        Some(l) => format!("body `{l}`"),
        None => format!("the {} at `{}`", if rigid { "rigid body" } else { "particle" }, it.m.point_name(point)),
    };
    // A massless body is legal (a gyrostat's rotor has inertia and no
    // mass, as SymPy accepts): only a singular mass matrix is an error, and
    // the plan names the massless bodies then.
    let kind = if rigid {
        let frame = it.frame(&args[1].0, args[1].1.clone())?;
        let (ie, iv) = args[3].clone();
        let inertia = match iv {
            Value::Dyadic(d) => d,
            Value::Tuple(items) if items.len() == 2 => {
                // (inertia about `about`, about): shift to the mass center.
                let d = match &items[0] {
                    Value::Dyadic(d) => d.clone(),
                    other => {
                        return Err(
                            it.err(&ie, format!("expected `(inertia(...), point)`, found {} first", other.kind()))
                        )
                    }
                };
                let about = it.point(&ie, items[1].clone())?;
                if about == point {
                    d
                } else {
                    let r = it.m.pos_from(point, about);
                    let r = it.mech(&ie, r)?;
                    let ipm = it.m.inertia_of_point_mass(mass, &r, frame);
                    let ipm = it.mech(&ie, ipm)?;
                    let neg = it.m.dscale(&ipm, it.m.arena.minus_one);
                    it.m.dadd(&d, &neg)
                }
            }
            Value::Poison => return Err(Reported),
            other => {
                return Err(it.err(
                    &ie,
                    format!(
                        "{label} has no inertia: expected `inertia(frame, ixx, iyy, izz, ..)`, found {}",
                        other.kind()
                    ),
                ))
            }
        };
        BodyKind::Rigid { frame, inertia }
    } else {
        BodyKind::Particle
    };
    let origin = it.origin(&c.at);
    let id = it.m.add_body(Body { name: label, point, mass, kind, origin });
    Ok(Value::Body(id))
}

/// `Rotor::new(center, frame, J, axis)`: a gyrostat's rotor, a massless
/// rigid body spinning in `frame` with inertia `J` about `axis` through
/// `center` and none across it (Kane and Levinson's gyrostat: its carrier's
/// inertia holds the rest). Its generalized inertia forces are the
/// gyrostat's internal ones, `-J {w_r . [q'' g + q' (w x g)] + C_r (w . g)' + q'')}`.
fn rotor(it: &mut Interp, c: &Call) -> R<Value> {
    let point = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let frame = it.frame(&c.args[1].0, c.args[1].1.clone())?;
    let j = it.scalar(&c.args[2].0, c.args[2].1.clone())?;
    let axis = it.vector(&c.args[3].0, c.args[3].1.clone())?;
    let unit = it.m.normalize(&axis);
    let unit = it.mech(&c.args[3].0, unit)?;
    let k = it.m.components_in(&unit, frame);
    let k = it.mech(&c.args[3].0, k)?;
    let a = &mut it.m.arena;
    let m = [0, 1, 2].map(|r| {
        [0, 1, 2].map(|s| {
            let kk = a.mul(k[r], k[s]);
            a.mul(j, kk)
        })
    });
    let inertia = crate::mech::Dyadic { terms: vec![(frame, m)] };
    let label = match it.hint.take() {
        Some(l) => format!("rotor `{l}`"),
        None => format!("the rotor at `{}`", it.m.point_name(point)),
    };
    let origin = it.origin(&c.at);
    let zero = it.m.arena.zero;
    let id = it.m.add_body(Body { name: label, point, mass: zero, kind: BodyKind::Rigid { frame, inertia }, origin });
    Ok(Value::Body(id))
}

/// `thrust(P, c)`: the material that the variable mass at `P` ejects at
/// velocity `c` relative to its body, as the extended Kane's equations'
/// generalized thrust `F_r' = V_r^P . c m'` (a force `m' c` at `P`; the
/// particle's inertia force stays `-m a`).
fn thrust(it: &mut Interp, c: &Call) -> R<Value> {
    let point = match c.args[0].1.clone() {
        Value::Body(b) => it.m.bodies[b.0 as usize].point,
        other => it.point(&c.args[0].0, other)?,
    };
    let velocity = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    let time_dependent = |m: &crate::mech::Mechanics, mass| {
        use crate::mech::SymbolKind::{Specified, SpecifiedRate, Time};
        m.arena.free(mass).iter().any(|s| matches!(m.kind(s), Some(Specified(_) | SpecifiedRate(_) | Time)))
    };
    let Some(mass) = it.m.bodies.iter().find(|b| b.point == point && time_dependent(&it.m, b.mass)).map(|b| b.mass)
    else {
        let name = it.m.point_name(point).to_string();
        return Err(it.err(
            &c.args[0].0,
            format!(
                "a thrust at `{name}`, where no particle or body of variable mass is: a thrust is the material a variable mass ejects; declare its mass with its rate (`specified {{ m; rates m }}`) and put the particle at `{name}` first"
            ),
        ));
    };
    let rate = it.m.scalar_dt(mass);
    let rate = it.mech(&c.at, rate)?;
    let missing = it.m.arena.free(rate).iter().find(|s| {
        matches!(it.m.kind(*s), Some(crate::mech::SymbolKind::SpecifiedRate(_))) && !it.m.given_rates.contains(s)
    });
    if let Some(s) = missing {
        let k = it.m.specified_rates.iter().position(|r| *r == s).unwrap_or(0);
        let name = it.m.arena.symbol_name(it.m.specified[k]).to_string();
        return Err(it.err(
            &c.at,
            format!("the thrust needs the rate of `{name}`, which is not an input: declare `specified {{ {name}; rates {name} }}`"),
        ));
    }
    let force = it.m.vscale(&velocity, rate);
    let origin = it.origin(&c.at);
    it.m.loads.push((Load::Force { point, force }, origin));
    Ok(Value::Unit)
}

// ----- functions -----

/// `sin(x)` or `x.sin()`, and the rest of [`Func`], `sqrt` and `signum`.
fn math(it: &mut Interp, c: &Call) -> R<Value> {
    let x = match &c.receiver {
        Value::Unit => it.scalar(&c.args[0].0, c.args[0].1.clone())?,
        Value::Scalar(x) => *x,
        _ => return Err(Reported),
    };
    let r = if c.name == "sqrt" {
        it.m.arena.sqrt(x)
    } else {
        let f = if c.name == "signum" {
            Func::Sign
        } else {
            Func::ALL.into_iter().find(|f| f.name() == c.name).ok_or(Reported)?
        };
        it.m.arena.call(f, x)
    };
    Ok(Value::Scalar(it.math(&c.at, r)?))
}

/// `atan2(y, x)` or `y.atan2(x)`.
fn atan2(it: &mut Interp, c: &Call) -> R<Value> {
    let (y, x) = match &c.receiver {
        Value::Scalar(y) => (*y, it.scalar(&c.args[0].0, c.args[0].1.clone())?),
        _ => {
            let y = it.scalar(&c.args[0].0, c.args[0].1.clone())?;
            (y, it.scalar(&c.args[1].0, c.args[1].1.clone())?)
        }
    };
    Ok(Value::Scalar(it.m.arena.atan2(y, x)))
}

/// `dot(a, b)` and the other vector operations as free functions.
fn vector_function(it: &mut Interp, c: &Call) -> R<Value> {
    let a = it.vector(&c.args[0].0, c.args[0].1.clone())?;
    it.vector_op(&c.at, c.name, a, &c.args[1..])
}

fn inertia(it: &mut Interp, c: &Call) -> R<Value> {
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let mut k = [it.m.arena.zero; 6];
    for (i, (e, v)) in c.args[1..].iter().enumerate() {
        k[i] = it.scalar(e, v.clone())?;
    }
    Ok(Value::Dyadic(it.m.inertia(f, k[0], k[1], k[2], k[3], k[4], k[5])))
}

fn inertia_of_point_mass(it: &mut Interp, c: &Call) -> R<Value> {
    let mass = it.scalar(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    let f = it.frame(&c.args[2].0, c.args[2].1.clone())?;
    let d = it.m.inertia_of_point_mass(mass, &r, f);
    Ok(Value::Dyadic(it.mech(&c.at, d)?))
}

fn load(it: &mut Interp, c: &Call) -> R<Value> {
    let v = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    let load = match c.args[0].1.clone() {
        Value::Point(p) => Load::Force { point: p, force: v },
        Value::Frame(f) => Load::Torque { frame: f, torque: v },
        // A load on a body acts at its mass center.
        Value::Body(b) => Load::Force { point: it.m.bodies[b.0 as usize].point, force: v },
        Value::Poison => return Err(Reported),
        other => {
            return Err(it.err(
                &c.args[0].0,
                format!("a load acts on a point (force) or a frame (torque), not on {}", other.kind()),
            ))
        }
    };
    let origin = it.origin(&c.at);
    it.m.loads.push((load, origin));
    Ok(Value::Unit)
}

fn gravity(it: &mut Interp, c: &Call) -> R<Value> {
    let g = it.vector(&c.args[0].0, c.args[0].1.clone())?;
    it.m.gravity.push(g);
    Ok(Value::Unit)
}

fn kinetic_energy(it: &mut Interp, c: &Call) -> R<Value> {
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.kinetic_energy(f);
    Ok(Value::Scalar(it.mech(&c.at, r)?))
}

/// `lagrangian(L)`: the model's equations by Lagrange's method with
/// Lagrangian `L` (a scalar in the coordinates and speeds, `u = q'`).
fn lagrangian(it: &mut Interp, c: &Call) -> R<Value> {
    let (e, v) = (&c.args[0].0, c.args[0].1.clone());
    let l = match v {
        Value::Vector(_) | Value::Dyadic(_) | Value::Frame(_) | Value::Point(_) | Value::Body(_) | Value::Array(_) => {
            return Err(it.err(
                e,
                format!(
                    "the Lagrangian is a scalar, an energy (`kinetic_energy(N) - potential_energy(O)`), not {}",
                    v.kind()
                ),
            ))
        }
        other => it.scalar(e, other)?,
    };
    if it.m.lagrangian.is_some() {
        return Err(it.err(&c.at, "the Lagrangian is given twice: a model has one `lagrangian(..)`"));
    }
    let origin = it.origin(&c.at);
    it.m.lagrangian = Some((l, origin));
    Ok(Value::Unit)
}

/// `multipliers()` in outputs: the constraints' multipliers `lambda`, one
/// per velocity constraint (with Lagrange's method the configuration
/// constraints' derivatives first), in SymPy's sign: `M u' = f - B^T lambda`.
fn multipliers(it: &mut Interp, c: &Call) -> R<Value> {
    if !it.in_outputs {
        return Err(it.err(&c.at, "the multipliers are solved at a state: use `multipliers()` in `outputs { .. }`"));
    }
    let (ncc, nvc) = (it.m.configuration_constraints.len(), it.m.velocity_constraints.len());
    let n = if it.m.lagrangian.is_some() { ncc + nvc } else { nvc };
    if n == 0 {
        return Err(it.err(
            &c.at,
            "this model has no constraints, so no multipliers: a multiplier is the force of a constraint in `constraints { .. }`",
        ));
    }
    if !it.numeric_constraints {
        return Err(it.err(
            &c.at,
            "the multipliers need the constraints at run time: remove `#[symbolic_constraints]`, which eliminates them in the macro",
        ));
    }
    let syms = it.m.multiplier_symbols(n);
    Ok(Value::Array(syms.into_iter().map(|s| Value::Scalar(it.m.arena.sym(s))).collect()))
}

fn potential_energy(it: &mut Interp, c: &Call) -> R<Value> {
    let o = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.potential_energy(o);
    Ok(Value::Scalar(it.mech(&c.at, r)?))
}

// ----- frames -----

fn receiver_frame(c: &Call) -> R<FrameId> {
    match c.receiver {
        Value::Frame(f) => Ok(f),
        _ => Err(Reported),
    }
}

fn basis(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    Ok(Value::Vector(it.m.basis(f, ["x", "y", "z"].iter().position(|a| *a == c.name).unwrap_or(0))))
}

/// `A.orientnew_axis(..)` and the other kinds: a new frame oriented from `A`.
fn orientnew(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    let o = it.orientation(c, f, &c.args)?;
    let child_name = it.fresh_name("frame");
    let child = it.m.new_frame(&child_name);
    let r = it.m.orient(child, f, o);
    it.mech(&c.at, r)?;
    Ok(Value::Frame(child))
}

/// `B.orient_axis(A, ..)` and the other kinds: orients `B` from `A`.
fn orient(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    if c.args.is_empty() {
        return Err(it.err(&c.at, format!("`{}` takes the parent frame first", c.name)));
    }
    let parent = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let o = it.orientation(c, parent, &c.args[1..])?;
    let r = it.m.orient(f, parent, o);
    it.mech(&c.at, r)?;
    Ok(Value::Unit)
}

fn set_ang_vel(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    let other = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let w = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    it.m.set_ang_vel_edge(f, other, w, true);
    Ok(Value::Unit)
}

fn ang_vel_in(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    let other = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.ang_vel_in(f, other);
    Ok(Value::Vector(it.mech(&c.at, r)?))
}

impl Interp {
    /// Reads `(angle, axis)` in either order.
    fn angle_axis(&mut self, c: &Call, args: &[(Expr, Value)]) -> R<(Id, Vector, Expr)> {
        self.arity(&c.at, c.name, args, &[2], "an angle and an axis vector")?;
        let (a, b) = (&args[0], &args[1]);
        let (angle, axis) = if matches!(a.1, Value::Vector(_)) { (b, a) } else { (a, b) };
        let angle_id = self.scalar(&angle.0, angle.1.clone())?;
        let axis_v = self.vector(&axis.0, axis.1.clone())?;
        Ok((angle_id, axis_v, axis.0.clone()))
    }

    /// The orientation that `orientnew_*` / `orient_*` names, relative to
    /// `parent`.
    fn orientation(&mut self, c: &Call, parent: FrameId, args: &[(Expr, Value)]) -> R<Orientation> {
        let name = c.name;
        let kind = name.trim_start_matches("orientnew_").trim_start_matches("orient_");
        match kind {
            "axis" => {
                let (angle, axis, axis_expr) = self.angle_axis(c, args)?;
                let k = self.m.components_in(&axis, parent);
                let k = self.mech(&axis_expr, k)?;
                if k.iter().all(|&x| self.m.arena.is_zero(x)) {
                    return Err(self.err(&axis_expr, "the rotation axis is the zero vector"));
                }
                // SymPy normalises the axis.
                let v = self.m.vector_in(parent, k);
                let unit = self.m.normalize(&v);
                let unit = self.mech(&axis_expr, unit)?;
                let k = self.m.components_in(&unit, parent);
                let axis = self.mech(&axis_expr, k)?;
                Ok(Orientation::Axis { angle, axis })
            }
            "body" | "body_fixed" | "space" | "space_fixed" => {
                let args = Self::flat(args.to_vec());
                self.arity(&c.at, name, &args, &[4], "three angles and a rotation order such as \"xyz\"")?;
                let mut angles = [self.m.arena.zero; 3];
                for k in 0..3 {
                    angles[k] = self.scalar(&args[k].0, args[k].1.clone())?;
                }
                let order = self.string(&args[3].0, args[3].1.clone())?;
                let Some(axes) = rotation_axes(&order) else {
                    return Err(self.err(&args[3].0, format!("\"{order}\" is not a rotation order: use three axes such as \"xyz\", \"ZXZ\" or \"313\", no axis twice in a row")));
                };
                if kind.starts_with("body") {
                    Ok(Orientation::Body { angles, axes })
                } else {
                    Ok(Orientation::Space { angles, axes })
                }
            }
            "quaternion" => {
                let args = Self::flat(args.to_vec());
                self.arity(&c.at, name, &args, &[4], "four quaternion components (q0 scalar first)")?;
                let mut q = [self.m.arena.zero; 4];
                for k in 0..4 {
                    q[k] = self.scalar(&args[k].0, args[k].1.clone())?;
                }
                Ok(Orientation::Quaternion(q))
            }
            _ => {
                self.arity(&c.at, name, args, &[1], DCM)?;
                let (e, v) = &args[0];
                let bad = "expected a 3x3 array `[[..], [..], [..]]`";
                let rows = match v {
                    Value::Array(rows) if rows.len() == 3 => rows.clone(),
                    _ => return Err(self.err(e, bad)),
                };
                let mut m = [[self.m.arena.zero; 3]; 3];
                for (i, row) in rows.iter().enumerate() {
                    let Value::Array(cols) = row else { return Err(self.err(e, bad)) };
                    if cols.len() != 3 {
                        return Err(self.err(e, bad));
                    }
                    for (j, x) in cols.iter().enumerate() {
                        m[i][j] = self.scalar(e, x.clone())?;
                    }
                }
                Ok(Orientation::Explicit(m))
            }
        }
    }

    /// `dot`, `cross`, `magnitude`, `normalize`, `express`, `dt` of `v`.
    fn vector_op(&mut self, at: &TokenStream, name: &str, v: Vector, args: &[(Expr, Value)]) -> R<Value> {
        match name {
            "dot" | "cross" => {
                let w = match &args[0].1 {
                    Value::Dyadic(d) if name == "dot" => {
                        let r = self.m.vec_dot_dyadic(&v, d);
                        return Ok(Value::Vector(self.mech(at, r)?));
                    }
                    other => self.vector(&args[0].0, other.clone())?,
                };
                if name == "dot" {
                    let r = self.m.dot(&v, &w);
                    Ok(Value::Scalar(self.mech(at, r)?))
                } else {
                    let r = self.m.cross(&v, &w);
                    Ok(Value::Vector(self.mech(at, r)?))
                }
            }
            "magnitude" => {
                let r = self.m.magnitude(&v);
                Ok(Value::Scalar(self.mech(at, r)?))
            }
            "normalize" => {
                let r = self.m.normalize(&v);
                Ok(Value::Vector(self.mech(at, r)?))
            }
            _ => {
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let r = if name == "express" { self.m.express(&v, f) } else { self.m.vector_dt(&v, f) };
                Ok(Value::Vector(self.mech(at, r)?))
            }
        }
    }
}

// ----- points -----

fn receiver_point(c: &Call) -> R<PointId> {
    match c.receiver {
        Value::Point(p) => Ok(p),
        _ => Err(Reported),
    }
}

fn locatenew(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let r = it.vector(&c.args[0].0, c.args[0].1.clone())?;
    let n = it.fresh_name("point");
    Ok(Value::Point(it.m.locatenew(&n, p, r)))
}

fn set_pos(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let other = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    it.m.set_pos(p, other, r);
    Ok(Value::Unit)
}

fn pos_from(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let other = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.pos_from(p, other);
    Ok(Value::Vector(it.mech(&c.at, r)?))
}

fn set_vel(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let v = it.vector(&c.args[1].0, c.args[1].1.clone())?;
    let r = it.m.set_vel(p, f, v);
    it.mech(&c.at, r)?;
    Ok(Value::Unit)
}

fn vel(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.vel(p, f);
    Ok(Value::Vector(it.mech(&c.at, r)?))
}

/// `P.v2pt_theory(O, N, B)` and `v1pt_theory`.
fn theory(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let other = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let out = it.frame(&c.args[1].0, c.args[1].1.clone())?;
    let body = it.frame(&c.args[2].0, c.args[2].1.clone())?;
    let r = if c.name == "v2pt_theory" {
        it.m.v2pt_theory(p, other, out, body)
    } else {
        it.m.v1pt_theory(p, other, out, body)
    };
    Ok(Value::Vector(it.mech(&c.at, r)?))
}

/// `A.ang_acc_in(N)`: the time derivative in `N` of `A`'s angular
/// velocity there. In `outputs { .. }` its speed rates are the solved ones.
fn ang_acc_in(it: &mut Interp, c: &Call) -> R<Value> {
    let f = receiver_frame(c)?;
    let other = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let w = it.m.ang_vel_in(f, other);
    let w = it.mech(&c.at, w)?;
    let a = it.m.vector_dt(&w, other);
    Ok(Value::Vector(it.mech(&c.at, a)?))
}

/// `P.acc(N)`: the time derivative in `N` of `P`'s velocity there (SymPy's
/// `acc` when none was set).
fn acc(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let f = it.frame(&c.args[0].0, c.args[0].1.clone())?;
    let v = it.m.vel(p, f);
    let v = it.mech(&c.at, v)?;
    let a = it.m.vector_dt(&v, f);
    Ok(Value::Vector(it.mech(&c.at, a)?))
}

/// `P.a2pt_theory(O, N, B)`: `a_O + alpha x r + w x (w x r)` (both points
/// fixed in `B`); `a1pt_theory` adds `a_P/B + 2 w x v_P/B` (`P` moving in `B`).
fn acc_theory(it: &mut Interp, c: &Call) -> R<Value> {
    let p = receiver_point(c)?;
    let other = it.point(&c.args[0].0, c.args[0].1.clone())?;
    let out = it.frame(&c.args[1].0, c.args[1].1.clone())?;
    let body = it.frame(&c.args[2].0, c.args[2].1.clone())?;
    let at = c.at.clone();
    let step = |it: &mut Interp| -> Result<crate::mech::Vector, crate::mech::MechError> {
        let m = &mut it.m;
        let r = m.pos_from(p, other)?;
        let w = m.ang_vel_in(body, out)?;
        let alpha = m.vector_dt(&w, out)?;
        let vo = m.vel(other, out)?;
        let ao = m.vector_dt(&vo, out)?;
        let ar = m.cross(&alpha, &r)?;
        let wr = m.cross(&w, &r)?;
        let wwr = m.cross(&w, &wr)?;
        let mut a = m.vadd(&ao, &ar);
        a = m.vadd(&a, &wwr);
        if c.name == "a1pt_theory" {
            let vb = m.vel(p, body)?;
            let ab = m.vector_dt(&vb, body)?;
            let wv = m.cross(&w, &vb)?;
            let coriolis = m.vscale_num(&wv, crate::sym::Number::int(2));
            a = m.vadd(&a, &ab);
            a = m.vadd(&a, &coriolis);
        }
        Ok(a)
    };
    let a = step(it);
    Ok(Value::Vector(it.mech(&at, a)?))
}

// ----- vectors, scalars, dyadics -----

fn vector_method(it: &mut Interp, c: &Call) -> R<Value> {
    let Value::Vector(v) = c.receiver.clone() else { return Err(Reported) };
    it.vector_op(&c.at, c.name, v, &c.args)
}

/// `x.powi(n)` (an integer exponent) and `x.powf(y)`.
fn power(it: &mut Interp, c: &Call) -> R<Value> {
    let Value::Scalar(x) = c.receiver else { return Err(Reported) };
    let e = it.scalar(&c.args[0].0, c.args[0].1.clone())?;
    if c.name == "powi" && !matches!(c.args[0].1, Value::Int(_)) {
        return Err(it.err(&c.args[0].0, "`powi` takes an integer exponent; use `powf` for others"));
    }
    let r = it.m.arena.pow(x, e);
    Ok(Value::Scalar(it.math(&c.at, r)?))
}

fn scalar_dt(it: &mut Interp, c: &Call) -> R<Value> {
    let Value::Scalar(x) = c.receiver else { return Err(Reported) };
    let r = it.m.scalar_dt(x);
    Ok(Value::Scalar(it.mech(&c.at, r)?))
}

fn dyadic_dot(it: &mut Interp, c: &Call) -> R<Value> {
    let Value::Dyadic(d) = c.receiver.clone() else { return Err(Reported) };
    let v = it.vector(&c.args[0].0, c.args[0].1.clone())?;
    let r = it.m.ddot_vec(&d, &v);
    Ok(Value::Vector(it.mech(&c.at, r)?))
}
