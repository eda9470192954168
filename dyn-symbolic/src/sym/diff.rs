//! Differentiation and substitution: forward passes over the DAG with a memo.
//!
//! [`Derivation`] differentiates along a direction given by the derivative of
//! every symbol: `d/ds` is the direction `s -> 1`, a total time derivative is
//! `q -> q'`, `u -> u'`, ... The memo lives as long as the `Derivation`, so
//! repeated requests (every partial velocity, every acceleration) share work.

use super::expr::{Arena, Func, Id, MathError, Node, SymId};
use super::fxhash::{FxMap, FxSet};
use super::number::Number;
use super::symset::SymSet;

/// A derivative along a direction (the rate of each symbol that moves),
/// with the memo of what it has differentiated.
#[derive(Clone)]
pub struct Derivation {
    rates: FxMap<SymId, Id>,
    moving: SymSet,
    memo: FxMap<Id, Id>,
}

impl Derivation {
    /// Differentiation with respect to one symbol.
    pub fn wrt(arena: &Arena, s: SymId) -> Derivation {
        Derivation::along(arena, [(s, arena.one)])
    }

    /// Differentiation along `sum(rate_s * d/ds)`; symbols not listed are
    /// constant.
    pub fn along(arena: &Arena, rates: impl IntoIterator<Item = (SymId, Id)>) -> Derivation {
        let mut moving = SymSet::default();
        let mut map = FxMap::default();
        for (s, r) in rates {
            if !arena.is_zero(r) {
                moving.insert(s);
                map.insert(s, r);
            }
        }
        Derivation { rates: map, moving, memo: FxMap::default() }
    }

    /// The derivative of `root`: zero without a walk when `root` depends on
    /// no moving symbol, memoized across calls.
    pub fn apply(&mut self, arena: &mut Arena, root: Id) -> Result<Id, MathError> {
        if !arena.free(root).intersects(&self.moving) {
            return Ok(arena.zero);
        }
        if let Some(&d) = self.memo.get(&root) {
            return Ok(d);
        }
        // Forward over the nodes that depend on a moving symbol.
        let order = reachable_where(arena, root, |a, id| a.free(id).intersects(&self.moving));
        for id in order {
            if self.memo.contains_key(&id) {
                continue;
            }
            let d = self.derive_node(arena, id)?;
            self.memo.insert(id, d);
        }
        Ok(self.memo[&root])
    }

    fn d(&self, arena: &Arena, id: Id) -> Id {
        if !arena.free(id).intersects(&self.moving) {
            return arena.zero;
        }
        self.memo[&id]
    }

    fn derive_node(&self, a: &mut Arena, id: Id) -> Result<Id, MathError> {
        Ok(match a.node(id).clone() {
            Node::Num(_) | Node::Pi => a.zero,
            Node::Sym(s) => self.rates.get(&s).copied().unwrap_or(a.zero),
            Node::Add(_, terms) => {
                let items: Vec<_> = terms.iter().map(|&(t, k)| (self.d(a, t), k)).collect();
                a.add_terms(Number::ZERO, items)
            }
            Node::Mul(fs) => {
                // sum_i e_i * b_i' * b_i^(e_i - 1) * prod_{j != i} b_j^e_j
                let mut terms = Vec::new();
                for (i, &(b, e)) in fs.iter().enumerate() {
                    let db = self.d(a, b);
                    if a.is_zero(db) {
                        continue;
                    }
                    let mut parts = vec![db];
                    for (j, &(bj, ej)) in fs.iter().enumerate() {
                        let ex = if i == j { ej.sub(Number::ONE) } else { ej };
                        parts.push(a.powr(bj, ex)?);
                    }
                    let prod = a.mul_all(parts);
                    terms.push((prod, e));
                }
                a.add_terms(Number::ZERO, terms)
            }
            Node::Pow(b, e) => {
                // d(b^e) = b^e * (e' ln b + e b' / b)
                let (db, de) = (self.d(a, b), self.d(a, e));
                let ln_b = a.call(Func::Ln, b)?;
                let t1 = a.mul(de, ln_b);
                let inv_b = a.recip(b)?;
                let t2 = a.mul_all([e, db, inv_b]);
                let s = a.add(t1, t2);
                a.mul(id, s)
            }
            Node::Call(f, x) => {
                let dx = self.d(a, x);
                let outer = match f {
                    Func::Sin => a.call(Func::Cos, x)?,
                    Func::Cos => {
                        let s = a.call(Func::Sin, x)?;
                        a.neg(s)
                    }
                    Func::Tan => {
                        let t2 = a.powi(id, 2)?;
                        a.add(a.one, t2)
                    }
                    Func::Asin | Func::Acos => {
                        let x2 = a.powi(x, 2)?;
                        let one_minus = a.sub(a.one, x2);
                        let r = a.powr(one_minus, Number::Rational(-1, 2))?;
                        if f == Func::Asin {
                            r
                        } else {
                            a.neg(r)
                        }
                    }
                    Func::Atan => {
                        let x2 = a.powi(x, 2)?;
                        let s = a.add(a.one, x2);
                        a.recip(s)?
                    }
                    Func::Exp => id,
                    Func::Ln => a.recip(x)?,
                    Func::Abs => a.call(Func::Sign, x)?,
                    // Zero almost everywhere, as SymPy's derivative away from 0.
                    Func::Sign | Func::Heaviside => a.zero,
                };
                a.mul(outer, dx)
            }
            Node::Atan2(y, x) => {
                // (x y' - y x') / (x^2 + y^2)
                let (dy, dx) = (self.d(a, y), self.d(a, x));
                let xdy = a.mul(x, dy);
                let ydx = a.mul(y, dx);
                let num = a.sub(xdy, ydx);
                let x2 = a.powi(x, 2)?;
                let y2 = a.powi(y, 2)?;
                let den = a.add(x2, y2);
                a.div(num, den)?
            }
        })
    }
}

