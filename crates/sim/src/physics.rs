//! The rapier side: the whole car as one reduced-coordinate multibody, built from the
//! articulation, with no colliders (tires are our own contact model).
//!
//! Body frames sit at each link's centre of mass with the link's axes (rapier's free root
//! treats its linear coordinates as the body origin's, so the root origin must be its CoG).
//! Joint frames have their x axis along the joint axis, so every joint's first coordinate is the
//! URDF coordinate: the prismatic suspension coordinate is the stroke, positive in compression.

use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::*;

use crate::articulation::{Articulation, JointKind, Transform};

/// rapier's world for one car, and where each link and joint of the articulation went.
pub struct Physics {
    /// The rigid bodies, one per link.
    pub bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    /// The car's multibody.
    pub multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    pipeline: PhysicsPipeline,
    ccd: CCDSolver,
    params: IntegrationParameters,
    gravity: Vector,
    /// Body of each articulation link.
    pub link_bodies: Vec<RigidBodyHandle>,
    /// Multibody handle of each articulation joint.
    pub joint_handles: Vec<MultibodyJointHandle>,
    /// Index of each moving joint's coordinate in the generalized velocity (None for fixed).
    pub joint_dofs: Vec<Option<usize>>,
    /// Which of rapier's six joint coordinates carries each joint's motion (LinX for prismatic,
    /// AngX for revolute).
    joint_axes: Vec<JointAxis>,
}

impl std::fmt::Debug for Physics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Physics")
            .field("links", &self.link_bodies.len())
            .field("dt", &self.params.dt)
            .finish_non_exhaustive()
    }
}

fn pose(t: &Transform) -> Pose {
    Pose::from_parts(t.translation, t.rotation)
}

/// The rotation that takes +x to `axis` (the joint frame's basis).
fn basis(axis: DVec3) -> Transform {
    Transform {
        translation: DVec3::ZERO,
        rotation: DQuat::from_rotation_arc(DVec3::X, axis),
    }
}

impl Physics {
    /// Builds the multibody with the root link's frame at `world_from_root_link`. `dt_secs` is
    /// the integration step; one substep per step.
    pub fn build(
        articulation: &Articulation,
        world_from_root_link: Transform,
        dt_secs: f64,
        gravity_mps2: f64,
    ) -> Self {
        let mut bodies = RigidBodySet::new();
        let rest = articulation.rest_poses_in_root();
        let link_bodies: Vec<RigidBodyHandle> = articulation
            .links
            .iter()
            .zip(&rest)
            .map(|(link, root_from_link)| {
                let world_from_body = world_from_root_link
                    .then(root_from_link)
                    .then(&Transform::from_translation(link.com_in_link));
                bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(pose(&world_from_body))
                        .additional_mass_properties(MassProperties::with_inertia_matrix(
                            Vector::ZERO,
                            link.mass_kg,
                            link.inertia_in_link,
                        ))
                        .can_sleep(false),
                )
            })
            .collect();

