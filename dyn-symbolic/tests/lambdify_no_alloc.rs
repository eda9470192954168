//! `Lambdified::eval` allocates nothing: a counting global allocator counts
//! the allocations of each thread (the test harness's own threads allocate
//! while a test runs).

use dyn_symbolic::lambdify::lambdify;
use dyn_symbolic::sym::{Arena, Node};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::collections::HashMap;

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the thread-local may be gone while a thread shuts down.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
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
    let before = allocations();
    std::hint::black_box(vec![1u8; 3]);
    assert!(allocations() > before);
    let before = allocations();
    for i in 0..1000 {
        let q = i as f64 * 1e-3;
        f.eval(std::hint::black_box(&[9.81, 0.7, 1.3, q]), &mut out).unwrap();
        std::hint::black_box(out);
    }
    assert_eq!(allocations(), before, "allocations in eval");
}
