//! A tiny arithmetic evaluator for derived study parameters
//! (`element.length = 300 mm - 2 * flexure_length`).
//!
//! Grammar: `+ - * /`, parentheses, unary minus, `sqrt(..)`, numbers with an optional
//! unit directly after them (`300 mm`, `25um`, `1.5e-3`; one unit symbol,
//! which only scales the number to SI: the result is an SI number, no
//! dimension check), and names of other parameters. A name is a parameter's
//! full path (`element.flexure_length`, `element.section[2].fibre.radius`;
//! a name with `-` in brackets: `element[ribbon-1].top.at[3]`) or
//! an ending of it that is unique among the parameters (`flexure_length`,
//! `section[2].fibre.radius`).

use super::StudyError;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// An SI number.
    Num(f64),
    /// A parameter, as written.
    Name(String),
    /// `-a`.
    Neg(Box<Expr>),
    /// `a op b` with op one of `+ - * /`.
    Bin(char, Box<Expr>, Box<Expr>),
    /// `sqrt(a)`.
    Sqrt(Box<Expr>),
}

fn bad(text: &str, reason: impl Into<String>) -> StudyError {
    StudyError::Spec {
        what: format!("expression {text:?}"),
        reason: reason.into(),
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Op(char),
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '[' | ']' | '-' | '"')
}

