#include "render/video_recorder.h"

#include <utility>

#include "render/leader_path.h"

namespace tocsim::render {

SceneSetup SetupFromWorld(const model::World& world) {
  SceneSetup s;
  s.robot = world.robot;
  s.n_robots = world.n_robots();
  s.edges = world.graph.edges();
  s.pinned = world.graph.pinned_list();
  s.title = world.spec.name;
  s.law = world.spec.controller.label();
  s.tau_max_Nm = world.spec.tau_max_Nm;
  if (!world.spec.variations.empty()) {
    for (int i = 0; i < world.n_robots(); ++i) s.robot_tau_max_Nm.push_back(world.TauMaxOf(i));
  }
  // formation: the leader's whole path is known ahead from the origin and the reference
  s.formation = world.spec.formation.enabled;
  if (s.formation) {
    s.formation_tol_m = world.spec.formation.tol_m;
    s.leader_path = LeaderPathOfWorld(world.spec);
  }
  return s;
}

core::Result<std::unique_ptr<VideoRecorder>> VideoRecorder::Open(const model::World& world,
                                                                 const std::filesystem::path& path,
                                                                 const RenderSettings& render,
                                                                 const PlaybackSettings& playback) {
  if (auto s = CheckPlayback(playback, render); !s) return s.error();
  std::unique_ptr<VideoRecorder> rec(new VideoRecorder());
  const SceneSetup setup = SetupFromWorld(world);
  auto renderer = Renderer::Create(setup, render);
  if (!renderer) return renderer.error();
  rec->renderer_ = std::move(*renderer);
  auto sink = OpenVideo(path, FormatForPath(path), render.width, render.height, playback.fps);
  if (!sink) return sink.error();
  rec->sink_ = std::move(*sink);
  rec->player_ =
      std::make_unique<FramePlayer>(setup, playback, rec->renderer_.get(), rec->sink_.get());
  return rec;
}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::OnTick(const model::TickView& view) {
  if (!status_) return;
  // every tick goes to the player, which integrates the wheel angles and draws the frames due
  sample_.t_s = view.t_s;
  sample_.robots.assign(view.robots.begin(), view.robots.end());
  sample_.tau.assign(view.tau.begin(), view.tau.end());
  sample_.alpha.assign(view.alpha.begin(), view.alpha.end());
  sample_.converged = view.converged;
  sample_.slots.assign(view.slots.begin(), view.slots.end());
  sample_.leader = view.leader;
  sample_.formation_error_m = view.formation_error;
  status_ = player_->Push(sample_);
}

core::Status VideoRecorder::Finish() {
  if (!status_) return status_;
  return sink_->Finish();
}

}  // namespace tocsim::render
