//! Fin and head kinematics in the body frame: the paper's eqs. 1-4, generalised from its
//! hand-derived D-H expressions to any URDF tree of revolute joints.
//!
//! For every link the pose and the velocity relative to the body follow the tree from the
//! root: `R_c = R_p R_origin R(axis, q)`, `omega_c = omega_p + qdot R_p R_origin axis`,
//! and a point `x` of the link moves at `v_c + omega_c x (x - o_c)` relative to the body
//! (the `v_0^i` of eq. 1, eq. 4 in the paper's special case).

use nalgebra::Matrix3;

use crate::Vec3;
use crate::robot::Robot;

/// Angle, rate and stroke clock of one joint at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointMotion {
    /// Joint angle, rad.
    pub angle_rad: f64,
    /// Joint rate, rad/s.
    pub rate_rad_s: f64,
    /// Joint angular acceleration, rad/s^2 (0 where a trajectory does not give it).
    pub acceleration_rad_s2: f64,
    /// Frequency of the joint's oscillation, Hz: what an unsteady force law takes the
    /// motion's reduced frequency from; 0 for a joint held or moved without a period.
    pub frequency_hz: f64,
    /// Time since the joint's current stroke began (its rate last changed sign), s;
    /// `f64::INFINITY` for a joint held still. The origin of the Wagner-type factor of
    /// the paper's eq. 20.
    pub stroke_time_s: f64,
}

impl Default for JointMotion {
    fn default() -> Self {
        JointMotion {
            angle_rad: 0.0,
            rate_rad_s: 0.0,
            acceleration_rad_s2: 0.0,
            frequency_hz: 0.0,
            stroke_time_s: f64::INFINITY,
        }
    }
}

/// Something that prescribes every joint's motion in time: a gait.
pub trait JointTrajectory: Send + Sync {
    /// Writes the motion of every joint at time `t_s` into `out` (indexed by `JointId`).
    /// Must not allocate: it runs inside the integrator's step loop.
    fn sample(&self, t_s: f64, out: &mut [JointMotion]);

    /// Period of one gait cycle, s (the averaging window of the turning metrics).
    fn period_s(&self) -> f64;

    /// Period of the gait's fastest oscillation, s: what a fixed time step must resolve.
    /// The default is [`period_s`](JointTrajectory::period_s), right for a gait of one
    /// frequency; a gait of several says which is fastest.
    fn fastest_period_s(&self) -> f64 {
        self.period_s()
    }

    /// The angle at which this gait holds `joint` for all time, if it does: the joint
    /// never moves, so a backend may treat it as fixed (the rapier backend merges the
    /// links it joins into one rigid body). `None` (the default, always correct) when the
    /// joint may move.
    fn constant_angle(&self, joint: crate::JointId) -> Option<f64> {
        let _ = joint;
        None
    }

    /// From when on, and at what angle, this gait holds `joint` still, if it does (a head
    /// ramped to its offset, say): `(time_s, angle_rad)`. The default is
    /// [`constant_angle`](JointTrajectory::constant_angle) from t = 0.
    fn held_from(&self, joint: crate::JointId) -> Option<(f64, f64)> {
        self.constant_angle(joint).map(|a| (0.0, a))
    }
}

impl<T: JointTrajectory + ?Sized> JointTrajectory for &T {
    fn sample(&self, t_s: f64, out: &mut [JointMotion]) {
        (**self).sample(t_s, out);
    }
    fn period_s(&self) -> f64 {
        (**self).period_s()
    }
    fn fastest_period_s(&self) -> f64 {
        (**self).fastest_period_s()
    }
    fn constant_angle(&self, joint: crate::JointId) -> Option<f64> {
        (**self).constant_angle(joint)
    }
    fn held_from(&self, joint: crate::JointId) -> Option<(f64, f64)> {
        (**self).held_from(joint)
    }
}

impl<T: JointTrajectory + ?Sized> JointTrajectory for Box<T> {
    fn sample(&self, t_s: f64, out: &mut [JointMotion]) {
        (**self).sample(t_s, out);
    }
    fn period_s(&self) -> f64 {
        (**self).period_s()
    }
    fn fastest_period_s(&self) -> f64 {
        (**self).fastest_period_s()
    }
    fn constant_angle(&self, joint: crate::JointId) -> Option<f64> {
        (**self).constant_angle(joint)
    }
    fn held_from(&self, joint: crate::JointId) -> Option<(f64, f64)> {
        (**self).held_from(joint)
    }
}

