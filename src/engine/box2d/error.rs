//! Box2D's errors as the adapter reports them: which step of building the world Box2D refused, or that a step of
//! the run failed, with Box2D's own error. A run that meets one stops with it ([`EngineStop::Engine`]).

use std::fmt;

use crate::trace::EngineStop;

named_enum! {
    /// A step of building the Box2D world (`super::world::build`), named as the error says it.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum BuildStep {
        /// `Foundation::initialize_default`.
        Foundation = "initializing the foundation",
        /// The `b2WorldDef`.
        WorldDefinition = "world definition",
        /// `b2CreateWorld`.
        CreateWorld = "creating the world",
        /// `b2World_SetContactRecycleDistance`.
        ContactRecycling = "contact recycling",
        /// The body's and the lines' surface material (friction, restitution).
        SurfaceMaterial = "surface material",
        /// The body's `b2ShapeDef`.
        ShapeDefinition = "shape definition",
        /// The body's `b2BodyDef`.
        BodyDefinition = "body definition",
        /// `b2CreateBody` of the moving body.
        CreateBody = "creating the body",
        /// A handle on the moving body.
        Body = "the body",
        /// One of the body's shapes (a circle, a polygon or a fan's piece).
        CreateBodyShape = "creating a body shape",
        /// The scene's mass and inertia as `b2MassData`.
        MassData = "mass data",
        /// `b2Body_SetMassData`.
        SetMassData = "setting the mass data",
        /// The lines' `b2ShapeDef`.
        LineShapeDefinition = "line shape definition",
        /// A line's body definition.
        LineBodyDefinition = "line body definition",
        /// `b2CreateBody` of a line's body.
        CreateLineBody = "creating a line body",
        /// A line's `b2Segment`.
        LineSegment = "line segment",
        /// `b2CreateSegmentShape` of a line.
        CreateLineSegment = "creating a line segment",
        /// The body's initial state read back.
        InitialState = "reading the initial state",
    }
}

/// Box2D returned an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Box2dError {
    /// While the world was built, at `step`.
    Build {
        /// What was being built.
        step: BuildStep,
        /// Box2D's error.
        error: boxdd::Error,
    },
    /// While the world was stepped or its state read.
    Run(boxdd::Error),
}

/// Box2D's error met at `step` of building the world, for `map_err`.
pub fn at(step: BuildStep) -> impl Fn(boxdd::Error) -> Box2dError {
    move |error| Box2dError::Build { step, error }
}

impl fmt::Display for Box2dError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Box2dError::Build { step, error } => write!(f, "Box2D: {step}: {error}"),
            Box2dError::Run(error) => write!(f, "Box2D: {error}"),
        }
    }
}

impl From<Box2dError> for EngineStop {
    fn from(e: Box2dError) -> EngineStop {
        EngineStop::Engine { message: e.to_string() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The words a run that stops on a Box2D error says, as they were when the error was a string.
    #[test]
    fn box2d_errors_say_the_step_and_box2d_s_words() {
        let error = boxdd::Error::InvalidBodyId;
        let built = EngineStop::from(at(BuildStep::CreateBody)(error));
        let ran = EngineStop::from(Box2dError::Run(error));
        println!("{built:?}\n{ran:?}");
        assert_eq!(built, EngineStop::Engine { message: format!("Box2D: creating the body: {error}") });
        assert_eq!(ran, EngineStop::Engine { message: format!("Box2D: {error}") });
    }
}
