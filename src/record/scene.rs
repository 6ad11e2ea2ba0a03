//! What the 3D panel draws: the fixed lines, each side's body outline (in the body's own frame, moved by the
//! side's transforms), and a contact point with its impulse arrow at each impact.
//!
//! Everything lies in the x-y plane (z = 0); the panel's 2D mode looks straight down on it.

use nalgebra::{Point2, Vector2};

use foxglove::messages::line_primitive::Type as LineType;
use foxglove::messages::{
    ArrowPrimitive, Color, Duration, KeyValuePair, LinePrimitive, Point3, Pose, SceneEntity, SceneUpdate,
    SpherePrimitive, TextPrimitive, Vector3,
};

use super::messages::{about_z, timestamp, xy};
use crate::engine::CollisionShape;
use crate::geometry::convex_hull;
use crate::geometry::{Line, Shape};
use crate::model::Side;
use crate::present::side_rgb;
use crate::trace::ImpactRecord;

/// The fixed frame everything is drawn in.
pub const WORLD: &str = "world";

/// Colour of each side ([`side_rgb`]).
pub fn side_color(side: Side) -> Color {
    let (r, g, b) = side_rgb(side);
    Color { r: f64::from(r) / 255.0, g: f64::from(g) / 255.0, b: f64::from(b) / 255.0, a: 1.0 }
}

const LINE_COLOR: Color = Color { r: 0.55, g: 0.55, b: 0.55, a: 1.0 };

/// Points drawn on a circle or on the parabolic arc of an exact outline.
const CURVE_POINTS: usize = 129;

/// The outline of a shape in its body frame, counter-clockwise, closed implicitly.
pub fn exact_outline(shape: &Shape) -> Vec<Point2<f64>> {
    match shape {
        Shape::Parabola(arc) => arc.polygon(CURVE_POINTS),
        Shape::Circle { radius } => circle(*radius),
        Shape::Box { .. } | Shape::Polygon { .. } => shape.vertices(),
    }
}

/// The outline of the engine's collision shape in its body frame.
pub fn engine_outline(shape: &CollisionShape) -> Vec<Point2<f64>> {
    match shape {
        CollisionShape::Ball { radius } => circle(*radius),
        CollisionShape::Cuboid { half_extents: [hx, hy] } => {
            vec![Point2::new(-hx, -hy), Point2::new(*hx, -hy), Point2::new(*hx, *hy), Point2::new(-hx, *hy)]
        }
        CollisionShape::Polygon { vertices } => vertices.clone(),
        CollisionShape::Compound { pieces } => convex_hull(pieces.iter().flatten().copied()),
    }
}

