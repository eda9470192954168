//! A [`Lambdified`] program compiled to machine code by Cranelift (feature
//! `jit`): the same instructions in the same order (so the same results up
//! to the libm calls' last bits), loads of the arguments, stores of the
//! outputs, and calls for the elementary functions. The interpreter stays
//! the reference it is tested against and the fallback.

use super::{Exponent, Lambdified, LambdifyError, Op};
use crate::sym::Func;
use cranelift_codegen::ir::{types::F64, AbiParam, InstBuilder, MemFlagsData, Value};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, Linkage, Module};

/// Why a program was not compiled.
#[derive(Clone, Debug, PartialEq)]
pub struct JitError {
    /// Cranelift's message.
    pub message: String,
}

impl std::fmt::Display for JitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the program could not be compiled: {}", self.message)
    }
}

impl std::error::Error for JitError {}

fn failed(e: impl std::fmt::Display) -> JitError {
    JitError { message: e.to_string() }
}

/// One trampoline per elementary function: the interpreter's own
/// [`Func::eval`], so that both give the same bits.
macro_rules! trampolines {
    ($($name:ident => $func:ident),* $(,)?) => {
        $(extern "C" fn $name(x: f64) -> f64 {
            Func::$func.eval(x)
        })*
        /// Each function's symbol and address, in [`Func::ALL`]'s order.
        const FUNCTIONS: [(&str, extern "C" fn(f64) -> f64); 11] = [$((stringify!($name), $name)),*];
    };
}
trampolines! {
    rudy_sin => Sin, rudy_cos => Cos, rudy_tan => Tan, rudy_asin => Asin, rudy_acos => Acos,
    rudy_atan => Atan, rudy_exp => Exp, rudy_ln => Ln, rudy_abs => Abs, rudy_sign => Sign,
    rudy_heaviside => Heaviside,
}
extern "C" fn call_pow(x: f64, y: f64) -> f64 {
    x.powf(y)
}
extern "C" fn call_powi(x: f64, n: i64) -> f64 {
    x.powi(n as i32)
}
extern "C" fn call_atan2(y: f64, x: f64) -> f64 {
    y.atan2(x)
}

/// A compiled program: `arguments` in, `outputs` out, no scratch.
pub struct Jitted {
    // Owns the code; never changed after it is finalized.
    _module: JITModule,
    code: extern "C" fn(*const f64, *mut f64),
    arguments: usize,
    outputs: usize,
}

// The module's code is immutable once finalized and the function reads and
// writes only the slices it is given: sharing it between threads is safe.
unsafe impl Send for Jitted {}
unsafe impl Sync for Jitted {}

impl std::fmt::Debug for Jitted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Jitted({} arguments, {} outputs)", self.arguments, self.outputs)
    }
}

impl Jitted {
    /// Evaluates at `arguments` into `out`, as [`Lambdified::eval_in`] does
    /// (the same errors).
    pub fn eval(&self, arguments: &[f64], out: &mut [f64]) -> Result<(), LambdifyError> {
        if arguments.len() != self.arguments {
            return Err(LambdifyError::Length { what: "arguments", expected: self.arguments, got: arguments.len() });
        }
        if out.len() != self.outputs {
            return Err(LambdifyError::Length { what: "outputs", expected: self.outputs, got: out.len() });
        }
        (self.code)(arguments.as_ptr(), out.as_mut_ptr());
        match out.iter().position(|o| !o.is_finite()) {
            Some(k) => Err(LambdifyError::NonFinite { output: k, value: out[k] }),
            None => Ok(()),
        }
    }
}

