//! Initial fields given as expressions of the position x, y (m), parsed with the `exmex`
//! crate: the usual operators, `sin`, `cos`, `exp`, `sqrt`, ..., the constants `PI` and `E`.
//! An expression is parsed and evaluated once at load time, so a bad one is refused with its
//! key before anything runs.

use crate::error::CaseError;
use exmex::prelude::*;

/// A parsed expression of x and y.
#[derive(Debug, Clone)]
pub struct Field {
    expr: exmex::FlatEx<f64>,
    /// For each of the expression's variables (sorted by name), whether it is y.
    is_y: Vec<bool>,
}

impl Field {
    /// Parses `text` (the value of `key` in `file`): only x and y may appear.
    pub fn parse(file: &str, key: &str, text: &str) -> Result<Field, CaseError> {
        let bad = |problem: String| CaseError::invalid(file, key, problem);
        let expr = exmex::parse::<f64>(text)
            .map_err(|e| bad(format!("cannot read the expression `{text}`: {e}")))?;
        let mut is_y = Vec::new();
        for v in expr.var_names() {
            match v.as_str() {
                "x" => is_y.push(false),
                "y" => is_y.push(true),
                other => {
                    return Err(bad(format!(
                        "the expression `{text}` uses `{other}`; only x and y (m) may appear"
                    )))
                }
            }
        }
        Ok(Field { expr, is_y })
    }

    /// The value at (x, y); NaN if the expression cannot be evaluated there.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let args: Vec<f64> = self
            .is_y
            .iter()
            .map(|&is_y| if is_y { y } else { x })
            .collect();
        self.expr.eval(&args).unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expressions_of_x_and_y_evaluate_and_others_are_refused() {
        let f = Field::parse("f.toml", "k", "sin(2*PI*x)*cos(2*PI*y)").unwrap();
        assert!((f.at(0.25, 0.0) - 1.0).abs() < 1e-15);
        assert!((f.at(0.25, 0.5) + 1.0).abs() < 1e-15);
        let g = Field::parse("f.toml", "k", "3*y").unwrap();
        assert_eq!(g.at(7.0, 2.0), 6.0);
        assert_eq!(
            Field::parse("f.toml", "k", "1.5").unwrap().at(0.0, 0.0),
            1.5
        );
        let e = Field::parse("f.toml", "k", "x*z").unwrap_err().to_string();
        assert!(e.contains("uses `z`"), "{e}");
        let e = Field::parse("f.toml", "k", "sin(x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot read the expression"), "{e}");
    }
}
