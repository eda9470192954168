//! Collecting a sum by its terms: `sum_k c_k * e_k` with every `e_k` split
//! into its terms, and the coefficients of equal terms added first. Kane's
//! sums over bodies (`sum m_k v_r.v_s`) repeat the same dot products with
//! different masses; collecting gives `(m_1 + m_2 + ...) * X` instead of
//! `m_1 X + m_2 X + ...`, and the mass sums themselves are shared.

use super::expr::{Arena, Id, Node};
use super::number::Number;
use std::collections::HashMap;

/// A sum being gathered term by term (see the module): the coefficients of
/// equal terms are added before they multiply the term.
#[derive(Default)]
pub struct Collector {
    order: Vec<Id>,
    coefficients: HashMap<Id, Vec<Id>>,
}

impl Collector {
    /// Adds `coef * expr`.
    pub fn add(&mut self, a: &mut Arena, coef: Id, expr: Id) {
        if a.is_zero(coef) || a.is_zero(expr) {
            return;
        }
        let terms: Vec<(Id, Number)> = match a.node(expr).clone() {
            Node::Add(c, terms) => {
                let mut v: Vec<(Id, Number)> = terms.to_vec();
                if !c.is_zero() {
                    v.push((a.one, c));
                }
                v
            }
            Node::Num(n) => vec![(a.one, n)],
            _ => vec![(expr, Number::ONE)],
        };
        for (t, k) in terms {
            let c = a.scale(coef, k);
            match self.coefficients.get_mut(&t) {
                Some(list) => list.push(c),
                None => {
                    self.order.push(t);
                    self.coefficients.insert(t, vec![c]);
                }
            }
        }
    }

    /// The collected sum, `sum over terms t of (t's coefficients added) * t`,
    /// in the order the terms first came.
    pub fn finish(self, a: &mut Arena) -> Id {
        let mut parts = Vec::with_capacity(self.order.len());
        for t in self.order {
            let coef = a.add_all(self.coefficients[&t].iter().copied());
            parts.push(a.mul(coef, t));
        }
        a.add_all(parts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_terms_share_one_coefficient_sum() {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let x = a.parse("cos(q)*l", &mut syms).unwrap();
        let y = a.parse("sin(q) + 2*cos(q)*l", &mut syms).unwrap();
        let m1 = a.parse("m1", &mut syms).unwrap();
        let m2 = a.parse("m2", &mut syms).unwrap();
        let mut c = Collector::default();
        c.add(&mut a, m1, x);
        c.add(&mut a, m2, y);
        let got = c.finish(&mut a);
        let want = a.parse("(m1 + 2*m2)*cos(q)*l + m2*sin(q)", &mut syms).unwrap();
        assert_eq!(a.print(got), a.print(want));
    }
}
