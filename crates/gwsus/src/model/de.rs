//! The model layer's deserialisers for SI quantities (issue 11 item 1):
//! a [`Quantity`] reads an SI number or a string with a unit (`"25 um"`,
//! `"4.2 kg"`), range-checked against [`crate::units`]'s bounds; fixed-length
//! arrays are read with their exact length ([`exact`]) and counts with
//! their valid range ([`count`]). The quantities, their units and the
//! parsing live in [`crate::units`]; reading them from files lives here.

use crate::units::{check_range, parse_as, Dimension, Quantity};
use serde::{Deserialize, Deserializer};
use std::fmt;

impl<'de, D: Dimension> Deserialize<'de> for Quantity<D> {
    fn deserialize<De: Deserializer<'de>>(de: De) -> Result<Self, De::Error> {
        struct V<D>(std::marker::PhantomData<D>);
        impl<D: Dimension> serde::de::Visitor<'_> for V<D> {
            type Value = Quantity<D>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(
                    f,
                    "{} as an SI number or a string with a unit",
                    D::DIM.describe()
                )
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                check_range(&v.to_string(), v, D::DIM)
                    .map(Quantity::new)
                    .map_err(|e| E::custom(e.to_string()))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                self.visit_f64(v as f64)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                parse_as(v, D::DIM)
                    .map(Quantity::new)
                    .map_err(|e| E::custom(e.to_string()))
            }
        }
        de.deserialize_any(V(std::marker::PhantomData))
    }
}

/// Fixed-length arrays read with their exact length (issue 15 item 6).
///
/// serde's `[T; N]` reads the first `N` entries of a TOML array and drops
/// the rest silently, so a 4-entry attachment point lost its 4th entry.
/// Every fixed-length array of a file schema is read through one of these
/// (`#[serde(deserialize_with = "crate::model::de::exact::array")]`), which reads
/// the whole array and refuses any other length with
/// `invalid length 4, expected exactly 3 entries`.
pub mod exact {
    use serde::de::{Deserialize, Deserializer, Error};
    use std::collections::BTreeMap;

    struct Expected(usize);
    impl serde::de::Expected for Expected {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "exactly {} entries", self.0)
        }
    }

    fn sized<T, E: Error, const N: usize>(v: Vec<T>) -> Result<[T; N], E> {
        let n = v.len();
        v.try_into().map_err(|_| E::invalid_length(n, &Expected(N)))
    }

    /// `[T; N]`, exactly `N` entries.
    pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        sized(Vec::<T>::deserialize(d)?)
    }

    /// `Option<[T; N]>` (use with `#[serde(default)]`).
    pub fn option<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        Option::<Vec<T>>::deserialize(d)?.map(sized).transpose()
    }

    /// `[[T; M]; N]`, exactly `N` rows of exactly `M` entries.
    pub fn matrix<'de, D, T, const N: usize, const M: usize>(d: D) -> Result<[[T; M]; N], D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        let rows = Vec::<Vec<T>>::deserialize(d)?;
        let rows = rows
            .into_iter()
            .map(sized::<T, D::Error, M>)
            .collect::<Result<Vec<_>, _>>()?;
        sized(rows)
    }

    /// `Option<[[T; M]; N]>` (use with `#[serde(default)]`).
    pub fn option_matrix<'de, D, T, const N: usize, const M: usize>(
        d: D,
    ) -> Result<Option<[[T; M]; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        match Option::<Vec<Vec<T>>>::deserialize(d)? {
            None => Ok(None),
            Some(rows) => {
                let rows = rows
                    .into_iter()
                    .map(sized::<T, D::Error, M>)
                    .collect::<Result<Vec<_>, _>>()?;
                sized(rows).map(Some)
            }
        }
    }

    /// `Vec<[T; N]>`, each entry exactly `N` long.
    pub fn vec<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        Vec::<Vec<T>>::deserialize(d)?
            .into_iter()
            .map(sized)
            .collect()
    }

    /// `Option<Vec<[T; N]>>` (use with `#[serde(default)]`).
    pub fn option_vec<'de, D, T, const N: usize>(d: D) -> Result<Option<Vec<[T; N]>>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        Option::<Vec<Vec<T>>>::deserialize(d)?
            .map(|v| v.into_iter().map(sized).collect())
            .transpose()
    }

    /// `BTreeMap<String, [T; N]>`, each value exactly `N` long.
    pub fn map<'de, D, T, const N: usize>(d: D) -> Result<BTreeMap<String, [T; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        BTreeMap::<String, Vec<T>>::deserialize(d)?
            .into_iter()
            .map(|(k, v)| sized(v).map(|a| (k, a)))
            .collect()
    }
}

