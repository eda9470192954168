//! Rewrites for emission: fewer operations for the same values. Hash-consing
//! already shares equal subexpressions; what it cannot share is structure
//! inside n-ary nodes, which SymPy's `cse` finds and a straight-line program
//! pays for:
//!
//! 1. common factors of a sum's terms (`a b x + a b y + c -> a b (x + y) + c`),
//!    pulled out greedily, the factor in most terms first (a multivariate
//!    Horner scheme), with a common coefficient (`2 x + 2 y -> 2 (x + y)`);
//! 2. a divisor of several products becomes one reciprocal and
//!    multiplications (the symbolic LDL^T solve divides by each pivot many
//!    times, and a division costs several multiplications);
//! 3. pairs of factors that occur in several products (`a b c`, `a b d` share
//!    `a b`), and pairs of terms in several sums (`p + q` in `p + q + r` and
//!    `-p - q`), each made its own node, the most frequent pair first.
//!
//! The result uses nodes the canonical constructors would flatten (a product
//! as a factor of a product, a sum with a coefficient), built with
//! [`Arena::raw`]; it is for the emitter only, never for further algebra.

use super::expr::{Arena, Id, Node};
use super::number::Number;
use super::FxMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

type Factors = Vec<(Id, Number)>;

/// The optimized form of each root, in order.
pub fn optimize(a: &mut Arena, roots: &[Id]) -> Vec<Id> {
    let roots = factor_sums(a, roots);
    let roots = share_reciprocals(a, &roots);
    let roots = share_pairs(a, &roots, Kind::Product);
    share_pairs(a, &roots, Kind::Sum)
}

/// Maps every node reachable from `roots` through `f` (children first), and
/// returns the roots' images.
fn rebuild(a: &mut Arena, roots: &[Id], mut f: impl FnMut(&mut Arena, Id, &FxMap<Id, Id>) -> Id) -> Vec<Id> {
    let mut map: FxMap<Id, Id> = FxMap::default();
    for id in a.reachable(roots) {
        let new = f(a, id, &map);
        map.insert(id, new);
    }
    roots.iter().map(|r| map[r]).collect()
}

