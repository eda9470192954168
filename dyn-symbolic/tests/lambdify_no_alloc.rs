//! `Lambdified::eval` allocates nothing: a counting global allocator sees
//! every allocation of this test binary.

use dyn_symbolic::lambdify::lambdify;
use dyn_symbolic::sym::{Arena, Node};
use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn eval_does_not_allocate() {
    let mut a = Arena::new();
    let mut syms = HashMap::new();
    let exprs: Vec<_> = ["m*l^2*cos(q)^2 + sqrt(g)", "-m*g*l*sin(q)/(1 + q^2)", "atan2(q, l)*exp(m)"]
        .iter()
        .map(|e| a.parse(e, &mut syms).unwrap())
        .collect();
    let args: Vec<_> = ["g", "l", "m", "q"]
        .iter()
        .map(|n| match a.node(syms[*n]) {
            Node::Sym(s) => *s,
            _ => unreachable!(),
        })
        .collect();
    let mut f = lambdify(&mut a, &args, &exprs).unwrap();
    let mut out = [0.0; 3];
    // The guard sees an allocation when there is one.
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(vec![1u8; 3]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for i in 0..1000 {
        let q = i as f64 * 1e-3;
        f.eval(std::hint::black_box(&[9.81, 0.7, 1.3, q]), &mut out).unwrap();
        std::hint::black_box(out);
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), before, "allocations in eval");
}