        let mut multibody_joints = MultibodyJointSet::new();
        let mut joint_handles = Vec::with_capacity(articulation.joints.len());
        for j in &articulation.joints {
            let parent = &articulation.links[j.parent];
            let child = &articulation.links[j.child];
            let b = basis(j.axis);
            let frame1 = Transform::from_translation(-parent.com_in_link)
                .then(&j.parent_from_joint)
                .then(&b);
            let frame2 = Transform::from_translation(-child.com_in_link).then(&b);
            let builder = match j.kind {
                JointKind::Prismatic { lower, upper } => {
                    GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
                        .limits(JointAxis::LinX, [lower, upper])
                }
                JointKind::Revolute { lower, upper } => {
                    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                        .limits(JointAxis::AngX, [lower, upper])
                }
                JointKind::Continuous => {
                    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                }
                JointKind::Fixed => GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES),
            };
            let joint = builder
                .local_frame1(pose(&frame1))
                .local_frame2(pose(&frame2))
                .build();
            let (b1, b2) = (link_bodies[j.parent], link_bodies[j.child]);
            // Kinematic (prescribed) joints are not used: rapier 0.36 sizes the constraint solves
            // of limits, motors and joint friction for all coordinates while it removes the
            // kinematic ones from the mass matrix, and panics. Steering is a stiff motor instead.
            let handle = multibody_joints.insert(b1, b2, joint, true);
            // The articulation is a checked tree inserted parents first, so insertion succeeds.
            joint_handles.push(handle.expect("a tree inserted parents first"));
        }

        let joint_dofs = articulation
            .joints
            .iter()
            .zip(&joint_handles)
            .map(|(j, h)| {
                if matches!(j.kind, JointKind::Fixed) {
                    return None;
                }
                let (mb, id) = multibody_joints.get(*h).expect("just inserted");
                mb.link(id).map(|l| l.assembly_id())
            })
            .collect();

        let joint_axes = articulation
            .joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Prismatic { .. } => JointAxis::LinX,
                _ => JointAxis::AngX,
            })
            .collect();

        if let Some(h) = joint_handles.first() {
            let (mb, _) = multibody_joints.get_mut(*h).expect("just inserted");
            // rapier gives every angular coordinate a small default damping; our damping is
            // explicit physics, so the engine's is removed.
            mb.damping_mut().fill(0.0);
        }

        let params = IntegrationParameters {
            dt: dt_secs,
            // One substep per step: the car's modes are slow next to 1 kHz, and each substep
            // costs a dense mass-matrix rebuild. The time-step test shows the physics converges.
            num_solver_iterations: 1,
            // No colliders, so no continuous collision detection.
            max_ccd_substeps: 0,
            ..IntegrationParameters::default()
        };

        let mut physics = Self {
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::new(),
            narrow_phase: NarrowPhase::new(),
            pipeline: PhysicsPipeline::new(),
            ccd: CCDSolver::new(),
            params,
            gravity: Vector::new(0.0, 0.0, -gravity_mps2),
            link_bodies,
            joint_handles,
            joint_dofs,
            joint_axes,
        };
        // A zero-length step computes mass properties and forward kinematics, so forces can be
        // applied at world points before the first real step.
        physics.params.dt = 0.0;
        physics.step();
        physics.params.dt = dt_secs;
        physics
    }

    /// The integration step [s].
    pub fn dt_secs(&self) -> f64 {
        self.params.dt
    }

    /// The car's multibody.
    pub fn multibody(&self) -> &Multibody {
        let (mb, _) = self
            .multibody_joints
            .get(self.joint_handles[0])
            .expect("the car has joints");
        mb
    }

    /// The car's multibody, mutable.
    pub fn multibody_mut(&mut self) -> &mut Multibody {
        let (mb, _) = self
            .multibody_joints
            .get_mut(self.joint_handles[0])
            .expect("the car has joints");
        mb
    }

    /// The coordinate of articulation joint `joint` (m or rad).
    pub fn joint_position(&self, joint: usize) -> f64 {
        let (mb, id) = self
            .multibody_joints
            .get(self.joint_handles[joint])
            .expect("joint");
        let link = mb.link(id).expect("link");
        link.joint().coords()[self.joint_axes[joint] as usize]
    }

    /// The rate of articulation joint `joint`'s coordinate.
    pub fn joint_velocity(&self, joint: usize) -> f64 {
        self.joint_dofs[joint].map_or(0.0, |dof| self.multibody().generalized_velocity()[dof])
    }

    /// Drives revolute joint `joint` to `target_rad` with a stiff position motor: the error is
    /// corrected within the step (ERP 1/dt), with 1 % compliance (dt²·k = 100).
    pub fn set_joint_target(&mut self, joint: usize, target_rad: f64) {
        let stiffness = 100.0 / (self.params.dt * self.params.dt);
        let (mb, id) = self
            .multibody_joints
            .get_mut(self.joint_handles[joint])
            .expect("joint");
        if let Some(link) = mb.link_mut(id) {
            link.joint
                .data
                .set_motor_position(JointAxis::AngX, target_rad, stiffness, 0.0);
        }
    }

    /// Sets the dry friction torque (or force) of joint `joint`'s coordinate: a brake.
    pub fn set_joint_friction(&mut self, joint: usize, friction: f64) {
        if let Some(dof) = self.joint_dofs[joint] {
            self.multibody_mut().frictions_mut()[dof] = friction;
        }
    }

    /// Removes every force and torque applied by the previous step (rapier keeps them).
    pub fn reset_forces(&mut self) {
        for &h in &self.link_bodies {
            let rb = &mut self.bodies[h];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
    }

    /// Advances one step.
    pub fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