/// [`rebuild`] over a graph whose edges `children` gives (the arena's, with
/// some nodes' items rewritten), children first by an explicit-stack
/// depth-first walk (models are too deep for recursion in the compiler).
fn rebuild_graph(
    a: &mut Arena,
    roots: &[Id],
    children: impl Fn(&Arena, Id) -> Vec<Id>,
    mut f: impl FnMut(&mut Arena, Id, &FxMap<Id, Id>) -> Id,
) -> Vec<Id> {
    let mut map: FxMap<Id, Id> = FxMap::default();
    let mut stack: Vec<(Id, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
    while let Some((id, expanded)) = stack.pop() {
        if map.contains_key(&id) {
            continue;
        }
        if expanded {
            let new = f(a, id, &map);
            map.insert(id, new);
        } else {
            stack.push((id, true));
            for c in children(a, id) {
                if !map.contains_key(&c) {
                    stack.push((c, false));
                }
            }
        }
    }
    roots.iter().map(|r| map[r]).collect()
}

/// `id`'s node with its children replaced through `map`, uninterpreted.
fn remap(a: &mut Arena, id: Id, map: &FxMap<Id, Id>) -> Id {
    let m = |c: &Id| map.get(c).copied().unwrap_or(*c);
    let node = match a.node(id) {
        Node::Num(_) | Node::Pi | Node::Sym(_) => return id,
        Node::Add(c, terms) => Node::Add(*c, terms.iter().map(|(t, k)| (m(t), *k)).collect()),
        Node::Mul(fs) => Node::Mul(fs.iter().map(|(b, e)| (m(b), *e)).collect()),
        Node::Pow(x, y) => Node::Pow(m(x), m(y)),
        Node::Call(f, x) => Node::Call(*f, m(x)),
        Node::Atan2(y, x) => Node::Atan2(m(y), m(x)),
    };
    a.raw(node)
}

/// A product of factors, merging equal bases; `flatten` splices products
/// among the factors into it (not for a shared pair, whose point is to stay
/// a factor).
fn product(a: &mut Arena, factors: Factors, flatten: bool) -> Id {
    let mut flat: Factors = Vec::with_capacity(factors.len());
    for (b, e) in factors {
        match a.node(b) {
            _ if !flatten => flat.push((b, e)),
            // A reciprocal (`share_reciprocals`) stays a factor of its own.
            Node::Mul(inner) if e.is_one() && !(inner.len() == 1 && inner[0].1.is_negative()) => {
                flat.extend(inner.iter().copied())
            }
            _ => flat.push((b, e)),
        }
    }
    flat.sort_by_key(|&(b, _)| b);
    let mut merged: Factors = Vec::with_capacity(flat.len());
    for (b, e) in flat {
        match merged.last_mut() {
            Some(last) if last.0 == b => last.1 = last.1.add(e),
            _ => merged.push((b, e)),
        }
    }
    merged.retain(|(_, e)| !e.is_zero());
    match merged.len() {
        0 => a.one,
        1 if merged[0].1.is_one() => merged[0].0,
        _ => a.raw(Node::Mul(merged.into_boxed_slice())),
    }
}

/// `constant + sum(k * term)`, merging equal terms.
fn sum(a: &mut Arena, constant: Number, mut terms: Vec<(Id, Number)>) -> Id {
    terms.sort_by_key(|&(t, _)| t);
    let mut merged: Vec<(Id, Number)> = Vec::with_capacity(terms.len());
    for (t, k) in terms {
        match merged.last_mut() {
            Some(last) if last.0 == t => last.1 = last.1.add(k),
            _ => merged.push((t, k)),
        }
    }
    merged.retain(|(_, k)| !k.is_zero());
    match merged.len() {
        0 => a.num(constant),
        1 if constant.is_zero() && merged[0].1.is_one() => merged[0].0,
        _ => a.raw(Node::Add(constant, merged.into_boxed_slice())),
    }
}

fn factors_of(a: &Arena, t: Id) -> Factors {
    match a.node(t) {
        Node::Mul(fs) => fs.to_vec(),
        _ => vec![(t, Number::ONE)],
    }
}

/// A positive integer power: one power of the base can be taken out.
fn divisible(e: Number) -> bool {
    e.is_integer() && !e.is_negative() && !e.is_zero()
}

fn factor_sums(a: &mut Arena, roots: &[Id]) -> Vec<Id> {
    rebuild(a, roots, |a, id, map| {
        let id = remap(a, id, map);
        match a.node(id).clone() {
            Node::Add(c, terms) if terms.len() > 1 => {
                let terms: Vec<(Factors, Number)> = terms.iter().map(|&(t, k)| (factors_of(a, t), k)).collect();
                factor(a, c, terms)
            }
            _ => id,
        }
    })
}

/// Greedy factoring of `c + sum(k_i prod(f_i))`.
fn factor(a: &mut Arena, c: Number, terms: Vec<(Factors, Number)>) -> Id {
    let mut count: FxMap<Id, usize> = FxMap::default();
    for (fs, _) in &terms {
        // Taking the base out of a term that is the base alone saves nothing.
        let bare = fs.len() == 1 && fs[0].1.is_one();
        for &(b, e) in fs {
            if divisible(e) && !bare {
                *count.entry(b).or_default() += 1;
            }
        }
    }
    let best = count.iter().filter(|&(_, &n)| n > 1).max_by_key(|&(b, &n)| (n, Reverse(*b))).map(|(b, _)| *b);
    let Some(best) = best else {
        let built: Vec<(Id, Number)> = terms.into_iter().map(|(fs, k)| (product(a, fs, true), k)).collect();
        return sum(a, c, built);
    };
    let (mut with, mut rest): (Vec<_>, Vec<_>) =
        terms.into_iter().partition(|(fs, _)| fs.iter().any(|&(b, e)| b == best && divisible(e)));
    for (fs, _) in &mut with {
        for f in fs.iter_mut() {
            if f.0 == best && divisible(f.1) {
                f.1 = f.1.sub(Number::ONE);
            }
        }
        fs.retain(|(_, e)| !e.is_zero());
    }
    // A coefficient common to the grouped terms (up to sign) goes outside.
    let scale = with[0].1.abs();
    let common = !scale.is_one() && with.iter().all(|(_, k)| k.abs() == scale);
    let outer = if common {
        for (_, k) in &mut with {
            *k = if k.is_negative() { Number::MINUS_ONE } else { Number::ONE };
        }
        scale
    } else {
        Number::ONE
    };
    let inner = factor(a, Number::ZERO, with);
    let grouped = product(a, vec![(best, Number::ONE), (inner, Number::ONE)], true);
    rest.push((vec![(grouped, Number::ONE)], outer));
    factor(a, c, rest)
}

/// A divisor used by several products becomes one reciprocal and
/// multiplications (a division costs several multiplications).
fn share_reciprocals(a: &mut Arena, roots: &[Id]) -> Vec<Id> {
    let mut count: FxMap<Id, usize> = FxMap::default();
    for id in a.reachable(roots) {
        if let Node::Mul(fs) = a.node(id) {
            for &(b, e) in fs.iter() {
                if e == Number::MINUS_ONE {
                    *count.entry(b).or_default() += 1;
                }
            }
        }
    }
    let mut reciprocal: FxMap<Id, Id> = FxMap::default();
    rebuild(a, roots, |a, id, map| {
        let Node::Mul(fs) = a.node(id).clone() else { return remap(a, id, map) };
        if !fs.iter().any(|&(b, e)| e == Number::MINUS_ONE && count[&b] > 1) {
            return remap(a, id, map);
        }
        let mut items = Vec::with_capacity(fs.len());
        for &(b, e) in fs.iter() {
            let base = map.get(&b).copied().unwrap_or(b);
            if e == Number::MINUS_ONE && count[&b] > 1 {
                let r =
                    *reciprocal.entry(base).or_insert_with(|| a.raw(Node::Mul(Box::new([(base, Number::MINUS_ONE)]))));
                items.push((r, Number::ONE));
            } else {
                items.push((base, e));
            }
        }
        product(a, items, false)
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Product,
    Sum,
}

/// An element of a product (a factor) or of a sum (a term with its
/// coefficient).
type Item = (Id, Number);

/// A pair key: two items in id order; for sums normalized so that the first
/// coefficient is 1 (the pair's multiple in the node is the first's).
type Pair = (Item, Item);

fn pair_key(kind: Kind, x: Item, y: Item) -> Option<(Pair, Number)> {
    let (x, y) = if x.0 <= y.0 { (x, y) } else { (y, x) };
    match kind {
        // Positive powers only: a shared quotient is not worth the care.
        Kind::Product => (!x.1.is_negative() && !y.1.is_negative()).then_some(((x, y), Number::ONE)),
        Kind::Sum => {
            // Signs only: a float ratio of coefficients is not exact.
            let unit = |k: Number| k.is_one() || k == Number::MINUS_ONE;
            if !unit(x.1) || !unit(y.1) {
                return None;
            }
            let m = x.1;
            let second = if m.is_one() { y.1 } else { y.1.neg() };
            Some((((x.0, Number::ONE), (y.0, second)), m))
        }
    }
}

/// A pair to share: how many nodes hold it, its items' ids (ties go to the
/// oldest), and its index in the list of keys.
type Candidate = (usize, Reverse<(u32, u32)>, usize);

/// Greedy pairwise sharing inside products or sums (see the module docs).
fn share_pairs(a: &mut Arena, roots: &[Id], kind: Kind) -> Vec<Id> {
    // The nodes to work on, with their items.
    let order = a.reachable(roots);
    let mut nodes: Vec<(Id, Number, Vec<Item>)> = Vec::new();
    for &id in &order {
        match (kind, a.node(id)) {
            (Kind::Product, Node::Mul(fs)) if fs.len() > 2 => nodes.push((id, Number::ZERO, fs.to_vec())),
            (Kind::Sum, Node::Add(c, ts)) if ts.len() > 2 => nodes.push((id, *c, ts.to_vec())),
            _ => {}
        }
    }
    let mut holders: FxMap<Pair, Vec<usize>> = FxMap::default();
    for (n, (_, _, items)) in nodes.iter().enumerate() {
        for i in 0..items.len() {
            for j in i + 1..items.len() {
                if let Some((key, _)) = pair_key(kind, items[i], items[j]) {
                    holders.entry(key).or_default().push(n);
                }
            }
        }
    }
    let mut heap: BinaryHeap<Candidate> = BinaryHeap::new();
    let mut keys: Vec<Pair> = Vec::new();
    for (key, h) in &holders {
        if h.len() > 1 {
            heap.push((h.len(), Reverse((key.0 .0 .0, key.1 .0 .0)), keys.len()));
            keys.push(*key);
        }
    }
    // Where the pair's items sit in a node, if both still do, and the
    // pair's multiple there.
    // (A node's items have distinct ids: find each, then compare keys.)
    let find = |items: &[Item], key: &Pair| -> Option<(usize, usize, Number)> {
        let i = items.iter().position(|it| it.0 == key.0 .0)?;
        let j = items.iter().position(|it| it.0 == key.1 .0)?;
        match pair_key(kind, items[i], items[j]) {
            Some((k, m)) if k == *key && i != j => Some((i, j, m)),
            _ => None,
        }
    };
    while let Some((listed, _, k)) = heap.pop() {
        let key = keys[k];
        let mut holding: Vec<usize> = holders[&key].clone();
        holding.sort_unstable();
        holding.dedup();
        holding.retain(|&n| find(&nodes[n].2, &key).is_some());
        if holding.len() < 2 {
            continue;
        }
        if holding.len() < listed {
            // Stale: try again with the true count.
            heap.push((holding.len(), Reverse((key.0 .0 .0, key.1 .0 .0)), k));
            holders.insert(key, holding);
            continue;
        }
        let shared = match kind {
            Kind::Product => product(a, vec![key.0, key.1], false),
            Kind::Sum => sum(a, Number::ZERO, vec![key.0, key.1]),
        };
        // Its items are rebuilt like every other node's.
        nodes.push((shared, Number::ZERO, vec![key.0, key.1]));
        for &n in &holding {
            let (i, j, m) = find(&nodes[n].2, &key).expect("checked above");
            let items = &mut nodes[n].2;
            let (hi, lo) = if i > j { (i, j) } else { (j, i) };
            items.remove(hi);
            items.remove(lo);
            let new_item = (shared, if kind == Kind::Product { Number::ONE } else { m });
            for &other in items.iter() {
                if let Some((nk, _)) = pair_key(kind, new_item, other) {
                    let h = holders.entry(nk).or_default();
                    h.push(n);
                    if h.len() > 1 {
                        heap.push((h.len(), Reverse((nk.0 .0 .0, nk.1 .0 .0)), keys.len()));
                        keys.push(nk);
                    }
                }
            }
            items.push(new_item);
        }
        holders.insert(key, Vec::new());
    }
    let replaced: FxMap<Id, usize> = nodes.iter().enumerate().map(|(n, (id, _, _))| (*id, n)).collect();
    let children = |a: &Arena, id: Id| -> Vec<Id> {
        match replaced.get(&id) {
            Some(&n) => nodes[n].2.iter().map(|&(t, _)| t).collect(),
            None => {
                let mut c = Vec::new();
                a.for_each_child(id, |x| c.push(x));
                c
            }
        }
    };
    rebuild_graph(a, roots, children, |a, id, map| match replaced.get(&id) {
        Some(&n) => {
            let m = |c: Id| map.get(&c).copied().unwrap_or(c);
            let items: Vec<Item> = nodes[n].2.iter().map(|&(t, k)| (m(t), k)).collect();
            match kind {
                Kind::Product => product(a, items, false),
                Kind::Sum => sum(a, nodes[n].1, items),
            }
        }
        None => remap(a, id, map),
    })
}

#[cfg(test)]
mod tests {
    use super::super::diff::evaluate;
    use super::*;
    use std::collections::HashMap;

    /// Operations a straight-line program spends on the DAG of `roots`
    /// (each node once), as the emitter counts them.
    fn ops(a: &Arena, roots: &[Id]) -> usize {
        a.reachable(roots)
            .iter()
            .map(|&id| match a.node(id) {
                Node::Add(c, ts) => {
                    ts.len() - 1 + ts.iter().filter(|(_, k)| !k.abs().is_one()).count() + !c.is_zero() as usize
                }
                Node::Mul(fs) => {
                    fs.iter()
                        .map(|(_, e)| e.abs().as_integer().filter(|&p| p <= 4).unwrap_or(2) as usize)
                        .sum::<usize>()
                        - 1
                }
                Node::Num(_) | Node::Pi | Node::Sym(_) => 0,
                _ => 1,
            })
            .sum()
    }

    #[test]
    fn factoring_and_pairs_keep_values_and_save_operations() {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let sources = [
            "g*m2*l*cos(q) + g*m3*l*cos(q) + g*m4*l*cos(q) + 2*x*y - 2*x*z",
            "l*m2*x*y*sin(q) + l*m3*x*y*cos(q)",
            "p + q + r",
            "-p - q + 3",
        ];
        let roots: Vec<Id> = sources.iter().map(|s| a.parse(s, &mut syms).unwrap()).collect();
        let before = ops(&a, &roots);
        let new = optimize(&mut a, &roots);
        let after = ops(&a, &new);
        assert!(after < before, "{after} operations after, {before} before");
        let values: Vec<f64> = (0..a.symbol_count()).map(|i| 0.3 + 0.17 * i as f64).collect();
        let (x, y) = (evaluate(&a, &roots, &values), evaluate(&a, &new, &values));
        for (x, y) in x.iter().zip(&y) {
            assert!((x - y).abs() < 1e-14 * x.abs().max(1.0), "{x} vs {y}");
        }
    }
}
