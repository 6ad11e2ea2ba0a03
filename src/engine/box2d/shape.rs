//! The collision shape as Box2D geometry on one body, and what Box2D actually holds, read back in `f64`.
//!
//! - a ball is a `b2Circle` at the body origin, a cuboid `b2MakeBox`;
//! - a convex polygon of at most `B2_MAX_POLYGON_VERTICES` (8) vertices is one polygon from Box2D's hull
//!   builder (`b2ComputeHull` + `b2MakePolygon`, through `Polygon::from_points`);
//! - a larger polygon (the dome's arc polygon, a scene polygon of more than 8 points) is a **fan** of convex
//!   pieces around its area centroid: the closed vertex loop is cut into runs of consecutive vertices (each
//!   run sharing its end vertex with the next), and each piece is the centroid plus one run. The pieces tile
//!   the polygon without overlap. The centroid, not the body origin, is the fan's centre: it is
//!   inside every convex polygon, while the body origin (the centre of mass) may lie on the boundary (the
//!   paper's dome has it on its chord) or outside.
//!
//! Box2D's hull builder welds points closer than `4 B2_LINEAR_SLOP` (2 cm) and drops a point within
//! `2 B2_LINEAR_SLOP` (1 cm) of the chord of its neighbours (`b2ComputeHull`, hull.c). Runs of 7 points of a
//! finely sampled arc lose their middle points that way (the paper's 64-point dome kept 39 of 86 points in 11
//! pieces, 17 outline vertices), so each run is made as long as the builder keeps all of its points, which for
//! a fine arc means triangles (see [`fan_runs`]): every vertex survives that is at least the weld distance from
//! its neighbour. A vertex that does not is reported as a warning, and the [`CollisionShape`] returned is the
//! pieces as Box2D holds them (`b2Polygon` vertices read back), so the shape report measures Box2D's own
//! polygon. Filling `b2Polygon` by hand would skip the builder, but Box2D's headers forbid it ("must come
//! directly from b2ComputeHull"): its collision routines rely on those tolerances.

use boxdd::{shapes, Circle, Polygon, Vec2, MAX_POLYGON_VERTICES};
use nalgebra::Point2;

use crate::engine::shape::CollisionShape;
use crate::geometry::shape::polygon_area;
use crate::trace::{EngineNote, Stand};

/// One piece of Box2D geometry on the body.
pub enum Piece {
    /// A circle.
    Circle(Circle),
    /// A convex polygon.
    Polygon(Polygon),
}

fn vec2(p: &Point2<f64>) -> Vec2 {
    Vec2::new(p.x as f32, p.y as f32)
}

fn point(v: &Vec2) -> Point2<f64> {
    Point2::new(v.x as f64, v.y as f64)
}

/// The area centroid of a simple polygon (counter-clockwise).
fn centroid(v: &[Point2<f64>]) -> Point2<f64> {
    let n = v.len();
    let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        let cross = p.x * q.y - q.x * p.y;
        a2 += cross;
        cx += (p.x + q.x) * cross;
        cy += (p.y + q.y) * cross;
    }
    Point2::new(cx / (3.0 * a2), cy / (3.0 * a2))
}

/// The runs of the fan around `c` over the closed loop `vertices` (indices, the last run ending at `n`, the
/// first vertex again), and the number of vertices left out. Each run is as long as Box2D's hull builder keeps
/// every point of the piece `c` + run (at most 7 vertices, the builder as the oracle): a finely sampled arc gives
/// triangles, whose arc vertices are never dropped as collinear (their neighbours in the piece are an arc
/// point and the centre), where a longer run would lose its middle points. A vertex that even a triangle cannot
/// hold (closer than the weld distance to the previous one) is left out.
fn fan_runs(vertices: &[Point2<f64>], c: &Point2<f64>) -> (Vec<Vec<usize>>, usize) {
    let n = vertices.len();
    let max = MAX_POLYGON_VERTICES - 1;
    let keeps_all = |run: &[usize]| {
        let mut p = Vec::with_capacity(run.len() + 1);
        p.push(*c);
        p.extend(run.iter().map(|&k| vertices[k % n]));
        hull_polygon(&p).is_some_and(|h| h.count() == p.len())
    };
    let mut runs: Vec<Vec<usize>> = Vec::new();
    let mut dropped = 0;
    let mut run = vec![0];
    for k in 1..=n {
        let with = |run: &[usize]| [run, &[k]].concat();
        if run.len() < max && keeps_all(&with(&run)) {
            run.push(k);
            continue;
        }
        if run.len() >= 2 {
            // Close the run at its last vertex; the next starts there.
            let end = run[run.len() - 1];
            runs.push(std::mem::replace(&mut run, vec![end]));
            if keeps_all(&with(&run)) {
                run.push(k);
                continue;
            }
        }
        // Not even the triangle holds: k is within the weld distance of the run's last vertex.
        dropped += 1;
        if k == n {
            // The loop's first vertex stays: the last run ends there instead of at its welded neighbour.
            if let Some(last) = runs.last_mut().and_then(|r| r.last_mut()) {
                *last = n;
            }
        }
    }
    if run.len() >= 2 {
        runs.push(run);
    }
    (runs, dropped)
}

/// A Box2D polygon from `points` (convex), and how many of them Box2D's hull builder kept.
fn hull_polygon(points: &[Point2<f64>]) -> Option<Polygon> {
    shapes::polygon_from_points(points.iter().map(vec2), 0.0).ok()
}

