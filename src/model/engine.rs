//! Which rigid-body engine a run is made in.

named_enum! {
    /// A rigid-body engine the harness can run a scene in: its name in scene files, on the command line, in
    /// the deviations file, in log topics and in reports.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
    pub enum EngineId {
        /// rapier2d 0.36 (dimforge), in `f32` or `f64` as the scene's `engine.rapier2d.precision` says.
        Rapier2d = "rapier2d",
        /// Box2D v3.2 (Erin Catto), through the crate `boxdd` 0.6; its solver is `f32`.
        Box2d = "box2d",
    }
}
