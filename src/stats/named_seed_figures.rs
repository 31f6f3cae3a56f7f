//! Structs of per-seed figures with a field per figure, written to and read from a summary as a
//! [`SeedFigures`](super::statistics::SeedFigures) map (`<name>_per_seed`, `<name>_ci`,
//! `<name>_iqm`). The claims read their fields: a figure renamed where it is made is renamed
//! where it is read, and one a summary lacks is an error when the summary is read, not a claim
//! quietly left undecided.

/// Declares `pub struct $name { pub $field: Vec<f64>, ... }` (one value per seed in each) that
/// serialises through [`SeedFigures`](crate::stats::statistics::SeedFigures) and fails to
/// deserialise when any `<field>_per_seed` is missing.
macro_rules! named_seed_figures {
    ($(#[$meta:meta])* $name:ident { $($(#[$field_meta:meta])* $field:ident),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(
            into = "crate::stats::statistics::SeedFigures",
            try_from = "crate::stats::statistics::SeedFigures"
        )]
        pub struct $name {
            $($(#[$field_meta])* pub $field: Vec<f64>,)+
        }

        impl From<$name> for crate::stats::statistics::SeedFigures {
            fn from(figures: $name) -> Self {
                crate::stats::statistics::SeedFigures::default()
                    $(.with(stringify!($field), figures.$field))+
            }
        }

        impl TryFrom<crate::stats::statistics::SeedFigures> for $name {
            type Error = String;
            fn try_from(figures: crate::stats::statistics::SeedFigures) -> Result<Self, String> {
                Ok(Self {
                    $($field: figures
                        .per_seed(stringify!($field))
                        .ok_or_else(|| format!("no `{}_per_seed` figure", stringify!($field)))?
                        .to_vec(),)+
                })
            }
        }
    };
}

pub(crate) use named_seed_figures;

#[cfg(test)]
mod tests {
    named_seed_figures!(
        /// Two figures, as a summary would hold them.
        Pair { left, right }
    );

    #[test]
    fn named_figures_write_a_seed_figures_map_and_read_it_back() {
        let pair = Pair {
            left: vec![1.0, 2.0],
            right: vec![3.0, 5.0],
        };
        let json = serde_json::to_value(&pair).unwrap();
        assert_eq!(json["left_per_seed"], serde_json::json!([1.0, 2.0]));
        assert_eq!(json["right_ci"]["estimate"], 4.0);
        assert_eq!(serde_json::from_value::<Pair>(json).unwrap(), pair);
    }

    #[test]
    fn a_missing_figure_is_an_error_that_names_it() {
        let json = serde_json::json!({ "left_per_seed": [1.0] });
        let error = serde_json::from_value::<Pair>(json).unwrap_err();
        assert!(error.to_string().contains("right_per_seed"), "{error}");
    }
}
