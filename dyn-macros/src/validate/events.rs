//! The events sub-language: `events { name = function.falling().impact(P,
//! N.y, e); .. }`. An event is a scalar function of the state that fires
//! where it crosses zero; the methods after it (peeled from the end of the
//! chain) say which way (`.rising()`, `.falling()`, either by default) and
//! what it does (`.stop()` by default, `.record()`, or
//! `.impact(P, direction, e)`: Newton's impact of point `P`'s velocity in
//! the Newtonian frame along `direction`, or along each of an array of
//! directions, with restitution `e`, a constant expression or an array of
//! one per direction).

use super::{Interp, Reported, Value, R};
use crate::mech::{Crossing, EventAction, EventDecl};
use crate::sym::Id;
use syn::{Expr, Stmt};

/// The methods an event's chain may end with.
const EVENT_METHODS: &[&str] = &["rising", "falling", "stop", "record", "impact"];

impl Interp {
    /// One statement of `events { .. }`.
    pub(super) fn event_statement(&mut self, s: &Stmt) -> R<()> {
        let Stmt::Expr(Expr::Assign(a), _) = s else {
            return Err(
                self.err(s, "an event is `name = function.falling().impact(P, N.y, e);` (or `.stop()`, `.record()`)")
            );
        };
        let name = match &*a.left {
            Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
            _ => None,
        };
        let Some(name) = name else {
            return Err(self.err(&a.left, "an event is named by an identifier: `floor = ...;`"));
        };
        if self.m.events.iter().any(|e| e.name == name) {
            return Err(self.err(&a.left, format!("event `{name}` is declared twice")));
        }
        // Peel the event's methods off the end of the chain.
        let mut calls = Vec::new();
        let mut function = &*a.right;
        while let Expr::MethodCall(c) = function {
            if !EVENT_METHODS.contains(&c.method.to_string().as_str()) {
                break;
            }
            calls.push(c);
            function = &c.receiver;
        }
        calls.reverse();
        let value = self.eval(function);
        let mut crossing = None;
        let mut action = None;
        let mut result = Ok(());
        for c in calls {
            let method = c.method.to_string();
            let argument_count = if method == "impact" { 3 } else { 0 };
            if c.args.len() != argument_count {
                let wanted = if argument_count == 0 {
                    "no arguments".into()
                } else {
                    format!("{argument_count} arguments: the point, the direction (or an array of them) and the restitution")
                };
                result = Err(self.err(&c.method, format!("`.{method}()` takes {wanted}")));
                continue;
            }
            match method.as_str() {
                "rising" | "falling" => {
                    if crossing.is_some() {
                        result = Err(self.err(&c.method, "the event's direction is given twice"));
                    }
                    crossing = Some(if method == "rising" { Crossing::Rising } else { Crossing::Falling });
                }
                _ => {
                    if action.is_some() {
                        result = Err(self.err(
                            &c.method,
                            "the event's action is given twice (one of `.stop()`, `.record()`, `.impact(..)`)",
                        ));
                        continue;
                    }
                    action = Some(match method.as_str() {
                        "stop" => EventAction::Stop,
                        "record" => EventAction::Record,
                        _ => match self.impact(&c.args[0], &c.args[1], &c.args[2]) {
                            Ok(a) => a,
                            Err(e) => {
                                result = Err(e);
                                continue;
                            }
                        },
                    });
                    if matches!(action, Some(EventAction::Impact { .. })) && crossing == Some(Crossing::Rising) {
                        result = Err(self.err(&c.method, "an impact fires where its gap closes: `.falling()` (the default for an impact), not `.rising()`"));
                    }
                }
            }
        }
        let function = match value {
            Ok(v) => match v {
                Value::Vector(_) => Err(self.err(function, "an event's function is a scalar (it fires where it crosses zero): take a component with `.dot(..)`")),
                other => self.scalar(function, other),
            },
            Err(e) => Err(e),
        };
        let function = function?;
        result?;
        let action = action.unwrap_or(EventAction::Stop);
        let crossing = crossing.unwrap_or(match action {
            EventAction::Impact { .. } => Crossing::Falling,
            _ => Crossing::Either,
        });
        self.m.events.push(EventDecl { name, function, crossing, action });
        Ok(())
    }

    /// `.impact(P, direction, e)`: the contact velocities `v_P . n` for
    /// each direction `n`, and their restitutions.
    fn impact(&mut self, point: &Expr, directions: &Expr, restitution: &Expr) -> R<EventAction> {
        let p = self.eval(point)?;
        let p = self.point(point, p)?;
        let n = self.m.newtonian.ok_or(Reported)?;
        let v = self.m.vel(p, n);
        let v = self.mech(point, v)?;
        let moves = self.m.components_in(&v, n);
        if self.mech(point, moves)?.iter().all(|&c| self.m.arena.is_zero(c)) {
            return Err(self.err(
                point,
                "the point does not move in the Newtonian frame (its velocity is zero): no impact can act on it",
            ));
        }
        let list = |e: &Expr| -> Vec<Expr> {
            match e {
                Expr::Array(a) => a.elems.iter().cloned().collect(),
                other => vec![other.clone()],
            }
        };
        let mut velocities = Vec::new();
        for d in list(directions) {
            let value = self.eval(&d)?;
            let direction = self.vector(&d, value)?;
            let components = self.m.components_in(&direction, n);
            let components = self.mech(&d, components)?;
            if components.iter().all(|&c| self.m.arena.is_zero(c)) {
                return Err(self.err(&d, "an impact is along a direction: this one is zero"));
            }
            let row = self.m.dot(&v, &direction);
            let row = self.mech(&d, row)?;
            if self.m.arena.is_zero(row) {
                return Err(self.err(
                    &d,
                    "the point's velocity has no component along this direction: no speed moves the contact, so no impact can act on it",
                ));
            }
            velocities.push(row);
        }
        let mut coefficients: Vec<Id> = Vec::new();
        for e in list(restitution) {
            let value = self.eval(&e)?;
            let c = self.scalar(&e, value)?;
            if let Some(x) = self.m.arena.as_number(c).map(|n| n.to_f64()) {
                if !(0.0..=1.0).contains(&x) {
                    return Err(self.err(
                        &e,
                        format!("a coefficient of restitution is in [0, 1] (0 plastic, 1 elastic), not {x}"),
                    ));
                }
            }
            let states = self.m.coordinates.iter().chain(&self.m.speeds).any(|&s| self.m.arena.depends_on(c, s));
            if states {
                return Err(
                    self.err(&e, "a coefficient of restitution is a constant expression, not a function of the state")
                );
            }
            coefficients.push(c);
        }
        let coefficients = match coefficients.len() {
            1 => vec![coefficients[0]; velocities.len()],
            k if k == velocities.len() => coefficients,
            k => {
                return Err(self.err(
                    restitution,
                    format!(
                        "{k} coefficients of restitution for {} directions: give one, or one per direction",
                        velocities.len()
                    ),
                ))
            }
        };
        Ok(EventAction::Impact { velocities, restitution: coefficients })
    }
}
