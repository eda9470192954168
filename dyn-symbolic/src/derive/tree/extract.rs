//! The tree read off the model: joints, their motion subspaces, the bodies
//! and particles that ride on them, the loads and gravity in each body's
//! frame.

use super::*;
use crate::mech::{BodyKind, FrameId, Mechanics, Origin, SymbolKind, Vector};
use crate::sym::{Arena, Derivation, Id, MathError, Substitution, SymId};

pub(super) fn constant(m: &Mechanics, id: Id) -> bool {
    m.arena.free(id).iter().all(|s| matches!(m.kind(s), Some(SymbolKind::Constant(_))))
}

pub(super) fn components(m: &mut Mechanics, v: &Vector, f: FrameId) -> Result<V3, TreeError> {
    m.components_in(v, f).map_err(TreeError::Mech)
}

pub(super) fn extract(
    m: &mut Mechanics,
    n: FrameId,
    qdot: &[Id],
    at: &mut Option<Origin>,
) -> Result<Vec<Joint>, TreeError> {
    if !m.dependent_speeds.is_empty() || !m.dependent_coordinates.is_empty() {
        return Err(TreeError::Constrained);
    }
    // The rigid bodies are the joints' bodies; particles, and rigid bodies
    // fixed in another's frame, ride on them.
    let bodies: Vec<crate::mech::Body> = (0..m.bodies.len())
        .filter(|&i| matches!(m.bodies[i].kind, BodyKind::Rigid { .. }))
        .collect::<Vec<_>>()
        .into_iter()
        .filter_map(|i| {
            *at = Some(m.bodies[i].origin);
            // A ground body (SymPy's joints' parent fixed in the Newtonian
            // frame) moves nothing: no joint of the tree.
            let frame = match &m.bodies[i].kind {
                BodyKind::Rigid { frame, .. } => Some(*frame),
                BodyKind::Particle => None,
            };
            if frame == Some(n) {
                let point = m.bodies[i].point;
                let still = m.vel(point, n).map(|v| v.terms.iter().all(|(_, c)| c.iter().all(|&x| m.arena.is_zero(x))));
                if still == Ok(true) {
                    return None;
                }
            }
            match rides(m, i) {
                Ok(true) => None,
                Ok(false) => Some(Ok(m.bodies[i].clone())),
                Err(e) => Some(Err(e)),
            }
        })
        .collect::<Result<_, _>>()?;
    let mut frames = Vec::new();
    for b in &bodies {
        if let BodyKind::Rigid { frame, .. } = &b.kind {
            frames.push(*frame);
        }
    }
    // Parents before children.
    let mut order: Vec<usize> = Vec::new();
    let mut placed = vec![false; bodies.len()];
    while order.len() < bodies.len() {
        let before = order.len();
        for k in 0..bodies.len() {
            if placed[k] {
                continue;
            }
            *at = Some(bodies[k].origin);
            let Some((parent, _)) = m.frames[frames[k].0 as usize].parent else {
                return Err(TreeError::FrameNotOriented { frame: m.frame_name(frames[k]).to_string() });
            };
            let ready = parent == n || frames.iter().enumerate().any(|(i, &f)| f == parent && placed[i]);
            if ready {
                if parent != n && !frames.contains(&parent) {
                    return Err(TreeError::OrientedFromNoBody { frame: m.frame_name(frames[k]).to_string() });
                }
                placed[k] = true;
                order.push(k);
            } else if parent != n && !frames.contains(&parent) {
                return Err(TreeError::OrientedFromOther {
                    frame: m.frame_name(frames[k]).to_string(),
                    parent: m.frame_name(parent).to_string(),
                });
            }
        }
        if order.len() == before {
            return Err(TreeError::NotATree);
        }
    }
    let fixed = fixed_point(m, n)?;
    let kin: Vec<(SymId, Id)> = m.coordinates.iter().copied().zip(qdot.iter().copied()).collect();
    let mut kinetic = Derivation::along(&m.arena, kin);
    let zero_speeds: Vec<(SymId, Id)> = m.speeds.iter().map(|&u| (u, m.arena.zero)).collect();
    let mut at_rest = Substitution::new(zero_speeds);
    let mut owner = vec![None; m.speeds.len()];
    let mut joints: Vec<Joint> = Vec::new();
    let mut index_of = vec![0; bodies.len()];
    for &k in &order {
        let b = &bodies[k];
        *at = Some(b.origin);
        let f = frames[k];
        let (pf, c) = m.frames[f.0 as usize].parent.expect("checked above");
        let parent = (pf != n).then(|| index_of[frames.iter().position(|&g| g == pf).expect("a body's frame")]);
        let name = m.frame_name(f).to_string();
        // The joint point (the mass center less a constant offset in this
        // frame) from the parent's, in the parent's components: constant
        // for a rotational joint, a function of the coordinates for a
        // sliding one or a floating base.
        let from = match parent {
            Some(p) => bodies[order[p]].point,
            None => fixed,
        };
        let r = m.pos_from(b.point, from).map_err(TreeError::Mech)?;
        let mut off_parent = [m.arena.zero; 3];
        let mut com = [m.arena.zero; 3];
        for &(g, comps) in &r.terms {
            let part = if g == f && comps.iter().all(|&x| constant(m, x)) {
                com = add(&mut m.arena, com, comps);
                continue;
            } else if g == pf {
                comps
            } else {
                let v = m.vector_in(g, comps);
                components(m, &v, pf)?
            };
            off_parent = add(&mut m.arena, off_parent, part);
        }
        if off_parent.iter().any(|&x| m.speeds.iter().any(|&u| m.arena.depends_on(x, u))) {
            return Err(TreeError::CenterInSpeeds { body: name.to_string() });
        }
        let d = match parent {
            Some(p) => {
                let pc = joints[p].com;
                add(&mut m.arena, off_parent, pc)
            }
            None => off_parent,
        };
        // The relative angular velocity and the joint point's velocity
        // relative to the parent, linear in this joint's speeds.
        let w = m.ang_vel_in(f, pf).map_err(TreeError::Mech)?;
        let w = components(m, &w, f)?;
        let d_rate = each(&mut m.arena, d, |a, x| kinetic.apply(a, x))?;
        let v_rel = mat_t_vec(&mut m.arena, &c, d_rate);
        let mut speeds = Vec::new();
        let mut s: Vec<(V3, V3)> = Vec::new();
        let mut ancestors: Vec<(usize, V3)> = Vec::new();
        for (i, &u) in m.speeds.clone().iter().enumerate() {
            let mut du = Derivation::wrt(&m.arena, u);
            let col =
                (each(&mut m.arena, w, |a, x| du.apply(a, x))?, each(&mut m.arena, v_rel, |a, x| du.apply(a, x))?);
            let entries = col.0.iter().chain(&col.1);
            if entries.clone().all(|&x| m.arena.is_zero(x)) {
                continue;
            }
            if entries.clone().any(|&x| m.speeds.iter().any(|&v| m.arena.depends_on(x, v))) {
                return Err(TreeError::JointNotLinear { body: name.to_string() });
            }
            if let Some(o) = owner[i] {
                // An ancestor's speed: allowed where the speeds are absolute
                // angular velocities (checked below).
                let mut at = parent;
                let mut is_ancestor = false;
                while let Some(p) = at {
                    if order[p] == o {
                        is_ancestor = true;
                        break;
                    }
                    at = joints[p].parent;
                }
                if !is_ancestor || col.1.iter().any(|&x| !m.arena.is_zero(x)) {
                    let speed = m.arena.symbol_name(u).to_string();
                    return Err(TreeError::SpeedInTwoJoints { speed });
                }
                ancestors.push((i, col.0));
                continue;
            }
            owner[i] = Some(k);
            speeds.push(i);
            s.push(col);
        }
        if has_rest_part(m, &mut at_rest, &[w, v_rel])? {
            return Err(TreeError::JointRestPart { body: name.to_string() });
        }
        if speeds.is_empty() || speeds.len() > 6 {
            return Err(TreeError::JointSpeeds { body: name.to_string(), count: speeds.len() });
        }
        let mut sdot_u = ([m.arena.zero; 3], [m.arena.zero; 3]);
        let mut absolute = None;
        if ancestors.is_empty() {
            sdot_u = subspace_rate(m, &mut kinetic, &s, &speeds)?;
        } else {
            if speeds.len() != 3 || s.iter().any(|col| col.1.iter().any(|&x| !m.arena.is_zero(x))) {
                return Err(TreeError::AbsoluteNotAngular { body: name.to_string() });
            }
            // nu = w_rel, and s the identity in this frame.
            let mut a3 = [[m.arena.zero; 3]; 3];
            for (c, col) in s.iter().enumerate() {
                for r in 0..3 {
                    a3[r][c] = col.0[r];
                }
            }
            let c = each(&mut m.arena, w, |a, x| kinetic.apply(a, x))?;
            let one = m.arena.one;
            let zero = m.arena.zero;
            s = (0..3).map(|x| ([0, 1, 2].map(|y| if x == y { one } else { zero }), [zero; 3])).collect();
            absolute = Some(Absolute { nu: w, a: a3, b: ancestors, c });
        }
        let BodyKind::Rigid { inertia, .. } = &b.kind else { unreachable!() };
        let mut im = [[m.arena.zero; 3]; 3];
        for col in 0..3 {
            let mut e = [m.arena.zero; 3];
            e[col] = m.arena.one;
            let ev = m.vector_in(f, e);
            let ie = m.ddot_vec(inertia, &ev).map_err(TreeError::Mech)?;
            let ic = components(m, &ie, f)?;
            for row in 0..3 {
                if !constant(m, ic[row]) {
                    return Err(TreeError::InertiaNotConstant { body: name.to_string() });
                }
                im[row][col] = ic[row];
            }
        }
        if !constant(m, b.mass) {
            return Err(TreeError::MassNotConstant { body: format!("`{name}`") });
        }
        index_of[k] = joints.len();
        joints.push(Joint {
            parent,
            frame: f,
            point: b.point,
            c,
            d,
            com,
            mass: b.mass,
            inertia: im,
            speeds,
            s,
            sdot_u,
            absolute,
            particle: false,
        });
    }
    sliding_particles(m, n, fixed, &mut joints, &mut owner, &mut kinetic, &mut at_rest, at)?;
    *at = None;
    if let Some(i) = owner.iter().position(|o| o.is_none()) {
        let speed = m.arena.symbol_name(m.speeds[i]).to_string();
        return Err(TreeError::SpeedMovesNoJoint { speed });
    }
    Ok(joints)
}

