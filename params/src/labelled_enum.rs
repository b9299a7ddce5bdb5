//! `labelled_enum!`: a fieldless enum whose variants carry a label and a description, with the
//! lookups written once (`ALL`, `LABELS`, `label`, `description`, `from_index`, `index`).

/// Defines a `Copy` enum with a label and a description per variant; the integer value of a variant
/// is its index in `ALL` (the order written).
macro_rules! labelled_enum {
    (
        $(#[$doc:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vdoc:meta])* $variant:ident = $label:literal, $description:literal; )*
        }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vdoc])* $variant, )*
        }

        impl $name {
            /// Every variant, in index order.
            pub const ALL: [$name; [$($name::$variant,)*].len()] = [$($name::$variant,)*];

            /// The labels, in index order.
            pub const LABELS: [&'static str; [$($name::$variant,)*].len()] = [$($label,)*];

            /// The short label (`snake_case`), as shown in the parameter docs.
            pub const fn label(self) -> &'static str {
                match self {
                    $($name::$variant => $label,)*
                }
            }

            /// One line saying what this choice does.
            pub const fn description(self) -> &'static str {
                match self {
                    $($name::$variant => $description,)*
                }
            }

            /// The index in [`Self::ALL`], the value stored in the parameter.
            pub const fn index(self) -> usize {
                self as usize
            }

            /// The variant at `index`, or `None` past the end.
            pub fn from_index(index: usize) -> Option<Self> {
                Self::ALL.get(index).copied()
            }
        }
    };
}