fn tokens(text: &str) -> Result<Vec<Tok>, StudyError> {
    let cs: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        if c.is_whitespace() {
            i += 1;
        } else if "+-*/()".contains(c) {
            out.push(Tok::Op(c));
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < cs.len() && (cs[i].is_ascii_digit() || cs[i] == '.') {
                i += 1;
            }
            // exponent
            if i < cs.len() && (cs[i] == 'e' || cs[i] == 'E') {
                let mut j = i + 1;
                if j < cs.len() && (cs[j] == '+' || cs[j] == '-') {
                    j += 1;
                }
                if j < cs.len() && cs[j].is_ascii_digit() {
                    while j < cs.len() && cs[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let s: String = cs[start..i].iter().collect();
            let v: f64 = s
                .parse()
                .map_err(|_| bad(text, format!("{s:?} is not a number")))?;
            out.push(Tok::Num(v));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            // a '-' is part of a name only inside brackets
            // (`element[ribbon-1].length`): `a-b` is a subtraction
            let mut depth = 0;
            while i < cs.len() && is_ident_char(cs[i]) && (cs[i] != '-' || depth > 0) {
                match cs[i] {
                    '[' => depth += 1,
                    ']' => depth -= 1,
                    _ => {}
                }
                i += 1;
            }
            out.push(Tok::Ident(cs[start..i].iter().collect()));
        } else {
            return Err(bad(
                text,
                format!(
                    "unexpected {c:?}; use + - * / ( ), numbers with units and parameter names"
                ),
            ));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<Tok>,
    pos: usize,
    text: &'a str,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }
    fn expr(&mut self) -> Result<Expr, StudyError> {
        let mut a = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.pos += 1;
            let b = self.term()?;
            a = Expr::Bin(c, Box::new(a), Box::new(b));
        }
        Ok(a)
    }
    fn term(&mut self) -> Result<Expr, StudyError> {
        let mut a = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            self.pos += 1;
            let b = self.unary()?;
            a = Expr::Bin(c, Box::new(a), Box::new(b));
        }
        Ok(a)
    }
    fn unary(&mut self) -> Result<Expr, StudyError> {
        if let Some(Tok::Op('-')) = self.peek() {
            self.pos += 1;
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        if let Some(Tok::Op('+')) = self.peek() {
            self.pos += 1;
            return self.unary();
        }
        self.atom()
    }
    fn atom(&mut self) -> Result<Expr, StudyError> {
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                // a unit right after a number scales it
                if let Some(Tok::Ident(u)) = self.peek().cloned() {
                    if let Ok((scale, _)) = crate::units::parse_unit(&u) {
                        self.pos += 1;
                        let (si, _) = crate::units::parse_quantity(&format!("{v:e} {u}"))
                            .unwrap_or((v * scale, crate::units::Dim::NONE));
                        return Ok(Expr::Num(si));
                    }
                }
                Ok(Expr::Num(v))
            }
            Some(Tok::Ident(n)) => {
                self.pos += 1;
                if n == "sqrt" {
                    if let Some(Tok::Op('(')) = self.peek() {
                        let a = self.atom()?;
                        return Ok(Expr::Sqrt(Box::new(a)));
                    }
                }
                Ok(Expr::Name(n))
            }
            Some(Tok::Op('(')) => {
                self.pos += 1;
                let e = self.expr()?;
                match self.peek() {
                    Some(Tok::Op(')')) => {
                        self.pos += 1;
                        Ok(e)
                    }
                    _ => Err(bad(self.text, "missing `)`")),
                }
            }
            Some(t) => Err(bad(self.text, format!("unexpected {t:?}"))),
            None => Err(bad(self.text, "ends too early")),
        }
    }
}

impl Expr {
    /// Parse an expression.
    pub fn parse(text: &str) -> Result<Expr, StudyError> {
        let mut p = Parser {
            toks: tokens(text)?,
            pos: 0,
            text,
        };
        if p.toks.is_empty() {
            return Err(bad(text, "is empty"));
        }
        let e = p.expr()?;
        if p.pos != p.toks.len() {
            return Err(bad(
                text,
                format!("unexpected {:?} after a complete expression", p.toks[p.pos]),
            ));
        }
        Ok(e)
    }

    /// The names the expression uses.
    pub fn names(&self) -> Vec<String> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect(&self, out: &mut Vec<String>) {
        match self {
            Expr::Num(_) => {}
            Expr::Name(n) => out.push(n.clone()),
            Expr::Neg(a) | Expr::Sqrt(a) => a.collect(out),
            Expr::Bin(_, a, b) => {
                a.collect(out);
                b.collect(out);
            }
        }
    }

    /// Evaluate with `lookup` giving each name's SI value.
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
        Ok(match self {
            Expr::Num(v) => *v,
            Expr::Name(n) => lookup(n).ok_or_else(|| format!("unknown parameter {n:?}"))?,
            Expr::Neg(a) => -a.eval(lookup)?,
            Expr::Sqrt(a) => a.eval(lookup)?.sqrt(),
            Expr::Bin(op, a, b) => {
                let (x, y) = (a.eval(lookup)?, b.eval(lookup)?);
                match op {
                    '+' => x + y,
                    '-' => x - y,
                    '*' => x * y,
                    _ => x / y,
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(t: &str, vars: &[(&str, f64)]) -> f64 {
        let e = Expr::parse(t).unwrap();
        e.eval(&|n| vars.iter().find(|(k, _)| *k == n).map(|(_, v)| *v))
            .unwrap()
    }

    #[test]
    fn arithmetic_precedence_units_and_names() {
        assert_eq!(ev("1 + 2 * 3", &[]), 7.0);
        assert_eq!(ev("(1 + 2) * 3", &[]), 9.0);
        assert_eq!(ev("-2 - -3", &[]), 1.0);
        assert_eq!(ev("8 / 2 / 2", &[]), 2.0);
        assert_eq!(ev("1.5e3", &[]), 1500.0);
        // "25 um" is the double nearest 25e-6, as in model files
        assert_eq!(ev("25 um", &[]), 25e-6);
        assert_eq!(ev("25um", &[]), 25e-6);
        assert!(
            (ev("300 mm - 2 * flexure_length", &[("flexure_length", 2e-3)]) - 0.296).abs() < 1e-15
        );
        assert_eq!(
            ev(
                "element.section[2].length * 2",
                &[("element.section[2].length", 0.25)]
            ),
            0.5
        );
        assert_eq!(ev("a-b", &[("a", 3.0), ("b", 1.0)]), 2.0);
        assert_eq!(ev("sqrt(9 + 16) * 2", &[]), 10.0);
        assert_eq!(
            ev("element[ribbon-1].x-1", &[("element[ribbon-1].x", 3.0)]),
            2.0
        );
        assert_eq!(ev("sqrt(x * x)", &[("x", 3.0)]), 3.0);
    }

    #[test]
    fn errors_say_what_is_wrong() {
        for bad in ["", "1 +", "(1", "1 2", "2 $ 3", ")"] {
            assert!(Expr::parse(bad).is_err(), "{bad}");
        }
        let e = Expr::parse("x * 2").unwrap();
        assert!(e.eval(&|_| None).unwrap_err().contains("\"x\""));
        assert_eq!(e.names(), vec!["x".to_string()]);
    }
}
