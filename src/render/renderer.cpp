#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <malloc.h>

#include "core/check.h"
#include "render/gl_context.h"
#include "render/hud.h"
#include "render/mesh.h"

namespace tocsim::render {
namespace {

constexpr float kSky[3] = {0.80f, 0.85f, 0.90f};
constexpr double kPi = 3.14159265358979323846;

// lit meshes: Lambert from one sun plus a sky/ground hemisphere term and a small highlight
constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
// one instance: a robot's visual or marker (model matrix, normal matrix, colour, unlit)
layout(location = 2) in mat4 i_model;
layout(location = 6) in mat3 i_normal;
layout(location = 9) in vec4 i_color;
layout(location = 10) in float i_unlit;
uniform mat4 u_view_proj;
out vec3 v_normal;
out vec3 v_world;
flat out vec4 v_color;
flat out float v_unlit;
void main() {
  vec4 w = i_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_normal = i_normal * a_normal;
  v_color = i_color;
  v_unlit = i_unlit;
  gl_Position = u_view_proj * w;
}
)";
constexpr const char* kMeshFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
flat in vec4 v_color;
flat in float v_unlit;
uniform vec3 u_eye;
out vec4 frag;
void main() {
  vec3 n = normalize(v_normal);
  vec3 l = normalize(vec3(0.35, 0.55, 1.0));
  vec3 v = normalize(u_eye - v_world);
  float diffuse = max(dot(n, l), 0.0);
  float hemi = 0.5 + 0.5 * n.z;
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 32.0) * 0.2;
  vec3 lit = v_color.rgb * (0.22 + 0.18 * hemi + 0.65 * diffuse) + vec3(spec);
  frag = vec4(mix(lit, v_color.rgb, v_unlit), v_color.a);
}
)";

// the ground: a 1 m grid drawn analytically (anti-aliased by its screen-space derivative),
// fading into the sky with distance
constexpr const char* kGroundVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
out vec3 v_world;
void main() {
  v_world = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";
constexpr const char* kGroundFs = R"(#version 330 core
in vec3 v_world;
uniform vec3 u_eye;
uniform vec3 u_sky;
uniform vec3 u_fog;  // x: fog start, y: fog end (m from the eye)
out vec4 frag;
float Lines(vec2 p, float width_px) {
  vec2 d = fwidth(p);
  vec2 g = abs(fract(p - 0.5) - 0.5) / max(d, vec2(1e-6));
  float on = 1.0 - clamp(min(g.x, g.y) - 0.5 * width_px + 0.5, 0.0, 1.0);
  // thin the grid out where a cell shrinks below a few pixels (no moire at the horizon)
  return on * (1.0 - smoothstep(0.08, 0.3, max(d.x, d.y)));
}
void main() {
  vec2 p = v_world.xy;
  vec3 c = vec3(0.92, 0.92, 0.90);
  c = mix(c, vec3(0.58, 0.60, 0.63), Lines(p, 1.3));
  vec2 da = fwidth(p);
  vec2 ga = abs(p) / max(da, vec2(1e-6));
  float axis = 1.0 - clamp(min(ga.x, ga.y) - 1.0 + 0.5, 0.0, 1.0);
  c = mix(c, vec3(0.35, 0.37, 0.42), axis);
  float dist = length(v_world - u_eye);
  frag = vec4(mix(c, u_sky, smoothstep(u_fog.x, u_fog.y, dist)), 1.0);
}
)";

// flat coloured geometry: ground marks (shadows, trails, graph, rings) and the HUD
constexpr const char* kColorVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_mvp;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
)";
constexpr const char* kColorFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; }
)";

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

// floats per instance: model matrix, normal matrix, colour, unlit
constexpr int kInstanceFloats = 16 + 9 + 4 + 1;

// a unit mesh and the instances of it queued for this frame (all robots: one draw call)
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0, instance_vbo = 0;
  int count = 0;                 // indices
  std::vector<float> instances;  // kInstanceFloats per instance
};

