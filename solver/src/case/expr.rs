//! Arithmetic expressions of named variables, for the fields and curves of a case file.
//!
//! Grammar, with the usual precedence (lowest first): `+` `-`; `*` `/`; unary `-` `+`; `^`
//! (right-associative, so `-x^2` is −(x²) and `2^-1` is ½); numbers (`1`, `2.5`, `1e-3`),
//! variables, the constants `PI` and `E`, parentheses, and the functions `sin`, `cos`, `tan`,
//! `asin`, `acos`, `atan`, `sinh`, `cosh`, `tanh`, `exp`, `ln` (also `log`), `log10`, `sqrt`,
//! `abs`, `floor`, `ceil`, `sign` of one argument and `atan2`, `min`, `max`, `pow` of two.

use std::fmt;

/// A parsed expression.
#[derive(Debug, Clone)]
pub struct Expr {
    node: Node,
}

#[derive(Debug, Clone)]
enum Node {
    Num(f64),
    Var(usize),
    Neg(Box<Node>),
    Bin(char, Box<Node>, Box<Node>),
    Call1(fn(f64) -> f64, Box<Node>),
    Call2(fn(f64, f64) -> f64, Box<Node>, Box<Node>),
}

/// Why an expression could not be read: what, and at which character (0-based).
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// The problem.
    pub problem: String,
    /// Character offset.
    pub at: usize,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} (character {})", self.problem, self.at + 1)
    }
}

impl Expr {
    /// Parses `text`; `vars` are the names a variable may have (their order is the order of
    /// the values [`Expr::eval`] takes).
    pub fn parse(text: &str, vars: &[&str]) -> Result<Expr, ParseError> {
        let mut p = Parser {
            s: text.chars().collect(),
            i: 0,
            vars,
        };
        let node = p.sum()?;
        p.skip();
        if p.i < p.s.len() {
            return Err(p.error(format!("unexpected `{}`", p.s[p.i])));
        }
        Ok(Expr { node })
    }

    /// The value for the variables' values `v` (in the order given to [`Expr::parse`]).
    pub fn eval(&self, v: &[f64]) -> f64 {
        eval(&self.node, v)
    }
}

fn eval(n: &Node, v: &[f64]) -> f64 {
    match n {
        Node::Num(x) => *x,
        Node::Var(k) => v[*k],
        Node::Neg(a) => -eval(a, v),
        Node::Bin(op, a, b) => {
            let (a, b) = (eval(a, v), eval(b, v));
            match op {
                '+' => a + b,
                '-' => a - b,
                '*' => a * b,
                '/' => a / b,
                _ => a.powf(b),
            }
        }
        Node::Call1(f, a) => f(eval(a, v)),
        Node::Call2(f, a, b) => f(eval(a, v), eval(b, v)),
    }
}

struct Parser<'a> {
    s: Vec<char>,
    i: usize,
    vars: &'a [&'a str],
}

