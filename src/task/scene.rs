//! A task's fixed scene: circles the encoding does not carry (the shelf), with bounding
//! circles over runs of them so that a pose far from a run skips all of it in one test.

use std::ops::Deref;

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::geometry::Circle;

/// Circles per run that one bounding circle covers: the shelf's 21 are seven runs of three
/// neighbours along its walls.
const RUN: usize = 3;

/// A fixed scene: its circles in constraint order, and one bounding circle per run of three
/// consecutive circles. It reads as the slice of its circles and (de)serialises as
/// their list; the bounds follow from the circles and are never stored or set apart from them.
///
/// ```
/// use ldl_ik::task::{shelf, Scene};
/// let scene = Scene::new(shelf());
/// assert_eq!(scene.len(), 21);
/// assert!(Scene::default().is_empty());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "Vec<Circle>", into = "Vec<Circle>")]
pub struct Scene {
    circles: Vec<Circle>,
    bounds: Vec<Circle>,
}

impl Scene {
    /// The scene of `circles`, in that order.
    pub fn new(circles: Vec<Circle>) -> Self {
        let bounds = circles.chunks(RUN).map(bounding_circle).collect();
        Self { circles, bounds }
    }

    /// Each run of circles with a circle that contains all of them, in order.
    pub(crate) fn runs(&self) -> impl Iterator<Item = (&Circle, &[Circle])> + '_ {
        self.bounds.iter().zip(self.circles.chunks(RUN))
    }
}

/// A circle containing every circle of `run` (not the smallest one; non-empty `run`): centred
/// on the middle of their centres' bounding box, out to the farthest rim.
fn bounding_circle(run: &[Circle]) -> Circle {
    let (lo, hi) = run
        .iter()
        .fold((run[0].center, run[0].center), |(lo, hi), c| {
            (lo.min(c.center), hi.max(c.center))
        });
    let center = 0.5 * (lo + hi);
    let radius = run
        .iter()
        .map(|c| center.distance(c.center) + c.radius)
        .fold(0.0, f32::max);
    Circle { center, radius }
}

impl Deref for Scene {
    type Target = [Circle];
    fn deref(&self) -> &[Circle] {
        &self.circles
    }
}

impl From<Vec<Circle>> for Scene {
    fn from(circles: Vec<Circle>) -> Self {
        Self::new(circles)
    }
}

impl From<Scene> for Vec<Circle> {
    fn from(scene: Scene) -> Self {
        scene.circles
    }
}

impl<'a> IntoIterator for &'a Scene {
    type Item = &'a Circle;
    type IntoIter = std::slice::Iter<'a, Circle>;
    fn into_iter(self) -> Self::IntoIter {
        self.circles.iter()
    }
}

/// Radius of the circles the shelf is built from, and their spacing (metres).
const SHELF_CIRCLE: (f32, f32) = (0.12, 0.15);

/// The fixed U-shaped shelf of `p-jl-shelf-arm`, open towards the base: a back wall at
/// x = 1.9 m from y = −0.6 to 0.6 m and two side walls along y = ±0.6 m from x = 1.0 m, each a
/// row of overlapping circles (no link fits between two of them).
pub fn shelf() -> Vec<Circle> {
    let (radius, step) = SHELF_CIRCLE;
    let at = |x: f32, y: f32| Circle {
        center: Vec2::new(x, y),
        radius,
    };
    let back = (0..=8).map(|i| at(1.9, -0.6 + step * i as f32));
    let side = |y: f32| (0..6).map(move |i| at(1.0 + step * i as f32, y));
    back.chain(side(0.6)).chain(side(-0.6)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_run_lies_inside_its_bound() {
        let scene = Scene::new(shelf());
        assert_eq!(scene.runs().count(), 7);
        let mut seen = 0;
        for (bound, run) in scene.runs() {
            for c in run {
                assert!(bound.center.distance(c.center) + c.radius <= bound.radius + 1e-6);
            }
            seen += run.len();
        }
        assert_eq!(seen, scene.len());
        // A short last run, and the serialised form is the plain list.
        let odd = Scene::new(shelf()[..4].to_vec());
        assert_eq!(odd.runs().map(|(_, r)| r.len()).collect::<Vec<_>>(), [3, 1]);
        let json = serde_json::to_string(&odd).unwrap();
        assert_eq!(json, serde_json::to_string(&shelf()[..4]).unwrap());
        assert_eq!(serde_json::from_str::<Scene>(&json).unwrap(), odd);
        let one = Circle {
            center: Vec2::new(1.0, 2.0),
            radius: 0.5,
        };
        assert_eq!(Scene::new(vec![one]).runs().next().unwrap().0, &one);
    }
}
