#pragma once
/// \file A minimal loop on raw Bullet with tocsim's burger robots: the Bullet benchmarks' baseline.

namespace tocsim::bench {

struct RawBulletResult {
  double build_s = 0.0;  ///< building the world (s)
  double step_s = 0.0;   ///< the ticks (s)
};

/// `robots` burgers `spacing_m` apart on a square grid in one Bullet world, `ticks` steps of 1 ms
/// with constant wheel torques, 50 solver sweeps at most, stopping early below `residual_mps`.
RawBulletResult RunRawBullet(int robots, int ticks, double spacing_m, double residual_mps);

}  // namespace tocsim::bench
