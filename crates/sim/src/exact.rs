//! Fixed-length arrays in input files: serde's `[T; N]` reads N elements and drops the rest,
//! so `current_ned = [0.1, 0.2, 0.3, "junk"]` would be accepted. These refuse any other length.

use serde::de::{Deserializer, Error, SeqAccess, Visitor};
use std::fmt;

struct Exact<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for Exact<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of exactly {N} numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0; N];
        for (i, v) in out.iter_mut().enumerate() {
            *v = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        // Any further element, whatever its type, is an error.
        if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            return Err(A::Error::custom(format_args!(
                "expected an array of exactly {N} numbers, found more"
            )));
        }
        Ok(out)
    }
}

/// `deserialize_with` for a `[f64; N]` field.
pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    d.deserialize_seq(Exact::<N>)
}

/// `deserialize_with` for an `Option<[f64; N]>` field (with `#[serde(default)]`).
pub fn option_array<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    array(d).map(Some)
}

/// `deserialize_with` for a `Vec<[f64; N]>` field: every element exactly N numbers.
pub fn vec_of_arrays<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Vec<[f64; N]>, D::Error> {
    struct Item<const N: usize>([f64; N]);
    impl<'de, const N: usize> serde::Deserialize<'de> for Item<N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            array(d).map(Item)
        }
    }
    let items: Vec<Item<N>> = serde::Deserialize::deserialize(d)?;
    Ok(items.into_iter().map(|i| i.0).collect())
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct T {
        #[serde(deserialize_with = "super::array")]
        v: [f64; 3],
    }

    #[test]
    fn extra_and_missing_elements_are_refused() {
        assert!(toml::from_str::<T>("v = [1, 2, 3]").is_ok());
        for bad in [
            "v = [1, 2]",
            "v = [1, 2, 3, 4]",
            "v = [1, 2, 3, \"junk\", {a = 1}]",
        ] {
            assert!(toml::from_str::<T>(bad).is_err(), "{bad}");
        }
    }

    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct P {
        #[serde(deserialize_with = "super::vec_of_arrays")]
        points: Vec<[f64; 2]>,
    }

    #[test]
    fn every_element_of_a_list_of_points_has_exactly_two_numbers() {
        let ok = toml::from_str::<P>("points = [[1, 2], [3, 4]]").unwrap();
        assert_eq!(ok.points, vec![[1.0, 2.0], [3.0, 4.0]]);
        for bad in [
            "points = [[1, 2], [3]]",
            "points = [[1, 2, 9]]",
            "points = [1, 2]",
        ] {
            assert!(toml::from_str::<P>(bad).is_err(), "{bad}");
        }
    }
}
