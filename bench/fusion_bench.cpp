// Texture normalisation's speed (fusion/texture_bake.h): drawing the standard wireframe's texel
// raster at 1024x1024 (once per session), and baking one 1280x1024 photo of the wireframe (drawn
// by blend's renderer with a smooth random texture) into it, as the neutral (unseen texels filled
// from their surroundings) and as a take (colour correction against the neutral, neutral fill).
// Figures only.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/render/rasterizer.h"
#include "facecap/fusion/texture_bake.h"

namespace {
using namespace facecap;

const CameraModel kCamera(1280, 1024, {2000, 2000, 639.5, 511.5, -0.1, 0.04, 0, 0, 0});

struct Take {
  fusion::StandardWireframe wireframe = fusion::load_standard_wireframe();
  Eigen::Matrix3Xf positions;
  cv::Mat photo;
  Take() {
    cv::Mat texture(1024, 1024, CV_8UC3);
    cv::RNG(1).fill(texture, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), 8);
    const Rigid3d camera_from_mesh(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())), Eigen::Vector3d(0, 0, 0.45));
    blend::render::RenderOptions flat;
    flat.shading = false;
    photo = blend::render::render_mesh(wireframe.mesh, texture, kCamera, camera_from_mesh, flat);
    positions = (camera_from_mesh.rotation.toRotationMatrix().cast<float>() * wireframe.mesh.positions).colwise() +
                camera_from_mesh.translation.cast<float>();
  }
};

const Take& take() {
  static const Take t;
  return t;
}

void BM_TexelRaster1024(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(fusion::TextureBaker(take().wireframe));
}
BENCHMARK(BM_TexelRaster1024)->Unit(benchmark::kMillisecond);

void BM_BakeNeutral1024(benchmark::State& state) {
  const fusion::TextureBaker baker(take().wireframe);
  for (auto _ : state) benchmark::DoNotOptimize(baker.bake(take().positions, take().photo, kCamera));
}
BENCHMARK(BM_BakeNeutral1024)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BakeTake1024(benchmark::State& state) {
  const fusion::TextureBaker baker(take().wireframe);
  const fusion::BakedTexture neutral = baker.bake(take().positions, take().photo, kCamera);
  for (auto _ : state) benchmark::DoNotOptimize(baker.bake(take().positions, take().photo, kCamera, &neutral));
}
BENCHMARK(BM_BakeTake1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