/// Counts read with their valid range (issue 15 item 2): a point count,
/// an order, a number of electrodes or wires is checked where it is read,
/// before anything is allocated from it. Use as
/// `#[serde(deserialize_with = "crate::model::de::count::range::<1, 1000, _>")]`
/// (`option` for an `Option<usize>` with `#[serde(default)]`). The error is
/// `invalid value: integer 1000000000, expected a count from 1 to 1000`,
/// behind the file's line with the field.
pub mod count {
    use serde::de::{Deserialize, Deserializer, Error, Unexpected};

    struct Expected(usize, usize);
    impl serde::de::Expected for Expected {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a count from {} to {}", self.0, self.1)
        }
    }

    fn check<E: Error>(n: u64, min: usize, max: usize) -> Result<usize, E> {
        if n >= min as u64 && n <= max as u64 {
            Ok(n as usize)
        } else {
            Err(E::invalid_value(
                Unexpected::Unsigned(n),
                &Expected(min, max),
            ))
        }
    }

    /// A `usize` from `MIN` to `MAX`.
    pub fn range<'de, const MIN: usize, const MAX: usize, D: Deserializer<'de>>(
        d: D,
    ) -> Result<usize, D::Error> {
        check(u64::deserialize(d)?, MIN, MAX)
    }

    /// An `Option<usize>` from `MIN` to `MAX` when given.
    pub fn option<'de, const MIN: usize, const MAX: usize, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<usize>, D::Error> {
        Option::<u64>::deserialize(d)?
            .map(|n| check(n, MIN, MAX))
            .transpose()
    }

    /// A `u32` from `MIN` to `MAX`.
    pub fn range_u32<'de, const MIN: usize, const MAX: usize, D: Deserializer<'de>>(
        d: D,
    ) -> Result<u32, D::Error> {
        check(u64::deserialize(d)?, MIN, MAX).map(|n| n as u32)
    }
}

#[cfg(test)]
mod exact_tests {
    use crate::units::Length;
    use serde::Deserialize;

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    struct S {
        #[serde(deserialize_with = "super::exact::array")]
        at: [Length; 3],
        #[serde(default, deserialize_with = "super::exact::option_matrix")]
        m: Option<[[f64; 2]; 2]>,
        #[serde(default, deserialize_with = "super::count::option::<1, 1000, _>")]
        n: Option<usize>,
    }

    #[test]
    fn a_count_is_read_with_its_range() {
        let ok: S = toml::from_str("at = [1, 2, 3]\nn = 1000").unwrap();
        assert_eq!(ok.n, Some(1000));
        for bad in ["n = 0", "n = 1001", "n = 4611686018427387904", "n = -1"] {
            let e = toml::from_str::<S>(&format!("at = [1, 2, 3]\n{bad}"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("n = "), "{bad}: {e}");
            if bad != "n = -1" {
                assert!(e.contains("a count from 1 to 1000"), "{bad}: {e}");
            }
        }
    }

    #[test]
    fn a_fixed_length_array_has_its_exact_length() {
        let ok: S = toml::from_str("at = [1, 2, \"3 mm\"]").unwrap();
        assert_eq!(ok.at[2].si, 3e-3);
        assert!(ok.m.is_none());
        for bad in [
            "at = [1, 2, 3, 4]",
            "at = [1, 2]",
            "at = [1, 2, 3]\nm = [[1, 2], [3]]",
            "at = [1, 2, 3]\nm = [[1, 2], [3, 4], [5, 6]]",
        ] {
            let e = toml::from_str::<S>(bad).unwrap_err().to_string();
            assert!(e.contains("expected exactly"), "{bad}: {e}");
        }
    }
}
