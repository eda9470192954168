//! The generated functions allocate nothing: a counting global allocator
//! sees zero allocations across many calls of `rhs`, `mass_matrix`,
//! `forcing` and the full forms.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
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

pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

use crate::models;

use models::*;

#[test]
fn the_counter_sees_allocations() {
    // Guards the guard: a Vec must be counted.
    let n = allocations_during(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        drop(v);
    });
    assert_eq!(n, 1);
}

#[test]
fn generated_functions_do_not_allocate() {
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let r = Cart10Specifieds { F: 0.3 };
    let mut x = [0.2; 22];
    let n = allocations_during(|| {
        for i in 0..1000 {
            x[0] = i as f64 * 1e-3;
            let dx = Cart10::rhs(0.0, std::hint::black_box(&x), &r, &p).unwrap();
            let m = Cart10::mass_matrix(&x, &r, &p);
            let f = Cart10::forcing(&x, &r, &p);
            let mf = Cart10::mass_matrix_full(&x, &r, &p);
            let ff = Cart10::forcing_full(&x, &r, &p);
            std::hint::black_box((dx, m, f, mf, ff));
        }
    });
    assert_eq!(n, 0, "allocations in generated functions");

    // The Jacobian on the interpreter (its slots are a fixed-size array).
    let p = Cart3TapeConstants::from_array(&[9.81, 1.0, 0.7, 0.4, 1.3, 1.0, 0.8, 0.6]);
    let r = Cart3TapeSpecifieds { T: [0.1; 3], F: 0.3 };
    let n = allocations_during(|| {
        for i in 0..100 {
            let x = [0.01 * i as f64; 8];
            std::hint::black_box(Cart3Tape::linearize(std::hint::black_box(&x), &r, &p).unwrap());
        }
    });
    assert_eq!(n, 0, "allocations in the interpreted Jacobian");

    use conical::*;
    let p = conical_params();
    let x = [0.1; 12];
    let n = allocations_during(|| {
        for _ in 0..100 {
            let dx = ConicalPendulum::rhs(0.0, std::hint::black_box(&x), &ConicalPendulumSpecifieds {}, &p).unwrap();
            std::hint::black_box(dx);
        }
    });
    assert_eq!(n, 0);
}

#[test]
fn integrator_steps_do_not_allocate() {
    use rudy::integrate::{rk4_step, Dop853, DormandPrince, Integrator, Radau5, Rk4};
    use rudy::ModelOde;
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let mut ode = ModelOde { model: &Cart10, constants: &p, specifieds: Cart10Specifieds { F: 0.1 } };
    let mut x0 = [0.0; 22];
    for q in x0.iter_mut().take(11).skip(1) {
        *q = -std::f64::consts::FRAC_PI_2 + 0.1;
    }
    let mut x = x0;
    let mut rk = Rk4::new(1e-3);
    let mut dp = DormandPrince::new(1e-8, 1e-8);
    let mut radau = Radau5::new(1e-6, 1e-6);
    let mut d8 = Dop853::new(1e-8, 1e-8);
    d8.reset(0.0, &x0);
    rk.reset(0.0, &x0);
    dp.reset(0.0, &x0);
    radau.reset(0.0, &x0);
    let n = allocations_during(|| {
        for k in 0..200 {
            rk4_step(&mut ode, k as f64 * 1e-3, &mut x, 1e-3).unwrap();
            rk.step(&mut ode, 1.0).unwrap();
            dp.step(&mut ode, 1.0).unwrap();
            radau.step(&mut ode, 1.0).unwrap();
            d8.step(&mut ode, 1.0).unwrap();
            d8.prepare_dense(&mut ode).unwrap();
            let mut y = x;
            dp.interpolate(dp.time(), &mut y);
            std::hint::black_box(y);
        }
    });
    assert_eq!(n, 0, "allocations in integrator steps");
    assert!(radau.stats().jacobian_evaluations > 0 && dp.stats().accepted_steps > 0);
}

/// The embedded path (issue 8): `rhs_generic` in f32 and f64, the generic RK4
/// step, and `linearize` (fixed-size nalgebra matrices on the stack) for a
/// holonomic model, the constrained bicycle and the recursive 3D chain.
#[test]
fn embedded_path_and_linearize_do_not_allocate() {
    use bicycle::*;
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let p32: [f32; 22] = p.to_scalars();
    let r32 = [0.3f32];
    let mut x32 = [0.2f32; 22];
    let pb = benchmark_params();
    let xb: [f64; 10] = seed_initial_state(&pb).unwrap().into();
    let pc = NBody2Constants { g: 9.81, m: 1.0, l: 1.0, iXX: 0.05, iYY: 0.02, iZZ: 0.05 };
    let xc = [0.3; 12];
    let n = allocations_during(|| {
        for k in 0..100 {
            let t = k as f32 * 1e-3;
            rudy::integrate::rk4_step_generic(
                |t, x: &[f32; 22]| Cart10::rhs_generic(t, x, &r32, &p32),
                t,
                &mut x32,
                1e-3,
            )
            .unwrap();
            let a = Cart10::linearize(&[0.2; 22], &Cart10Specifieds { F: 0.0 }, &p).unwrap();
            let b = CarvalloWhipple::linearize(&xb, &CarvalloWhippleSpecifieds::default(), &pb).unwrap();
            let c = NBody2::rhs(0.0, &xc, &NBody2Specifieds {}, &pc).unwrap();
            std::hint::black_box((&x32, a, b, c));
        }
    });
    assert_eq!(n, 0, "allocations in the embedded path or linearize");
}