// ribbon of `width` along a ground polyline at height z, one colour per point
void AppendRibbon(const std::vector<Eigen::Vector2d>& pts, const std::vector<Eigen::Vector4f>& rgba,
                  double width, double z, std::vector<float>* out) {
  const std::size_t n = pts.size();
  if (n < 2) return;
  std::vector<Eigen::Vector2d> side(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = pts[i == 0 ? 0 : i - 1], b = pts[i + 1 == n ? n - 1 : i + 1];
    Eigen::Vector2d d = b - a;
    const double len = d.norm();
    d = len > 1e-12 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::UnitX();
    side[i] = 0.5 * width * Eigen::Vector2d(-d.y(), d.x());
  }
  const auto put = [&](const Eigen::Vector2d& p, const Eigen::Vector4f& c) {
    out->insert(out->end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(z), c[0], c[1], c[2], c[3]});
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if ((pts[i + 1] - pts[i]).squaredNorm() < 1e-16) continue;
    const Eigen::Vector2d a0 = pts[i] - side[i], a1 = pts[i] + side[i];
    const Eigen::Vector2d b0 = pts[i + 1] - side[i + 1], b1 = pts[i + 1] + side[i + 1];
    put(a0, rgba[i]);
    put(b0, rgba[i + 1]);
    put(b1, rgba[i + 1]);
    put(a0, rgba[i]);
    put(b1, rgba[i + 1]);
    put(a1, rgba[i]);
  }
}