/// Replaces symbols by expressions, rebuilding (and re-simplifying) every node
/// above them.
pub struct Substitution {
    map: FxMap<SymId, Id>,
    touched: SymSet,
    memo: FxMap<Id, Id>,
}

impl Substitution {
    /// Replaces each symbol of `map` by its expression; the others stay.
    pub fn new(map: impl IntoIterator<Item = (SymId, Id)>) -> Substitution {
        let map: FxMap<SymId, Id> = map.into_iter().collect();
        let mut touched = SymSet::default();
        for s in map.keys() {
            touched.insert(*s);
        }
        Substitution { map, touched, memo: FxMap::default() }
    }

    /// `root` with the symbols replaced, in canonical form; memoized across
    /// calls.
    pub fn apply(&mut self, arena: &mut Arena, root: Id) -> Result<Id, MathError> {
        if !arena.free(root).intersects(&self.touched) {
            return Ok(root);
        }
        if let Some(&r) = self.memo.get(&root) {
            return Ok(r);
        }
        let order = reachable_where(arena, root, |a, id| a.free(id).intersects(&self.touched));
        for id in order {
            if self.memo.contains_key(&id) {
                continue;
            }
            let new = match *arena.node(id) {
                Node::Sym(s) => self.map.get(&s).copied().unwrap_or(id),
                _ => {
                    // Children not depending on the substituted symbols stay.
                    let memo = &self.memo;
                    arena.rebuild(id, &|c: Id| memo.get(&c).copied().unwrap_or(c))?
                }
            };
            self.memo.insert(id, new);
        }
        Ok(self.memo[&root])
    }
}

/// Nodes reachable from `root` through nodes satisfying `keep`, in increasing
/// id order (children first).
fn reachable_where(arena: &Arena, root: Id, keep: impl Fn(&Arena, Id) -> bool) -> Vec<Id> {
    let mut seen = FxSet::default();
    let mut stack = vec![root];
    let mut out = Vec::new();
    while let Some(id) = stack.pop() {
        if !keep(arena, id) || !seen.insert(id) {
            continue;
        }
        out.push(id);
        arena.for_each_child(id, |c| stack.push(c));
    }
    out.sort_unstable();
    out
}

/// Numeric evaluation of several roots at once; `values[s]` is the value of
/// symbol `s`.
pub fn evaluate(arena: &Arena, roots: &[Id], values: &[f64]) -> Vec<f64> {
    // One root (the emitter's constant folding): walk only its own nodes.
    let order = if roots.len() == 1 { reachable_where(arena, roots[0], |_, _| true) } else { arena.reachable(roots) };
    let mut val: FxMap<Id, f64> = FxMap::default();
    for &id in &order {
        let v = match arena.node(id) {
            Node::Num(n) => n.to_f64(),
            Node::Pi => std::f64::consts::PI,
            Node::Sym(s) => values.get(s.0 as usize).copied().unwrap_or(f64::NAN),
            Node::Add(c, terms) => terms.iter().fold(c.to_f64(), |acc, (t, k)| acc + k.to_f64() * val[t]),
            Node::Mul(fs) => fs.iter().fold(1.0, |acc, (b, e)| {
                let x = val[b];
                acc * match e {
                    Number::Rational(p, 1) => x.powi(*p as i32),
                    Number::Rational(1, 2) => x.sqrt(),
                    _ => x.powf(e.to_f64()),
                }
            }),
            Node::Pow(b, e) => val[b].powf(val[e]),
            Node::Call(f, x) => f.eval(val[x]),
            Node::Atan2(y, x) => val[y].atan2(val[x]),
        };
        val.insert(id, v);
    }
    roots.iter().map(|r| val[r]).collect()
}
