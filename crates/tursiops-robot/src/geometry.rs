//! Geometry-derived properties from the URDF collision shapes (parry3d): displaced volume,
//! its centroid (the centre of buoyancy a fully submerged robot would have) and the
//! planform area of each link, so that the hand-entered hydrodynamic annotations of a new
//! robot can be checked against its geometry.

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape};

use crate::Vec3;
use crate::robot::Robot;

/// Volume, centroid and areas derived from the collision geometry in the rest pose.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometrySummary {
    /// Total displaced volume of all collision shapes, m^3.
    pub volume_m3: f64,
    /// Centroid of that volume in the body frame, m.
    pub centroid_m: Vec3,
    /// For each link with collision geometry: its name and its largest projected
    /// (planform) area, m^2. For a thin box this is the fin area.
    pub link_areas_m2: Vec<(String, f64)>,
    /// Collision shapes that could not be measured (meshes), by link name.
    pub unsupported: Vec<String>,
}

/// A collision primitive of a link, in the shape's own frame (URDF conventions: the
/// cylinder's and capsule's axis is z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CollisionShape {
    /// A box with these half extents, m.
    Box {
        /// Half extents along x, y, z, m.
        half_extents_m: Vec3,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// A capsule along z (length of the cylindrical part).
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
}

impl crate::robot::Link {
    /// The link's collision primitives with their poses in the link frame; meshes are
    /// skipped (see [`GeometrySummary::unsupported`]).
    pub fn collision_shapes(&self) -> impl Iterator<Item = (Isometry3<f64>, CollisionShape)> + '_ {
        self.collision.iter().filter_map(|(pose, g)| {
            let shape = match *g {
                urdf_rs::Geometry::Box { size } => CollisionShape::Box {
                    half_extents_m: Vec3::new(size.0[0], size.0[1], size.0[2]).abs() / 2.0,
                },
                urdf_rs::Geometry::Sphere { radius } => CollisionShape::Sphere { radius_m: radius },
                urdf_rs::Geometry::Cylinder { radius, length } => CollisionShape::Cylinder {
                    radius_m: radius,
                    length_m: length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => CollisionShape::Capsule {
                    radius_m: radius,
                    length_m: length,
                },
                urdf_rs::Geometry::Mesh { .. } => return None,
            };
            Some((*pose, shape))
        })
    }
}

impl Robot {
    /// Volume, centroid and areas of the collision geometry, computed with parry3d.
    #[must_use]
    pub fn geometry(&self) -> GeometrySummary {
        let poses = self.link_poses(&[]);
        let mut volume = 0.0;
        let mut first = Vec3::zeros();
        let mut areas = Vec::new();
        let mut unsupported = Vec::new();
        for (link, pose) in self.links.iter().zip(&poses) {
            let mut area: f64 = 0.0;
            let mut shapes = 0;
            for (origin, shape) in link.collision_shapes() {
                shapes += 1;
                // Local volume, centroid (in the shape's own frame) and planform area.
                let (props, local_area) = match shape {
                    CollisionShape::Box { half_extents_m: h } => {
                        let mut dims = [2.0 * h.x, 2.0 * h.y, 2.0 * h.z];
                        dims.sort_by(f64::total_cmp);
                        let s = Cuboid::new(PVec::new(h.x, h.y, h.z));
                        (s.mass_properties(1.0), dims[1] * dims[2])
                    }
                    CollisionShape::Sphere { radius_m: radius } => {
                        let s = Ball::new(radius);
                        (
                            s.mass_properties(1.0),
                            std::f64::consts::PI * radius * radius,
                        )
                    }
                    CollisionShape::Cylinder {
                        radius_m: radius,
                        length_m: length,
                    } => {
                        // parry's cylinder axis is y, URDF's is z; volume and centroid
                        // (at the origin) do not depend on the axis.
                        let s = Cylinder::new(length / 2.0, radius);
                        (
                            s.mass_properties(1.0),
                            (2.0 * radius * length).max(std::f64::consts::PI * radius * radius),
                        )
                    }
                    CollisionShape::Capsule {
                        radius_m: radius,
                        length_m: length,
                    } => {
                        let s = Capsule::new_z(length / 2.0, radius);
                        (
                            s.mass_properties(1.0),
                            2.0 * radius * length + std::f64::consts::PI * radius * radius,
                        )
                    }
                };
                let v = props.mass();
                let com = props.local_com;
                let c = pose * origin * Point3::new(com.x, com.y, com.z);
                volume += v;
                first += v * c.coords;
                area = area.max(local_area);
            }
            // Meshes are the shapes `collision_shapes` leaves out.
            for _ in shapes..link.collision.len() {
                unsupported.push(link.name.clone());
            }
            if !link.collision.is_empty() {
                areas.push((link.name.clone(), area));
            }
        }
        GeometrySummary {
            volume_m3: volume,
            centroid_m: if volume > 0.0 { first / volume } else { first },
            link_areas_m2: areas,
            unsupported,
        }
    }
}
