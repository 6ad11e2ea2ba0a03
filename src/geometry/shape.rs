//! Convex body shapes in the body frame (origin at the centre of mass).
//!
//! Every shape answers two questions exactly: its *support point* in a direction (the material point that is
//! farthest along it, which is where a line facing that direction touches first), and its *features*: the finite
//! set of smooth pieces whose distance functions the event finder tracks one by one (see
//! [`crate::analytic::events`]).

use nalgebra::{Point2, Vector2};

use crate::model::Feature;

/// A convex shape in the body frame. The origin is the centre of mass: mass and inertia are given separately by
/// the scene, as in the paper (Table 1 gives m and I; P2 is the centre of gravity).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// The paper's damper: the dome `y_b = p2 - p1 x_b^2`, `|x_b| <= half_width`, closed by its chord.
    Parabola(ParabolicArc),
    /// A disk of the given radius centred on the centre of mass.
    Circle {
        /// Radius (m).
        radius: f64,
    },
    /// An axis-aligned box `|x_b| <= hx, |y_b| <= hy`.
    Box {
        /// Half extents `(hx, hy)` (m).
        half_extents: Vector2<f64>,
    },
    /// A convex polygon, vertices counter-clockwise.
    Polygon {
        /// Vertices, body frame (m).
        vertices: Vec<Point2<f64>>,
    },
}

/// The parabolic arc of the paper's section 4, `y_b = p2 - p1 x_b^2` for `|x_b| <= w`, with `p1 > 0` (a dome).
///
/// The paper prints `p1 = -2` together with `y = -p1 x^2 + p2`, which is an upward cup that cannot touch the
/// platforms; the dome `y = 2 - 2 x^2` is the reading consistent with its eq. (9) (see reference/README.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParabolicArc {
    /// Curvature coefficient `p1` (1/m), positive for a dome.
    pub p1: f64,
    /// Height `p2` of the apex above the centre of mass (m).
    pub p2: f64,
    /// Half width `w` of the arc: it spans `|x_b| <= w` (m).
    pub half_width: f64,
}

impl ParabolicArc {
    /// `n >= 3` points on the arc, equally spaced in `x` from `+w` to `-w` (end points included):
    /// counter-clockwise once the chord from `-w` back to `+w` closes the polygon, which is inscribed in the dome.
    pub fn polygon(&self, n: usize) -> Vec<Point2<f64>> {
        let n = n.max(3);
        let w = self.half_width;
        (0..n)
            .map(|i| {
                // Written symmetrically so that the end points are exactly +-w.
                let s = i as f64 / (n - 1) as f64;
                self.point(w * (1.0 - 2.0 * s))
            })
            .collect()
    }

    /// The arc point at parameter `x` (body frame).
    #[inline]
    pub fn point(&self, x: f64) -> Point2<f64> {
        Point2::new(x, self.p2 - self.p1 * x * x)
    }

    /// Radius of curvature of the arc at `x`: `(1 + 4 p1^2 x^2)^{3/2} / (2 p1)`.
    #[inline]
    pub fn radius_of_curvature(&self, x: f64) -> f64 {
        let q = 1.0 + 4.0 * self.p1 * self.p1 * x * x;
        q * q.sqrt() / (2.0 * self.p1)
    }

    /// Parameter of the arc point whose outward normal is `u` (body frame), if `u` points into the dome's open
    /// side (`u_y > 0`) and that point lies within the arc; this is the contact condition of eqs. (1)-(2):
    /// the arc's tangent `(1, -2 p1 x)` is perpendicular to `u`.
    #[inline]
    pub fn tangent_parameter(&self, u: Vector2<f64>) -> Option<f64> {
        if u.y <= 0.0 {
            return None;
        }
        let x = u.x / (2.0 * self.p1 * u.y);
        (x.abs() <= self.half_width).then_some(x)
    }

