//! Simplification on the arena: [`expand`] (products of sums multiplied
//! out), [`trigsimp`] (the Pythagorean identity and the cancellations it
//! enables) and [`simplify`] (the one after the other). What the seed's
//! `simplify()` and `trigsimp()` calls need, nothing more: angle sums stay as
//! products of sines and cosines, and no `log` or power rules are applied.

#![warn(missing_docs)]

use super::expr::{Arena, Func, Id, Node};
use super::fxhash::FxMap;
use super::number::Number;

/// Products of sums multiplied out, and positive integer powers (up to the
/// 8th) of sums (SymPy's `expand`, without its `log` and power rules).
pub fn expand(a: &mut Arena, id: Id) -> Id {
    expand_memo(a, id, &mut FxMap::default())
}

/// [`expand`] then [`trigsimp`].
pub fn simplify(a: &mut Arena, id: Id) -> Id {
    let e = expand(a, id);
    trigsimp(a, e)
}

/// The Pythagorean identity applied everywhere: in every sum, pairs of
/// terms `c X sin(a)^2 + c X cos(a)^2` become `c X` until none is left (so
/// that `sin(q1)^2 cos(q2) + cos(q1)^2 cos(q2)` is `cos(q2)`, and the four
/// terms of `(c3 c4 - s3 s4)^2 + (s3 c4 + c3 s4)^2` expanded are 1),
/// children first, and a divisor common to a sum's terms cancels. Nothing
/// else: angle sums and products of sines are left as they are.
pub fn trigsimp(a: &mut Arena, id: Id) -> Id {
    pythagoras(a, id, &mut FxMap::default())
}

/// [`expand`] of `id`, each node once (`memo`).
fn expand_memo(a: &mut Arena, id: Id, memo: &mut FxMap<Id, Id>) -> Id {
    if let Some(&done) = memo.get(&id) {
        return done;
    }
    let out = match a.node(id).clone() {
        Node::Add(c, terms) => {
            let items: Vec<(Id, Number)> = terms.iter().map(|&(t, k)| (expand_memo(a, t, memo), k)).collect();
            a.add_terms(c, items)
        }
        Node::Mul(fs) => {
            let mut acc = a.one;
            for &(b, e) in fs.iter() {
                let b = expand_memo(a, b, memo);
                match e {
                    Number::Rational(n, 1) if (1..=8).contains(&n) && matches!(a.node(b), Node::Add(..)) => {
                        for _ in 0..n {
                            acc = distribute(a, acc, b);
                        }
                    }
                    e => {
                        let p = a.powr(b, e).unwrap_or(b);
                        acc = distribute(a, acc, p);
                    }
                }
            }
            acc
        }
        _ => {
            let mut children = Vec::new();
            a.for_each_child(id, |c| children.push(c));
            let map: FxMap<Id, Id> = children.iter().map(|&c| (c, expand_memo(a, c, memo))).collect();
            a.rebuild(id, &|c| map.get(&c).copied().unwrap_or(c)).unwrap_or(id)
        }
    };
    memo.insert(id, out);
    out
}

/// `x y` with sums on either side multiplied out.
fn distribute(a: &mut Arena, x: Id, y: Id) -> Id {
    for (sum, other) in [(x, y), (y, x)] {
        if let Node::Add(c, terms) = a.node(sum).clone() {
            let mut items: Vec<(Id, Number)> = terms.iter().map(|&(t, k)| (distribute(a, t, other), k)).collect();
            if !c.is_zero() {
                items.push((other, c));
            }
            return a.add_terms(Number::ZERO, items);
        }
    }
    a.mul(x, y)
}

fn pythagoras(a: &mut Arena, id: Id, memo: &mut FxMap<Id, Id>) -> Id {
    if let Some(&done) = memo.get(&id) {
        return done;
    }
    let mut children = Vec::new();
    a.for_each_child(id, |c| children.push(c));
    let out = if children.is_empty() {
        id
    } else {
        let images: Vec<(Id, Id)> = children.iter().map(|&c| (c, pythagoras(a, c, memo))).collect();
        let map: FxMap<Id, Id> = images.into_iter().collect();
        let rebuilt = a.rebuild(id, &|c| map.get(&c).copied().unwrap_or(c)).unwrap_or(id);
        combine(a, rebuilt)
    };
    memo.insert(id, out);
    out
}

/// The factors of a product term (`x` alone is `x^1`).
fn factors_of(a: &Arena, t: Id) -> Vec<(Id, Number)> {
    match a.node(t) {
        Node::Mul(fs) => fs.to_vec(),
        _ => vec![(t, Number::ONE)],
    }
}

