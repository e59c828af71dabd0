# Every outside library, found once here as Debian bookworm ships it (scripts/debian-packages.txt).
# Layers link the imported targets below; nothing is downloaded.

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d aruco structured_light video ximgproc objdetect)
find_package(Ceres 2.1 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)

pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)
pkg_check_modules(LIBV4L2 REQUIRED IMPORTED_TARGET libv4l2 libv4lconvert)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)
# calib: printable board targets (SVG, PDF)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# PCL pulls in VTK and much of Boost; it is found here but only facecap_structured_light_pcl (and the
# tests of it) link it, so its heavy headers stay out of every other translation unit.
find_package(PCL 1.13 QUIET REQUIRED COMPONENTS common io kdtree search features surface registration)

if(FACECAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(FACECAP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

find_program(ARV_FAKE_GV_CAMERA arv-fake-gv-camera-0.8)

# capture/: SHA-256 checksums of session files (libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# capture/: capture plans, YAML read with line numbers (libyaml-cpp-dev; its target is yaml-cpp).
find_package(yaml-cpp 0.7 REQUIRED)

# lipsync/: speech from text (espeak-ng), its alignment (pocketsphinx 0.8 with its US English model,
# whose folder pkg-config's `modeldir` names), Japanese readings (MeCab; its IPA dictionary has no
# pkg-config file: mecab-ipadic-utf8 installs it in a fixed place) and resampling (libsamplerate).
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which the multiarch package does not
# have (its headers are under /usr/include/<triplet>/); CMake refuses an imported target with a
# missing folder, so the target is made here from the folders that exist.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
pkg_get_variable(POCKETSPHINX_MODEL_DIR pocketsphinx modeldir)
set(POCKETSPHINX_EXISTING_INCLUDE_DIRS)
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND POCKETSPHINX_EXISTING_INCLUDE_DIRS "${dir}")
  endif()
endforeach()
add_library(Pocketsphinx::Pocketsphinx INTERFACE IMPORTED)
target_include_directories(Pocketsphinx::Pocketsphinx INTERFACE ${POCKETSPHINX_EXISTING_INCLUDE_DIRS})
target_link_libraries(Pocketsphinx::Pocketsphinx INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
find_path(MECAB_INCLUDE_DIR mecab.h REQUIRED)
find_library(MECAB_LIBRARY mecab REQUIRED)
add_library(Mecab::Mecab INTERFACE IMPORTED)
target_include_directories(Mecab::Mecab INTERFACE "${MECAB_INCLUDE_DIR}")
target_link_libraries(Mecab::Mecab INTERFACE "${MECAB_LIBRARY}")
# lipsync/: the speech video, H.264 (libx264 inside Debian's libavcodec) and AAC in MP4, through
# FFmpeg's libraries (libavformat, libavcodec, libswscale, libswresample, libavutil).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libswresample libavutil)

# console/: the operator's console served over HTTP (libcpp-httplib-dev: its header and library).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
