#include "actor/env/render/depth_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "actor/env/quadrotor.h"
#include "actor/env/render/meshes.h"

namespace cfsnav::actor::env::render {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in mat4 model;  // per instance: locations 1-4
uniform mat4 view;
uniform mat4 projection;
out float eye_depth;
void main() {
  vec4 eye = view * model * vec4(position, 1.0);
  eye_depth = -eye.z;
  gl_Position = projection * eye;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in float eye_depth;
layout(location = 0) out float depth;
void main() { depth = eye_depth; }
)";

Status GlCheck(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return Status::Ok();
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%s failed: GL error 0x%04x", what, static_cast<unsigned>(e));
  return Internal(buf);
}

Expected<GLuint> Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    return Internal(std::string("shader compilation failed: ") + log);
  }
  return shader;
}

int MeshIndex(const env::Primitive& p, int kinds) {
  return static_cast<int>(p.kind) + kinds * static_cast<int>(DetailFor(p));
}

// World -> OpenGL eye coordinates of a camera at `pos` with heading `yaw` (camera frame: x
// forward, y left, z up; eye frame: -z forward, x right, y up).
Eigen::Matrix4f ViewMatrix(const Eigen::Vector3d& pos, double yaw) {
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  Eigen::Matrix3f world_to_cam;
  world_to_cam << c, s, 0, -s, c, 0, 0, 0, 1;
  Eigen::Matrix3f cam_to_eye;
  cam_to_eye << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  Eigen::Matrix4f v = Eigen::Matrix4f::Identity();
  const Eigen::Matrix3f r = cam_to_eye * world_to_cam;
  v.topLeftCorner<3, 3>() = r;
  v.topRightCorner<3, 1>() = -r * pos.cast<float>();
  return v;
}

// A pinhole projection with the model's focal length (pixels) and principal point at the
// image centre; near and far planes well outside [min_range, max_range].
Eigen::Matrix4f ProjectionMatrix(const obs::CameraModel& m) {
  const float f = static_cast<float>(m.focal_px());
  const float n = static_cast<float>(0.5 * m.min_range), far = static_cast<float>(2.0 * m.max_range);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 2.0f * f / static_cast<float>(m.width);
  p(1, 1) = 2.0f * f / static_cast<float>(m.height);
  p(2, 2) = -(far + n) / (far - n);
  p(2, 3) = -2.0f * far * n / (far - n);
  p(3, 2) = -1.0f;
  return p;
}

}  // namespace

EglDepthCameras::EglDepthCameras(const obs::CameraModel& model, int max_cameras, std::unique_ptr<EglContext> context)
    : model_(model), max_cameras_(max_cameras), context_(std::move(context)) {}

Expected<std::unique_ptr<EglDepthCameras>> EglDepthCameras::Create(const obs::CameraModel& model, int max_cameras) {
  CFSNAV_ASSIGN_OR_RETURN(auto context, EglContext::Create());
  std::unique_ptr<EglDepthCameras> r(new EglDepthCameras(model, max_cameras, std::move(context)));
  CFSNAV_RETURN_IF_ERROR(r->Init());
  return r;
}

