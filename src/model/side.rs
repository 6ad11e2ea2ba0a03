//! Which run a quantity belongs to.

named_enum! {
    /// One of the runs of a scene.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
    pub enum Side {
        /// The exact model under the scene's own contact law.
        Analytic = "analytic",
        /// The exact model under the engine's like-for-like law (Newton with Coulomb friction).
        Reference = "reference",
        /// The rigid-body engine (rapier2d).
        Engine = "engine",
    }
}