/// Kinematics of one hydrodynamic element (a fin surface or the head) in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementKinematics {
    /// Centroid position relative to the centre of mass, m (`r_i` of eq. 1).
    pub position_m: Vec3,
    /// Centroid velocity relative to the body, m/s (`v_0^i` of eq. 1).
    pub velocity_m_s: Vec3,
    /// Unit normal (eqs. 8 and 22, generalised).
    pub normal: Vec3,
    /// Unit spanwise axis.
    pub span: Vec3,
    /// Unit chordwise axis pointing to the leading edge (the surface's
    /// `leading_edge_axis`, rotated with its link).
    pub chord: Vec3,
    /// Angular velocity of the element relative to the body, rad/s.
    pub angular_velocity_rad_s: Vec3,
    /// Centroid acceleration relative to the body, m/s^2: the second derivative of its
    /// body-frame position (`d v_0^i / dt` in the body frame).
    pub acceleration_m_s2: Vec3,
    /// Angular acceleration of the element relative to the body, rad/s^2 (the body-frame
    /// derivative of `angular_velocity_rad_s`).
    pub angular_acceleration_rad_s2: Vec3,
    /// The fastest oscillation frequency of the joints that move the element, Hz (0:
    /// none oscillates).
    pub beat_frequency_hz: f64,
    /// Time since the element's current stroke began, s (see [`JointMotion`]).
    pub stroke_time_s: f64,
}

