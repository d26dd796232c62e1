#include "actor/env/bullet_world.h"

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletCollisionCommon.h>

#include <cmath>

#include "actor/env/quadrotor.h"

namespace cfsnav::actor::env {
namespace {

// Collision filter groups: rays see UAVs and statics.
constexpr int kUavGroup = 1, kStaticGroup = 2, kRayGroup = 8;
// userIndex tags (a static's is its ContactKind); userIndex2 is a UAV's index, a static's index
// in the background, then the obstacles.
constexpr int kUavTag = static_cast<int>(ContactKind::kUav);

btVector3 Bt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}

ContactKind KindOf(PrimitiveRole role) {
  switch (role) {
    case PrimitiveRole::kObstacle:
      return ContactKind::kObstacle;
    case PrimitiveRole::kScenery:
      return ContactKind::kScenery;
    case PrimitiveRole::kGround:
      return ContactKind::kGround;
  }
  return ContactKind::kObstacle;
}

}  // namespace

// A collision shape with what it points into: a terrain's triangles, a compound's children.
struct BulletWorld::OwnedShape {
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btTriangleMesh> mesh;
  std::vector<OwnedShape> children;
};

namespace {

using OwnedShape = BulletWorld::OwnedShape;

btTransform Pose(const Eigen::Vector3d& position, double yaw) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(Bt(position));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw)));
  return t;
}

OwnedShape MakeShape(const Primitive& p);

// The terrain's triangles (Terrain::Tiles, as the renderer draws them) in a BVH mesh shape.
OwnedShape TerrainShape(const Terrain& terrain) {
  OwnedShape owned;
  auto& mesh = owned.mesh;
  mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/false);
  for (const Terrain::Tile& tile : terrain.Tiles()) {
    const std::vector<float>& v = tile.triangles;
    for (std::size_t k = 0; k + 8 < v.size(); k += 9) {
      mesh->addTriangle(btVector3(v[k], v[k + 1], v[k + 2]), btVector3(v[k + 3], v[k + 4], v[k + 5]),
                        btVector3(v[k + 6], v[k + 7], v[k + 8]), /*removeDuplicateVertices=*/false);
    }
  }
  owned.shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), /*useQuantizedAabbCompression=*/true);
  return owned;
}

// The quadrotor's parts (quadrotor.h) as a compound in the body's own frame.
OwnedShape QuadrotorShape(const Primitive& p) {
  OwnedShape owned;
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
  Primitive local = p;
  local.center = Eigen::Vector3d::Zero();
  local.yaw = 0;
  for (const Primitive& part : QuadrotorParts(local)) {
    owned.children.push_back(MakeShape(part));
    // Arms and rotors are thinner than Bullet's default margin (4 cm), which would round them
    // out of shape.
    owned.children.back().shape->setMargin(0.001f);
    compound->addChildShape(Pose(part.center, part.yaw), owned.children.back().shape.get());
  }
  owned.shape = std::move(compound);
  return owned;
}

OwnedShape Owned(std::unique_ptr<btCollisionShape> shape) {
  OwnedShape owned;
  owned.shape = std::move(shape);
  return owned;
}

OwnedShape MakeShape(const Primitive& p) {
  const auto half = Bt(0.5 * p.size);
  switch (p.kind) {
    case PrimitiveKind::kTerrain:
      return TerrainShape(*p.terrain);
    case PrimitiveKind::kQuadrotor:
      return QuadrotorShape(p);
    case PrimitiveKind::kBox:
      return Owned(std::make_unique<btBoxShape>(half));
    case PrimitiveKind::kSphere:
      return Owned(std::make_unique<btSphereShape>(half.x()));
    case PrimitiveKind::kCylinder:
      return Owned(std::make_unique<btCylinderShapeZ>(btVector3(half.x(), half.x(), half.z())));
    case PrimitiveKind::kCone: {
      auto cone = std::make_unique<btConeShapeZ>(half.x(), static_cast<btScalar>(p.size.z()));
      cone->setMargin(0.001f);  // cones and hulls grow by their margin: keep them true to size
      return Owned(std::move(cone));
    }
    case PrimitiveKind::kTriangularPrism: {
      auto hull = std::make_unique<btConvexHullShape>();
      const double r = p.size.x() / std::sqrt(3.0);  // circumradius
      for (int k = 0; k < 3; ++k) {
        const double a = M_PI / 2 + k * 2 * M_PI / 3;
        for (const double z : {-half.z(), half.z()}) {
          hull->addPoint(btVector3(static_cast<btScalar>(r * std::cos(a)), static_cast<btScalar>(r * std::sin(a)),
                                   static_cast<btScalar>(z)));
        }
      }
      hull->setMargin(0.001f);
      return Owned(std::move(hull));
    }
  }
  return Owned(std::make_unique<btBoxShape>(half));
}

