//! Validation harness (placeholder until the harness lands).
fn main() {}
