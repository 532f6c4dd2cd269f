// SPDX-License-Identifier: Apache-2.0
// The Python module tocsim._render: frames of a world's team as numpy arrays, drawn off-screen by
// the renderer of `tocsim render` (OSMesa). A module of its own so that `import tocsim` and
// libtocsim never load the render stack; the package imports it on the first render.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "io/world_reader.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/video_recorder.h"

namespace py = pybind11;
using namespace tocsim;

namespace {

[[noreturn]] void Throw(const core::Diagnostic& d) {
  if (d.kind == core::ErrorKind::kBadInput) throw py::value_error(d.ToString());
  throw std::runtime_error(d.ToString());
}

/// One world's scene, drawn for the poses it is given.
class FrameRenderer {
 public:
  FrameRenderer(const std::string& source_text, const std::string& file, int width, int height,
                const std::string& camera, int msaa)
      : width_(width), height_(height) {
    auto world = io::LoadWorldFromText(source_text, file);
    if (!world) Throw(world.error());
    auto mode = render::ParseCameraMode(camera);
    if (!mode) Throw(mode.error());
    mode_ = *mode;
    setup_ = render::SetupFromWorld(*world);
    extent_ = render::ComputeExtent(setup_.robot);
    render::RenderSettings rs;
    rs.width = width;
    rs.height = height;
    rs.msaa_samples = msaa;
    auto r = render::Renderer::Create(setup_, rs);
    if (!r) Throw(r.error());
    renderer_ = std::move(*r);
  }

  /// poses (n, 3) [x, y, yaw] (resting on the ground) or (n, 6) [x, y, yaw, z, roll, pitch];
  /// wheels (n, 2) joint angles [right, left] (rad)
  py::array_t<std::uint8_t> Render(
      py::array_t<double, py::array::c_style | py::array::forcecast> poses,
      py::array_t<double, py::array::c_style | py::array::forcecast> wheels, double t_s,
      double max_abs_tau_Nm, bool converged) {
    const int n = setup_.n_robots;
    if (poses.ndim() != 2 || poses.shape(0) != n || (poses.shape(1) != 3 && poses.shape(1) != 6)) {
      throw py::value_error("render: poses must be (" + std::to_string(n) + ", 3) or (" +
                            std::to_string(n) + ", 6)");
    }
    if (wheels.ndim() != 2 || wheels.shape(0) != n || wheels.shape(1) != 2) {
      throw py::value_error("render: wheel angles must be (" + std::to_string(n) + ", 2)");
    }
    render::FrameState f;
    f.t_s = t_s;
    // the HUD's ratio against the world's limit (a torque given in N m for the whole team)
    f.max_tau_ratio = setup_.tau_max_Nm > 0.0 ? max_abs_tau_Nm / setup_.tau_max_Nm : 0.0;
    f.converged = converged;
    f.robots.resize(n);
    f.trails.resize(n);
    const auto p = poses.unchecked<2>();
    const auto w = wheels.unchecked<2>();
    for (int i = 0; i < n; ++i) {
      f.robots[i].x_m = p(i, 0);
      f.robots[i].y_m = p(i, 1);
      f.robots[i].yaw_rad = p(i, 2);
      if (poses.shape(1) == 6) {
        f.robots[i].z_m = p(i, 3);
        f.robots[i].roll_rad = p(i, 4);
        f.robots[i].pitch_rad = p(i, 5);
      }
      f.robots[i].right_wheel_rad = w(i, 0);
      f.robots[i].left_wheel_rad = w(i, 1);
    }
    const render::Camera cam = render::FrameCamera(mode_, setup_, extent_, f, width_, height_);
    render::Image img;
    {
      py::gil_scoped_release release;
      img = renderer_->Render(f, cam);
    }
    py::array_t<std::uint8_t> out({height_, width_, 3});
    std::memcpy(out.mutable_data(), img.rgb.data(), img.rgb.size());
    return out;
  }

  int n_robots() const { return setup_.n_robots; }

 private:
  int width_, height_;
  render::CameraMode mode_ = render::CameraMode::kFollow;
  render::SceneSetup setup_;
  render::RobotExtent extent_;
  std::unique_ptr<render::Renderer> renderer_;
};

}  // namespace

PYBIND11_MODULE(_render, m) {
  m.doc() = "tocsim's off-screen renderer (OSMesa) as numpy frames; use tocsim.Renderer";
  py::class_<FrameRenderer>(m, "FrameRenderer")
      .def(py::init<const std::string&, const std::string&, int, int, const std::string&, int>(),
           py::arg("source_text"), py::arg("file"), py::arg("width"), py::arg("height"),
           py::arg("camera"), py::arg("msaa"))
      .def("render", &FrameRenderer::Render, py::arg("poses"), py::arg("wheels"), py::arg("t"),
           py::arg("max_abs_tau"), py::arg("converged"))
      .def_property_readonly("n_robots", &FrameRenderer::n_robots);
}