struct IgnoreSelfRay : btCollisionWorld::ClosestRayResultCallback {
  IgnoreSelfRay(const btVector3& from, const btVector3& to, int self_uav, bool gjk)
      : ClosestRayResultCallback(from, to), self(self_uav) {
    m_collisionFilterGroup = kRayGroup;
    m_collisionFilterMask = kUavGroup | kStaticGroup;
    if (gjk) m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  }
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (!ClosestRayResultCallback::needsCollision(proxy)) return false;
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return !(obj->getUserIndex() == kUavTag && obj->getUserIndex2() == self);
  }
  // Bullet reports only hits closer than the closest so far: the latest is the closest.
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result, bool normal_in_world_space) override {
    part = result.m_localShapeInfo != nullptr ? result.m_localShapeInfo->m_triangleIndex : -1;
    return ClosestRayResultCallback::addSingleResult(result, normal_in_world_space);
  }
  int self;
  int part = -1;
};

}  // namespace

struct BulletWorld::Object {
  OwnedShape own_shape;  // empty for UAVs (they share one body)
  btCollisionObject object;
  int group = 0, mask = 0;
};

BulletWorld::BulletWorld(const Geometry& background, int num_uavs, double uav_radius)
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      world_(std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(), config_.get())),
      uav_shape_(std::make_unique<OwnedShape>(
          MakeShape(Quadrotor(Eigen::Vector3d::Zero(), 2.0 * uav_radius, 0.0, PrimitiveRole::kObstacle)))),
      uav_enabled_(num_uavs, true),
      uav_active_(num_uavs, true) {
  // Statics never move and UAVs refresh their own boxes when moved (SetUavPose): the
  // collision pass need not recompute every box (~200 in the forest) at each sub-step.
  world_->setForceUpdateAllAabbs(false);
  for (int i = 0; i < num_uavs; ++i) {
    auto o = std::make_unique<Object>();
    o->object.setCollisionShape(uav_shape_->shape.get());
    o->object.setUserIndex(kUavTag);
    o->object.setUserIndex2(i);
    o->object.setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT);
    o->group = kUavGroup;
    o->mask = kUavGroup | kStaticGroup | kRayGroup;
    world_->addCollisionObject(&o->object, o->group, o->mask);
    uavs_.push_back(std::move(o));
  }
  for (const Primitive& p : background) background_.push_back(AddStatic(p, static_cast<int>(background_.size())));
}

BulletWorld::~BulletWorld() {
  SetObstacles({});
  for (auto& o : background_) world_->removeCollisionObject(&o->object);
  for (int i = 0; i < num_uavs(); ++i) {
    if (uav_enabled_[i]) world_->removeCollisionObject(&uavs_[i]->object);
  }
}

std::unique_ptr<BulletWorld::Object> BulletWorld::AddStatic(const Primitive& p, int index) {
  auto o = std::make_unique<Object>();
  o->own_shape = MakeShape(p);
  o->object.setCollisionShape(o->own_shape.shape.get());
  // Terrain triangles are in world coordinates.
  o->object.setWorldTransform(p.kind == PrimitiveKind::kTerrain ? Pose(Eigen::Vector3d::Zero(), 0)
                                                                : Pose(p.center, p.yaw));
  o->object.setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  o->object.setActivationState(ISLAND_SLEEPING);  // its box is computed once, when added
  o->object.setUserIndex(static_cast<int>(KindOf(p.role)));
  o->object.setUserIndex2(index);
  o->group = kStaticGroup;
  o->mask = kUavGroup | kRayGroup;
  world_->addCollisionObject(&o->object, o->group, o->mask);
  return o;
}

