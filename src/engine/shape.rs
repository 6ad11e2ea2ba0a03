//! The collision shape the engine is given for each scene shape, and how well it represents the exact one.
//!
//! Circles and boxes have exact engine counterparts (`ball`, `cuboid`). Convex polygons are passed vertex for
//! vertex. The parabolic dome has none: it is sampled at `n` points along the arc (end points included) and
//! closed by its chord, an inscribed polygon, so its area and polar moment are slightly too small.
//!
//! Everything here is `f64`; the precision-specific adapters ([`super::world`], and `super::box2d`) convert at
//! their boundary and hand back what the engine actually holds, so that [`shape_report`] measures the engine's
//! own polygon. An engine whose polygons are small (Box2D: at most 8 vertices) holds a larger polygon as a
//! [`CollisionShape::Compound`] of convex pieces on one body.

use nalgebra::Point2;

use super::ShapeReport;
use crate::geometry::shape::polygon_area;
use crate::geometry::{convex_hull, ParabolicArc, Shape};

/// The engine's collision shape in the body frame (origin at the centre of mass), in `f64`.
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionShape {
    /// A disk centred on the centre of mass (rapier's `ball`).
    Ball {
        /// Radius (m).
        radius: f64,
    },
    /// An axis-aligned box centred on the centre of mass (rapier's `cuboid`).
    Cuboid {
        /// Half extents `[hx, hy]` (m).
        half_extents: [f64; 2],
    },
    /// Convex polygon, vertices counter-clockwise.
    Polygon {
        /// Vertices, body frame (m).
        vertices: Vec<Point2<f64>>,
    },
    /// Convex pieces on one body that tile the collision region without overlap (Box2D's fan of a polygon of
    /// more than 8 vertices), each counter-clockwise.
    Compound {
        /// Each piece's vertices, body frame (m).
        pieces: Vec<Vec<Point2<f64>>>,
    },
}

impl CollisionShape {
    /// The collision shape for scene shape `shape`, sampling a parabolic arc at `arc_points` points.
    pub fn for_shape(shape: &Shape, arc_points: usize) -> CollisionShape {
        match shape {
            Shape::Circle { radius } => CollisionShape::Ball { radius: *radius },
            Shape::Box { half_extents } => CollisionShape::Cuboid { half_extents: [half_extents.x, half_extents.y] },
            Shape::Polygon { vertices } => CollisionShape::Polygon { vertices: vertices.clone() },
            Shape::Parabola(arc) => CollisionShape::Polygon { vertices: arc.polygon(arc_points) },
        }
    }

    /// Number of polygon vertices (0 for a ball, 4 for a cuboid; a compound's outline's).
    pub fn vertex_count(&self) -> usize {
        match self {
            CollisionShape::Ball { .. } => 0,
            CollisionShape::Cuboid { .. } => 4,
            CollisionShape::Polygon { vertices } => vertices.len(),
            CollisionShape::Compound { pieces } => convex_hull(pieces.iter().flatten().copied()).len(),
        }
    }

    /// Area of the collision shape.
    pub fn area(&self) -> f64 {
        match self {
            CollisionShape::Ball { radius } => std::f64::consts::PI * radius * radius,
            CollisionShape::Cuboid { half_extents: h } => 4.0 * h[0] * h[1],
            CollisionShape::Polygon { vertices } => polygon_area(vertices),
            // The pieces do not overlap: areas and moments add.
            CollisionShape::Compound { pieces } => pieces.iter().map(|p| polygon_area(p)).sum(),
        }
    }

    /// Polar moment of area `J = integral (x^2 + y^2) dA` about the body origin.
    pub fn polar_moment(&self) -> f64 {
        match self {
            CollisionShape::Ball { radius } => std::f64::consts::PI * radius.powi(4) / 2.0,
            CollisionShape::Cuboid { half_extents: h } => 4.0 * h[0] * h[1] * (h[0] * h[0] + h[1] * h[1]) / 3.0,
            CollisionShape::Polygon { vertices } => polygon_polar_moment(vertices),
            CollisionShape::Compound { pieces } => pieces.iter().map(|p| polygon_polar_moment(p)).sum(),
        }
    }
}

/// Polar moment of area of a simple polygon about the origin (vertices counter-clockwise):
///
/// ```text
/// J = 1/12 sum_i (x_i y_{i+1} - x_{i+1} y_i) (x_i^2 + x_i x_{i+1} + x_{i+1}^2 + y_i^2 + y_i y_{i+1} + y_{i+1}^2)
/// ```
///
/// the sum of the standard `I_x` and `I_y` polygon formulas (Green's theorem; e.g. Wikipedia, "Second moment
/// of area", section "Any polygon").
pub fn polygon_polar_moment(v: &[Point2<f64>]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let cross = a.x * b.y - b.x * a.y;
            cross * (a.x * a.x + a.x * b.x + b.x * b.x + a.y * a.y + a.y * b.y + b.y * b.y)
        })
        .sum::<f64>()
        / 12.0
}

