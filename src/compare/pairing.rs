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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Regime;

    /// An impact at `t` on obstacle `on`; pairing reads only these two.
    fn at(t: f64, on: usize) -> ImpactRecord {
        ImpactRecord {
            t,
            obstacle: format!("line {on}"),
            obstacle_index: on,
            point: [0.0; 2],
            normal: [0.0, 1.0],
            tangent: [1.0, 0.0],
            g_na: -1.0,
            g_ha: 0.0,
            lambda_nc: None,
            lambda_hc: None,
            lambda_ne: None,
            lambda_he: None,
            lambda_n: 1.0,
            lambda_h: 0.0,
            g_ne: 0.5,
            g_he: 0.0,
            delta_energy: 0.0,
            delta_energy_velocities: 0.0,
            regime: Regime::Frictionless,
            notes: Vec::new(),
            feature: Vec::new(),
            abc: None,
        }
    }

    fn matching(reference: &[ImpactRecord], engine: &[ImpactRecord]) -> Matching {
        let m = pair(reference, engine, 10.0, 0.02);
        println!("pairs {:?}, missing {:?}, extra {:?}", m.pairs, m.missing, m.extra);
        m
    }

    #[test]
    fn same_obstacle_in_order_within_the_window() {
        // The engine is 5 ms late everywhere: every impact pairs.
        let r = [at(0.1, 0), at(0.5, 1), at(0.9, 0)];
        let e = [at(0.105, 0), at(0.505, 1), at(0.905, 0)];
        assert_eq!(matching(&r, &e).pairs, [(0, 0), (1, 1), (2, 2)]);
        // Another obstacle at the right time is not the same impact.
        let m = matching(&[at(0.1, 0)], &[at(0.1, 1)]);
        assert_eq!((m.pairs.len(), m.missing, m.extra), (0, vec![0], vec![0]));
        // Outside the window: one missing, one extra.
        let m = matching(&[at(0.1, 0)], &[at(0.15, 0)]);
        assert_eq!((m.missing, m.extra), (vec![0], vec![0]));
    }

    #[test]
    fn a_steady_drift_does_not_break_the_pairing() {
        // The engine's lag grows by 15 ms per impact: 60 ms by the fourth, three windows, yet each impact is
        // within one window of where the previous match's offset predicts it.
        let r: Vec<_> = (0..4).map(|k| at(0.2 * k as f64, 0)).collect();
        let e: Vec<_> = (0..4).map(|k| at(0.2 * k as f64 + 0.015 * (k + 1) as f64, 0)).collect();
        assert_eq!(matching(&r, &e).pairs, [(0, 0), (1, 1), (2, 2), (3, 3)]);
    }

    #[test]
    fn an_extra_engine_bounce_is_extra_and_the_rest_still_pair() {
        let r = [at(0.1, 0), at(0.5, 0)];
        let e = [at(0.1, 0), at(0.11, 0), at(0.5, 0)];
        let m = matching(&r, &e);
        assert_eq!((m.pairs, m.missing, m.extra), (vec![(0, 0), (1, 2)], vec![], vec![1]));
    }

    #[test]
    fn impacts_past_the_horizon_are_not_compared() {
        let r = [at(0.1, 0), at(2.0, 0)];
        let e = [at(0.1, 0), at(1.01, 0), at(3.0, 0)];
        let m = pair(&r, &e, 1.0, 0.02);
        // The reference impact at 2 s is beyond the horizon; the engine's at 1.01 s is within horizon + window
        // (extra), the one at 3 s outside the comparison.
        assert_eq!((m.pairs, m.missing, m.extra), (vec![(0, 0)], vec![], vec![1]));
    }
}