impl Lambdified {
    /// This program compiled to machine code (Cranelift), for the host.
    pub fn jit(&self) -> Result<Jitted, JitError> {
        let mut flags = settings::builder();
        // Measured on the bicycle: `single_pass` register allocation
        // compiles in half the time and runs 1.5x slower; `none` is slower
        // to run and no faster to compile.
        flags.set("opt_level", "speed").map_err(failed)?;
        let isa = cranelift_native::builder().map_err(failed)?.finish(settings::Flags::new(flags)).map_err(failed)?;
        let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
        for (name, f) in FUNCTIONS {
            builder.symbol(name, f as *const u8);
        }
        builder.symbol("rudy_pow", call_pow as *const u8);
        builder.symbol("rudy_powi", call_powi as *const u8);
        builder.symbol("rudy_atan2", call_atan2 as *const u8);
        let mut module = JITModule::new(builder);
        let pointer = module.target_config().pointer_type();
        let mut ctx = module.make_context();
        ctx.func.signature.params.push(AbiParam::new(pointer));
        ctx.func.signature.params.push(AbiParam::new(pointer));
        let signature = |params: &[cranelift_codegen::ir::Type], module: &JITModule| {
            let mut s = module.make_signature();
            for &p in params {
                s.params.push(AbiParam::new(p));
            }
            s.returns.push(AbiParam::new(F64));
            s
        };
        let i64t = cranelift_codegen::ir::types::I64;
        // pow, powi, atan2, then the functions in `Func::ALL`'s order.
        let mut imports = vec![
            ("rudy_pow", signature(&[F64, F64], &module)),
            ("rudy_powi", signature(&[F64, i64t], &module)),
            ("rudy_atan2", signature(&[F64, F64], &module)),
        ];
        imports.extend(FUNCTIONS.iter().map(|(name, _)| (*name, signature(&[F64], &module))));
        let mut ids = Vec::new();
        for (name, sig) in &imports {
            ids.push(module.declare_function(name, Linkage::Import, sig).map_err(failed)?);
        }
        let frontend = module.isa().frontend_config();
        let mut fbc = FunctionBuilderContext::new();
        {
            let mut b = FunctionBuilder::new(&mut ctx.func, &mut fbc);
            let refs: Vec<_> = ids.iter().map(|&id| module.declare_func_in_func(id, b.func)).collect();
            let block = b.create_block();
            b.append_block_params_for_function_params(block);
            b.switch_to_block(block);
            b.seal_block(block);
            let (args, out) = (b.block_params(block)[0], b.block_params(block)[1]);
            let flags = MemFlagsData::trusted();
            let mut v: Vec<Value> = Vec::with_capacity(self.ops.len());
            for op in &self.ops {
                let value = match op {
                    Op::Number(x) => b.ins().f64const(*x),
                    Op::Argument(i) => b.ins().load(F64, flags, args, (*i as i32) * 8),
                    Op::Sum { constant, start, end } => {
                        let terms = &self.terms[*start as usize..*end as usize];
                        // `0 + 1 x` is `x` (up to the sign of a zero).
                        let mut acc = (*constant != 0.0).then(|| b.ins().f64const(*constant));
                        for &(t, c) in terms {
                            let x = v[t as usize];
                            acc = Some(match (acc, c) {
                                (None, 1.0) => x,
                                (Some(a), 1.0) => b.ins().fadd(a, x),
                                (Some(a), -1.0) => b.ins().fsub(a, x),
                                (a, c) => {
                                    let k = b.ins().f64const(c);
                                    let term = b.ins().fmul(k, x);
                                    match a {
                                        Some(a) => b.ins().fadd(a, term),
                                        None => term,
                                    }
                                }
                            });
                        }
                        acc.unwrap_or_else(|| b.ins().f64const(0.0))
                    }
                    Op::Product { start, end } => {
                        let mut acc: Option<Value> = None;
                        for &(f, e) in &self.factors[*start as usize..*end as usize] {
                            let x = v[f as usize];
                            let term = match e {
                                Exponent::Integer(1) => x,
                                Exponent::Integer(-1) => {
                                    let one = b.ins().f64const(1.0);
                                    b.ins().fdiv(one, x)
                                }
                                Exponent::Integer(2) => b.ins().fmul(x, x),
                                Exponent::Integer(n) => {
                                    let n = b.ins().iconst(i64t, n as i64);
                                    let call = b.ins().call(refs[1], &[x, n]);
                                    b.inst_results(call)[0]
                                }
                                Exponent::Sqrt => b.ins().sqrt(x),
                                Exponent::Real(r) => {
                                    let r = b.ins().f64const(r);
                                    let call = b.ins().call(refs[0], &[x, r]);
                                    b.inst_results(call)[0]
                                }
                            };
                            // `1 x` is `x`.
                            acc = Some(match acc {
                                Some(a) => b.ins().fmul(a, term),
                                None => term,
                            });
                        }
                        acc.unwrap_or_else(|| b.ins().f64const(1.0))
                    }
                    Op::Pow(x, y) => {
                        let call = b.ins().call(refs[0], &[v[*x as usize], v[*y as usize]]);
                        b.inst_results(call)[0]
                    }
                    Op::Call(f, x) => {
                        let x = v[*x as usize];
                        match f {
                            Func::Abs => b.ins().fabs(x),
                            _ => {
                                let k = Func::ALL.iter().position(|g| g == f).unwrap_or(0);
                                let call = b.ins().call(refs[3 + k], &[x]);
                                b.inst_results(call)[0]
                            }
                        }
                    }
                    Op::Atan2(y, x) => {
                        let call = b.ins().call(refs[2], &[v[*y as usize], v[*x as usize]]);
                        b.inst_results(call)[0]
                    }
                };
                v.push(value);
            }
            for (k, &s) in self.outputs.iter().enumerate() {
                b.ins().store(flags, v[s as usize], out, (k as i32) * 8);
            }
            b.ins().return_(&[]);
            b.finalize(frontend);
        }
        let id = module.declare_function("program", Linkage::Local, &ctx.func.signature).map_err(failed)?;
        module.define_function(id, &mut ctx).map_err(failed)?;
        module.clear_context(&mut ctx);
        module.finalize_definitions().map_err(failed)?;
        let pointer = module.get_finalized_function(id);
        // The function was built with exactly this signature.
        let code = unsafe { std::mem::transmute::<*const u8, extern "C" fn(*const f64, *mut f64)>(pointer) };
        Ok(Jitted { _module: module, code, arguments: self.arguments, outputs: self.outputs.len() })
    }
}