    /// Area of the region between the arc and its chord: `(4/3) p1 w^3`.
    pub fn area(&self) -> f64 {
        4.0 / 3.0 * self.p1 * self.half_width.powi(3)
    }
}

impl Shape {
    /// Number of vertices (corners of polygons and boxes, the arc's two end points, none for a circle).
    pub fn vertex_count(&self) -> usize {
        match self {
            Shape::Parabola(_) => 2,
            Shape::Circle { .. } => 0,
            Shape::Box { .. } => 4,
            Shape::Polygon { vertices } => vertices.len(),
        }
    }

    /// Vertex `i`, counter-clockwise (no allocation: this is on the event finder's hot path).
    #[inline]
    pub fn vertex(&self, i: usize) -> Option<Point2<f64>> {
        match self {
            Shape::Parabola(arc) => match i {
                0 => Some(arc.point(-arc.half_width)),
                1 => Some(arc.point(arc.half_width)),
                _ => None,
            },
            Shape::Circle { .. } => None,
            Shape::Box { half_extents: h } => {
                let (sx, sy) = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].get(i).copied()?;
                Some(Point2::new(sx * h.x, sy * h.y))
            }
            Shape::Polygon { vertices } => vertices.get(i).copied(),
        }
    }

    /// All vertices, counter-clockwise.
    pub fn vertices(&self) -> Vec<Point2<f64>> {
        (0..self.vertex_count()).filter_map(|i| self.vertex(i)).collect()
    }

    /// The features the event finder tracks: every vertex, then the smooth part if there is one.
    pub fn features(&self) -> impl Iterator<Item = Feature> + '_ {
        let smooth = match self {
            Shape::Parabola(_) => Some(Feature::Arc),
            Shape::Circle { .. } => Some(Feature::Rim),
            _ => None,
        };
        (0..self.vertex_count()).map(Feature::Vertex).chain(smooth)
    }

    /// Largest distance of a material point from the centre of mass.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Circle { radius } => *radius,
            Shape::Parabola(arc) => {
                // The arc's distance from the origin is a quadratic in x^2, so its maximum is at x = 0 or at
                // an end point (or at the stationary point, checked too).
                let mut r = arc.point(0.0).coords.norm().max(arc.point(arc.half_width).coords.norm());
                let x2 = (2.0 * arc.p1 * arc.p2 - 1.0) / (2.0 * arc.p1 * arc.p1);
                if x2 > 0.0 && x2 < arc.half_width * arc.half_width {
                    r = r.max(arc.point(x2.sqrt()).coords.norm());
                }
                r
            }
            _ => (0..self.vertex_count()).filter_map(|i| self.vertex(i)).map(|v| v.coords.norm()).fold(0.0, f64::max),
        }
    }

    /// Largest radius of curvature along smooth parts of the boundary (0 for polygons).
    pub fn max_radius_of_curvature(&self) -> f64 {
        match self {
            Shape::Parabola(arc) => arc.radius_of_curvature(arc.half_width),
            Shape::Circle { radius } => *radius,
            _ => 0.0,
        }
    }

    /// The material point of feature `f` that is farthest along body-frame direction `u`, if the feature can
    /// be the support in that direction. Vertices always answer; the arc answers only where it faces `u`.
    #[inline]
    pub fn feature_point(&self, f: Feature, u: Vector2<f64>) -> Option<Point2<f64>> {
        match (self, f) {
            (_, Feature::Vertex(i)) => self.vertex(i),
            (Shape::Parabola(arc), Feature::Arc) => arc.tangent_parameter(u).map(|x| arc.point(x)),
            (Shape::Circle { radius }, Feature::Rim) => {
                let n = u.norm();
                (n > 0.0).then(|| Point2::from(u * (*radius / n)))
            }
            _ => None,
        }
    }

    /// The support point in body-frame direction `u`: `argmax_s u . s` over the shape. Ties (an edge or the
    /// chord parallel to the line) return the first vertex; [`Shape::features`] and [`Shape::feature_point`]
    /// give every candidate.
    pub fn support(&self, u: Vector2<f64>) -> (Feature, Point2<f64>) {
        let mut best: Option<(Feature, Point2<f64>, f64)> = None;
        for f in self.features() {
            if let Some(p) = self.feature_point(f, u) {
                let h = u.dot(&p.coords);
                // Prefer the smooth feature on exact ties: an arc point that coincides with an end point.
                if best.is_none_or(|(_, _, hb)| h > hb) {
                    best = Some((f, p, h));
                }
            }
        }
        let (f, p, _) = best.expect("every shape has a support point");
        (f, p)
    }

    /// Polygon area (shoelace) or the exact area of the curved shapes.
    pub fn area(&self) -> f64 {
        match self {
            Shape::Parabola(arc) => arc.area(),
            Shape::Circle { radius } => std::f64::consts::PI * radius * radius,
            _ => polygon_area(&self.vertices()),
        }
    }

    /// Short human name of the shape kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Parabola(_) => "parabola",
            Shape::Circle { .. } => "circle",
            Shape::Box { .. } => "box",
            Shape::Polygon { .. } => "polygon",
        }
    }
}

