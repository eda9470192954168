//! Every kind of model error is a compile error at the token at fault, in the
//! domain's words: one `cases/<kind>.rs` per kind with the expected `.stderr`
//! beside it (regenerate with `TRYBUILD=overwrite cargo test -p rudy-ui` and
//! review the diff).

#[test]
fn model_errors() {
    trybuild::TestCases::new().compile_fail("cases/*.rs");
}