Status EglDepthCameras::Init() {
  CFSNAV_ASSIGN_OR_RETURN(const GLuint vs, Compile(GL_VERTEX_SHADER, kVertexShader));
  CFSNAV_ASSIGN_OR_RETURN(const GLuint fs, Compile(GL_FRAGMENT_SHADER, kFragmentShader));
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) return Internal("depth shader program failed to link");
  view_loc_ = glGetUniformLocation(program_, "view");
  projection_loc_ = glGetUniformLocation(program_, "projection");

  glGenVertexArrays(kMeshes, vao_.data());
  glGenBuffers(kMeshes, mesh_vbo_.data());
  glGenBuffers(kMeshes, instance_vbo_.data());
  for (int k = 0; k < kMeshes; ++k) {
    const std::vector<float> mesh =
        UnitMesh(static_cast<env::PrimitiveKind>(k % kKinds), static_cast<Detail>(k / kKinds));
    mesh_vertices_[k] = static_cast<int>(mesh.size() / 3);
    glBindVertexArray(vao_[k]);
    glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_[k]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.size() * sizeof(float)), mesh.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_[k]);
    for (int col = 0; col < 4; ++col) {  // a mat4 attribute is four vec4 columns (Eigen: column-major)
      glEnableVertexAttribArray(1 + col);
      glVertexAttribPointer(1 + col, 4, GL_FLOAT, GL_FALSE, sizeof(Eigen::Matrix4f),
                            reinterpret_cast<const void*>(col * 4 * sizeof(float)));
      glVertexAttribDivisor(1 + col, 1);
    }
  }
  // The terrain: its own vertex buffer, drawn as one instance of the identity transform.
  glGenVertexArrays(1, &terrain_vao_);
  glGenBuffers(1, &terrain_vbo_);
  glGenBuffers(1, &identity_vbo_);
  glBindVertexArray(terrain_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, terrain_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  glBindBuffer(GL_ARRAY_BUFFER, identity_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(Eigen::Matrix4f), identity.data(), GL_STATIC_DRAW);
  for (int col = 0; col < 4; ++col) {
    glEnableVertexAttribArray(1 + col);
    glVertexAttribPointer(1 + col, 4, GL_FLOAT, GL_FALSE, sizeof(Eigen::Matrix4f),
                          reinterpret_cast<const void*>(col * 4 * sizeof(float)));
    glVertexAttribDivisor(1 + col, 1);
  }
  glBindVertexArray(0);

  const int width = model_.width * max_cameras_, height = model_.height;
  glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
  glGenRenderbuffers(1, &depth_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return Internal("depth framebuffer (R32F + DEPTH24, " + std::to_string(width) + "x" + std::to_string(height) +
                    ") is incomplete");
  }
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  readback_.resize(static_cast<std::size_t>(width) * height);
  return GlCheck("renderer set-up");
}

EglDepthCameras::~EglDepthCameras() {
  if (context_ == nullptr || !context_->MakeCurrent().ok()) return;
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &depth_rb_);
  glDeleteTextures(1, &color_);
  glDeleteBuffers(1, &identity_vbo_);
  glDeleteBuffers(1, &terrain_vbo_);
  glDeleteVertexArrays(1, &terrain_vao_);
  glDeleteBuffers(kMeshes, instance_vbo_.data());
  glDeleteBuffers(kMeshes, mesh_vbo_.data());
  glDeleteVertexArrays(kMeshes, vao_.data());
  glDeleteProgram(program_);
}