/// Signed area of a polygon (positive when counter-clockwise).
pub fn polygon_area(v: &[Point2<f64>]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].coords.perp(&v[(i + 1) % n].coords)).sum::<f64>() / 2.0
}

/// Whether the points form a strictly convex polygon, counter-clockwise, with no repeated vertex.
pub fn is_strictly_convex_ccw(v: &[Point2<f64>]) -> bool {
    let n = v.len();
    if n < 3 {
        return false;
    }
    let mut turning = 0.0;
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let c = v[(i + 2) % n];
        let cross = (b - a).perp(&(c - b));
        if cross <= 0.0 {
            return false;
        }
        turning += (b - a).angle(&(c - b));
    }
    // A star-shaped polygon can turn left at every vertex yet wind twice.
    (turning - 2.0 * std::f64::consts::PI).abs() < 1e-6
}

/// The convex hull of `points`, counter-clockwise, without collinear or repeated points (Andrew's monotone
/// chain): the outline of a compound whose pieces tile a convex polygon. Where an engine dropped a vertex that
/// one piece shares with its neighbour, the union has a notch there that the hull bridges (area and moment are
/// summed over the pieces, not taken from the hull).
pub fn convex_hull(points: impl Iterator<Item = Point2<f64>>) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> = points.collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| (a - o).perp(&(b - o));
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for q in iter {
            while hull.len() >= start + 2 && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(*q);
        }
        // The last point of each chain starts the other.
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dome_support_is_the_tangent_point() {
        let arc = ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 };
        let s = Shape::Parabola(arc);
        // Direction whose tangent point is x = 0.25: u ~ (2 p1 x, 1) = (1, 1).
        let (f, p) = s.support(Vector2::new(1.0, 1.0));
        assert_eq!(f, Feature::Arc);
        assert!((p.x - 0.25).abs() < 1e-15);
        // Facing down: the chord end points.
        let (f, p) = s.support(Vector2::new(0.3, -1.0));
        assert_eq!(f, Feature::Vertex(1));
        assert_eq!(p, Point2::new(1.0, 0.0));
    }

    #[test]
    fn convexity_check() {
        let sq = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0)];
        assert!(is_strictly_convex_ccw(&sq));
        let mut cw = sq;
        cw.reverse();
        assert!(!is_strictly_convex_ccw(&cw));
        let dart = [Point2::new(0.0, 0.0), Point2::new(2.0, 1.0), Point2::new(0.0, 2.0), Point2::new(0.5, 1.0)];
        assert!(!is_strictly_convex_ccw(&dart));
        assert!((polygon_area(&sq) - 1.0).abs() < 1e-15);
    }
}