fn circle(r: f64) -> Vec<Point2<f64>> {
    let n = CURVE_POINTS - 1;
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            Point2::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

fn kv(key: &str, value: impl ToString) -> KeyValuePair {
    KeyValuePair { key: key.to_string(), value: value.to_string() }
}

/// A pose at `position`, turned by `angle` (rad) about z.
fn pose(position: Vector3, angle: f64) -> Option<Pose> {
    Some(Pose { position: Some(position), orientation: Some(about_z(angle)) })
}

fn identity() -> Option<Pose> {
    pose(xy(0.0, 0.0), 0.0)
}

/// A point of the x-y plane as a line vertex.
fn vertex(x: f64, y: f64) -> Point3 {
    Point3 { x, y, z: 0.0 }
}

fn polyline(kind: LineType, points: Vec<Point3>, thickness_px: f64, color: Color) -> LinePrimitive {
    LinePrimitive {
        r#type: kind as i32,
        pose: identity(),
        thickness: thickness_px,
        scale_invariant: true,
        points,
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

fn label(position: Vector3, text: &str, color: Color) -> TextPrimitive {
    TextPrimitive {
        pose: pose(position, 0.0),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color: Some(color),
        text: text.to_string(),
    }
}

/// A sphere of diameter `d` at `position`.
fn dot(position: Vector3, d: f64, color: Color) -> SpherePrimitive {
    SpherePrimitive { pose: pose(position, 0.0), size: Some(Vector3 { x: d, y: d, z: d }), color: Some(color) }
}

/// An entity with no primitives yet, lasting until replaced (a zero lifetime).
fn entity(ns: u64, frame_id: &str, id: &str, frame_locked: bool) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: frame_id.to_string(),
        id: id.to_string(),
        lifetime: Some(Duration::default()),
        frame_locked,
        ..SceneEntity::default()
    }
}

fn update(e: SceneEntity) -> SceneUpdate {
    SceneUpdate { deletions: Vec::new(), entities: vec![e] }
}

/// The body of one side, drawn once in frame `frame` (the side's body frame) and locked to it: the outline,
/// a dot at the centre of mass, a radius (so that a disk's rotation shows) and the side's name.
pub fn body_update(side: Side, frame: &str, outline: &[Point2<f64>], size: f64, description: &str) -> SceneUpdate {
    let color = side_color(side);
    let mut e = entity(0, frame, &format!("{side}/body"), true);
    e.metadata = vec![kv("side", side.name()), kv("outline", description), kv("vertices", outline.len())];
    e.lines.push(polyline(LineType::LineLoop, outline.iter().map(|p| vertex(p.x, p.y)).collect(), 2.0, color));
    // The radius towards the outline's first point turns with the body.
    if let Some(p) = outline.first() {
        e.lines.push(polyline(LineType::LineList, vec![vertex(0.0, 0.0), vertex(p.x, p.y)], 1.0, color));
    }
    e.spheres.push(dot(xy(0.0, 0.0), 0.04 * size, color));
    e.texts.push(label(xy(0.0, 0.0), side.name(), color));
    update(e)
}

/// The frame a moving line is drawn in, `lines/NAME`: the world frame shifted by the line's displacement
/// (its motion is a translation), moved by the transforms on `/scene/tf`.
pub fn line_frame(line: &Line) -> String {
    format!("lines/{}", line.name)
}

/// The lines, drawn once: each as a segment of half length `half_length` about the foot of `centre` on it,
/// labelled; the fixed ones in the world frame, each moving one (at displacement zero) in its own frame
/// [`line_frame`], so that its transforms move it and it is never redrawn.
pub fn lines_update(lines: &[Line], centre: Point2<f64>, half_length: f64) -> SceneUpdate {
    let fixed: Vec<&Line> = lines.iter().filter(|l| !l.is_moving()).collect();
    let mut entities = Vec::new();
    if !fixed.is_empty() {
        entities.push(lines_entity(&fixed, WORLD, "lines", centre, half_length));
    }
    for line in lines.iter().filter(|l| l.is_moving()) {
        let frame = line_frame(line);
        entities.push(lines_entity(&[line], &frame, &frame, centre, half_length));
    }
    SceneUpdate { deletions: Vec::new(), entities }
}

/// One entity drawing `lines` in `frame` (locked to it unless it is the world).
fn lines_entity(lines: &[&Line], frame: &str, id: &str, centre: Point2<f64>, half_length: f64) -> SceneEntity {
    let mut e = entity(0, frame, id, frame != WORLD);
    let mut segments = Vec::with_capacity(2 * lines.len());
    for line in lines {
        let foot = line.point + line.tangent * line.tangent.dot(&(centre - line.point));
        let (a, b) = (foot - line.tangent * half_length, foot + line.tangent * half_length);
        segments.extend([vertex(a.x, a.y), vertex(b.x, b.y)]);
        let at = foot + line.tangent * (0.9 * half_length);
        e.texts.push(label(xy(at.x, at.y), &line.name, LINE_COLOR));
        e.metadata.push(kv(
            &line.name,
            format!("point {:?}, normal {:?}", line.point.coords.as_slice(), [line.normal.x, line.normal.y]),
        ));
    }
    e.lines.push(polyline(LineType::LineList, segments, 3.0, LINE_COLOR));
    e
}

/// The impacts of one side so far, at the time `ns` of the last: for each, a dot at the contact point and an arrow
/// along the impulse on the body, `Lambda_N n + Lambda_H t`, of length `scale * |Lambda|` (m per N s); the last
/// one carries its numbers as metadata (every impact's are on `/SIDE/impacts`).
///
/// Every message holds the `carried` latest impacts up to it ([`carried`]): a viewer that jumps to an instant
/// shows only the latest message of a topic (Lichtblick does), and the recent impacts' markers must still be
/// there. Entities keep their ids, so a viewer playing through replaces them in place and keeps the older ones.
/// The cap keeps the log linear in the impact count (all earlier impacts in every message made it quadratic: 2 GB
/// at 4,000 impacts).
pub fn impacts_update(
    side: Side,
    ns: u64,
    impacts: &[ImpactRecord],
    carried: usize,
    scale: f64,
    size: f64,
) -> SceneUpdate {
    let last = impacts.len().saturating_sub(1);
    let first = impacts.len().saturating_sub(carried);
    let entities = impacts
        .iter()
        .enumerate()
        .skip(first)
        .map(|(index, r)| impact_entity(side, index, ns, r, scale, size, index == last))
        .collect();
    SceneUpdate { deletions: Vec::new(), entities }
}

/// How many impact markers one `/SIDE/contacts` message carries at most: the latest impact and those before it.
pub const CARRIED_IMPACTS: usize = 50;

/// Markers the `/SIDE/contacts` messages of one log carry in all at most (about 250 bytes each uncompressed):
/// a log of many impacts carries fewer per message.
pub const MAX_CARRIED_MARKERS: usize = 200_000;

/// Impacts each marker message carries in a log of `impacts` impacts (all sides): [`CARRIED_IMPACTS`], or as
/// many as keep the markers within [`MAX_CARRIED_MARKERS`], at least the message's own.
pub fn carried(impacts: usize) -> usize {
    CARRIED_IMPACTS.min(MAX_CARRIED_MARKERS / impacts.max(1)).max(1)
}

fn impact_entity(
    side: Side,
    index: usize,
    ns: u64,
    r: &ImpactRecord,
    scale: f64,
    size: f64,
    with_metadata: bool,
) -> SceneEntity {
    let color = side_color(side);
    let mut e = entity(ns, WORLD, &format!("{side}/impact/{index}"), false);
    let p = xy(r.point[0], r.point[1]);
    e.spheres.push(dot(p, 0.06 * size, color));
    let impulse =
        Vector2::new(r.normal[0], r.normal[1]) * r.lambda_n + Vector2::new(r.tangent[0], r.tangent[1]) * r.lambda_h;
    let length = scale * impulse.norm();
    if length > 0.0 {
        let head = (0.25 * length).min(0.3 * size);
        e.arrows.push(ArrowPrimitive {
            pose: pose(p, impulse.y.atan2(impulse.x)),
            shaft_length: length - head,
            shaft_diameter: 0.03 * size,
            head_length: head,
            head_diameter: 0.08 * size,
            color: Some(color),
        });
    }
    if with_metadata {
        e.metadata = vec![
            kv("side", side.name()),
            kv("index", index),
            kv("t", r.t),
            kv("obstacle", &r.obstacle),
            kv("lambda_n", r.lambda_n),
            kv("lambda_h", r.lambda_h),
            kv("g_na", r.g_na),
            kv("g_ne", r.g_ne),
            kv("regime", r.regime),
        ];
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::polygon_area;

    #[test]
    fn outlines_are_counter_clockwise() {
        let arc = crate::geometry::ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 };
        for shape in
            [Shape::Parabola(arc), Shape::Circle { radius: 0.5 }, Shape::Box { half_extents: Vector2::new(1.0, 0.5) }]
        {
            let o = exact_outline(&shape);
            let rel = (polygon_area(&o) - shape.area()) / shape.area();
            println!("{}: {} points, area error {rel:.2e}", shape.kind(), o.len());
            assert!(rel.abs() < 2e-3, "{}: {rel}", shape.kind());
        }
    }
}