/// A model built at run time: its rhs, exact Jacobian, `complete_state`,
/// and adaptive steps over its padded state allocate nothing once it is
/// built (on the interpreter, and on machine code with the `jit` feature).
#[test]
fn run_time_model_steps_do_not_allocate() {
    use crate::runtime_model::bicycle;
    use rudy::integrate::{DormandPrince, Integrator, Radau5, Tolerances};
    use rudy::{Dynamics, ModelOde, RuntimeModel};
    let bike = bicycle::bicycle();
    let model: RuntimeModel = RuntimeModel::new(&bike.kane).unwrap();
    let values: Vec<_> = bike.constants.iter().map(|c| (c.1, 0.5)).collect();
    let p = model.constants(&values).unwrap();
    let r = [0.0; 32];
    let mut tolerances: Tolerances<[f64; 32]> = Tolerances::scalar(1e-8, 1e-8);
    tolerances.atol[10..].fill(f64::INFINITY);
    let mut dp = DormandPrince::with_tolerances(tolerances);
    let mut radau = Radau5::with_tolerances(tolerances);
    let mut x0 = [0.0; 32];
    x0[4] = 0.5;
    x0[5] = -5.0;
    let x0 = model.complete_state(&x0, &r, &p).unwrap();
    dp.reset(0.0, &x0);
    radau.reset(0.0, &x0);
    let mut ode = ModelOde { model: &model, constants: &p, specifieds: r };
    // The exact Jacobian's program is compiled (feature jit) on its first
    // use: once, before the steps.
    model.prepare_jacobian();
    assert!(model.has_exact_jacobian());
    let mut jac = [[0.0; 32]; 32];
    let n = allocations_during(|| {
        for _ in 0..50 {
            std::hint::black_box(model.rhs(0.0, std::hint::black_box(&x0), &r, &p).unwrap());
            model.jacobian(0.0, &x0, &r, &p, &mut jac).unwrap();
            std::hint::black_box(model.complete_state(&x0, &r, &p).unwrap());
            dp.step(&mut ode, 1.0).unwrap();
            radau.step(&mut ode, 1.0).unwrap();
        }
    });
    assert_eq!(n, 0, "allocations in a run-time model's steps");
    assert!(dp.stats().accepted_steps > 10 && radau.stats().jacobian_evaluations > 0);
}

/// A run's steps allocate nothing with events armed: a run's allocations
/// (its trajectory, the events' buffers) do not grow with the steps it
/// takes, here a pendulum whose wall it never reaches, over 1 s and 200 s
/// with the same eleven samples; each event fired allocates its record.
#[test]
fn steps_with_events_do_not_allocate() {
    use crate::events::{WallPendulum, WallPendulumConstants, WallPendulumState};
    use rudy::{linspace, Event, Method, Simulation};
    let c = WallPendulumConstants { m: 1.0, l: 1.0, g: 9.81, e: 0.5, qw: -3.0 };
    let x0 = WallPendulumState { q: 1.0, u: 0.0 };
    let run = |t_end: f64, method: Method| {
        allocations_during(|| {
            let crossing = Event::new("crossing", |_, x: &WallPendulumState| x.q - 2.0).record();
            let traj = Simulation::new(WallPendulum, c, x0)
                .times(linspace(0.0, t_end, 11))
                .method(method)
                .event(crossing)
                .run()
                .unwrap();
            assert!(traj.events().is_empty(), "{:?}", traj.events().iter().map(|e| (&e.name, e.t)).collect::<Vec<_>>());
            std::hint::black_box(traj);
        })
    };
    for method in [Method::DormandPrince, Method::Dop853, Method::Radau, Method::Rk4 { h: 1e-2 }] {
        let (short, long) = (run(1.0, method), run(200.0, method));
        assert_eq!(short, long, "{method:?}: {short} allocations over 1 s, {long} over 200 s");
    }
}

/// A robot's recursions (the humanoid Talos, floating, 38 speeds) allocate
/// nothing per call: the state derivative, the forward and inverse
/// dynamics, the mass matrix, the ABA derivatives and the Jacobian.
#[cfg(feature = "urdf")]
#[test]
fn tree_models_do_not_allocate() {
    use rudy::Dynamics;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/urdf/talos.urdf");
    let model = rudy::urdf::read_tree_file(path, rudy::urdf::Base::Free).unwrap();
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    let mut x = model.neutral();
    for (k, v) in x.iter_mut().enumerate().take(nq + nv).skip(7) {
        *v = 0.1 * (k as f64).sin();
    }
    let tau = [0.1; 96];
    let (mut a, mut m) = (vec![0.0; nv], vec![0.0; nv * nv]);
    let (mut dq, mut dv, mut dt) = (vec![0.0; nv * nv], vec![0.0; nv * nv], vec![0.0; nv * nv]);
    let mut jac = Box::new([[0.0; 96]; 96]);
    let (q, v) = (&x[..nq], &x[nq..nq + nv]);
    let n = allocations_during(|| {
        for _ in 0..5 {
            std::hint::black_box(model.rhs(0.0, std::hint::black_box(&x), &tau, &()).unwrap());
            model.forward_dynamics(q, v, &tau[..nv], &mut a).unwrap();
            model.inverse_dynamics(q, v, &a, &mut m[..nv]);
            model.mass_matrix(q, &mut m);
            model.aba_derivatives(q, v, &tau[..nv], &mut dq, &mut dv, &mut dt).unwrap();
            model.jacobian(0.0, &x, &tau, &(), &mut jac).unwrap();
        }
    });
    assert_eq!(n, 0);
}