/// Particles that move on a body of the tree (a bead on a rod, a mass on a
/// spring at a link's tip), or in the Newtonian frame, each as a joint of
/// its own speeds: the joint point is the particle, its frame the parent's
/// (no rotation), its inertia a point mass. The parent is the deepest joint
/// (or the fixed point) from which the particle's velocity, in that joint's
/// frame, holds only speeds no other joint has.
#[allow(clippy::too_many_arguments)]
pub(super) fn sliding_particles(
    m: &mut Mechanics,
    n: FrameId,
    fixed: crate::mech::PointId,
    joints: &mut Vec<Joint>,
    owner: &mut [Option<usize>],
    kinetic: &mut Derivation,
    at_rest: &mut Substitution,
    at: &mut Option<Origin>,
) -> Result<(), TreeError> {
    let zero = m.arena.zero;
    let identity = [0, 1, 2].map(|r| [0, 1, 2].map(|c| if r == c { m.arena.one } else { zero }));
    for b in m.bodies.clone() {
        if !matches!(b.kind, BodyKind::Particle) || carrier(m, joints, b.point)?.is_some() {
            continue;
        }
        *at = Some(b.origin);
        let name = m.point_name(b.point).to_string();
        // Candidates from the deepest joint to the fixed point.
        let mut found = None;
        let candidates: Vec<Option<usize>> = (0..joints.len()).rev().map(Some).chain([None]).collect();
        for candidate in candidates {
            let (parent, frame, d) = match candidate {
                None => {
                    let r = m.pos_from(b.point, fixed).map_err(TreeError::Mech)?;
                    (None, n, components(m, &r, n)?)
                }
                Some(k) => {
                    let j = &joints[k];
                    let (point, frame, com) = (j.point, j.frame, j.com);
                    let r = m.pos_from(b.point, point).map_err(TreeError::Mech)?;
                    let c = components(m, &r, frame)?;
                    (Some(k), frame, add(&mut m.arena, c, com))
                }
            };
            if d.iter().any(|&x| m.speeds.iter().any(|&u| m.arena.depends_on(x, u))) {
                return Err(TreeError::PositionInSpeeds { what: name.to_string() });
            }
            let v = each(&mut m.arena, d, |a, x| kinetic.apply(a, x))?;
            let moved_by: Vec<usize> =
                (0..m.speeds.len()).filter(|&i| v.iter().any(|&x| m.arena.depends_on(x, m.speeds[i]))).collect();
            if moved_by.iter().all(|&i| owner[i].is_none()) {
                found = Some((parent, frame, d, v, moved_by));
                break;
            }
        }
        let Some((parent, frame, d, v, moved_by)) = found else {
            return Err(TreeError::OnTwoBranches { what: name.to_string() });
        };
        if moved_by.is_empty() {
            return Err(TreeError::FixedInNewtonian { what: name.to_string() });
        }
        let mut s = Vec::new();
        for &i in &moved_by {
            let mut du = Derivation::wrt(&m.arena, m.speeds[i]);
            let col = each(&mut m.arena, v, |a, x| du.apply(a, x))?;
            if col.iter().any(|&x| m.speeds.iter().any(|&w| m.arena.depends_on(x, w))) {
                return Err(TreeError::VelocityNotLinear { what: name.to_string() });
            }
            owner[i] = Some(usize::MAX);
            s.push(([zero; 3], col));
        }
        if has_rest_part(m, at_rest, &[v])? {
            return Err(TreeError::VelocityRestPart { what: name.to_string() });
        }
        let sdot_u = subspace_rate(m, kinetic, &s, &moved_by)?;
        if !constant(m, b.mass) {
            return Err(TreeError::MassNotConstant { body: name.to_string() });
        }
        joints.push(Joint {
            parent,
            frame,
            point: b.point,
            c: identity,
            d,
            com: [zero; 3],
            mass: b.mass,
            inertia: [[zero; 3]; 3],
            speeds: moved_by,
            s,
            sdot_u,
            absolute: None,
            particle: true,
        });
    }
    Ok(())
}

