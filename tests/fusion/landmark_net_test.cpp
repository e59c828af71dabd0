// The landmark network's parts (fusion/net_layers.h, tfjs_weights.h, landmark_net.h) checked against
// independent computations: OpenCV's filter2D for the 3x3 convolutions (TensorFlow's 'same'
// padding: for stride 2 on an even size, output i is the stride-1 output at 2i + 1), plain loops
// for the products, and hand-made weight files for the manifest reader.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>

#include "facecap/core/assets.h"
#include "facecap/core/error.h"
#include "facecap/fusion/landmark_net.h"
#include "facecap/fusion/net_layers.h"
#include "facecap/fusion/tfjs_weights.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {
using test::thrown_kind;

std::vector<float> random_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

FeatureMap random_map(int h, int w, int c, unsigned seed) {
  FeatureMap m(h, w, c);
  m.values = random_values(m.values.size(), seed);
  return m;
}

cv::Mat channel(const FeatureMap& m, int c) {
  cv::Mat out(m.height, m.width, CV_32F);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) out.at<float>(y, x) = m.at(y, x, c);
  return out;
}

// OpenCV's correlation of one channel with one 3x3 kernel, zeros outside, at stride 1.
cv::Mat filter3x3(const cv::Mat& image, const float* kernel9) {
  cv::Mat k(3, 3, CV_32F);
  std::memcpy(k.ptr<float>(), kernel9, 9 * sizeof(float));
  cv::Mat out;
  cv::filter2D(image, out, CV_32F, k, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  return out;
}

// TensorFlow's 'same' stride 2 on an even size is the stride-1 result at odd rows and columns.
float at_stride(const cv::Mat& stride1, int y, int x, int stride) {
  return stride == 1 ? stride1.at<float>(y, x) : stride1.at<float>(2 * y + 1, 2 * x + 1);
}

TEST(NetLayers, DepthwiseMatchesOpenCVsFilterAtStrideOneAndTwo) {
  const FeatureMap in = random_map(12, 10, 5, 1);
  const std::vector<float> filters = random_values(9 * 5, 2);
  for (int stride : {1, 2}) {
    const FeatureMap out = depthwise3x3(in, filters, stride);
    ASSERT_EQ(out.height, 12 / stride);
    ASSERT_EQ(out.width, 10 / stride);
    for (int c = 0; c < 5; ++c) {
      float kernel[9];
      for (int k = 0; k < 9; ++k) kernel[k] = filters[k * 5 + c];  // [3, 3, C, 1]
      const cv::Mat ref = filter3x3(channel(in, c), kernel);
      for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) ASSERT_NEAR(out.at(y, x, c), at_stride(ref, y, x, stride), 1e-5);
    }
  }
}

TEST(NetLayers, FullConvolutionIsTheSumOfPerChannelFiltersPlusBias) {
  const int cin = 3, cout = 4;
  const FeatureMap in = random_map(8, 8, cin, 3);
  const std::vector<float> filters = random_values(9 * cin * cout, 4), bias = random_values(cout, 5);
  for (int stride : {1, 2}) {
    const FeatureMap out = conv3x3(in, filters, bias, cout, stride);
    for (int co = 0; co < cout; ++co) {
      cv::Mat ref(8, 8, CV_32F, cv::Scalar(bias[co]));
      for (int ci = 0; ci < cin; ++ci) {
        float kernel[9];
        for (int k = 0; k < 9; ++k) kernel[k] = filters[(k * cin + ci) * cout + co];  // [3, 3, in, out]
        ref += filter3x3(channel(in, ci), kernel);
      }
      for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) ASSERT_NEAR(out.at(y, x, co), at_stride(ref, y, x, stride), 1e-5);
    }
  }
}

TEST(NetLayers, PointwiseFullyConnectedAndPoolingMatchPlainLoops) {
  const FeatureMap in = random_map(3, 4, 6, 6);
  const std::vector<float> w = random_values(6 * 5, 7), b = random_values(5, 8);
  const FeatureMap out = pointwise(in, w, b, 5);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      for (int co = 0; co < 5; ++co) {
        double ref = b[co];
        for (int ci = 0; ci < 6; ++ci) ref += double(in.at(y, x, ci)) * w[ci * 5 + co];
        ASSERT_NEAR(out.at(y, x, co), ref, 1e-5);
      }
  const std::vector<float> mean = global_average(in);
  for (int c = 0; c < 6; ++c) {
    double ref = 0;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) ref += in.at(y, x, c) / 12.0;
    EXPECT_NEAR(mean[c], ref, 1e-6);
  }
  const std::vector<float> fc = fully_connected(mean, w, b);
  for (int co = 0; co < 5; ++co) {
    double ref = b[co];
    for (int ci = 0; ci < 6; ++ci) ref += double(mean[ci]) * w[ci * 5 + co];
    EXPECT_NEAR(fc[co], ref, 1e-5);
  }
  FeatureMap r = in;
  relu_in_place(r);
  for (std::size_t i = 0; i < r.values.size(); ++i) EXPECT_EQ(r.values[i], std::max(in.values[i], 0.0f));
}

