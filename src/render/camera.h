#pragma once
/// \file The camera: a pinhole with view and projection matrices, and the three framing modes.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/diagnostic.h"
#include "render/scene.h"

namespace tocsim::render {

enum class CameraMode { kFollow, kTop, kChase };

/// Parses "follow", "top" or "chase"; a bad-input diagnostic on the `--camera` key otherwise.
core::Result<CameraMode> ParseCameraMode(const std::string& name);

/// A perspective camera in the world frame W.
struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();  ///< world to eye (OpenGL convention)
  Eigen::Matrix4d proj = Eigen::Matrix4d::Identity();  ///< eye to clip
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();      ///< eye position
  int width = 1, height = 1;                           ///< image size (pixels)

  /// Pixel coordinates of a world point: x to the right and y down from the image's top-left
  /// corner, in pixels (pixel (i, j) covers [i, i+1) x [j, j+1)). Empty when the point is behind
  /// the camera or outside the near/far range; may lie outside the image otherwise.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_W) const;
};

/// A camera at p_WE looking at p_WT with the given up direction and vertical field of view.
Camera LookAt(const Eigen::Vector3d& p_WE, const Eigen::Vector3d& p_WT, const Eigen::Vector3d& up_W,
              double fov_deg, int width, int height, double near_m, double far_m);

/// The camera for one frame: follow keeps the whole formation in view from an oblique angle, top
/// looks straight down on it, chase rides behind the first pinned robot (robot 0 if none).
Camera FrameCamera(CameraMode mode, const SceneSetup& setup, const FrameState& frame, int width,
                   int height);
/// As above with the robot's extent given (ComputeExtent(setup.robot), which walks every visual
/// mesh's vertices): what a caller drawing many frames of one setup computes once.
Camera FrameCamera(CameraMode mode, const SceneSetup& setup, const RobotExtent& extent,
                   const FrameState& frame, int width, int height);

}  // namespace tocsim::render