void EglDepthCameras::UploadTerrain(const std::shared_ptr<const env::Terrain>& terrain) {
  if (terrain == terrain_) return;
  terrain_ = terrain;
  terrain_tiles_.clear();
  if (terrain == nullptr) return;
  std::vector<float> vertices;
  for (const env::Terrain::Tile& tile : terrain->Tiles()) {
    terrain_tiles_.push_back({static_cast<int>(vertices.size() / 3), static_cast<int>(tile.triangles.size() / 3),
                              tile.centre.cast<float>(), static_cast<float>(tile.radius)});
    vertices.insert(vertices.end(), tile.triangles.begin(), tile.triangles.end());
  }
  glBindBuffer(GL_ARRAY_BUFFER, terrain_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
}

Status EglDepthCameras::SetStatics(const env::Geometry& statics) {
  CFSNAV_RETURN_IF_ERROR(context_->MakeCurrent());
  for (auto& list : statics_) list.clear();
  std::shared_ptr<const env::Terrain> terrain;
  for (const env::Primitive& p : statics) {
    if (p.kind == env::PrimitiveKind::kTerrain) {
      terrain = p.terrain;
      continue;
    }
    statics_[MeshIndex(p, kKinds)].push_back(
        {ModelMatrix(p), p.center.cast<float>(), static_cast<float>(0.5 * p.size.norm())});
  }
  UploadTerrain(terrain);
  return GlCheck("terrain upload");
}

bool EglDepthCameras::InFrustum(const Eigen::Vector3f& centre, float r, const Eigen::Matrix4f& view) const {
  const Eigen::Vector3f e = view.topLeftCorner<3, 3>() * centre + view.topRightCorner<3, 1>();
  const float forward = -e.z();
  if (forward + r < 0.0f || forward - r > static_cast<float>(model_.max_range)) return false;
  const float th = static_cast<float>(0.5 * model_.horizontal_fov),
              tv = static_cast<float>(0.5 * model_.vertical_fov());
  const auto outside = [&](float lateral, float half_angle) {
    return std::abs(lateral) * std::cos(half_angle) - forward * std::sin(half_angle) > r;
  };
  return !outside(e.x(), th) && !outside(e.y(), tv);
}

Status EglDepthCameras::Render(const env::SwarmView& view, std::span<float> out) {
  const int n = static_cast<int>(view.cameras.size());
  const std::size_t pixels = static_cast<std::size_t>(model_.width) * model_.height;
  if (n > max_cameras_) {
    return InvalidArgument("EglDepthCameras::Render: " + std::to_string(n) + " cameras, built for " +
                           std::to_string(max_cameras_));
  }
  if (out.size() != n * pixels) return InvalidArgument("EglDepthCameras::Render: output of the wrong size");
  CFSNAV_RETURN_IF_ERROR(context_->MakeCurrent());
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, model_.width * n, model_.height);
  const float far = static_cast<float>(model_.max_range);
  glClearBufferfv(GL_COLOR, 0, &far);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(program_);
  const Eigen::Matrix4f projection = ProjectionMatrix(model_);
  glUniformMatrix4fv(projection_loc_, 1, GL_FALSE, projection.data());
  const int quadrotor = MeshIndex(
      env::Quadrotor(Eigen::Vector3d::Zero(), 2.0 * view.uav_radius, 0.0, env::PrimitiveRole::kObstacle), kKinds);
  triangles_drawn_ = 0;
  for (int i = 0; i < n; ++i) {
    const env::CameraPose& cam = view.cameras[i];
    const Eigen::Matrix4f v = ViewMatrix(cam.position, cam.yaw);
    glViewport(i * model_.width, 0, model_.width, model_.height);
    glUniformMatrix4fv(view_loc_, 1, GL_FALSE, v.data());
    glBindVertexArray(terrain_vao_);
    for (const TerrainTile& tile : terrain_tiles_) {
      if (!InFrustum(tile.centre, tile.radius, v)) continue;
      glDrawArraysInstanced(GL_TRIANGLES, tile.first, tile.count, 1);
      triangles_drawn_ += tile.count / 3;
    }
    for (int k = 0; k < kMeshes; ++k) {
      auto& visible = visible_[k];
      visible.clear();
      for (const Instance& inst : statics_[k]) {
        if (InFrustum(inst.centre, inst.radius, v)) visible.push_back(inst.model);
      }
      if (k == quadrotor) {
        for (std::size_t u = 0; u < view.uav_positions.size(); ++u) {
          if (static_cast<int>(u) == cam.uav || !view.uav_visible[u]) continue;
          const double yaw = u < view.uav_yaws.size() ? view.uav_yaws[u] : 0.0;
          const env::Primitive p =
              env::Quadrotor(view.uav_positions[u], 2.0 * view.uav_radius, yaw, env::PrimitiveRole::kObstacle);
          const Instance inst{ModelMatrix(p), p.center.cast<float>(), static_cast<float>(view.uav_radius)};
          if (InFrustum(inst.centre, inst.radius, v)) visible.push_back(inst.model);
        }
      }
      if (visible.empty()) continue;
      glBindVertexArray(vao_[k]);
      glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_[k]);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(visible.size() * sizeof(Eigen::Matrix4f)), visible.data(),
                   GL_STREAM_DRAW);
      glDrawArraysInstanced(GL_TRIANGLES, 0, mesh_vertices_[k], static_cast<GLsizei>(visible.size()));
      triangles_drawn_ += static_cast<long>(visible.size()) * mesh_vertices_[k] / 3;
    }
  }
  glBindVertexArray(0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, model_.width * n, model_.height, GL_RED, GL_FLOAT, readback_.data());
  CFSNAV_RETURN_IF_ERROR(GlCheck("depth render / glReadPixels"));
  // GL rows run bottom-up; images run top-down.
  const int row_len = model_.width * n;
  for (int i = 0; i < n; ++i) {
    for (int row = 0; row < model_.height; ++row) {
      const float* src = &readback_[static_cast<std::size_t>(model_.height - 1 - row) * row_len + i * model_.width];
      float* dst = &out[i * pixels + static_cast<std::size_t>(row) * model_.width];
      for (int u = 0; u < model_.width; ++u) {
        dst[u] = std::clamp(src[u], static_cast<float>(model_.min_range), static_cast<float>(model_.max_range));
      }
    }
  }
  return Status::Ok();
}

}  // namespace cfsnav::actor::env::render
