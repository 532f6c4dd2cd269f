# The only code with OSMesa / GL: off-screen renderer, camera, frame sinks (PNG, ffmpeg pipe).
add_library(tocsim_render scene.cpp camera.cpp mesh.cpp hud.cpp gl_context.cpp renderer.cpp
            frame_sink.cpp frame_player.cpp video_recorder.cpp leader_path.cpp)
target_link_libraries(tocsim_render PUBLIC tocsim_model PRIVATE PkgConfig::OSMESA)
