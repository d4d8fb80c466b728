//! Kinds of flag that several commands take, each a method on clap's `Arg` that the derive
//! calls by name (`#[arg(long, metres())]`), so what a kind means is set in one place.

/// The flag kinds, as settings of a `clap::Arg`.
pub(crate) trait ArgKinds {
    /// A length in metres, shown as `M`. A negative value is taken as a value rather than as a
    /// flag, so that the command's own check refuses it and names the flag.
    fn metres(self) -> Self;
    /// Comma-separated coordinates, shown as `names` (`X,Y`). The value may start with a minus
    /// (`--target -3,4`): real maps usually have a negative origin.
    fn coordinates(self, names: &'static str) -> Self;
}

impl ArgKinds for clap::Arg {
    fn metres(self) -> Self {
        self.value_name("M").allow_negative_numbers(true)
    }

    fn coordinates(self, names: &'static str) -> Self {
        self.value_name(names).allow_hyphen_values(true)
    }
}