#[cfg(test)]
mod tests {
    use crate::lambdify::lambdify;
    use crate::sym::{Arena, Node};
    use std::collections::HashMap;

    /// The JIT against the interpreter on expressions with every kind of
    /// operation: sums, products with integer, square-root and real
    /// exponents, powers, every function, atan2.
    #[test]
    fn the_jit_is_the_interpreter() {
        let exprs = [
            "m*l^2 + 3*q - 2",
            "-m*g*l*cos(q)/(l + 1)",
            "sqrt(l^2 + g^2)/m + atan2(q, l) - exp(-q)*q^(3/2) + q^5 - l^(-3)",
            "sin(q)*tan(l/4) + asin(q/4) + acos(l/5) + atan(g) + ln(m) + abs(q - l) + sign(q) + heaviside(l - q)",
            "(m + q)^(l/3) * g^q",
        ];
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let ids: Vec<_> = exprs.iter().map(|e| a.parse(e, &mut syms).unwrap()).collect();
        let mut names: Vec<_> = syms.iter().map(|(n, &id)| (n.clone(), id)).collect();
        names.sort();
        let args: Vec<_> = names
            .iter()
            .map(|(_, id)| match a.node(*id) {
                Node::Sym(s) => *s,
                _ => unreachable!(),
            })
            .collect();
        let mut f = lambdify(&mut a, &args, &ids).unwrap();
        let jit = f.jit().unwrap();
        for point in [[9.81, 0.7, 1.3, 0.4], [1.0, 2.0, 0.5, 2.5], [3.0, 0.1, 7.0, 0.01], [0.2, 4.5, 2.0, 0.3]] {
            let (mut want, mut got) = ([0.0; 5], [0.0; 5]);
            f.eval(&point, &mut want).unwrap();
            jit.eval(&point, &mut got).unwrap();
            for k in 0..5 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-13 * want[k].abs().max(1.0),
                    "{}: {} vs {}",
                    exprs[k],
                    got[k],
                    want[k]
                );
            }
        }
        // The same errors.
        assert!(jit.eval(&[1.0], &mut [0.0; 5]).is_err());
    }
}