impl Default for ElementKinematics {
    fn default() -> Self {
        ElementKinematics {
            position_m: Vec3::zeros(),
            velocity_m_s: Vec3::zeros(),
            normal: Vec3::z(),
            span: Vec3::y(),
            chord: Vec3::x(),
            angular_velocity_rad_s: Vec3::zeros(),
            acceleration_m_s2: Vec3::zeros(),
            angular_acceleration_rad_s2: Vec3::zeros(),
            beat_frequency_hz: 0.0,
            stroke_time_s: f64::INFINITY,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct LinkFrame {
    rot: Matrix3<f64>,
    /// `R_p R_origin`: the joint frame's orientation, which depends on the parent only.
    r_joint: Matrix3<f64>,
    /// The joint axis in the body frame, `R_p R_origin axis` (parent only).
    axis: Vec3,
    origin: Vec3,
    omega: Vec3,
    vel: Vec3,
    /// Angular acceleration relative to the body.
    alpha: Vec3,
    /// Acceleration of the origin relative to the body.
    acc: Vec3,
    /// The fastest oscillation frequency along the chain from the root.
    freq: f64,
    stroke: f64,
    /// The motion of the parent joint this frame was computed for (`None`: never).
    motion: Option<JointMotion>,
    /// Whether the last update changed this frame.
    changed: bool,
}

impl Default for LinkFrame {
    fn default() -> Self {
        LinkFrame {
            rot: Matrix3::identity(),
            r_joint: Matrix3::identity(),
            axis: Vec3::zeros(),
            origin: Vec3::zeros(),
            omega: Vec3::zeros(),
            vel: Vec3::zeros(),
            alpha: Vec3::zeros(),
            acc: Vec3::zeros(),
            freq: 0.0,
            stroke: f64::INFINITY,
            motion: None,
            changed: true,
        }
    }
}

impl LinkFrame {
    /// The kinematics of an element fixed to this link at `centroid` (link frame), with
    /// its `[normal, span, chord]` axes in the link frame; its acceleration only when
    /// `accelerations` is on.
    #[inline]
    fn element(
        &self,
        centroid: Vec3,
        [normal, span, chord]: [Vec3; 3],
        accelerations: bool,
    ) -> ElementKinematics {
        let pos = self.origin + self.rot * centroid;
        let r = pos - self.origin;
        ElementKinematics {
            position_m: pos,
            velocity_m_s: self.vel + self.omega.cross(&r),
            normal: self.rot * normal,
            span: self.rot * span,
            chord: self.rot * chord,
            angular_velocity_rad_s: self.omega,
            acceleration_m_s2: if accelerations {
                self.acc + self.alpha.cross(&r) + self.omega.cross(&self.omega.cross(&r))
            } else {
                Vec3::zeros()
            },
            angular_acceleration_rad_s2: self.alpha,
            beat_frequency_hz: self.freq,
            stroke_time_s: self.stroke,
        }
    }
}

/// A joint's constant data, precomputed once so that the update does only what the angle
/// changes.
#[derive(Clone, Copy, Debug)]
struct JointData {
    parent: usize,
    joint: usize,
    origin_rot: Matrix3<f64>,
    origin_t: Vec3,
    axis: Vec3,
    /// `axis_plan(axis)`.
    plan: AxisPlan,
    movable: bool,
}

/// How [`rotated`] turns a frame about a joint axis: for an axis along a coordinate axis
/// (every joint of the dolphin), `(i, j, sign)`, column i turning towards column j about
/// the third; `None` for any other axis. Fixed by the axis, so found once per joint.
type AxisPlan = Option<(usize, usize, f64)>;

/// The [`AxisPlan`] of a unit `axis`.
fn axis_plan(axis: &Vec3) -> AxisPlan {
    let (x, y, z) = (axis.x, axis.y, axis.z);
    if x == 0.0 && y == 0.0 && z.abs() == 1.0 {
        Some((0, 1, z))
    } else if z == 0.0 && x == 0.0 && y.abs() == 1.0 {
        Some((2, 0, y))
    } else if y == 0.0 && z == 0.0 && x.abs() == 1.0 {
        Some((1, 2, x))
    } else {
        None
    }
}

/// `frame * R(axis, angle)`: for an axis along a coordinate axis two of the frame's
/// columns are mixed by the angle's sine and cosine and the third kept, a third of the
/// general product; any other axis takes Rodrigues' matrix and the full product. `plan`
/// is `axis_plan(axis)`.
#[inline]
fn rotated(frame: &Matrix3<f64>, plan: AxisPlan, axis: &Vec3, angle: f64) -> Matrix3<f64> {
    let Some((i, j, sign)) = plan else {
        return frame * rotation(axis, angle);
    };
    let (s, c) = tursiops_fastmath::sin_cos(angle);
    let s = s * sign;
    let (ci, cj) = (frame.column(i), frame.column(j));
    // The third column is the frame's own.
    let mut out = *frame;
    out.set_column(i, &(ci * c + cj * s));
    out.set_column(j, &(cj * c - ci * s));
    out
}

/// Whether `last` is `m` bit for bit: the same inputs, hence the same frame. Three
/// integer compares without branches, cheaper than `PartialEq` on the `Option` (and it
/// also treats a repeated NaN or signed zero as the same input, which it is).
#[inline]
fn same_motion(last: Option<&JointMotion>, m: &JointMotion) -> bool {
    last.is_some_and(|l| {
        (l.angle_rad.to_bits() == m.angle_rad.to_bits())
            & (l.rate_rad_s.to_bits() == m.rate_rad_s.to_bits())
            & (l.stroke_time_s.to_bits() == m.stroke_time_s.to_bits())
            & (l.acceleration_rad_s2.to_bits() == m.acceleration_rad_s2.to_bits())
            & (l.frequency_hz.to_bits() == m.frequency_hz.to_bits())
    })
}

/// Rodrigues' rotation matrix about the unit `axis` by `angle`.
#[inline]
fn rotation(axis: &Vec3, angle: f64) -> Matrix3<f64> {
    let (s, c) = tursiops_fastmath::sin_cos(angle);
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Matrix3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Reusable buffers holding the body-frame kinematics of a robot at one instant; update
/// with [`Kinematics::update`] inside a step loop without allocating.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// Per link (root first): the joint data of its parent joint and its frame, side by
    /// side in one allocation (separate arrays can land 4 KiB apart and alias in the L1
    /// cache, which slowed the update several times over).
    slots: Vec<(Option<JointData>, LinkFrame)>,
    /// One entry per [`Robot::surfaces`] entry, in the same order.
    pub surfaces: Vec<ElementKinematics>,
    /// The head, if the robot has one.
    pub head: Option<ElementKinematics>,
    /// Whether [`update`](Kinematics::update) computes the elements' accelerations (on
    /// by default; a simulation turns it off for a force model that does not read them,
    /// see `ForceModel::uses_accelerations` in tursiops-hydro).
    accelerations: bool,
}

impl Kinematics {
    /// Buffers sized for `robot`, in the rest pose.
    #[must_use]
    pub fn new(robot: &Robot) -> Kinematics {
        let slots = robot
            .links()
            .iter()
            .map(|link| {
                let Some(jid) = link.parent_joint else {
                    return (None, LinkFrame::default());
                };
                let j = &robot.joints()[jid.0];
                let jd = JointData {
                    parent: j.parent.0,
                    joint: jid.0,
                    origin_rot: *j.origin.rotation.to_rotation_matrix().matrix(),
                    origin_t: j.origin.translation.vector,
                    axis: j.axis.into_inner(),
                    plan: axis_plan(&j.axis.into_inner()),
                    movable: j.is_movable(),
                };
                (Some(jd), LinkFrame::default())
            })
            .collect();
        let mut k = Kinematics {
            slots,
            surfaces: vec![ElementKinematics::default(); robot.surfaces().len()],
            head: robot.head().map(|_| ElementKinematics::default()),
            accelerations: true,
        };
        let rest = vec![JointMotion::default(); robot.joints().len()];
        k.update(robot, &rest);
        k
    }

    /// Whether updates compute the elements' accelerations (`acceleration_m_s2`,
    /// `angular_acceleration_rad_s2`); when off they stay zero and an update costs about
    /// 6% less on the dolphin.
    pub fn set_accelerations(&mut self, on: bool) {
        self.accelerations = on;
        // Recompute every frame at the next update.
        for (_, f) in &mut self.slots {
            f.motion = None;
            f.alpha = Vec3::zeros();
            f.acc = Vec3::zeros();
        }
    }

    /// The motion of `joint` at the last [`update`](Kinematics::update) (the rest
    /// motion before the first, or for an id beyond the robot's joints): a control
    /// surface's deflection, a propeller's shaft rate.
    #[must_use]
    pub fn joint_motion(&self, joint: crate::JointId) -> JointMotion {
        self.slots
            .iter()
            .find_map(|(jd, f)| match jd {
                Some(jd) if jd.joint == joint.0 => f.motion,
                _ => None,
            })
            .unwrap_or_default()
    }

    /// Recomputes every element's kinematics for the given joint motions (indexed by
    /// `JointId`; a shorter slice holds the remaining joints at rest). Links whose joint
    /// motion and parent are unchanged since the last update keep their frames (a held
    /// head or fin costs nothing).
    pub fn update(&mut self, robot: &Robot, motions: &[JointMotion]) {
        let accelerations = self.accelerations;
        let root = &mut self.slots[0].1;
        root.changed = root.motion.is_none(); // the root frame never moves: first time only
        root.motion = Some(JointMotion::default());
        for i in 1..self.slots.len() {
            // Links are stored parents first, so the parent's frame (already updated in
            // this pass) is in `done` and the child's is `rest[0]`; both are borrowed,
            // not copied.
            let (done, rest) = self.slots.split_at_mut(i);
            let (Some(jd), child) = &mut rest[0] else {
                continue;
            };
            let m = motions.get(jd.joint).copied().unwrap_or_default();
            let p = &done[jd.parent].1;
            if !p.changed && same_motion(child.motion.as_ref(), &m) {
                child.changed = false;
                continue;
            }
            if p.changed || child.motion.is_none() {
                // What the parent alone fixes: the joint frame, its axis, the link origin
                // (on the joint) and that origin's velocity.
                child.r_joint = p.rot * jd.origin_rot;
                child.axis = child.r_joint * jd.axis;
                child.origin = p.origin + p.rot * jd.origin_t;
                let d = child.origin - p.origin;
                child.vel = p.vel + p.omega.cross(&d);
                if accelerations {
                    child.acc = p.acc + p.alpha.cross(&d) + p.omega.cross(&p.omega.cross(&d));
                }
            }
            child.rot = rotated(&child.r_joint, jd.plan, &jd.axis, m.angle_rad);
            let (rate, accel, freq) = if jd.movable {
                (m.rate_rad_s, m.acceleration_rad_s2, m.frequency_hz)
            } else {
                (0.0, 0.0, 0.0)
            };
            let spin = child.axis * rate;
            child.omega = p.omega + spin;
            if accelerations {
                // d/dt (omega_p + qdot a) with a turning at omega_p.
                child.alpha = p.alpha + child.axis * accel + p.omega.cross(&spin);
            }
            child.freq = p.freq.max(freq);
            let own_stroke = if rate != 0.0 {
                m.stroke_time_s
            } else {
                f64::INFINITY
            };
            child.stroke = own_stroke.min(p.stroke);
            child.motion = Some(m);
            child.changed = true;
        }
        for (out, s) in self.surfaces.iter_mut().zip(robot.surfaces()) {
            let f = &self.slots[s.link.0].1;
            if !f.changed {
                continue;
            }
            *out = f.element(
                s.centroid_m,
                [s.normal, s.span_axis, s.leading_edge_axis],
                accelerations,
            );
        }
        if let (Some(out), Some(h)) = (self.head.as_mut(), robot.head()) {
            let f = &self.slots[h.link.0].1;
            if !f.changed {
                return;
            }
            *out = f.element(
                h.centroid_m,
                [Vec3::x(), Vec3::y(), Vec3::z()],
                accelerations,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coordinate-axis shortcut is the product with Rodrigues' matrix, for every axis
    /// and sign, a general axis, and angles of both signs beyond a turn.
    #[test]
    fn rotated_frame_equals_the_product_with_rodrigues_matrix() {
        let frame = *nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0).matrix();
        let general = Vec3::new(0.3, -0.5, 0.8).normalize();
        for axis in [
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
            general,
        ] {
            for angle in [
                -7.0,
                -1.2,
                -0.1,
                0.0,
                0.4,
                std::f64::consts::FRAC_PI_2,
                3.0,
                9.5,
            ] {
                let want = frame * rotation(&axis, angle);
                let got = rotated(&frame, axis_plan(&axis), &axis, angle);
                assert!(
                    (want - got).abs().max() < 1e-15,
                    "{axis:?} {angle}: {got} vs {want}"
                );
            }
        }
    }
}
