//! `define_params!`: the parameter table written once, expanded into the [`ParamId`](crate::ParamId)
//! enum, [`COUNT`](crate::COUNT), the metadata array and the function that computes the defaults.

/// The rustdoc line giving a unit, empty for a dimensionless value.
macro_rules! unit_doc {
    ("") => {
        ""
    };
    ($unit:literal) => {
        concat!("\n\nUnit: ", $unit, ".")
    };
}

/// Expands the table in `table.rs`.
///
/// Each entry is `Id = "NAME", type, [min, max], "unit", reboot: bool, default: expr, "description";`
/// inside a `group Group { … }` block. The default expressions read the core's constructors through
/// the identifier named after `defaults from`.
macro_rules! define_params {
    (
        defaults from $d:ident;
        $(
            group $group:ident {
                $(
                    $id:ident = $name:literal, $ty:expr, [$min:expr, $max:expr], $unit:literal,
                        reboot: $reboot:literal, default: $default:expr,
                        $doc:literal;
                )*
            }
        )*
    ) => {
        /// Every parameter, in table order; `id as usize` is its index.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum ParamId {
            $($(
                #[doc = concat!("`", $name, "`: ", $doc)]
                #[doc = unit_doc!($unit)]
                $id,
            )*)*
        }

        /// The number of parameters.
        pub const COUNT: usize = [$($(ParamId::$id,)*)*].len();

        impl ParamId {
            /// Every parameter, in index order.
            pub const ALL: [ParamId; COUNT] = [$($(ParamId::$id,)*)*];
        }

        /// The metadata, indexed by `ParamId as usize`.
        pub(crate) static META: [ParamMeta; COUNT] = [
            $($(
                ParamMeta {
                    id: ParamId::$id,
                    name: $name,
                    ty: $ty,
                    min: $min,
                    max: $max,
                    unit: $unit,
                    group: Group::$group,
                    reboot_required: $reboot,
                    description: $doc,
                },
            )*)*
        ];

        /// The defaults, indexed by `ParamId as usize`, before clamping into range.
        pub(crate) fn raw_defaults($d: &CoreDefaults) -> [f32; COUNT] {
            [$($($default,)*)*]
        }
    };
}
