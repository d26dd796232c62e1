// The Bullet collision world of one swarm (the only place cfsnav includes Bullet): static
// primitives (ground and terrain, scenery, obstacles) and one quadrotor body per UAV
// (quadrotor.h: a compound of hub, arms and rotors, 2 x uav_radius across), moved kinematically
// by the simulator. Collisions are Bullet's penetrating contacts;
// ray casts serve the reference depth camera.
// Owns every Bullet object (RAII, removed from the world before deletion). Not thread-safe:
// Bullet here is single-threaded; one world per thread.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "actor/env/geometry.h"

class btCollisionWorld;
class btCollisionObject;
class btCollisionShape;
class btCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;

namespace cfsnav::actor::env {

// What a UAV touched: another UAV, or a static primitive of that role.
enum class ContactKind { kUav, kObstacle, kScenery, kGround };

struct Contact {
  int uav = -1;  // the UAV in contact
  ContactKind kind = ContactKind::kObstacle;
  int other_uav = -1;  // for kUav
};

// The closest thing a ray met: a UAV, a static primitive, or nothing.
struct RayHit {
  double fraction = 1;  // in (0, 1] along from -> to; 1 when nothing is hit
  int uav = -1;         // the UAV hit, or -1
  int primitive = -1;   // the static hit, or -1: its index in the background, then the obstacles
  int part = -1;        // a compound's child (quadrotor.h's parts) or a terrain's triangle; -1 otherwise
  bool hit() const { return uav >= 0 || primitive >= 0; }
};

class BulletWorld {
 public:
  // `background` (ground, terrain, scenery) stays for the world's life.
  BulletWorld(const Geometry& background, int num_uavs, double uav_radius);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // Replaces the obstacles (a new episode's); the background and the UAVs stay.
  void SetObstacles(const Geometry& obstacles);
  void SetUavPose(int uav, const Eigen::Vector3d& position, double yaw);
  // A removed UAV neither collides nor is seen until re-enabled.
  void SetUavEnabled(int uav, bool enabled);
  // Whether it still moves: contacts between two UAVs that are both frozen are not reported.
  void SetUavActive(int uav, bool active);

  // Every penetrating contact of an active UAV (a UAV-UAV contact is reported for each side
  // that is active).
  std::vector<Contact> DetectContacts();

  // The closest hit on from -> to against statics and enabled UAVs other than `self`.
  RayHit CastRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int self) const;

  int num_uavs() const { return static_cast<int>(uavs_.size()); }

  struct OwnedShape;

 private:
  struct Object;
  std::unique_ptr<Object> AddStatic(const Primitive& p, int index);

  std::unique_ptr<btCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::unique_ptr<OwnedShape> uav_shape_;
  std::vector<std::unique_ptr<Object>> background_, obstacles_;
  std::vector<std::unique_ptr<Object>> uavs_;
  std::vector<bool> uav_enabled_, uav_active_;
};

}  // namespace cfsnav::actor::env
