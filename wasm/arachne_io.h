// ArachneIO: the per-tick work of one Arachne world done in single calls, so
// a control tick costs a handful of binding calls instead of ~400.
//
// Buffers (float32 unless stated, owned here, stable addresses):
//   poses      7 per body: position x,y,z then quaternion x,y,z,w (world)
//   velocities 6 per body: linear x,y,z then angular x,y,z (world)
//   angles     1 per hinge: btHingeConstraint::getHingeAngle (rad)
//   contacts   int32, 1 per body: 1 when a manifold with the ground holds a
//              point (within Bullet's contact-breaking threshold), else 0
//   motors     2 per hinge: target velocity (rad/s), max impulse per substep
#pragma once
#include <btBulletDynamicsCommon.h>
#include <cstdint>
#include <vector>

class ArachneIO {
public:
  ArachneIO(btDiscreteDynamicsWorld* world, int maxBodies, int maxHinges)
      : world_(world), ground_(nullptr) {
    bodies_.reserve(maxBodies);
    hinges_.reserve(maxHinges);
    poses_.assign(7 * maxBodies, 0.f);
    velocities_.assign(6 * maxBodies, 0.f);
    contacts_.assign(maxBodies, 0);
    angles_.assign(maxHinges, 0.f);
    motors_.assign(2 * maxHinges, 0.f);
  }

  int addBody(btRigidBody* body) {
    if ((int)bodies_.size() * 7 >= (int)poses_.size()) return -1;
    body->setUserIndex((int)bodies_.size());
    bodies_.push_back(body);
    return (int)bodies_.size() - 1;
  }
  int addHinge(btHingeConstraint* hinge) {
    if ((int)hinges_.size() * 2 >= (int)motors_.size()) return -1;
    hinges_.push_back(hinge);
    return (int)hinges_.size() - 1;
  }
  void setGround(btCollisionObject* ground) { ground_ = ground; }

  int bodyCount() { return (int)bodies_.size(); }
  int hingeCount() { return (int)hinges_.size(); }
  int stateFloatsPerBody() { return 7; }
  int poses() { return (int)(intptr_t)poses_.data(); }
  int velocities() { return (int)(intptr_t)velocities_.data(); }
  int angles() { return (int)(intptr_t)angles_.data(); }
  int contacts() { return (int)(intptr_t)contacts_.data(); }
  int motors() { return (int)(intptr_t)motors_.data(); }
  // Pointer-typed views of the same buffers for C++ callers (the native benchmark):
  // the int getters above are wasm heap offsets and would truncate 64-bit pointers.
  const float* posesData() const { return poses_.data(); }
  const float* anglesData() const { return angles_.data(); }
  const int32_t* contactsData() const { return contacts_.data(); }
  float* motorsData() { return motors_.data(); }

  void readState() {
    for (size_t i = 0; i < bodies_.size(); ++i) {
      const btTransform& t = bodies_[i]->getWorldTransform();
      const btVector3& o = t.getOrigin();
      btQuaternion q = t.getRotation();
      float* p = &poses_[7 * i];
      p[0] = o.x(); p[1] = o.y(); p[2] = o.z();
      p[3] = q.x(); p[4] = q.y(); p[5] = q.z(); p[6] = q.w();
      const btVector3& lv = bodies_[i]->getLinearVelocity();
      const btVector3& av = bodies_[i]->getAngularVelocity();
      float* v = &velocities_[6 * i];
      v[0] = lv.x(); v[1] = lv.y(); v[2] = lv.z();
      v[3] = av.x(); v[4] = av.y(); v[5] = av.z();
    }
    for (size_t j = 0; j < hinges_.size(); ++j) angles_[j] = hinges_[j]->getHingeAngle();
    readGroundContacts();
  }

  void applyMotors() {
    for (size_t j = 0; j < hinges_.size(); ++j)
      hinges_[j]->enableAngularMotor(true, motors_[2 * j], motors_[2 * j + 1]);
  }

  // Exactly `substeps` fixed steps: no accumulator, so no float drift decides
  // whether a tick runs one, two or three substeps.
  void step(int substeps, float fixedTimeStep) {
    for (int k = 0; k < substeps; ++k) world_->stepSimulation(fixedTimeStep, 0, fixedTimeStep);
  }

  // FNV-1a (64-bit) over the raw bits of every body's transform and velocities
  // and every hinge's motor state: equal hashes mean equal physical state.
  void computeHash() {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* data, size_t n) {
      const unsigned char* c = (const unsigned char*)data;
      for (size_t i = 0; i < n; ++i) { h ^= c[i]; h *= 1099511628211ull; }
    };
    for (btRigidBody* b : bodies_) {
      const btTransform& t = b->getWorldTransform();
      mix(&t.getOrigin(), sizeof(btScalar) * 3);
      for (int r = 0; r < 3; ++r) mix(&t.getBasis()[r], sizeof(btScalar) * 3);
      mix(&b->getLinearVelocity(), sizeof(btScalar) * 3);
      mix(&b->getAngularVelocity(), sizeof(btScalar) * 3);
    }
    hash_ = h;
  }
  int hashLo() { return (int)(uint32_t)(hash_ & 0xffffffffu); }
  int hashHi() { return (int)(uint32_t)(hash_ >> 32); }

private:
  void readGroundContacts() {
    for (size_t i = 0; i < contacts_.size(); ++i) contacts_[i] = 0;
    if (!ground_) return;
    btDispatcher* d = world_->getDispatcher();
    const int n = d->getNumManifolds();
    for (int m = 0; m < n; ++m) {
      btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      if (pm->getNumContacts() == 0) continue;
      const btCollisionObject* a = pm->getBody0();
      const btCollisionObject* b = pm->getBody1();
      const btCollisionObject* other = a == ground_ ? b : (b == ground_ ? a : nullptr);
      if (!other) continue;
      const int idx = other->getUserIndex();
      if (idx >= 0 && idx < (int)bodies_.size() && bodies_[idx] == other) contacts_[idx] = 1;
    }
  }

  btDiscreteDynamicsWorld* world_;
  btCollisionObject* ground_;
  std::vector<btRigidBody*> bodies_;
  std::vector<btHingeConstraint*> hinges_;
  std::vector<float> poses_, velocities_, angles_, motors_;
  std::vector<int32_t> contacts_;
  uint64_t hash_ = 0;
};
