# simplicia_video: FFmpeg (libav*) export of frames (MP4/H.264, WebM/VP9, GIF, EXR UV maps) and reading of footage
# (VideoReader). Links core only.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil libavfilter)
add_library(simplicia_video STATIC
    video_encoder.cpp
    encode_thread.cpp
    video_reader.cpp
    video_reader_convert.cpp
    clip_frames.cpp
    audio_track.cpp
    frame_ops.cpp
    stmap.cpp
)
target_include_directories(simplicia_video PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(simplicia_video
    PUBLIC simplicia_core
    PRIVATE simplicia_warnings PkgConfig::FFMPEG)