// A manifest of one group: a float32 tensor [2, 2] then a uint8-quantised [3].
void write_weights(const test::ScratchDir& dir, const std::string& manifest, std::size_t bin_bytes_extra = 0,
                   std::size_t bin_bytes_short = 0) {
  test::write_text(dir / "m.json", manifest);
  std::string bin(16 + 3, '\0');
  const float f[4] = {1.5f, -2.0f, 0.25f, 8.0f};
  std::memcpy(bin.data(), f, 16);
  bin[16] = 0, bin[17] = char(10), bin[18] = char(255);
  bin.resize(bin.size() + bin_bytes_extra - bin_bytes_short);
  test::write_text(dir / "m.bin", bin);
}
const char* kManifest = R"([{"paths": ["m.bin"], "weights": [
  {"name": "a", "shape": [2, 2], "dtype": "float32"},
  {"name": "q", "shape": [3], "dtype": "float32", "quantization": {"dtype": "uint8", "scale": 0.5, "min": -1.0}}]}])";

TEST(TfjsWeights, FloatAndQuantisedTensorsAreDecoded) {
  test::ScratchDir dir("tfjs-weights");
  write_weights(dir, kManifest);
  const NetWeights w = read_tfjs_weights(dir / "m.json");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.at("a").shape, (std::vector<int>{2, 2}));
  EXPECT_EQ(w.at("a").values, (std::vector<float>{1.5f, -2.0f, 0.25f, 8.0f}));
  // value = q * scale + min
  EXPECT_EQ(w.at("q").values, (std::vector<float>{-1.0f, 4.0f, 126.5f}));
}

TEST(TfjsWeights, ShardsOfTheWrongSizeAndBadManifestsAreRefused) {
  test::ScratchDir dir("tfjs-weights-bad");
  write_weights(dir, kManifest, 0, 1);
  EXPECT_EQ(thrown_kind([&] { read_tfjs_weights(dir / "m.json"); }), ErrorKind::malformed);
  write_weights(dir, kManifest, 4);
  EXPECT_EQ(thrown_kind([&] { read_tfjs_weights(dir / "m.json"); }), ErrorKind::malformed);
  write_weights(dir, R"([{"paths": ["m.bin"], "weights": [{"name": "a", "shape": [19], "dtype": "int8"}]}])");
  EXPECT_EQ(thrown_kind([&] { read_tfjs_weights(dir / "m.json"); }), ErrorKind::malformed);
  write_weights(dir, R"({"weights": []})");
  EXPECT_EQ(thrown_kind([&] { read_tfjs_weights(dir / "m.json"); }), ErrorKind::malformed);
  write_weights(dir, R"([{"paths": ["gone.bin"], "weights": []}])");
  EXPECT_EQ(thrown_kind([&] { read_tfjs_weights(dir / "m.json"); }), ErrorKind::file_not_found);
}

TEST(LandmarkNetWeights, TheCachedWeightsAreFaceApisNetAndAMissingTensorIsRefused) {
  // scripts/setup.sh caches them (docs/development.md, "Run-time assets").
  NetWeights w = read_tfjs_weights(asset_path(LandmarkNet::kDefaultManifest));
  // dense0: a full convolution (filters, bias) and 3 separable ones (depthwise, pointwise, bias);
  // dense1-3: 4 separable each; the fully connected layer's weights and bias.
  EXPECT_EQ(w.size(), std::size_t(2 + 3 * 3 + 3 * 4 * 3 + 2));
  const LandmarkNet net(w, "cached");
  w.erase("dense2/conv1/pointwise_filter");
  EXPECT_EQ(thrown_kind([&] { LandmarkNet(w, "cached"); }), ErrorKind::malformed);
}

TEST(LandmarkNetInput, ColoursAreRgbMinusFaceApisMeanOver255) {
  cv::Mat crop(LandmarkNet::kInputSize, LandmarkNet::kInputSize, CV_8UC3, cv::Scalar(255, 0, 0));  // BGR blue
  const FeatureMap x = LandmarkNet::normalised_input(crop);
  EXPECT_NEAR(x.at(5, 7, 0), (0 - 122.782f) / 255, 1e-6);
  EXPECT_NEAR(x.at(5, 7, 1), (0 - 117.001f) / 255, 1e-6);
  EXPECT_NEAR(x.at(5, 7, 2), (255 - 104.298f) / 255, 1e-6);
  const cv::Mat grey(LandmarkNet::kInputSize, LandmarkNet::kInputSize, CV_8UC1, cv::Scalar(100));
  EXPECT_NEAR(LandmarkNet::normalised_input(grey).at(0, 0, 2), (100 - 104.298f) / 255, 1e-6);
}

}  // namespace
}  // namespace facecap::fusion
