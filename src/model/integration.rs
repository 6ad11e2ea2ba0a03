//! How the exact model advances between events.

named_enum! {
    /// How the analytic side advances free flight.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum FlightMethod {
        /// Exact ballistic motion; impacts found by guaranteed-bound root finding.
        ClosedForm = "closed-form",
        /// Fixed-step RK4; impacts detected where the gap changes sign between steps (the paper's method).
        Rk4 = "rk4",
    }
}

/// Error tolerances of the persistent-contact integrator: a step is accepted when
/// `|err_i| <= atol + rtol |y_i|` for every component (max norm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the component's unit).
    pub atol: f64,
}
