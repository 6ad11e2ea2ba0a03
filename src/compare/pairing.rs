//! Pairing engine impacts with reference impacts: same obstacle, in time order, within a time window.

use crate::scene::Scene;
use crate::trace::ImpactRecord;

/// Largest time difference at which two impacts can be the same event: 20 engine steps, at least 20 ms.
/// An engine impact starts at the step whose contact first carries impulse, which lags the exact contact
/// time by up to a step plus the soft contact's response; later impacts drift further as the trajectories do.
pub fn match_window(scene: &Scene) -> f64 {
    (20.0 * scene.engine.dt).max(0.02)
}

/// Result of pairing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Matching {
    /// `(reference index, engine index)`.
    pub pairs: Vec<(usize, usize)>,
    /// Reference indices with no engine impact.
    pub missing: Vec<usize>,
    /// Engine indices with no reference impact, up to `horizon + window`.
    pub extra: Vec<usize>,
}

/// Pairs impacts on the same obstacle, preserving order: each reference impact takes the first unused engine
/// impact on its obstacle, after the previous match, within `window` seconds of where the previous match's
/// time offset predicts it (so a slow, steady drift of the engine's timing does not break the pairing).
/// Impacts after `horizon` are not compared.
pub fn pair(reference: &[ImpactRecord], engine: &[ImpactRecord], horizon: f64, window: f64) -> Matching {
    let mut m = Matching::default();
    let mut used = vec![false; engine.len()];
    let mut next = 0; // engine impacts before this index are behind the last match
    let mut offset = 0.0; // t_engine - t_reference of the last match
    for (a, ra) in reference.iter().enumerate().filter(|(_, r)| r.t <= horizon) {
        let expected = ra.t + offset;
        let found = (next..engine.len())
            .filter(|&e| !used[e] && engine[e].obstacle_index == ra.obstacle_index)
            .take_while(|&e| engine[e].t <= expected + window)
            .find(|&e| (engine[e].t - expected).abs() <= window);
        match found {
            Some(e) => {
                used[e] = true;
                m.pairs.push((a, e));
                next = e + 1;
                offset = engine[e].t - ra.t;
            }
            None => m.missing.push(a),
        }
    }
    // Engine impacts later than the horizon plus the window are outside the comparison, not extra.
    m.extra = (0..engine.len()).filter(|&e| !used[e] && engine[e].t <= horizon + window).collect();
    m
}