/// `f` (a derivative, a substitution) on each component.
pub(super) fn each(
    a: &mut Arena,
    v: V3,
    mut f: impl FnMut(&mut Arena, Id) -> Result<Id, MathError>,
) -> Result<V3, TreeError> {
    let mut out = v;
    for x in out.iter_mut() {
        *x = f(a, *x).map_err(|_| TreeError::DivisionByZero)?;
    }
    Ok(out)
}

/// `sum_j (d s_j / dt) u_j` over a joint's motion subspace.
pub(super) fn subspace_rate(
    m: &mut Mechanics,
    kinetic: &mut Derivation,
    s: &[(V3, V3)],
    speeds: &[usize],
) -> Result<(V3, V3), TreeError> {
    let zero = m.arena.zero;
    let mut out = ([zero; 3], [zero; 3]);
    for (col, &i) in s.iter().zip(speeds) {
        let u = m.arena.sym(m.speeds[i]);
        for (part, acc) in [(col.0, &mut out.0), (col.1, &mut out.1)] {
            let rate = each(&mut m.arena, part, |a, x| kinetic.apply(a, x))?;
            let t = scale(&mut m.arena, rate, u);
            *acc = add(&mut m.arena, *acc, t);
        }
    }
    Ok(out)
}

/// Whether a velocity keeps a part with every speed zero (motion the
/// speeds do not describe).
pub(super) fn has_rest_part(
    m: &mut Mechanics,
    at_rest: &mut Substitution,
    velocities: &[V3],
) -> Result<bool, TreeError> {
    for &v in velocities {
        let rest = each(&mut m.arena, v, |a, x| at_rest.apply(a, x))?;
        if rest.iter().any(|&x| !m.arena.is_zero(x)) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The joint whose body carries point `p` (a constant offset in its
/// frame from its mass center), and `p` from that joint's point in its
/// components.
pub(super) fn carrier(
    m: &mut Mechanics,
    joints: &[Joint],
    p: crate::mech::PointId,
) -> Result<Option<(usize, V3)>, TreeError> {
    for (k, j) in joints.iter().enumerate() {
        let Ok(r) = m.pos_from(p, j.point) else { continue };
        let c = components(m, &r, j.frame)?;
        if c.iter().all(|&x| constant(m, x)) {
            return Ok(Some((k, [0, 1, 2].map(|x| m.arena.add(j.com[x], c[x])))));
        }
    }
    Ok(None)
}

/// Whether rigid body `b` is fixed in another rigid body (its frame the
/// same as an earlier body's, or oriented from a body's frame at constant
/// angles: a fixed joint, and its mass center at a constant offset in that
/// body), so that it rides on that body. A body at constant angles whose
/// mass center moves is on a sliding joint; one sharing a frame must not
/// move in it.
pub(super) fn rides(m: &mut Mechanics, index: usize) -> Result<bool, TreeError> {
    let BodyKind::Rigid { frame, .. } = m.bodies[index].kind.clone() else { return Ok(false) };
    let rigid_in = |m: &Mechanics, f: FrameId, upto: usize| {
        m.bodies[..upto].iter().position(|o| matches!(&o.kind, BodyKind::Rigid { frame: g, .. } if *g == f))
    };
    let (carrier, shared) = match rigid_in(m, frame, index) {
        Some(o) => (o, true),
        None => {
            let Some((parent, dcm)) = m.frames[frame.0 as usize].parent else { return Ok(false) };
            match rigid_in(m, parent, m.bodies.len()) {
                Some(o) if dcm.iter().flatten().all(|&x| constant(m, x)) => (o, false),
                _ => return Ok(false),
            }
        }
    };
    let (point, base) = (m.bodies[index].point, m.bodies[carrier].point);
    let BodyKind::Rigid { frame: carrier_frame, .. } = m.bodies[carrier].kind.clone() else { return Ok(false) };
    let fixed = match m.pos_from(point, base) {
        Ok(r) => components(m, &r, carrier_frame)?.iter().all(|&x| constant(m, x)),
        Err(_) => false,
    };
    if !fixed && shared {
        let name = m.bodies[index].name.clone();
        return Err(TreeError::SlidesInAnotherFrame { what: name.to_string() });
    }
    Ok(fixed)
}

/// Each rider as a rigid body on the body that carries it: the joint, the
/// mass, its mass center from the joint point, and its central inertia, in
/// that joint's frame (particles have none).
pub(super) fn particles(
    m: &mut Mechanics,
    joints: &[Joint],
    at: &mut Option<Origin>,
) -> Result<Vec<(usize, Id, V3, M3)>, TreeError> {
    let mut out = Vec::new();
    for (index, b) in m.bodies.clone().into_iter().enumerate() {
        *at = Some(b.origin);
        if let BodyKind::Rigid { inertia, .. } = &b.kind {
            if !rides(m, index)? {
                continue;
            }
            if !constant(m, b.mass) {
                return Err(TreeError::MassNotConstant { body: format!("`{}`", b.name) });
            }
            let Some((k, r)) = carrier(m, joints, b.point)? else {
                return Err(TreeError::CenterMovesInFrame { body: b.name.clone() });
            };
            let f = joints[k].frame;
            let mut im = [[m.arena.zero; 3]; 3];
            for col in 0..3 {
                let mut e = [m.arena.zero; 3];
                e[col] = m.arena.one;
                let ev = m.vector_in(f, e);
                let ie = m.ddot_vec(inertia, &ev).map_err(TreeError::Mech)?;
                let ic = components(m, &ie, f)?;
                for row in 0..3 {
                    if !constant(m, ic[row]) {
                        return Err(TreeError::InertiaNotConstantOnCarrier { body: b.name.clone() });
                    }
                    im[row][col] = ic[row];
                }
            }
            out.push((k, b.mass, r, im));
            continue;
        }
        if joints.iter().any(|j| j.particle && j.point == b.point) {
            continue;
        }
        if !constant(m, b.mass) {
            return Err(TreeError::MassNotConstant { body: format!("`{}`", b.name) });
        }
        match carrier(m, joints, b.point)? {
            Some((k, r)) => out.push((k, b.mass, r, [[m.arena.zero; 3]; 3])),
            None => return Err(TreeError::ParticleOnNoBody { particle: b.name.clone() }),
        }
    }
    Ok(out)
}

/// The loads as spatial forces at the joint points, in each body's frame:
/// a force `F` at a point `r` from the joint point is `(r x F, F)`, a
/// torque `T` on a body's frame `(T, 0)`. Forces may depend on anything but
/// accelerations (the seed's collision springs between balls); a force on
/// a point fixed in the Newtonian frame does no work and is dropped.
pub(super) fn loads(
    m: &mut Mechanics,
    n: FrameId,
    joints: &[Joint],
    at: &mut Option<Origin>,
) -> Result<Vec<(V3, V3)>, TreeError> {
    let zero = m.arena.zero;
    let mut out = vec![([zero; 3], [zero; 3]); joints.len()];
    // Forces at the same point of the same body are summed as vectors
    // first and brought into the body's frame once (the seed's springs: one
    // conversion per ball, not one per pair; at 20 bodies rhs 231,124
    // operations converting each force, 67,975 summed).
    let mut at_points: Vec<(usize, V3, Vector)> = Vec::new();
    for (load, origin) in m.loads.clone() {
        *at = Some(origin);
        match load {
            crate::mech::Load::Force { point, force } => match carrier(m, joints, point)? {
                Some((k, r)) => match at_points.iter_mut().find(|(j, s, _)| *j == k && *s == r) {
                    Some(entry) => entry.2 = m.vadd(&entry.2, &force),
                    None => at_points.push((k, r, force)),
                },
                None => {
                    let fixed = fixed_point(m, n)?;
                    let still = match m.pos_from(point, fixed) {
                        Ok(r) => components(m, &r, n)?.iter().all(|&x| constant(m, x)),
                        Err(_) => false,
                    };
                    if !still {
                        let name = m.point_name(point).to_string();
                        return Err(TreeError::ForceOnNoBody { point: name.to_string() });
                    }
                }
            },
            crate::mech::Load::Torque { frame, torque } => match joints.iter().position(|j| j.frame == frame) {
                Some(k) => {
                    let t = components(m, &torque, frame)?;
                    out[k].0 = add(&mut m.arena, out[k].0, t);
                }
                None if frame == n => {}
                None => {
                    let name = m.frame_name(frame).to_string();
                    return Err(TreeError::TorqueOnNoBody { frame: name.to_string() });
                }
            },
        }
    }
    for (k, r, force) in at_points {
        let f = components(m, &force, joints[k].frame)?;
        let moment = cross(&mut m.arena, r, f);
        out[k] = (add(&mut m.arena, out[k].0, moment), add(&mut m.arena, out[k].1, f));
    }
    Ok(out)
}

/// The point the tree hangs from: one with zero velocity in the Newtonian
/// frame.
pub(super) fn fixed_point(m: &Mechanics, n: FrameId) -> Result<crate::mech::PointId, TreeError> {
    (0..m.points.len())
        .find(|&p| m.points[p].vel.iter().any(|(f, v)| *f == n && v.is_zero()))
        .map(|p| crate::mech::PointId(p as u32))
        .ok_or(TreeError::NoFixedPoint)
}

/// The gravitational acceleration in the Newtonian frame's components.
pub(super) fn gravity(m: &mut Mechanics, n: FrameId) -> Result<V3, TreeError> {
    let mut g = [m.arena.zero; 3];
    for v in m.gravity.clone() {
        let c = components(m, &v, n)?;
        for x in 0..3 {
            g[x] = m.arena.add(g[x], c[x]);
        }
    }
    if !g.iter().all(|&x| constant(m, x)) {
        return Err(TreeError::GravityNotConstant);
    }
    Ok(g)
}

// ----- 3-vectors and 3x3 matrices on the arena -----