/// Polar moment of area of the dome region `y_c <= y <= p2 - p1 x^2`, `|x| <= w` (closed by its chord at
/// `y_c = p2 - p1 w^2`) about the body origin, in closed form.
///
/// With `f(x) = p2 - p1 x^2` and the region's height `f(x) - y_c = p1 (w^2 - x^2)`:
///
/// ```text
/// I_y = int_{-w}^{w} x^2 p1 (w^2 - x^2) dx                     = (4/15) p1 w^5
/// I_x = int_{-w}^{w} (f(x)^3 - y_c^3) / 3 dx
///     = (2/3) [p2^3 w - p2^2 p1 w^3 + (3/5) p2 p1^2 w^5 - (1/7) p1^3 w^7 - y_c^3 w]
/// J   = I_x + I_y
/// ```
///
/// (expand `f^3 = p2^3 - 3 p2^2 p1 x^2 + 3 p2 p1^2 x^4 - p1^3 x^6` and integrate term by term; the region is
/// vertically simple, so `int int y^2 dA = int [y^3/3]_{y_c}^{f(x)} dx`, as in any calculus text on double
/// integrals, e.g. Stewart, *Calculus*, section 15.5 "Applications of double integrals", moments of
/// inertia). Checked against the polygon formula in the tests.
pub fn dome_polar_moment(arc: &ParabolicArc) -> f64 {
    let (p1, p2, w) = (arc.p1, arc.p2, arc.half_width);
    let yc = p2 - p1 * w * w;
    let i_y = 4.0 / 15.0 * p1 * w.powi(5);
    let i_x = 2.0 / 3.0
        * (p2.powi(3) * w - p2 * p2 * p1 * w.powi(3) + 0.6 * p2 * p1 * p1 * w.powi(5)
            - p1.powi(3) * w.powi(7) / 7.0
            - yc.powi(3) * w);
    i_x + i_y
}

/// Polar moment of area of the exact scene shape about the body origin.
pub fn exact_polar_moment(shape: &Shape) -> f64 {
    match shape {
        Shape::Parabola(arc) => dome_polar_moment(arc),
        _ => CollisionShape::for_shape(shape, 0).polar_moment(),
    }
}

/// Compares the engine's collision shape `engine` with the exact scene shape.
pub fn shape_report(shape: &Shape, engine: &CollisionShape) -> ShapeReport {
    let area_exact = shape.area();
    let area_engine = engine.area();
    let j_exact = exact_polar_moment(shape);
    ShapeReport {
        kind: shape.kind().to_string(),
        vertices: engine.vertex_count(),
        pieces: match engine {
            CollisionShape::Compound { pieces } => pieces.len(),
            _ => 1,
        },
        area_exact,
        area_engine,
        area_error: (area_engine - area_exact) / area_exact,
        inertia_error: (engine.polar_moment() - j_exact) / j_exact,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dome_polar_moment_matches_a_fine_polygon() {
        for arc in
            [ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 }, ParabolicArc { p1: 0.7, p2: -0.4, half_width: 1.3 }]
        {
            let exact = dome_polar_moment(&arc);
            let fine = polygon_polar_moment(&arc.polygon(20_001));
            println!("J exact {exact:.12}, polygon(20001) {fine:.12}");
            assert!(((fine - exact) / exact).abs() < 1e-7);
            let area = polygon_area(&arc.polygon(20_001));
            assert!(((area - arc.area()) / arc.area()).abs() < 1e-7);
        }
    }

    #[test]
    fn a_fan_of_pieces_measures_as_its_polygon() {
        let arc = ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 };
        let v = arc.polygon(20);
        let c = Point2::new(0.0, 0.8);
        let pieces: Vec<Vec<Point2<f64>>> = (0..v.len()).map(|i| vec![c, v[i], v[(i + 1) % v.len()]]).collect();
        let whole = CollisionShape::Polygon { vertices: v.clone() };
        let fan = CollisionShape::Compound { pieces };
        println!("area {} vs {}, J {} vs {}", fan.area(), whole.area(), fan.polar_moment(), whole.polar_moment());
        assert!((fan.area() - whole.area()).abs() < 1e-14);
        assert!((fan.polar_moment() - whole.polar_moment()).abs() < 1e-14);
        assert_eq!(fan.vertex_count(), 20);
        assert_eq!(convex_hull(v.iter().copied()).len(), 20);
    }

    #[test]
    fn box_and_ball_are_exact() {
        let b = Shape::Box { half_extents: nalgebra::Vector2::new(0.5, 0.25) };
        let r = shape_report(&b, &CollisionShape::for_shape(&b, 64));
        assert_eq!(r.area_error, 0.0);
        assert!(r.inertia_error.abs() < 1e-15);
    }
}