/// In a product `(X g + Y g) / g`, a divisor `g` common to every term of a
/// sum cancels (the solved kinematics' `cos(q2)` once the Pythagorean
/// identity has made it visible).
fn cancel(a: &mut Arena, id: Id) -> Id {
    let Node::Mul(fs) = a.node(id).clone() else { return id };
    let mut fs = fs.to_vec();
    for s in 0..fs.len() {
        let (sum, e) = fs[s];
        let Node::Add(c, terms) = a.node(sum).clone() else { continue };
        if !c.is_zero() || e != Number::ONE {
            continue;
        }
        for d in 0..fs.len() {
            let (g, k) = fs[d];
            if d == s || !k.is_negative() {
                continue;
            }
            let divisible =
                terms.iter().all(|&(t, _)| factors_of(a, t).iter().any(|&(b, x)| b == g && x == Number::ONE));
            if !divisible {
                continue;
            }
            // Each term divided by g; the divisor's power raised by one.
            let reduced: Vec<(Id, Number)> = terms
                .iter()
                .map(|&(t, kt)| {
                    let rest: Vec<Id> = factors_of(a, t)
                        .into_iter()
                        .filter(|&(b, _)| b != g)
                        .map(|(b, x)| a.powr(b, x).unwrap_or(b))
                        .collect();
                    (a.mul_all(rest), kt)
                })
                .collect();
            let new_sum = a.add_terms(Number::ZERO, reduced);
            fs[s] = (new_sum, Number::ONE);
            fs[d] = (g, k.add(Number::ONE));
            let parts: Vec<Id> =
                fs.iter().filter(|(_, x)| !x.is_zero()).map(|&(b, x)| a.powr(b, x).unwrap_or(b)).collect();
            return a.mul_all(parts);
        }
    }
    id
}

/// A term `X sin(a)^2` (or `cos`) as `X`'s factors, the function and `a`.
type Squared = (Vec<(Id, Number)>, Func, Id);

/// In a sum, each `c X sin(a)^2` with a matching `c X cos(a)^2` -> `c X`;
/// in a product, a common divisor of a sum's terms cancels.
fn combine(a: &mut Arena, id: Id) -> Id {
    // Until nothing pairs: `c2 c4 + s2 c4 + s4` pairs to `c4 + s4`, then 1.
    let mut current = id;
    for _ in 0..16 {
        let next = combine_once(a, current);
        if next == current {
            break;
        }
        current = next;
    }
    current
}

/// Each way of writing term `t` as `X sin(a)^2` or `X cos(a)^2`.
fn squares(a: &Arena, t: Id) -> Vec<Squared> {
    let factors = factors_of(a, t);
    factors
        .iter()
        .enumerate()
        .filter_map(|(k, &(b, e))| match (a.node(b), e) {
            (Node::Call(f @ (Func::Sin | Func::Cos), x), Number::Rational(2, 1)) => {
                let mut rest = factors.clone();
                rest.remove(k);
                Some((rest, *f, *x))
            }
            _ => None,
        })
        .collect()
}

/// One pass of [`combine`]: each pair `c X sin(a)^2 + c X cos(a)^2` of a
/// sum becomes `c X` (any squared factor of a term may pair).
fn combine_once(a: &mut Arena, id: Id) -> Id {
    if matches!(a.node(id), Node::Mul(_)) {
        return cancel(a, id);
    }
    let Node::Add(constant, terms) = a.node(id).clone() else { return id };
    // A term's product may be new (a rebuilt sum's sign moves out of it).
    let terms: Vec<(Id, Number)> = terms.iter().map(|&(t, k)| (cancel(a, t), k)).collect();
    let splits: Vec<Vec<Squared>> = terms.iter().map(|&(t, _)| squares(a, t)).collect();
    let mut used = vec![false; terms.len()];
    let mut out: Vec<(Id, Number)> = Vec::new();
    for i in 0..terms.len() {
        if used[i] {
            continue;
        }
        let (ti, ki) = terms[i];
        let partner = splits[i].iter().find_map(|(rest_i, fi, xi)| {
            (i + 1..terms.len())
                .find(|&j| {
                    !used[j]
                        && terms[j].1 == ki
                        && splits[j].iter().any(|(rest_j, fj, xj)| fj != fi && xj == xi && rest_j == rest_i)
                })
                .map(|j| (j, rest_i.clone()))
        });
        used[i] = true;
        match partner {
            Some((j, rest)) => {
                used[j] = true;
                let parts: Vec<Id> = rest.iter().map(|&(b, e)| a.powr(b, e).unwrap_or(b)).collect();
                let cofactor = a.mul_all(parts);
                out.push((cofactor, ki));
            }
            None => out.push((ti, ki)),
        }
    }
    a.add_terms(constant, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// `f` of the parsed `text`, printed.
    fn through(f: fn(&mut Arena, Id) -> Id, text: &str) -> String {
        let mut a = Arena::new();
        let e = a.parse(text, &mut HashMap::new()).unwrap();
        let r = f(&mut a, e);
        a.print(r)
    }

    #[test]
    fn expand_multiplies_out_products_and_powers_of_sums() {
        assert_eq!(through(expand, "(x + y)*(x - y)"), through(expand, "x^2 - y^2"));
        assert_eq!(through(expand, "(x + 1)^2 - x^2 - 2*x"), "1");
    }

    #[test]
    fn trigsimp_applies_the_pythagorean_identity() {
        assert_eq!(through(trigsimp, "sin(a)^2*cos(b) + cos(a)^2*cos(b)"), "cos(b)");
        assert_eq!(through(trigsimp, "u/(sin(a)^2 + cos(a)^2)"), "u");
        // Nothing to pair: left as it is.
        assert_eq!(through(trigsimp, "sin(a)^2 + cos(a)"), "sin(a)^2 + cos(a)");
    }

    #[test]
    fn simplify_expands_then_applies_the_identity() {
        let angle_sum = "(cos(a)*cos(b) - sin(a)*sin(b))^2 + (sin(a)*cos(b) + cos(a)*sin(b))^2";
        assert_eq!(through(simplify, angle_sum), "1");
        assert_eq!(through(trigsimp, "(x + y)^2 - x^2"), "(x + y)^2 - x^2");
    }
}
