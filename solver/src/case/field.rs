//! Initial fields given as expressions of the position x, y (m), and reference curves of
//! the time t (s), read by [`super::expr`] (operators, functions and constants listed
//! there). An expression is parsed and evaluated once at load time, so a bad one is refused
//! with its key before anything runs.

use super::expr::Expr;
use crate::error::CaseError;

/// A parsed expression of x and y.
#[derive(Debug, Clone)]
pub struct Field {
    expr: Expr,
}

impl Field {
    /// Parses `text` (the value of `key` in `file`): only x and y may appear.
    pub fn parse(file: &str, key: &str, text: &str) -> Result<Field, CaseError> {
        let expr = Expr::parse(text, &["x", "y"]).map_err(|e| {
            CaseError::invalid(
                file,
                key,
                format!("cannot read the expression `{text}`: {e}"),
            )
        })?;
        Ok(Field { expr })
    }

    /// The value at (x, y); NaN where the expression is undefined.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        self.expr.eval(&[x, y])
    }
}

/// A parsed expression of the time t (s): a reference curve of a declared check.
#[derive(Debug, Clone)]
pub struct Curve {
    expr: Expr,
}

impl Curve {
    /// Parses `text` (the value of `key` in `file`): only t may appear.
    pub fn parse(file: &str, key: &str, text: &str) -> Result<Curve, CaseError> {
        let expr = Expr::parse(text, &["t"]).map_err(|e| {
            CaseError::invalid(
                file,
                key,
                format!("cannot read the expression `{text}`: {e}"),
            )
        })?;
        Ok(Curve { expr })
    }

    /// The value at t; NaN where the expression is undefined.
    pub fn at(&self, t: f64) -> f64 {
        self.expr.eval(&[t])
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
        assert!(e.contains("unknown name `z`"), "{e}");
        let e = Field::parse("f.toml", "k", "sin(x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot read the expression"), "{e}");
    }

    #[test]
    fn curves_are_expressions_of_t() {
        let c = Curve::parse("f.toml", "k", "exp(-2*t)").unwrap();
        assert!((c.at(0.5) - (-1.0f64).exp()).abs() < 1e-15);
        assert_eq!(Curve::parse("f.toml", "k", "2").unwrap().at(3.0), 2.0);
        let e = Curve::parse("f.toml", "k", "x*t").unwrap_err().to_string();
        assert!(e.contains("unknown name `x`"), "{e}");
    }
}