impl Parser<'_> {
    fn error(&self, problem: String) -> ParseError {
        ParseError {
            problem,
            at: self.i,
        }
    }

    fn skip(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_whitespace() {
            self.i += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip();
        self.s.get(self.i).copied()
    }

    fn sum(&mut self) -> Result<Node, ParseError> {
        let mut a = self.product()?;
        while let Some(op @ ('+' | '-')) = self.peek() {
            self.i += 1;
            a = Node::Bin(op, Box::new(a), Box::new(self.product()?));
        }
        Ok(a)
    }

    fn product(&mut self) -> Result<Node, ParseError> {
        let mut a = self.unary()?;
        while let Some(op @ ('*' | '/')) = self.peek() {
            self.i += 1;
            a = Node::Bin(op, Box::new(a), Box::new(self.unary()?));
        }
        Ok(a)
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        match self.peek() {
            Some('-') => {
                self.i += 1;
                Ok(Node::Neg(Box::new(self.unary()?)))
            }
            Some('+') => {
                self.i += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let base = self.atom()?;
        if self.peek() == Some('^') {
            self.i += 1;
            let exp = self.unary()?;
            return Ok(Node::Bin('^', Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Node, ParseError> {
        match self.peek() {
            None => Err(self.error("the expression ends too early".into())),
            Some('(') => {
                self.i += 1;
                let a = self.sum()?;
                self.expect(')')?;
                Ok(a)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => self.name(),
            Some(c) => Err(self.error(format!("unexpected `{c}`"))),
        }
    }

    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if self.peek() == Some(c) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.error(format!("expected `{c}`")))
        }
    }

    fn number(&mut self) -> Result<Node, ParseError> {
        let start = self.i;
        let s = &self.s;
        let mut j = self.i;
        while j < s.len() && (s[j].is_ascii_digit() || s[j] == '.') {
            j += 1;
        }
        if j < s.len() && (s[j] == 'e' || s[j] == 'E') {
            let mut k = j + 1;
            if k < s.len() && (s[k] == '+' || s[k] == '-') {
                k += 1;
            }
            if k < s.len() && s[k].is_ascii_digit() {
                while k < s.len() && s[k].is_ascii_digit() {
                    k += 1;
                }
                j = k;
            }
        }
        let text: String = s[start..j].iter().collect();
        self.i = j;
        text.parse::<f64>().map(Node::Num).map_err(|_| ParseError {
            problem: format!("`{text}` is not a number"),
            at: start,
        })
    }

    fn name(&mut self) -> Result<Node, ParseError> {
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_alphanumeric() || self.s[self.i] == '_') {
            self.i += 1;
        }
        let name: String = self.s[start..self.i].iter().collect();
        if self.peek() == Some('(') {
            self.i += 1;
            return self.call(&name, start);
        }
        if let Some(k) = self.vars.iter().position(|v| *v == name) {
            return Ok(Node::Var(k));
        }
        match name.as_str() {
            "PI" | "pi" => Ok(Node::Num(std::f64::consts::PI)),
            "E" => Ok(Node::Num(std::f64::consts::E)),
            _ => Err(ParseError {
                problem: format!(
                    "unknown name `{name}`; the variables are {}",
                    self.vars.join(", ")
                ),
                at: start,
            }),
        }
    }

    fn call(&mut self, name: &str, start: usize) -> Result<Node, ParseError> {
        let one: Option<fn(f64) -> f64> = match name {
            "sin" => Some(f64::sin),
            "cos" => Some(f64::cos),
            "tan" => Some(f64::tan),
            "asin" => Some(f64::asin),
            "acos" => Some(f64::acos),
            "atan" => Some(f64::atan),
            "sinh" => Some(f64::sinh),
            "cosh" => Some(f64::cosh),
            "tanh" => Some(f64::tanh),
            "exp" => Some(f64::exp),
            "ln" | "log" => Some(f64::ln),
            "log10" => Some(f64::log10),
            "sqrt" => Some(f64::sqrt),
            "abs" => Some(f64::abs),
            "floor" => Some(f64::floor),
            "ceil" => Some(f64::ceil),
            "sign" => Some(|x: f64| if x == 0.0 { 0.0 } else { x.signum() }),
            _ => None,
        };
        let two: Option<fn(f64, f64) -> f64> = match name {
            "atan2" => Some(f64::atan2),
            "min" => Some(f64::min),
            "max" => Some(f64::max),
            "pow" => Some(f64::powf),
            _ => None,
        };
        let a = self.sum()?;
        if let Some(f) = one {
            self.expect(')')?;
            return Ok(Node::Call1(f, Box::new(a)));
        }
        if let Some(f) = two {
            self.expect(',')?;
            let b = self.sum()?;
            self.expect(')')?;
            return Ok(Node::Call2(f, Box::new(a), Box::new(b)));
        }
        Err(ParseError {
            problem: format!("unknown function `{name}`"),
            at: start,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn at(text: &str, t: f64) -> f64 {
        Expr::parse(text, &["t"]).unwrap().eval(&[t])
    }

    #[test]
    fn precedence_and_unary_minus_follow_mathematics() {
        assert_eq!(at("-2^2", 0.0), -4.0);
        assert_eq!(at("2^-1", 0.0), 0.5);
        assert_eq!(at("2^3^2", 0.0), 512.0);
        assert_eq!(at("1 - 2 - 3", 0.0), -4.0);
        assert_eq!(at("8 / 4 / 2", 0.0), 1.0);
        assert_eq!(at("-t*PI*PI", 2.0), -2.0 * PI * PI);
        assert_eq!(
            at("exp(-16*t*PI^2*0.01)", 1.0),
            (-16.0 * PI * PI * 0.01f64).exp()
        );
        assert_eq!(at("exp(-3^2)", 0.0), (-9.0f64).exp());
        assert_eq!(at("2*-t", 3.0), -6.0);
        assert_eq!(at("1.5e-3*t + 2E2", 2.0), 1.5e-3 * 2.0 + 200.0);
        assert_eq!(at("max(t, 1) + atan2(1, 1)", 0.5), 1.0 + PI / 4.0);
        assert_eq!(at(" sqrt( 4 ) ", 0.0), 2.0);
    }

    #[test]
    fn bad_text_is_refused_with_the_place() {
        for (text, says) in [
            ("sin(t", "expected `)`"),
            ("t +", "ends too early"),
            ("2 ** t", "unexpected `*`"),
            ("x*t", "unknown name `x`"),
            ("foo(t)", "unknown function `foo`"),
            ("atan2(t)", "expected `,`"),
            ("1 2", "unexpected `2`"),
            ("1..2", "is not a number"),
        ] {
            let e = Expr::parse(text, &["t"]).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
