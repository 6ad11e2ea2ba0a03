//! Persistent contact: what a closed contact does tangentially, and what changes between its phases.

named_enum! {
    /// What a closed contact does tangentially.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum ContactMode {
        /// No slip: `gH' = 0`, `|lambda_H| <= mu lambda_N`.
        Stick = "stick",
        /// Slip along the line's direction (`gH' > 0`), `lambda_H = -mu lambda_N`.
        SlipPositive = "slip-positive",
        /// Slip against the line's direction (`gH' < 0`), `lambda_H = +mu lambda_N`.
        SlipNegative = "slip-negative",
        /// Closed without friction (`mu = 0`): the contact carries no tangential force, so it neither sticks nor
        /// slips, whatever its tangential velocity.
        Frictionless = "frictionless",
    }
}

impl ContactMode {
    /// True for either slip direction.
    pub fn is_slip(self) -> bool {
        matches!(self, ContactMode::SlipPositive | ContactMode::SlipNegative)
    }

    /// The slip mode for slip velocity `v` (`v != 0`).
    pub fn slip(v: f64) -> ContactMode {
        if v > 0.0 {
            ContactMode::SlipPositive
        } else {
            ContactMode::SlipNegative
        }
    }
}

named_enum! {
    /// What changed at a contact transition.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum TransitionKind {
        /// Persistent contact begins (after an accumulation of impacts, or a touch at zero normal velocity).
        Close = "close",
        /// The contact opens (`lambda_N` reaches 0).
        Open = "open",
        /// Sticking ends: `|lambda_H|` reached `mu lambda_N`.
        StickToSlip = "stick-to-slip",
        /// Slip stops and the contact sticks.
        SlipToStick = "slip-to-stick",
        /// Slip stops and restarts the other way.
        Reversal = "reversal",
    }
}

impl TransitionKind {
    /// The transition between two consecutive modes of one contact, if they differ.
    pub fn between(from: ContactMode, to: ContactMode) -> Option<TransitionKind> {
        match (from, to) {
            (a, b) if a == b => None,
            (ContactMode::Stick, _) => Some(TransitionKind::StickToSlip),
            (_, ContactMode::Stick) => Some(TransitionKind::SlipToStick),
            _ => Some(TransitionKind::Reversal),
        }
    }
}
