//! The Rapier world of the RMCT: bodies, revolute joints, and the state read back each step.
//!
//! Bodies (all with their centre of mass at O, so no joint carries a force):
//! - **thruster body** R0: fixed;
//! - **motor shaft + magnet carrier** S1: inertia I_z1 about z1 (`motor.inertia_kg_m2`; the
//!   transverse inertia is set equal, it never moves about those axes), revolute about z0;
//! - **fork** S2: inertia I_y23 − I_x3 about y2 (`fork.inertia_y_kg_m2` is fork + propeller),
//!   revolute about y0 through O, driven by the servo torque;
//! - **propeller + spherical inner rotor** S3: principal inertia (I_x3, I_x3, I_z3)
//!   (`propeller.inertia_x_kg_m2`, `propeller.inertia_z_kg_m2`), revolute about the fork's z2.
//!
//! Inertias come from the design file, not from shapes. The fork–propeller joint is an impulse
//! revolute joint (its axis drifts by < 1e-3 rad under load; the angles are recovered from the
//! actual orientations, so the drift does not accumulate in θ). The two joints to the fixed
//! body are, by [`GroundJoints`], either impulse revolute joints or exact locked axes (the
//! default: the motor and the fork have isotropic inertia and their centre of mass at O, so
//! locking translations and two world rotation axes *is* a perfect revolute joint to the
//! ground, without drift and at a lower cost). Rapier parameters follow the pitfalls
//! of docs/references.md §3: one substep (`num_solver_iterations = 1`, more substeps pump energy into the
//! coupling spring), no gravity, no sleeping, fast rotation allowed, gyroscopic forces on.

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
pub use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::*;
use rmct_core::drive::DriveParams;
use rmct_core::scenario::InitialState;

/// Mass given to each moving body [kg]: irrelevant (centres of mass at O), but Rapier needs one.
const BODY_MASS_KG: f64 = 0.1;

/// How the motor shaft and the fork are jointed to the fixed thruster body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GroundJoints {
    /// Locked translations and world rotation axes (x, y for the motor; x, z for the fork).
    #[default]
    LockedAxes,
    /// Rapier impulse revolute joints to a fixed body.
    Impulse,
}

/// The Rapier world and the handles of the three moving bodies.
pub struct RmctWorld {
    /// The Rapier state (bodies, joints, pipeline).
    pub world: PhysicsWorld,
    /// Motor shaft + magnet carrier S1.
    pub motor: RigidBodyHandle,
    /// Fork S2.
    pub fork: RigidBodyHandle,
    /// Propeller + inner rotor S3.
    pub propeller: RigidBodyHandle,
    /// Principal inertias (body axes) of motor, fork and propeller [kg·m²].
    pub inertias: [DVec3; 3],
}

/// Orientation and world angular velocity of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Orientation (body → world).
    pub rotation: DQuat,
    /// Angular velocity in world axes [rad/s].
    pub angvel: DVec3,
}

impl BodyState {
    /// Body axis `local` in world axes.
    pub fn axis(&self, local: DVec3) -> DVec3 {
        self.rotation * local
    }

    /// Orientation as an nalgebra rotation (for the rmct-core frame helpers).
    pub fn rotation3(&self) -> Rotation3<f64> {
        let q = self.rotation;
        UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z)).to_rotation_matrix()
    }
}

impl RmctWorld {
    /// Builds the world at α = `alpha0_rad`, fork rate `alpha_rate0`, and the initial state.
    pub fn new(
        d: &DriveParams,
        initial: &InitialState,
        alpha0_rad: f64,
        alpha_rate0: f64,
        dt_s: f64,
        internal_pgs_iterations: usize,
        ground_joints: GroundJoints,
    ) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = DVec3::ZERO;
        let p = &mut world.integration_parameters;
        p.dt = dt_s;
        p.num_solver_iterations = 1;
        p.num_internal_pgs_iterations = internal_pgs_iterations;
        // no colliders: CCD has nothing to do (0 also switches its per-body checks off)
        p.max_ccd_substeps = 0;
        p.num_internal_stabilization_iterations = 0;