/// The Box2D pieces for `wanted`, the shape Box2D holds (read back in `f64`), and the problems met.
pub fn pieces(wanted: &CollisionShape, notes: &mut Vec<EngineNote>) -> (Vec<Piece>, CollisionShape) {
    match wanted {
        CollisionShape::Ball { radius } => ball(*radius, notes),
        CollisionShape::Cuboid { half_extents: h } => match shapes::box_polygon(h[0] as f32, h[1] as f32) {
            Ok(p) => {
                let v = p.vertices();
                // b2MakeBox: vertex 2 is (+hx, +hy).
                let back = CollisionShape::Cuboid { half_extents: [v[2].x as f64, v[2].y as f64] };
                (vec![Piece::Polygon(p)], back)
            }
            Err(e) => {
                notes.push(EngineNote::ShapeRefused {
                    shape: format!("box {h:?}"),
                    error: e.to_string(),
                    instead: Stand::BallOfSameArea,
                });
                ball((4.0 * h[0] * h[1] / std::f64::consts::PI).sqrt(), notes)
            }
        },
        CollisionShape::Polygon { vertices } => polygon(vertices, notes),
        CollisionShape::Compound { pieces } => {
            // Not made by `for_shape`; each piece as a polygon of its own.
            let mut out = Vec::new();
            let mut back = Vec::new();
            for p in pieces {
                if let (mut ps, CollisionShape::Polygon { vertices }) = polygon(p, notes) {
                    out.append(&mut ps);
                    back.push(vertices);
                }
            }
            (out, CollisionShape::Compound { pieces: back })
        }
    }
}

fn ball(radius: f64, notes: &mut Vec<EngineNote>) -> (Vec<Piece>, CollisionShape) {
    let r = (radius as f32).max(f32::MIN_POSITIVE);
    match shapes::circle(Vec2::new(0.0, 0.0), r) {
        Ok(c) => (vec![Piece::Circle(c)], CollisionShape::Ball { radius: r as f64 }),
        Err(e) => {
            notes.push(EngineNote::ShapeRefused {
                shape: format!("circle of radius {r:e}"),
                error: e.to_string(),
                instead: Stand::NoShape,
            });
            (Vec::new(), CollisionShape::Ball { radius: 0.0 })
        }
    }
}

/// One polygon (<= 8 vertices) or a fan of pieces.
fn polygon(vertices: &[Point2<f64>], notes: &mut Vec<EngineNote>) -> (Vec<Piece>, CollisionShape) {
    let n = vertices.len();
    if n <= MAX_POLYGON_VERTICES {
        return match hull_polygon(vertices) {
            Some(p) => {
                if p.count() < n {
                    notes.push(EngineNote::HullDroppedVertices { kept: p.count(), of: n });
                }
                let back = p.vertices().iter().map(point).collect();
                (vec![Piece::Polygon(p)], CollisionShape::Polygon { vertices: back })
            }
            None => collapsed(vertices, notes),
        };
    }
    let c = centroid(vertices);
    let (runs, dropped) = fan_runs(vertices, &c);
    let mut out = Vec::with_capacity(runs.len());
    let mut back = Vec::with_capacity(runs.len());
    for run in &runs {
        let mut points = Vec::with_capacity(run.len() + 1);
        points.push(c);
        points.extend(run.iter().map(|&k| vertices[k % n]));
        if let Some(p) = hull_polygon(&points) {
            back.push(p.vertices().iter().map(point).collect());
            out.push(Piece::Polygon(p));
        }
    }
    if out.is_empty() {
        return collapsed(vertices, notes);
    }
    if dropped > 0 {
        notes.push(EngineNote::FanDroppedVertices { dropped, of: n, pieces: out.len() });
    }
    (out, CollisionShape::Compound { pieces: back })
}

/// A polygon Box2D cannot hold at all: a ball of its area, as the rapier adapter does.
fn collapsed(vertices: &[Point2<f64>], notes: &mut Vec<EngineNote>) -> (Vec<Piece>, CollisionShape) {
    let r = (polygon_area(vertices).abs() / std::f64::consts::PI).sqrt().max(1e-9);
    notes.push(EngineNote::PolygonCollapsed { radius: r });
    ball(r, notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fan_runs_keep_every_vertex_box2d_can_hold() {
        super::super::hooks::install();
        let _ = boxdd::Foundation::initialize_default().unwrap();
        let arc = crate::geometry::ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 };
        for n in [9, 16, 64, 200] {
            let v = arc.polygon(n);
            let (runs, dropped) = fan_runs(&v, &centroid(&v));
            let edges: usize = runs.iter().map(|r| r.len() - 1).sum();
            let lens: Vec<usize> = runs.iter().map(|r| r.len()).collect();
            println!("{n} arc points: {} pieces of {lens:?} arc points, {dropped} left out", runs.len());
            assert!(runs.iter().all(|r| r.len() >= 2 && r.len() <= 7));
            assert!(runs.windows(2).all(|w| w[0].last() == w[1].first()));
            assert_eq!((runs[0][0], *runs.last().unwrap().last().unwrap()), (0, n));
            assert_eq!(edges + dropped, n);
            let mut w = Vec::new();
            let (pieces, shape) = polygon(&v, &mut w);
            println!("  {} Box2D pieces, {} outline vertices, notes {w:?}", pieces.len(), shape.vertex_count());
            assert_eq!(shape.vertex_count(), n - dropped);
        }
    }
}