void BulletWorld::SetObstacles(const Geometry& obstacles) {
  for (auto& o : obstacles_) world_->removeCollisionObject(&o->object);
  obstacles_.clear();
  for (const Primitive& p : obstacles) {
    obstacles_.push_back(AddStatic(p, static_cast<int>(background_.size() + obstacles_.size())));
  }
}

void BulletWorld::SetUavPose(int uav, const Eigen::Vector3d& position, double yaw) {
  uavs_[uav]->object.setWorldTransform(Pose(position, yaw));
  // Rays query the broadphase: a moved object needs its box there now, not at the next
  // collision pass.
  if (uav_enabled_[uav]) world_->updateSingleAabb(&uavs_[uav]->object);
}

void BulletWorld::SetUavEnabled(int uav, bool enabled) {
  if (uav_enabled_[uav] == enabled) return;
  uav_enabled_[uav] = enabled;
  Object& o = *uavs_[uav];
  if (enabled) {
    world_->addCollisionObject(&o.object, o.group, o.mask);
  } else {
    world_->removeCollisionObject(&o.object);
  }
}

void BulletWorld::SetUavActive(int uav, bool active) { uav_active_[uav] = active; }

std::vector<Contact> BulletWorld::DetectContacts() {
  world_->performDiscreteCollisionDetection();
  std::vector<Contact> contacts;
  // A compound body touches through several child pairs, a manifold each: one contact per pair
  // of objects.
  const auto add = [&](const Contact& c) {
    for (const Contact& seen : contacts) {
      if (seen.uav == c.uav && seen.kind == c.kind && seen.other_uav == c.other_uav) return;
    }
    contacts.push_back(c);
  };
  const int manifolds = dispatcher_->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts() && !touching; ++c)
      touching = manifold->getContactPoint(c).getDistance() < 0;
    if (!touching) continue;
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    if (a->getUserIndex() != kUavTag) std::swap(a, b);
    if (a->getUserIndex() != kUavTag) continue;
    const int ua = a->getUserIndex2();
    if (b->getUserIndex() == kUavTag) {
      const int ub = b->getUserIndex2();
      if (uav_active_[ua]) add({ua, ContactKind::kUav, ub});
      if (uav_active_[ub]) add({ub, ContactKind::kUav, ua});
      continue;
    }
    if (!uav_active_[ua]) continue;
    add({ua, static_cast<ContactKind>(b->getUserIndex()), -1});
  }
  return contacts;
}

RayHit BulletWorld::CastRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int self) const {
  const btVector3 f = Bt(from), t = Bt(to);
  // Bullet's default ray test against convex shapes (the sub-simplex cast) is approximate: the
  // depth sweep (depth_sweep.h) found it hitting a prism a ray passed 1.4 cm beside, and the
  // ground slab centimetres off its plane. GJK's cast is exact where it hits, but now and then
  // misses a solid (a rock at 6.6 m): where it sees nothing, the sub-simplex cast looks again.
  IgnoreSelfRay callback(f, t, self, /*gjk=*/true);
  world_->rayTest(f, t, callback);
  if (!callback.hasHit()) {
    callback = IgnoreSelfRay(f, t, self, /*gjk=*/false);
    world_->rayTest(f, t, callback);
  }
  RayHit hit;
  if (!callback.hasHit()) return hit;
  hit.fraction = callback.m_closestHitFraction;
  hit.part = callback.part;
  const btCollisionObject* object = callback.m_collisionObject;
  (object->getUserIndex() == kUavTag ? hit.uav : hit.primitive) = object->getUserIndex2();
  return hit;
}

}  // namespace cfsnav::actor::env