// annulus (r_in > 0) or disc on the ground, colour fading from `inner` to `outer`
void AppendDisc(const Eigen::Vector2d& c, double r_in, double r_out, double z,
                const Eigen::Vector4f& inner, const Eigen::Vector4f& outer, int segments,
                std::vector<float>* out) {
  const auto put = [&](double r, double a, const Eigen::Vector4f& col) {
    out->insert(out->end(), {static_cast<float>(c.x() + r * std::cos(a)),
                             static_cast<float>(c.y() + r * std::sin(a)), static_cast<float>(z),
                             col[0], col[1], col[2], col[3]});
  };
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    put(r_in, a0, inner);
    put(r_out, a0, outer);
    put(r_out, a1, outer);
    put(r_in, a0, inner);
    put(r_out, a1, outer);
    put(r_in, a1, inner);
  }
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<GlContext> ctx;
  RenderSettings settings;
  SceneSetup setup;
  RobotExtent extent;
  std::vector<std::pair<int, int>> drawn_edges;  // unordered pairs, i < j
  GLuint mesh_prog = 0, ground_prog = 0, color_prog = 0;
  GpuMesh box, cylinder, sphere;
  std::vector<GpuMesh> file_meshes;  // the robot's visual meshes, one per file
  std::map<const model::TriangleMesh*, std::size_t> file_mesh_of;
  GLuint dyn_vao = 0, dyn_vbo = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
  std::vector<float> scratch;
  std::vector<std::uint8_t> rows;
  Image image;

  const GlApi& gl() const { return ctx->gl(); }

  core::Result<GLuint> Program(const char* vs, const char* fs, const char* what) {
    const auto compile = [&](GLenum type, const char* src) -> core::Result<GLuint> {
      const GLuint s = gl().CreateShader(type);
      gl().ShaderSource(s, 1, &src, nullptr);
      gl().CompileShader(s);
      GLint ok = 0;
      gl().GetShaderiv(s, GL_COMPILE_STATUS, &ok);
      if (!ok) {
        char log[2048] = {0};
        gl().GetShaderInfoLog(s, sizeof(log), nullptr, log);
        return core::Internal(std::string("render: the ") + what +
                              " shader does not compile: " + log);
      }
      return s;
    };
    auto v = compile(GL_VERTEX_SHADER, vs);
    if (!v) return v.error();
    auto f = compile(GL_FRAGMENT_SHADER, fs);
    if (!f) return f.error();
    const GLuint p = gl().CreateProgram();
    gl().AttachShader(p, *v);
    gl().AttachShader(p, *f);
    gl().LinkProgram(p);
    gl().DeleteShader(*v);
    gl().DeleteShader(*f);
    GLint ok = 0;
    gl().GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl().GetProgramInfoLog(p, sizeof(log), nullptr, log);
      return core::Internal(std::string("render: the ") + what + " program does not link: " + log);
    }
    return p;
  }

  GpuMesh Upload(const MeshData& m) {
    GpuMesh g;
    std::vector<float> unique;
    std::vector<GLuint> indices;
    Index(m, &unique, &indices);
    gl().GenVertexArrays(1, &g.vao);
    gl().GenBuffers(1, &g.vbo);
    gl().GenBuffers(1, &g.ebo);
    gl().BindVertexArray(g.vao);
    gl().BindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl().BufferData(GL_ARRAY_BUFFER, unique.size() * sizeof(float), unique.data(), GL_STATIC_DRAW);
    gl().BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    gl().BufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLuint), indices.data(),
                    GL_STATIC_DRAW);
    gl().VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl().EnableVertexAttribArray(0);
    gl().VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                             reinterpret_cast<void*>(3 * sizeof(float)));
    gl().EnableVertexAttribArray(1);
    // per-instance attributes, advanced once per instance
    gl().GenBuffers(1, &g.instance_vbo);
    gl().BindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
    const auto instanced = [&](GLuint location, int size, int offset) {
      gl().VertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, kInstanceFloats * sizeof(float),
                               reinterpret_cast<void*>(offset * sizeof(float)));
      gl().EnableVertexAttribArray(location);
      gl().VertexAttribDivisor(location, 1);
    };
    for (int c = 0; c < 4; ++c) instanced(2 + c, 4, 4 * c);       // model matrix columns
    for (int c = 0; c < 3; ++c) instanced(6 + c, 3, 16 + 3 * c);  // normal matrix columns
    instanced(9, 4, 25);                                          // colour
    instanced(10, 1, 29);                                         // unlit
    g.count = static_cast<int>(indices.size());
    return g;
  }

  // the same triangles over bit-identical vertices shared: llvmpipe shades a shared vertex once
  static void Index(const MeshData& m, std::vector<float>* unique, std::vector<GLuint>* indices) {
    std::map<std::array<std::uint32_t, 6>, GLuint> seen;
    for (int v = 0; v < m.vertex_count(); ++v) {
      const float* vertex = m.vertices.data() + 6 * v;
      std::array<std::uint32_t, 6> bits;
      std::memcpy(bits.data(), vertex, sizeof(bits));
      const auto [it, added] = seen.try_emplace(bits, static_cast<GLuint>(seen.size()));
      if (added) unique->insert(unique->end(), vertex, vertex + 6);
      indices->push_back(it->second);
    }
  }

  // draws `scratch` (7 floats a vertex) as triangles with the colour program
  void DrawScratch(const Eigen::Matrix4f& mvp) {
    if (scratch.empty()) return;
    gl().UseProgram(color_prog);
    gl().UniformMatrix4fv(gl().GetUniformLocation(color_prog, "u_mvp"), 1, GL_FALSE, mvp.data());
    gl().BindVertexArray(dyn_vao);
    gl().BindBuffer(GL_ARRAY_BUFFER, dyn_vbo);
    gl().BufferData(GL_ARRAY_BUFFER, scratch.size() * sizeof(float), scratch.data(),
                    GL_STREAM_DRAW);
    gl().DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(scratch.size() / 7));
  }

  // queues one instance of `mesh`; DrawInstances() draws them
  static void AddInstance(GpuMesh* mesh, const Eigen::Matrix4d& model, const Eigen::Vector4f& rgba,
                          bool unlit) {
    const Eigen::Matrix4f m = ToFloat(model);
    const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
    std::vector<float>& out = mesh->instances;
    out.insert(out.end(), m.data(), m.data() + 16);
    out.insert(out.end(), normal.data(), normal.data() + 9);
    out.insert(out.end(), rgba.data(), rgba.data() + 4);
    out.push_back(unlit ? 1.0f : 0.0f);
  }

  // one instanced draw call per mesh for every queued instance
  void DrawInstances() {
    std::vector<GpuMesh*> all{&box, &cylinder, &sphere};
    for (GpuMesh& m : file_meshes) all.push_back(&m);
    for (GpuMesh* mesh : all) {
      const auto n = static_cast<GLsizei>(mesh->instances.size() / kInstanceFloats);
      if (n == 0) continue;
      gl().BindVertexArray(mesh->vao);
      gl().BindBuffer(GL_ARRAY_BUFFER, mesh->instance_vbo);
      gl().BufferData(GL_ARRAY_BUFFER, mesh->instances.size() * sizeof(float),
                      mesh->instances.data(), GL_STREAM_DRAW);
      gl().DrawElementsInstanced(GL_TRIANGLES, mesh->count, GL_UNSIGNED_INT, nullptr, n);
      mesh->instances.clear();
    }
  }

  void DrawGround(const Camera& cam, const Eigen::Matrix4f& vp) {
    // a square round the point under the eye, as wide as the far plane reaches
    const double half = 1000.0;
    const float cx = static_cast<float>(cam.p_WE.x()), cy = static_cast<float>(cam.p_WE.y());
    scratch.clear();
    for (const auto& [dx, dy] : std::initializer_list<std::pair<float, float>>{
             {-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}}) {
      scratch.insert(scratch.end(), {cx + dx * static_cast<float>(half),
                                     cy + dy * static_cast<float>(half), 0.0f, 0, 0, 0, 0});
    }
    gl().UseProgram(ground_prog);
    gl().UniformMatrix4fv(gl().GetUniformLocation(ground_prog, "u_view_proj"), 1, GL_FALSE,
                          vp.data());
    const Eigen::Vector3f eye = cam.p_WE.cast<float>();
    gl().Uniform3fv(gl().GetUniformLocation(ground_prog, "u_eye"), 1, eye.data());
    gl().Uniform3fv(gl().GetUniformLocation(ground_prog, "u_sky"), 1, kSky);
    const float h = static_cast<float>(std::max(0.5, std::abs(cam.p_WE.z())));
    const float fog[3] = {4.0f * h + 2.0f, 12.0f * h + 8.0f, 0.0f};
    gl().Uniform3fv(gl().GetUniformLocation(ground_prog, "u_fog"), 1, fog);
    gl().BindVertexArray(dyn_vao);
    gl().BindBuffer(GL_ARRAY_BUFFER, dyn_vbo);
    gl().BufferData(GL_ARRAY_BUFFER, scratch.size() * sizeof(float), scratch.data(),
                    GL_STREAM_DRAW);
    gl().DrawArrays(GL_TRIANGLES, 0, 6);
  }
  // the multisampled target cleared to the sky, depth on, blending off
  void BeginFrame() {
    const int W = settings.width, H = settings.height;
    gl().BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    gl().Viewport(0, 0, W, H);
    gl().ClearColor(kSky[0], kSky[1], kSky[2], 1.0f);
    gl().Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl().Enable(GL_DEPTH_TEST);
    gl().DepthFunc(GL_LEQUAL);
    gl().DepthMask(GL_TRUE);
    gl().Disable(GL_BLEND);
  }

  // ground, the background: drawn first and kept out of the depth buffer, so the marks on it and
  // the robots over it win without a depth test against it (on llvmpipe its per-sample depth work
  // was a sixth of a 4x MSAA frame). The frames are those of the ground in depth wherever nothing
  // reaches below z = 0 (six_robots: every byte); a visual that does (a wheel sunk into the ground,
  // a mesh larger than its collision shape) now shows through the ground instead of being cut
  void DrawGroundLayer(const Camera& cam, const Eigen::Matrix4f& vp) {
    gl().Disable(GL_DEPTH_TEST);
    gl().DepthMask(GL_FALSE);
    DrawGround(cam, vp);
    gl().DepthMask(GL_TRUE);
    gl().Enable(GL_DEPTH_TEST);
  }

  // marks on the ground: blended, depth-tested against robots but not written
  void DrawMarks(const FrameState& frame, const Camera& cam, const Eigen::Matrix4f& vp, int n) {
    gl().Enable(GL_BLEND);
    gl().BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl().DepthMask(GL_FALSE);
    scratch.clear();
    // ribbon widths: at least about 1.5 pixels at the formation's distance
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i)
      centre += Eigen::Vector3d(frame.robots[i].x_m, frame.robots[i].y_m, 0);
    if (n > 0) centre /= n;
    const double px_m = 2.0 * (cam.p_WE - centre).norm() / (cam.proj(1, 1) * settings.height);
    const double line_w = std::max(0.1 * extent.radius_m, 1.5 * px_m);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p(frame.robots[i].x_m, frame.robots[i].y_m);
      AppendDisc(p, 0.0, 1.25 * extent.radius_m, 0.001, {0.1f, 0.1f, 0.12f, 0.35f},
                 {0.1f, 0.1f, 0.12f, 0.0f}, 32, &scratch);
    }
    if (setup.formation) AppendLeaderPath(frame, line_w);
    AppendTrails(frame, n, line_w);
    for (const auto& [a, b] : drawn_edges) {
      if (a >= n || b >= n) continue;
      const Eigen::Vector4f c(0.22f, 0.27f, 0.38f, 0.6f);
      AppendRibbon(
          {{frame.robots[a].x_m, frame.robots[a].y_m}, {frame.robots[b].x_m, frame.robots[b].y_m}},
          {c, c}, 0.8 * line_w, 0.003, &scratch);
    }
    if (setup.formation) AppendSlotRings(frame, n, px_m);
    for (int p : setup.pinned) {
      if (p < 0 || p >= n) continue;
      const Eigen::Vector4f gold(1.0f, 0.75f, 0.05f, 0.95f);
      AppendDisc({frame.robots[p].x_m, frame.robots[p].y_m}, 1.35 * extent.radius_m,
                 1.35 * extent.radius_m + std::max(0.25 * extent.radius_m, 2.0 * px_m), 0.004, gold,
                 gold, 48, &scratch);
    }
    DrawScratch(vp);
    gl().DepthMask(GL_TRUE);
    gl().Disable(GL_BLEND);
  }

  // the virtual leader's path (ALGORITHM.md section 9): a thin dark line up to the leader, faint
  // ahead of it, and a small dot on the leader itself
  void AppendLeaderPath(const FrameState& frame, double line_w) {
    const Eigen::Vector4f past(0.15f, 0.17f, 0.22f, 0.75f), ahead(0.15f, 0.17f, 0.22f, 0.22f);
    const Eigen::Vector2d leader(frame.leader.x_m, frame.leader.y_m);
    std::vector<Eigen::Vector2d> done, todo;
    for (const LeaderPoint& p : setup.leader_path) {
      (p.t_s <= frame.t_s ? done : todo).emplace_back(p.x_m, p.y_m);
    }
    done.push_back(leader);
    todo.insert(todo.begin(), leader);
    AppendRibbon(done, std::vector<Eigen::Vector4f>(done.size(), past), line_w, 0.0015, &scratch);
    AppendRibbon(todo, std::vector<Eigen::Vector4f>(todo.size(), ahead), line_w, 0.0015, &scratch);
    AppendDisc(leader, 0.0, std::max(0.25 * extent.radius_m, 2.0 * line_w), 0.0016, past, past, 24,
               &scratch);
  }

  // each robot's slot: an opaque ring in the robot's colour round the point it should be at
  void AppendSlotRings(const FrameState& frame, int n, double px_m) {
    const SlotRing ring = SlotRingRadii(extent);
    const double outer = std::max(ring.outer_m, ring.inner_m + 2.0 * px_m);
    for (int i = 0; i < n && i < static_cast<int>(frame.slots.size()); ++i) {
      const Eigen::Vector3f c = RobotColor(i);
      const Eigen::Vector4f rgba(c.x(), c.y(), c.z(), 1.0f);
      AppendDisc({frame.slots[i].x_m, frame.slots[i].y_m}, ring.inner_m, outer, 0.0035, rgba, rgba,
                 48, &scratch);
    }
  }

  // each robot's recent path, fading with age
  void AppendTrails(const FrameState& frame, int n, double line_w) {
    for (int i = 0; i < n && i < static_cast<int>(frame.trails.size()); ++i) {
      const auto& trail = frame.trails[i];
      std::vector<Eigen::Vector2d> pts;
      std::vector<Eigen::Vector4f> cols;
      const Eigen::Vector3f c = RobotColor(i);
      for (const TrailPoint& tp : trail) {
        const double age = frame.t_s - tp.t_s;
        if (age > frame.trail_s || age < 0) continue;
        pts.emplace_back(tp.x_m, tp.y_m);
        cols.emplace_back(c.x(), c.y(), c.z(),
                          static_cast<float>(0.8 * (1.0 - age / frame.trail_s)));
      }
      AppendRibbon(pts, cols, 2.0 * line_w, 0.002, &scratch);
    }
  }

  // robots from their URDF visuals, wheels turned by their joint angles
  void DrawRobots(const FrameState& frame, const Camera& cam, const Eigen::Matrix4f& vp, int n) {
    gl().UseProgram(mesh_prog);
    gl().UniformMatrix4fv(gl().GetUniformLocation(mesh_prog, "u_view_proj"), 1, GL_FALSE,
                          vp.data());
    const Eigen::Vector3f eye = cam.p_WE.cast<float>();
    gl().Uniform3fv(gl().GetUniformLocation(mesh_prog, "u_eye"), 1, eye.data());
    std::vector<Eigen::Isometry3d> X_BL(setup.robot.links.size(), Eigen::Isometry3d::Identity());
    for (int i = 0; i < n; ++i) {
      const RobotPose& pose = frame.robots[i];
      LinkPoses(pose, &X_BL);
      DrawVisuals(BasePose(pose), X_BL);
      // identity marker: an unlit disc in the robot's colour on top, centred over the base origin
      Eigen::Affine3d M = Eigen::Affine3d::Identity();
      M.translate(Eigen::Vector3d(pose.x_m, pose.y_m, extent.top_m + 0.002));
      M.scale(Eigen::Vector3d(0.3 * extent.radius_m, 0.3 * extent.radius_m, 0.004));
      const Eigen::Vector3f c = RobotColor(i);
      AddInstance(&cylinder, M.matrix(), Eigen::Vector4f(c.x(), c.y(), c.z(), 1.0f), true);
    }
    DrawInstances();
  }

  // the full base pose: height, yaw, pitch, roll (URDF rpy); resting when the height is unknown
  Eigen::Isometry3d BasePose(const RobotPose& pose) const {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    const double z = std::isfinite(pose.z_m) ? pose.z_m : extent.base_height_m;
    X_WB.translate(Eigen::Vector3d(pose.x_m, pose.y_m, z));
    X_WB.rotate(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
    X_WB.rotate(Eigen::AngleAxisd(pose.pitch_rad, Eigen::Vector3d::UnitY()));
    X_WB.rotate(Eigen::AngleAxisd(pose.roll_rad, Eigen::Vector3d::UnitX()));
    return X_WB;
  }

  // every link's pose in the base frame; links are ordered parents first, so each parent's pose
  // is ready
  void LinkPoses(const RobotPose& pose, std::vector<Eigen::Isometry3d>* X_BL) const {
    const model::RobotDescription& robot = setup.robot;
    for (std::size_t l = 0; l < robot.links.size(); ++l) {
      const int j = robot.links[l].parent_joint;
      if (j < 0) {
        (*X_BL)[l] = robot.X_BL_zero[l];
        continue;
      }
      const model::Joint& joint = robot.joints[j];
      double q = 0.0;
      if (j == robot.left_wheel_joint) q = pose.left_wheel_rad;
      if (j == robot.right_wheel_joint) q = pose.right_wheel_rad;
      (*X_BL)[l] = (*X_BL)[joint.parent_link] * joint.X_PJ * Eigen::AngleAxisd(q, joint.axis_J);
    }
  }

  // one robot's visuals: the unit box, cylinder or sphere scaled to each geometry
  void DrawVisuals(const Eigen::Isometry3d& X_WB, const std::vector<Eigen::Isometry3d>& X_BL) {
    const model::RobotDescription& robot = setup.robot;
    for (std::size_t l = 0; l < robot.links.size(); ++l) {
      for (const model::Visual& v : robot.links[l].visuals) {
        Eigen::Affine3d M = Eigen::Affine3d(X_WB * X_BL[l] * v.X_LG);
        GpuMesh* mesh = nullptr;
        switch (v.geometry.type) {
          case model::GeometryType::kBox:
            mesh = &box;
            M.scale(v.geometry.box_size_m);
            break;
          case model::GeometryType::kCylinder:
            mesh = &cylinder;
            M.scale(Eigen::Vector3d(v.geometry.radius_m, v.geometry.radius_m, v.geometry.length_m));
            break;
          case model::GeometryType::kSphere:
            mesh = &sphere;
            M.scale(v.geometry.radius_m);
            break;
          case model::GeometryType::kMesh:
            mesh = &file_meshes[file_mesh_of.at(v.geometry.mesh.get())];
            M.scale(v.geometry.mesh_scale);
            break;
        }
        AddInstance(mesh, M.matrix(), v.rgba.cast<float>(), false);
      }
    }
  }

  // HUD: a translucent panel with the run's numbers, in pixels from the top-left corner
  void DrawHud(const FrameState& frame) {
    const int W = settings.width, H = settings.height;
    gl().Disable(GL_DEPTH_TEST);
    gl().Enable(GL_BLEND);
    const float scale = std::max(1.0f, std::round(H / 360.0f));
    const std::vector<std::string> lines = HudLines(frame);
    const float pad = 6.0f * scale, lh = TextLineHeight(scale);
    scratch.clear();
    std::vector<float> text;
    const float white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    float width = 0.0f;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      width = std::max(width, AppendText(lines[k], 2 * pad, 2 * pad + lh * k, scale, white, &text));
    }
    const float x0 = pad, y0 = pad, x1 = 3 * pad + width,
                y1 = 3 * pad + lh * lines.size() - 3 * scale;
    for (const auto& [x, y] : std::initializer_list<std::pair<float, float>>{
             {x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}) {
      scratch.insert(scratch.end(), {x, y, 0.0f, 0.08f, 0.10f, 0.14f, 0.6f});
    }
    scratch.insert(scratch.end(), text.begin(), text.end());
    Eigen::Matrix4f ortho = Eigen::Matrix4f::Identity();
    ortho(0, 0) = 2.0f / W;
    ortho(0, 3) = -1.0f;
    ortho(1, 1) = -2.0f / H;
    ortho(1, 3) = 1.0f;
    DrawScratch(ortho);
    gl().Disable(GL_BLEND);
    gl().Enable(GL_DEPTH_TEST);
  }

  // the HUD's text: title, time, law and alpha, torque use, convergence
  std::vector<std::string> HudLines(const FrameState& frame) const {
    std::string alpha =
        frame.alpha_min == frame.alpha_max
            ? Format("%.3g", frame.alpha_min)
            : Format("%.3g", frame.alpha_min) + ".." + Format("%.3g", frame.alpha_max);
    const double tau_ratio = frame.max_tau_ratio;
    std::vector<std::string> lines = {
        setup.title + "  " + std::to_string(setup.n_robots) + " robots",
        "t = " + Format("%.3f", frame.t_s) + " s", "law " + setup.law + "   alpha " + alpha,
        "max|tau| / tau_max " + Format("%.3f", tau_ratio),
        std::string("converged: ") + (frame.converged ? "yes" : "no")};
    // formation: F(t) against its settle band (ALGORITHM.md section 9)
    if (setup.formation) {
      lines.push_back("formation F = " + Format("%.4f", frame.formation_error_m) + " m  (tol " +
                      Format("%.3g", setup.formation_tol_m) + " m)");
    }
    return lines;
  }

  // resolve the samples and read back, bottom row first in GL
  void ReadBack() {
    const int W = settings.width, H = settings.height;
    gl().BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    gl().BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
    gl().BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl().BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    gl().ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl().PixelStorei(GL_PACK_ALIGNMENT, 1);
    rows.resize(static_cast<std::size_t>(W) * H * 3);
    gl().ReadPixels(0, 0, W, H, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
    const std::size_t stride = static_cast<std::size_t>(W) * 3;
    for (int y = 0; y < H; ++y) {
      std::copy_n(rows.data() + (H - 1 - y) * stride, stride, image.rgb.data() + y * stride);
    }
    TOCSIM_CHECK(gl().GetError() == GL_NO_ERROR);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

const RenderSettings& Renderer::settings() const { return impl_->settings; }
const RobotExtent& Renderer::extent() const { return impl_->extent; }

core::Result<std::unique_ptr<Renderer>> Renderer::Create(const SceneSetup& setup,
                                                         const RenderSettings& settings) {
  TOCSIM_CHECK(settings.width > 0 && settings.height > 0);
  // llvmpipe allocates and frees its vertex and bin buffers (several MB) every frame; served by
  // mmap, each frame would fault its pages in afresh (a third of a 100-robot frame's CPU)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  std::unique_ptr<Renderer> r(new Renderer());
  Impl& d = *r->impl_;
  d.settings = settings;
  d.setup = setup;
  d.extent = ComputeExtent(setup.robot);
  std::set<std::pair<int, int>> pairs;
  for (const auto& [i, j] : setup.edges) {
    if (i != j) pairs.insert({std::min(i, j), std::max(i, j)});
  }
  d.drawn_edges.assign(pairs.begin(), pairs.end());

  auto ctx = GlContext::Create(settings.width, settings.height);
  if (!ctx) return ctx.error();
  d.ctx = std::move(*ctx);
  const GlApi& gl = d.gl();

  auto mesh = d.Program(kMeshVs, kMeshFs, "mesh");
  if (!mesh) return mesh.error();
  auto ground = d.Program(kGroundVs, kGroundFs, "ground");
  if (!ground) return ground.error();
  auto color = d.Program(kColorVs, kColorFs, "colour");
  if (!color) return color.error();
  d.mesh_prog = *mesh;
  d.ground_prog = *ground;
  d.color_prog = *color;

  d.box = d.Upload(UnitBox());
  d.cylinder = d.Upload(UnitCylinder(40));
  d.sphere = d.Upload(UnitSphere(32, 16));
  for (const model::Link& link : setup.robot.links) {
    for (const model::Visual& v : link.visuals) {
      const model::TriangleMesh* m = v.geometry.mesh.get();
      if (v.geometry.type != model::GeometryType::kMesh || d.file_mesh_of.count(m) > 0) continue;
      d.file_mesh_of[m] = d.file_meshes.size();
      d.file_meshes.push_back(d.Upload(FromTriangles(*m)));
    }
  }
  gl.GenVertexArrays(1, &d.dyn_vao);
  gl.GenBuffers(1, &d.dyn_vbo);
  gl.BindVertexArray(d.dyn_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, d.dyn_vbo);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float),
                         reinterpret_cast<void*>(3 * sizeof(float)));
  gl.EnableVertexAttribArray(1);

  // a multisampled target for anti-aliased edges, resolved into a plain one for read-back
  GLint max_samples = 0;
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = std::clamp(settings.msaa_samples, 0, static_cast<int>(max_samples));
  d.settings.msaa_samples = samples;
  gl.GenFramebuffers(1, &d.msaa_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, d.msaa_fbo);
  gl.GenRenderbuffers(1, &d.msaa_color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, d.msaa_color);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, settings.width,
                                    settings.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, d.msaa_color);
  gl.GenRenderbuffers(1, &d.msaa_depth);
  gl.BindRenderbuffer(GL_RENDERBUFFER, d.msaa_depth);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, settings.width,
                                    settings.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, d.msaa_depth);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return core::Internal("render: the " + std::to_string(samples) +
                          "x multisampled framebuffer is incomplete");
  }
  gl.GenFramebuffers(1, &d.resolve_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, d.resolve_fbo);
  gl.GenRenderbuffers(1, &d.resolve_color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, d.resolve_color);
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, settings.width, settings.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             d.resolve_color);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return core::Internal("render: the resolve framebuffer is incomplete");
  }
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    return core::Internal("render: OpenGL error " + std::to_string(e) + " while setting up");
  }
  d.image.width = settings.width;
  d.image.height = settings.height;
  d.image.rgb.resize(static_cast<std::size_t>(settings.width) * settings.height * 3);
  return r;
}

const Image& Renderer::Render(const FrameState& frame, const Camera& cam) {
  Impl& d = *impl_;
  TOCSIM_CHECK(d.ctx->MakeCurrent());
  TOCSIM_CHECK(cam.width == d.settings.width && cam.height == d.settings.height);
  const int n = std::min<int>(d.setup.n_robots, static_cast<int>(frame.robots.size()));
  const Eigen::Matrix4f vp = ToFloat(cam.proj * cam.view);
  d.BeginFrame();
  if (d.settings.scene) {
    d.DrawGroundLayer(cam, vp);
    d.DrawMarks(frame, cam, vp, n);
    d.DrawRobots(frame, cam, vp, n);
    if (d.settings.hud) d.DrawHud(frame);
  }
  d.ReadBack();
  return d.image;
}

}  // namespace tocsim::render