        let i_m = d.motor.inertia_kg_m2;
        let i_x3 = d.propeller.inertia_x_kg_m2;
        let i_z3 = d.propeller.inertia_z_kg_m2;
        let i_fork = d.fork.inertia_y_kg_m2 - i_x3;

        let theta_m0 = initial.theta_h_rad + initial.twist_rad;
        let q_motor = DQuat::from_rotation_z(theta_m0);
        let q_fork = DQuat::from_rotation_y(alpha0_rad);
        let q_prop = q_fork * DQuat::from_rotation_z(initial.theta_h_rad);
        let y0 = DVec3::Y;
        let z3 = q_prop * DVec3::Z;

        let body = |q: DQuat, w: DVec3, inertia: DVec3| {
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_rotation(q))
                .angvel(w)
                .additional_mass_properties(MassProperties::new(DVec3::ZERO, BODY_MASS_KG, inertia))
                .can_sleep(false)
                .allow_fast_rotation(true)
        };
        let locked = ground_joints == GroundJoints::LockedAxes;
        let lock = |axes: LockedAxes| {
            if locked {
                LockedAxes::TRANSLATION_LOCKED | axes
            } else {
                LockedAxes::empty()
            }
        };
        let motor = world.insert_body(
            body(
                q_motor,
                DVec3::Z * initial.omega_m_rad_per_s,
                DVec3::splat(i_m),
            )
            .locked_axes(lock(
                LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y,
            )),
        );
        let fork = world.insert_body(
            body(q_fork, y0 * alpha_rate0, DVec3::splat(i_fork)).locked_axes(lock(
                LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Z,
            )),
        );
        let propeller = world.insert_body(body(
            q_prop,
            y0 * alpha_rate0 + z3 * initial.omega_h_rad_per_s,
            DVec3::new(i_x3, i_x3, i_z3),
        ));
        if !locked {
            // the fixed thruster body exists only to anchor these joints (locked axes need none)
            let ground = world.insert_body(RigidBodyBuilder::fixed());
            world.insert_impulse_joint(ground, motor, RevoluteJointBuilder::new(DVec3::Z).build());
            world.insert_impulse_joint(ground, fork, RevoluteJointBuilder::new(DVec3::Y).build());
        }
        world.insert_impulse_joint(fork, propeller, RevoluteJointBuilder::new(DVec3::Z).build());
        Self {
            world,
            motor,
            fork,
            propeller,
            inertias: [
                DVec3::splat(i_m),
                DVec3::splat(i_fork),
                DVec3::new(i_x3, i_x3, i_z3),
            ],
        }
    }

    /// Orientation and angular velocity of a body.
    pub fn state(&self, h: RigidBodyHandle) -> BodyState {
        let b = &self.world.bodies[h];
        BodyState {
            rotation: *b.rotation(),
            angvel: b.angvel(),
        }
    }

    /// Replaces the user torque of a body (Rapier keeps user torques across steps).
    pub fn set_torque(&mut self, h: RigidBodyHandle, torque: DVec3) {
        let b = &mut self.world.bodies[h];
        b.reset_torques(false);
        b.add_torque(torque, false);
    }

    /// Replaces the user torque and force of a body (force at its centre of mass, O).
    pub fn set_load(&mut self, h: RigidBodyHandle, torque: DVec3, force: DVec3) {
        let b = &mut self.world.bodies[h];
        b.reset_torques(false);
        b.reset_forces(false);
        b.add_torque(torque, false);
        b.add_force(force, false);
    }

    /// Kinetic energy ½·ω·I·ω of the three moving bodies [J], from the design inertias (Rapier
    /// fills its own mass properties only at the first step).
    pub fn kinetic_energy_j(&self) -> f64 {
        [self.motor, self.fork, self.propeller]
            .iter()
            .zip(self.inertias)
            .map(|(&h, inertia)| {
                let s = self.state(h);
                let local = s.rotation.inverse() * s.angvel;
                0.5 * local.dot(local * inertia)
            })
            .sum()
    }

    /// Advances Rapier by one step.
    pub fn step(&mut self) {
        self.world.step();
    }
}
