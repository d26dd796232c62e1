#include "actor/env/render/meshes.h"

#include <cmath>
#include <numbers>

#include "actor/env/quadrotor.h"

namespace cfsnav::actor::env::render {
namespace {

int Segments(Detail d) { return d == Detail::kFine ? 24 : 12; }  // around curved shapes
int Rings(Detail d) { return d == Detail::kFine ? 12 : 8; }      // sphere latitude bands

// An inscribed polygon's chords sag inside the true surface by up to 1 - c of its radius (c:
// the cosine of half a step, times the other direction's for a sphere's faces). Vertices
// pushed out by 2 / (1 + c) split that error evenly, +-(1 - c) / (1 + c): half the worst gap
// (cylinders of 12 sides: 1.7 % of the radius instead of 3.4 %). The depth sweep
// (depth_sweep.h) found the inscribed meshes' gap the most common disagreement with Bullet.
double Balanced(double c) { return 2.0 / (1.0 + c); }
double HalfStepCosine(int steps_per_turn) { return std::cos(std::numbers::pi / steps_per_turn); }

void Triangle(std::vector<float>* v, const float* a, const float* b, const float* c) {
  v->insert(v->end(), a, a + 3);
  v->insert(v->end(), b, b + 3);
  v->insert(v->end(), c, c + 3);
}

// A vertical prism of `sides` sides (circumradius r at angle offset a0), z in [-0.5, 0.5], or a
// cone when apex is set.
std::vector<float> Extrusion(int sides, double r, double a0, bool apex) {
  std::vector<float> v;
  for (int i = 0; i < sides; ++i) {
    const double a = a0 + 2 * std::numbers::pi * i / sides, b = a0 + 2 * std::numbers::pi * (i + 1) / sides;
    const float p0[3] = {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), -0.5f};
    const float p1[3] = {static_cast<float>(r * std::cos(b)), static_cast<float>(r * std::sin(b)), -0.5f};
    const float bottom[3] = {0, 0, -0.5f}, top[3] = {0, 0, 0.5f};
    Triangle(&v, bottom, p1, p0);
    if (apex) {
      Triangle(&v, p0, p1, top);
      continue;
    }
    const float q0[3] = {p0[0], p0[1], 0.5f}, q1[3] = {p1[0], p1[1], 0.5f};
    Triangle(&v, top, q0, q1);
    Triangle(&v, p0, p1, q1);
    Triangle(&v, p0, q1, q0);
  }
  return v;
}

std::vector<float> Sphere(Detail detail) {
  std::vector<float> v;
  const int rings = Rings(detail), segments = Segments(detail);
  const double r = 0.5 * Balanced(HalfStepCosine(segments) * HalfStepCosine(2 * rings));
  const auto point = [&](int ring, int seg, float* out) {
    const double theta = std::numbers::pi * ring / rings, phi = 2 * std::numbers::pi * seg / segments;
    out[0] = static_cast<float>(r * std::sin(theta) * std::cos(phi));
    out[1] = static_cast<float>(r * std::sin(theta) * std::sin(phi));
    out[2] = static_cast<float>(r * std::cos(theta));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      float a[3], b[3], c[3], d[3];
      point(r, s, a);
      point(r + 1, s, b);
      point(r + 1, s + 1, c);
      point(r, s + 1, d);
      if (r > 0) Triangle(&v, a, b, d);
      if (r + 1 < rings) Triangle(&v, b, c, d);
    }
  }
  return v;
}

std::vector<float> Box() {
  std::vector<float> v;
  // Two triangles per face: for each axis and sign, the face's four corners.
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {-0.5f, 0.5f}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      float c[4][3];
      const float du[4] = {-0.5f, 0.5f, 0.5f, -0.5f}, dw[4] = {-0.5f, -0.5f, 0.5f, 0.5f};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = sign;
        c[k][u] = du[k];
        c[k][w] = dw[k];
      }
      Triangle(&v, c[0], c[1], c[2]);
      Triangle(&v, c[0], c[2], c[3]);
    }
  }
  return v;
}

// The quadrotor's parts (quadrotor.h) of a unit body, each part's unit mesh placed by its own
// scale, yaw and centre.
std::vector<float> Quadrotor(Detail detail) {
  env::Primitive unit{env::PrimitiveKind::kQuadrotor, env::PrimitiveRole::kObstacle, Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::Ones(), 0};
  std::vector<float> v;
  for (const env::Primitive& part : env::QuadrotorParts(unit)) {
    const std::vector<float> mesh = UnitMesh(part.kind, detail);
    const double c = std::cos(part.yaw), s = std::sin(part.yaw);
    for (std::size_t k = 0; k + 2 < mesh.size(); k += 3) {
      const double x = mesh[k] * part.size.x(), y = mesh[k + 1] * part.size.y(), z = mesh[k + 2] * part.size.z();
      v.push_back(static_cast<float>(part.center.x() + c * x - s * y));
      v.push_back(static_cast<float>(part.center.y() + s * x + c * y));
      v.push_back(static_cast<float>(part.center.z() + z));
    }
  }
  return v;
}

}  // namespace

Eigen::Matrix4f ModelMatrix(const env::Primitive& p) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(p.yaw)), s = static_cast<float>(std::sin(p.yaw));
  Eigen::Matrix3f r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  m.topLeftCorner<3, 3>() = r * p.size.cast<float>().asDiagonal();
  m.topRightCorner<3, 1>() = p.center.cast<float>();
  return m;
}

Detail DetailFor(const env::Primitive& p) {
  // A cone seen from below meets the rays at a slant that stretches its mesh's radial error
  // along them, and a coarse sphere's faces sag 2.7 % of its radius: at the coarse level the
  // forest's crowns (99.6 % of pixels) and the grassland's bushes (99.88 %) failed the depth
  // sweep.
  if (p.kind == env::PrimitiveKind::kCone || p.kind == env::PrimitiveKind::kSphere) return Detail::kFine;
  return p.FootprintRadius() <= kCoarseMaxRadius ? Detail::kCoarse : Detail::kFine;
}

std::vector<float> UnitMesh(env::PrimitiveKind kind, Detail detail) {
  switch (kind) {
    case env::PrimitiveKind::kBox:
      return Box();
    case env::PrimitiveKind::kSphere:
      return Sphere(detail);
    case env::PrimitiveKind::kCylinder:
      return Extrusion(Segments(detail), 0.5 * Balanced(HalfStepCosine(Segments(detail))), 0, false);
    case env::PrimitiveKind::kCone:
      return Extrusion(Segments(detail), 0.5 * Balanced(HalfStepCosine(Segments(detail))), 0, true);
    case env::PrimitiveKind::kTriangularPrism:
      return Extrusion(3, 1.0 / std::sqrt(3.0), std::numbers::pi / 2, false);
    case env::PrimitiveKind::kQuadrotor:
      return Quadrotor(detail);
    case env::PrimitiveKind::kTerrain:
      return {};  // no unit mesh: its triangles are its own (Terrain::Tiles)
  }
  return Box();
}

}  // namespace cfsnav::actor::env::render
