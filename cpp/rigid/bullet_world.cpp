#include "rigid/bullet_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>

namespace itsph {

static_assert(sizeof(btScalar) == sizeof(Real), "Bullet must be built in the precision of Real (bullet-float64)");

bool RigidBodySettings::contains(const Vec3& p, Real margin) const {
    const Vec3 local = orientation.conjugate() * (p - position);
    if (mesh) return mesh->contains(local, margin);
    return (local.array().abs() < (size / 2).array() + margin).all();
}

struct BulletWorld::Bullet {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    std::vector<std::unique_ptr<btDefaultMotionState>> motions;
    std::vector<std::unique_ptr<btRigidBody>> statics;
    std::vector<std::unique_ptr<btRigidBody>> bodies;

    ~Bullet() {
        for (auto& b : bodies) world.removeRigidBody(b.get());
        for (auto& b : statics) world.removeRigidBody(b.get());
    }

    btRigidBody* add(const Vec3& half, const btTransform& pose, Real mass, Real margin, Real friction,
                     Real restitution) {
        auto shape = std::make_unique<btBoxShape>(btVector3(half[0], half[1], half[2]));
        shape->setMargin(margin);
        btVector3 inertia(0, 0, 0);
        if (mass > 0) shape->calculateLocalInertia(mass, inertia);
        btRigidBody* body = add(std::move(shape), pose, mass, inertia, friction, restitution);
        (mass > 0 ? bodies : statics).push_back(std::move(owned.back()));
        owned.pop_back();
        return body;
    }

    /// A body of the given shape; the caller moves it from `owned` into bodies or statics.
    btRigidBody* add(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, Real mass,
                     const btVector3& inertia, Real friction, Real restitution) {
        auto motion = std::make_unique<btDefaultMotionState>(pose);
        btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shape.get(), inertia);
        info.m_friction = friction;
        info.m_restitution = restitution;
        auto body = std::make_unique<btRigidBody>(info);
        btRigidBody* raw = body.get();
        world.addRigidBody(raw);
        shapes.push_back(std::move(shape));
        motions.push_back(std::move(motion));
        owned.push_back(std::move(body));
        return raw;
    }

    /// The collision shape of a mesh: the convex hull of its one piece, or a compound of
    /// the hulls of its pieces (body frame), with a margin `margin` around each hull.
    std::unique_ptr<btCollisionShape> mesh_shape(const MeshShape& mesh, Real margin) {
        auto hull = [&](const std::vector<Vec3>& points) {
            auto h = std::make_unique<btConvexHullShape>();
            for (const Vec3& p : points) h->addPoint(btVector3(p[0], p[1], p[2]), false);
            h->recalcLocalAabb();
            h->setMargin(margin);
            return h;
        };
        if (mesh.pieces.size() == 1) return hull(mesh.pieces[0]);
        auto compound = std::make_unique<btCompoundShape>();
        btTransform identity;
        identity.setIdentity();
        for (const std::vector<Vec3>& piece : mesh.pieces) {
            std::unique_ptr<btConvexHullShape> h = hull(piece);
            compound->addChildShape(identity, h.get());
            shapes.push_back(std::move(h));
        }
        return compound;
    }

    std::vector<std::unique_ptr<btRigidBody>> owned;  ///< just added, not yet filed
};

