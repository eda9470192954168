//! The integration tests as one binary: one link, and every example model
//! expanded once (`tests/support/models.rs`) instead of once per file.

#[path = "../support/models.rs"]
mod models;
#[path = "../support/reference.rs"]
mod reference;

// By feature. Each module's first line says what it checks and against what.

// The model language and its checks.
mod actuators; // SymPy's actuators and pathways against SymPy's
mod edges; // correctness at the edges: SymPy's own test models, bad inputs named
mod joints; // SymPy's joints against SymPy's System
mod language; // the seed's way of writing models (loops, lists, conditions)
mod language_reference; // src/language.md's examples against closed forms
mod shapes; // bodies from curves, surfaces and solids

// The equations of motion, by method.
mod auxiliary; // auxiliary speeds and unknown forces against SymPy
mod closed_form; // models with known closed forms
mod lagrange; // Lagrange's method against SymPy
mod recursive_joints; // the recursive form: sliding joints, a floating base
mod recursive_loads; // the recursive form with the seed's loads
mod symbolic_lagrange; // rudy::symbolic's LagrangesMethod

// What the generated model computes besides rhs.
mod accelerations; // accelerations among the outputs
mod events; // events and impacts against closed forms and SciPy
mod linearize; // A, B from the exact Jacobian
mod reactions; // constraint and reaction forces
mod tape; // the automatic Jacobian on the interpreter

// Whole models of the seed and of PyDy, against their references.
mod bicycle;
mod bicycle_linear;
mod kane_levinson;
mod kane_levinson_3_10;
mod kane_levinson_3_15;
mod kane_levinson_4;
mod kane_levinson_5;
mod kane_levinson_6;
mod pydy_parity;
mod rocket_car;
mod rocket_car_derivation;
mod trajectories; // simulated trajectories against PyDy's odeint

// Run-time models, export, allocation, the repository itself.
mod architecture; // ARCHITECTURE.md names every module
mod export; // C, Octave, NumPy and LaTeX against PyDy
#[cfg(feature = "mjcf")]
mod mjcf; // MuJoCo's MJCF models against MuJoCo
mod no_alloc; // hot paths allocate nothing
mod runtime_model; // rudy::symbolic models driven by Simulation
#[cfg(feature = "urdf")]
mod urdf; // robots from URDF against Pinocchio
