// itsph — the Bullet world of the rigid bodies (paper Section IV).
//
// Each dynamic box is a Bullet rigid body (double precision); container walls and
// obstacles are static Bullet bodies, so bodies collide with them and with each
// other. BulletWorld::step advances every body by exactly the fluid's Δt under
// gravity, contacts and the fluid's force and torque (Eqs. 13–14, summed by
// rigid/body_coupling). A scene without dynamic bodies creates no Bullet world.
//
// Only bullet_world.cpp includes Bullet.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>

#include "core/types.hpp"
#include "rigid/mesh_shape.hpp"

namespace itsph {

/// A dynamic box, or a body shaped as a triangle mesh (dynamic, or static with density 0). SI units.
struct RigidBodySettings {
    Vec3 size = Vec3::Constant(0.1);                    ///< edge lengths [m]; of a mesh: its bounding box in the body frame
    Real density = 500;                                 ///< [kg/m^3]; 0: a static mesh obstacle
    Vec3 position = Vec3::Zero();                       ///< centre of mass [m]
    Eigen::Quaternion<Real> orientation = Eigen::Quaternion<Real>::Identity();  ///< body to world
    Vec3 velocity = Vec3::Zero();                       ///< of the centre of mass [m/s]
    Vec3 angular_velocity = Vec3::Zero();               ///< [rad/s]
    Real friction = 0.5;                                ///< Bullet contact friction [-]
    Real restitution = 0.1;                             ///< Bullet restitution [-]

    std::shared_ptr<const MeshShape> mesh;              ///< the shape when not a box (body frame)
    Vec3 box_centre = Vec3::Zero();                     ///< centre of the bounding box `size` in the body frame [m]

    bool is_static() const { return mesh && density == 0; }
    Real volume() const { return mesh ? mesh->volume : size.prod(); }
    Real mass() const { return density * volume(); }
    /// True when the world point p is inside the body (its box, or its mesh) grown by `margin`.
    bool contains(const Vec3& p, Real margin) const;
};

/// A body's state after the last step.
struct RigidBodyState {
    Vec3 position = Vec3::Zero();
    Eigen::Quaternion<Real> orientation = Eigen::Quaternion<Real>::Identity();
    Vec3 velocity = Vec3::Zero();
    Vec3 angular_velocity = Vec3::Zero();
    Vec3 fluid_force = Vec3::Zero();   ///< Σ F_k of the last step (Eq. 13) [N]
    Vec3 fluid_torque = Vec3::Zero();  ///< Σ (x_k − c) × F_k (Eq. 14) [N m]
};

/// Everything Bullet integrates for one body, exactly as Bullet holds it (a checkpoint):
/// the rotation as its 3 × 3 basis, not a quaternion, so that a restore is bit-exact.
struct BulletBodyState {
    std::array<Real, 9> basis{};       ///< rotation body → world, row-major [-]
    Vec3 origin = Vec3::Zero();        ///< centre of mass [m]
    Vec3 velocity = Vec3::Zero();      ///< [m/s]
    Vec3 angular_velocity = Vec3::Zero();  ///< [rad/s]
    Vec3 fluid_force = Vec3::Zero();   ///< of the last step [N] (reported, not integrated)
    Vec3 fluid_torque = Vec3::Zero();  ///< of the last step [N m]
};

class BulletWorld {
   public:
    BulletWorld(const std::vector<RigidBodySettings>& bodies, const Box& container, bool open_top,
                  const std::vector<Box>& obstacles, const Vec3& gravity);
    ~BulletWorld();
    BulletWorld(const BulletWorld&) = delete;
    BulletWorld& operator=(const BulletWorld&) = delete;

    std::size_t size() const { return m_state.size(); }
    const RigidBodyState& state(std::size_t b) const { return m_state[b]; }
    const RigidBodySettings& settings(std::size_t b) const { return m_settings[b]; }

    /// Bullet advances every body by exactly dt under gravity, contacts and the given
    /// fluid forces and torques (per body).
    void step(const std::vector<Vec3>& force, const std::vector<Vec3>& torque, Real dt);

    /// The integrated state of every body (for checkpoints).
    std::vector<BulletBodyState> save() const;
    /// Put every body back into a saved state. Bullet's contact caches (persistent
    /// manifolds with their warm-starting impulses, broadphase pairs) are not restored:
    /// a restored run is bit-exact only while no body touches anything (see contact_points).
    void restore(const std::vector<BulletBodyState>& states);
    /// Contact points in Bullet's persistent manifolds now (0: no cached contact state).
    std::size_t contact_points() const;

   private:
    struct Bullet;
    std::unique_ptr<Bullet> m_bullet;
    std::vector<RigidBodySettings> m_settings;
    std::vector<RigidBodyState> m_state;
    void read_states();
};

}  // namespace itsph
