#include "facecap/fusion/net_layers.h"

#include <Eigen/Core>
#include <algorithm>
#include <cassert>

namespace facecap::fusion {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// TensorFlow's 'same' padding: the output is ceil(size / stride) long, and of the padding the
// kernel needs, the smaller half goes before the image.
int same_output(int size, int stride) { return (size + stride - 1) / stride; }
int same_pad_before(int size, int stride, int kernel) {
  const int total = std::max((same_output(size, stride) - 1) * stride + kernel - size, 0);
  return total / 2;
}

// Calls tap(o, k, sy, sx) for every output pixel (o: its channels) and each of its 3x3 taps k
// (ky * 3 + kx) that falls inside `in` at row sy, column sx; taps outside read TensorFlow's zeros.
template <typename Tap>
void for_each_tap(const FeatureMap& in, FeatureMap& out, int stride, Tap tap) {
  const int py = same_pad_before(in.height, stride, 3), px = same_pad_before(in.width, stride, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      float* o = &out.at(y, x, 0);
      for (int ky = 0; ky < 3; ++ky) {
        const int sy = y * stride + ky - py;
        if (sy < 0 || sy >= in.height) continue;
        for (int kx = 0; kx < 3; ++kx) {
          const int sx = x * stride + kx - px;
          if (sx >= 0 && sx < in.width) tap(o, ky * 3 + kx, sy, sx);
        }
      }
    }
}

}  // namespace

FeatureMap conv3x3(const FeatureMap& in, const std::vector<float>& filters, const std::vector<float>& bias,
                   int out_channels, int stride) {
  assert(filters.size() == std::size_t(9) * in.channels * out_channels && bias.size() == std::size_t(out_channels));
  FeatureMap out(same_output(in.height, stride), same_output(in.width, stride), out_channels);
  for (int i = 0; i < out.height * out.width; ++i)
    std::copy(bias.begin(), bias.end(), out.values.begin() + std::ptrdiff_t(i) * out_channels);
  for_each_tap(in, out, stride, [&](float* o, int k, int sy, int sx) {
    for (int ci = 0; ci < in.channels; ++ci) {
      const float v = in.at(sy, sx, ci);
      const float* f = &filters[(std::size_t(k) * in.channels + ci) * out_channels];
      for (int c = 0; c < out_channels; ++c) o[c] += v * f[c];
    }
  });
  return out;
}

FeatureMap depthwise3x3(const FeatureMap& in, const std::vector<float>& filters, int stride) {
  assert(filters.size() == std::size_t(9) * in.channels);
  const int ch = in.channels;
  FeatureMap out(same_output(in.height, stride), same_output(in.width, stride), ch);
  for_each_tap(in, out, stride, [&](float* o, int k, int sy, int sx) {
    const float* v = &in.at(sy, sx, 0);
    const float* f = &filters[std::size_t(k) * ch];
    for (int c = 0; c < ch; ++c) o[c] += v[c] * f[c];
  });
  return out;
}

FeatureMap pointwise(const FeatureMap& in, const std::vector<float>& weights, const std::vector<float>& bias,
                     int out_channels) {
  assert(weights.size() == std::size_t(in.channels) * out_channels);
  FeatureMap out(in.height, in.width, out_channels);
  const Eigen::Index pixels = Eigen::Index(in.height) * in.width;
  Eigen::Map<const RowMatrix> x(in.values.data(), pixels, in.channels);
  Eigen::Map<const RowMatrix> w(weights.data(), in.channels, out_channels);
  Eigen::Map<RowMatrix> y(out.values.data(), pixels, out_channels);
  y.noalias() = x * w;
  if (!bias.empty()) y.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(bias.data(), out_channels);
  return out;
}

FeatureMap separable3x3(const FeatureMap& in, const std::vector<float>& depthwise_filters,
                        const std::vector<float>& pointwise_weights, const std::vector<float>& bias,
                        int out_channels, int stride) {
  return pointwise(depthwise3x3(in, depthwise_filters, stride), pointwise_weights, bias, out_channels);
}

void add_in_place(FeatureMap& a, const FeatureMap& b) {
  assert(a.values.size() == b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) a.values[i] += b.values[i];
}

void relu_in_place(FeatureMap& a) {
  for (float& v : a.values) v = std::max(v, 0.0f);
}

std::vector<float> global_average(const FeatureMap& in) {
  const Eigen::Index pixels = Eigen::Index(in.height) * in.width;
  Eigen::Map<const RowMatrix> x(in.values.data(), pixels, in.channels);
  const Eigen::RowVectorXf mean = x.colwise().mean();
  return {mean.data(), mean.data() + mean.size()};
}

std::vector<float> fully_connected(const std::vector<float>& x, const std::vector<float>& weights,
                                   const std::vector<float>& bias) {
  const Eigen::Index n_in = Eigen::Index(x.size()), n_out = Eigen::Index(bias.size());
  assert(weights.size() == std::size_t(n_in * n_out));
  Eigen::Map<const RowMatrix> w(weights.data(), n_in, n_out);
  const Eigen::RowVectorXf y =
      Eigen::Map<const Eigen::RowVectorXf>(x.data(), n_in) * w + Eigen::Map<const Eigen::RowVectorXf>(bias.data(), n_out);
  return {y.data(), y.data() + y.size()};
}

}  // namespace facecap::fusion
