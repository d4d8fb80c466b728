//! Hedges (`x is very not t`): fuzzylite 6's any, extremely, not, seldom, somewhat and very.

use std::fmt;

/// fuzzylite's tolerance for its `isLE` comparisons in `extremely` and `seldom`.
const MACHEPS: f64 = 1e-6;

/// A linguistic hedge, applied to a membership degree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hedge {
    /// `1` whatever the input (the proposition holds for any value); ends the proposition.
    Any,
    /// `2 x^2` up to 0.5, `1 - 2 (1 - x)^2` above.
    Extremely,
    /// `1 - x`.
    #[default]
    Not,
    /// `sqrt(x / 2)` up to 0.5, `1 - sqrt((1 - x) / 2)` above.
    Seldom,
    /// `sqrt(x)`.
    Somewhat,
    /// `x^2`.
    Very,
}

/// Every hedge name, FLL spelling.
pub const HEDGES: [&str; 6] = ["any", "extremely", "not", "seldom", "somewhat", "very"];

impl Hedge {
    /// The hedge applied to `x`. Degrees below 0 are taken as 0 under the square roots, so a
    /// `Constant` input term outside [0, 1] cannot make a NaN.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        let le_half = x <= 0.5 || (x - 0.5).abs() < MACHEPS;
        match self {
            Hedge::Any => 1.0,
            Hedge::Extremely => {
                if le_half {
                    2.0 * x * x
                } else {
                    let y = 1.0 - x;
                    1.0 - 2.0 * y * y
                }
            }
            Hedge::Not => 1.0 - x,
            Hedge::Seldom => {
                if le_half {
                    (0.5 * x).max(0.0).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).max(0.0).sqrt()
                }
            }
            Hedge::Somewhat => x.max(0.0).sqrt(),
            Hedge::Very => x * x,
        }
    }

    /// The FLL name.
    pub fn name(self) -> &'static str {
        match self {
            Hedge::Any => "any",
            Hedge::Extremely => "extremely",
            Hedge::Not => "not",
            Hedge::Seldom => "seldom",
            Hedge::Somewhat => "somewhat",
            Hedge::Very => "very",
        }
    }

    /// Parses an FLL hedge name.
    pub fn from_name(s: &str) -> Option<Hedge> {
        Some(match s {
            "any" => Hedge::Any,
            "extremely" => Hedge::Extremely,
            "not" => Hedge::Not,
            "seldom" => Hedge::Seldom,
            "somewhat" => Hedge::Somewhat,
            "very" => Hedge::Very,
            _ => return None,
        })
    }
}

/// The most hedges one proposition may carry (kept small so a rule node stays `Copy`).
pub const MAX_HEDGES: usize = 6;

/// The hedges of one proposition in written order (`very not` is `[Very, Not]`); they apply
/// right to left, innermost first, as fuzzylite does: `very not t` is `(1 - mu_t)^2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hedges {
    items: [Hedge; MAX_HEDGES],
    len: u8,
}

impl Hedges {
    /// No hedge.
    pub const NONE: Hedges = Hedges {
        items: [Hedge::Not; MAX_HEDGES],
        len: 0,
    };

    /// Just `not` (the common case, kept on the rules' fast path).
    pub const NOT: Hedges = Hedges {
        items: [Hedge::Not; MAX_HEDGES],
        len: 1,
    };

    /// Builds from a written-order list; `None` if longer than [`MAX_HEDGES`].
    pub fn from_slice(list: &[Hedge]) -> Option<Hedges> {
        if list.len() > MAX_HEDGES {
            return None;
        }
        let mut h = Hedges::NONE;
        h.items[..list.len()].copy_from_slice(list);
        h.len = list.len() as u8;
        Some(h)
    }

    /// The hedges in written order.
    pub fn as_slice(&self) -> &[Hedge] {
        &self.items[..usize::from(self.len)]
    }

    /// Whether there is no hedge.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether the proposition is `x is any` (possibly hedged): it needs no term.
    pub fn is_any(&self) -> bool {
        self.as_slice().last() == Some(&Hedge::Any)
    }

    /// Applies the hedges to membership `mu`, innermost (last written) first. With `any`
    /// the membership is ignored: the hedges before it apply to 1.
    #[inline]
    pub fn apply(&self, mu: f64) -> f64 {
        let mut v = mu;
        for h in self.as_slice().iter().rev() {
            v = h.apply(v);
        }
        v
    }
}

impl fmt::Display for Hedges {
    /// Written order, each followed by a space (`"very not "`), as it goes before the term.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for h in self.as_slice() {
            write!(f, "{} ", h.name())?;
        }
        Ok(())
    }
}
