//! # viscut-choice
//!
//! Many of viscut's settings are a choice among a few named options — a value coding
//! (`f32`, `u8`, `bit`), a leaf ordering (`median-split`, `hilbert`), a ray tracing back
//! end (`bvh`, `embree`) — named on the command line and in scene files, and some of
//! them also stored as a number in data files (docs/FORMAT.md). [`choices!`] declares,
//! for an enum, its names (with aliases), and [`codes!`] its data-file codes, each in
//! one table, so that parsing, printing and the error for an unknown name cannot drift
//! apart, and a data file's codes never depend on the variants' order or `Debug` output.
//!
//! Written here rather than taken from a crate such as `strum`: viscut's refusal of an
//! unknown name lists every accepted name ("unknown leaf ordering "x" (expected
//! median-split or hilbert)"), each crate returns its own error type, and the codes are
//! part of a file format; a small declarative macro says exactly that and nothing more.

/// `"a"`, `"a or b"`, `"a, b or c"`: the accepted names as an error message lists them.
pub fn expected(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// Implements, for a field-less enum, `ALL`, `name()`, [`std::fmt::Display`] and
/// [`std::str::FromStr`] from one table of names.
///
/// ```
/// #[derive(Clone, Copy, Debug, PartialEq)]
/// enum Spacing { Linear, Geometric }
/// viscut_choice::choices! {
///     Spacing, "radius spacing", String, |m| m;
///     Linear => "linear",
///     Geometric => "geometric" | "geo",
/// }
/// assert_eq!("geo".parse::<Spacing>(), Ok(Spacing::Geometric));
/// assert_eq!(Spacing::Linear.name(), "linear");
/// assert_eq!(Spacing::Geometric.to_string(), "geometric");
/// assert_eq!(
///     "x".parse::<Spacing>().unwrap_err(),
///     "unknown radius spacing \"x\" (expected linear or geometric)"
/// );
/// ```
///
/// The header is `Type, "what it is", ErrorType, |message| error`: the closure turns the
/// refusal's message into the crate's error. Each row is `Variant => "name"`, then any
/// aliases as `| "alias"`; the first name is the one printed.
#[macro_export]
macro_rules! choices {
    (
        $ty:ident, $what:literal, $err_ty:ty, $err:expr;
        $($variant:ident => $name:literal $(| $alias:literal)*),+ $(,)?
    ) => {
        impl $ty {
            /// Every choice, in the order of its table.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The choice's name, as the command line and scene files spell it.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $err_ty;
            fn from_str(s: &str) -> ::std::result::Result<Self, Self::Err> {
                match s {
                    $($name $(| $alias)* => Ok($ty::$variant),)+
                    _ => {
                        let make: fn(String) -> $err_ty = $err;
                        Err(make(format!(
                            "unknown {} {s:?} (expected {})",
                            $what,
                            $crate::expected(&[$($name),+])
                        )))
                    }
                }
            }
        }
    };
}

/// Implements `code()` and `from_code()` for a field-less enum from one table of the
/// stable numbers a data file stores for it.
///
/// ```
/// #[derive(Clone, Copy, Debug, PartialEq)]
/// enum Coding { Height, Index }
/// viscut_choice::codes! { Coding: u8; Height = 0, Index = 1 }
/// assert_eq!(Coding::Index.code(), 1);
/// assert_eq!(Coding::from_code(0), Some(Coding::Height));
/// assert_eq!(Coding::from_code(7), None);
/// ```
#[macro_export]
macro_rules! codes {
    ($ty:ident: $int:ty; $($variant:ident = $code:literal),+ $(,)?) => {
        impl $ty {
            /// Stable numeric code used in data files.
            pub fn code(self) -> $int {
                match self {
                    $($ty::$variant => $code),+
                }
            }

            /// Inverse of `code`: `None` for a number no variant has.
            pub fn from_code(code: $int) -> Option<Self> {
                match code {
                    $($code => Some($ty::$variant),)+
                    _ => None,
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::expected;

    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    enum Three {
        A,
        B,
        C,
    }

    crate::choices! {
        Three, "letter", String, |m| m;
        A => "a" | "alpha",
        B => "b",
        C => "c",
    }
    crate::codes! { Three: u32; A = 0, B = 5, C = 2 }

    #[test]
    fn names_lists_read_as_prose() {
        assert_eq!(expected(&[]), "");
        assert_eq!(expected(&["x"]), "x");
        assert_eq!(expected(&["x", "y"]), "x or y");
        assert_eq!(expected(&["x", "y", "z"]), "x, y or z");
    }

    #[test]
    fn every_name_and_alias_parses_and_names_round_trip() {
        for &t in Three::ALL {
            assert_eq!(t.name().parse::<Three>(), Ok(t));
            assert_eq!(t.to_string(), t.name());
        }
        assert_eq!("alpha".parse::<Three>(), Ok(Three::A));
        assert_eq!(
            "d".parse::<Three>().unwrap_err(),
            "unknown letter \"d\" (expected a, b or c)"
        );
    }

    #[test]
    fn codes_round_trip_and_refuse_unknown_numbers() {
        for &t in Three::ALL {
            assert_eq!(Three::from_code(t.code()), Some(t));
        }
        assert_eq!(Three::B.code(), 5);
        assert_eq!(Three::from_code(1), None);
    }
}