namespace {
btVector3 bt(const Vec3& v) { return btVector3(v[0], v[1], v[2]); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
}  // namespace

BulletWorld::BulletWorld(const std::vector<RigidBodySettings>& bodies, const Box& container, bool open_top,
                             const std::vector<Box>& obstacles, const Vec3& gravity)
    : m_bullet(std::make_unique<Bullet>()), m_settings(bodies), m_state(bodies.size()) {
    m_bullet->world.setGravity(bt(gravity));
    // Static solids: the container walls as slabs outside its faces, and the obstacles.
    const Vec3 size = container.size();
    const Real thick = std::max(size.maxCoeff(), Real(0.1));
    const Real static_margin = 1e-3 * size.minCoeff();
    for (int a = 0; a < 3; ++a) {
        for (int side = 0; side < 2; ++side) {
            if (a == 1 && side == 1 && open_top) continue;
            Vec3 half = size / 2 + Vec3::Constant(thick);
            half[a] = thick / 2;
            Vec3 centre = (container.lo + container.hi) / 2;
            centre[a] = side ? container.hi[a] + thick / 2 : container.lo[a] - thick / 2;
            btTransform pose;
            pose.setIdentity();
            pose.setOrigin(bt(centre));
            m_bullet->add(half, pose, 0, static_margin, 0.5, 0.1);
        }
    }
    for (const Box& o : obstacles) {
        btTransform pose;
        pose.setIdentity();
        pose.setOrigin(bt((o.lo + o.hi) / 2));
        m_bullet->add(o.size() / 2, pose, 0, 1e-3 * o.size().minCoeff(), 0.5, 0.1);
    }
    for (const RigidBodySettings& s : bodies) {
        btTransform pose;
        pose.setIdentity();
        pose.setOrigin(bt(s.position));
        pose.setRotation(btQuaternion(s.orientation.x(), s.orientation.y(), s.orientation.z(), s.orientation.w()));
        btRigidBody* body;
        if (s.mesh) {
            // The hulls grown by a margin of 0.5% of the smallest extent (Bullet's GJK needs one).
            const Real mass = s.is_static() ? 0 : s.mass();
            const btVector3 inertia = s.is_static() ? btVector3(0, 0, 0) : bt(s.density * s.mesh->inertia_per_density);
            body = m_bullet->add(m_bullet->mesh_shape(*s.mesh, 0.005 * s.size.minCoeff()), pose, mass, inertia,
                                 s.friction, s.restitution);
            m_bullet->bodies.push_back(std::move(m_bullet->owned.back()));
            m_bullet->owned.pop_back();
        } else {
            // A collision margin small against the body: 2% of its smallest edge.
            body = m_bullet->add(s.size / 2, pose, s.mass(), 0.02 * s.size.minCoeff(), s.friction, s.restitution);
        }
        if (!s.is_static()) {
            body->setLinearVelocity(bt(s.velocity));
            body->setAngularVelocity(bt(s.angular_velocity));
        }
        body->setActivationState(DISABLE_DEACTIVATION);  // fluid forces keep acting on a resting body
        body->setDamping(0, 0);
    }
    read_states();
}

BulletWorld::~BulletWorld() = default;

void BulletWorld::step(const std::vector<Vec3>& force, const std::vector<Vec3>& torque, Real dt) {
    for (std::size_t b = 0; b < m_bullet->bodies.size(); ++b) {
        btRigidBody* body = m_bullet->bodies[b].get();
        body->applyCentralForce(bt(force[b]));
        body->applyTorque(bt(torque[b]));
        m_state[b].fluid_force = force[b];
        m_state[b].fluid_torque = torque[b];
    }
    m_bullet->world.stepSimulation(dt, 0, dt);  // no sub-steps: exactly the fluid's Δt
    read_states();
}

void BulletWorld::read_states() {
    for (std::size_t b = 0; b < m_bullet->bodies.size(); ++b) {
        const btRigidBody* body = m_bullet->bodies[b].get();
        const btTransform& t = body->getCenterOfMassTransform();
        const btQuaternion q = t.getRotation();
        m_state[b].position = eig(t.getOrigin());
        m_state[b].orientation = Eigen::Quaternion<Real>(q.w(), q.x(), q.y(), q.z());
        m_state[b].velocity = eig(body->getLinearVelocity());
        m_state[b].angular_velocity = eig(body->getAngularVelocity());
    }
}

}  // namespace itsph

namespace itsph {

std::vector<BulletBodyState> BulletWorld::save() const {
    std::vector<BulletBodyState> out(size());
    for (std::size_t b = 0; b < out.size(); ++b) {
        const btRigidBody* body = m_bullet->bodies[b].get();
        const btTransform& t = body->getCenterOfMassTransform();
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) out[b].basis[3 * r + c] = t.getBasis()[r][c];
        out[b].origin = eig(t.getOrigin());
        out[b].velocity = eig(body->getLinearVelocity());
        out[b].angular_velocity = eig(body->getAngularVelocity());
        out[b].fluid_force = m_state[b].fluid_force;
        out[b].fluid_torque = m_state[b].fluid_torque;
    }
    return out;
}

void BulletWorld::restore(const std::vector<BulletBodyState>& states) {
    if (states.size() != size())
        throw std::invalid_argument("checkpoint has " + std::to_string(states.size()) + " rigid bodies, the scene " +
                                    std::to_string(size()));
    for (std::size_t b = 0; b < states.size(); ++b) {
        btRigidBody* body = m_bullet->bodies[b].get();
        const BulletBodyState& s = states[b];
        const btMatrix3x3 basis(s.basis[0], s.basis[1], s.basis[2], s.basis[3], s.basis[4], s.basis[5], s.basis[6],
                                s.basis[7], s.basis[8]);
        const btTransform t(basis, bt(s.origin));
        body->setLinearVelocity(bt(s.velocity));
        body->setAngularVelocity(bt(s.angular_velocity));
        body->setCenterOfMassTransform(t);  // also the interpolation transform and the world inertia
        body->getMotionState()->setWorldTransform(t);
        body->clearForces();
        m_state[b].fluid_force = s.fluid_force;
        m_state[b].fluid_torque = s.fluid_torque;
    }
    // Moved bodies need new bounding boxes in the broadphase before the next query.
    m_bullet->world.updateAabbs();
    read_states();
}

std::size_t BulletWorld::contact_points() const {
    std::size_t n = 0;
    btDispatcher& d = m_bullet->dispatcher;  // (its manifold accessor is not const)
    for (int m = 0; m < d.getNumManifolds(); ++m) n += static_cast<std::size_t>(d.getManifoldByIndexInternal(m)->getNumContacts());
    return n;
}

}  // namespace itsph
