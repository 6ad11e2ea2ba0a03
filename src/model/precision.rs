//! The floating-point precision an engine computes in.

named_enum! {
    /// The floating-point precision an engine computes in (a build of it, or the only one it has).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
    pub enum Precision {
        /// IEEE 754 binary32.
        F32 = "f32",
        /// IEEE 754 binary64.
        F64 = "f64",
    }
}
