#pragma once
// The few layers of a small convolutional network, on feature maps in height x width x channel
// order, with TensorFlow's weight layouts and its 'same' padding (for stride 2 on an even size the
// extra row and column of zeros go after the image, not before). Plain loops and Eigen products:
// the landmark network (landmark_net.h) runs about 50 M multiply-adds per face.

#include <vector>

namespace facecap::fusion {

struct FeatureMap {
  int height = 0, width = 0, channels = 0;
  std::vector<float> values;  // (y * width + x) * channels + c

  FeatureMap() = default;
  FeatureMap(int h, int w, int c) : height(h), width(w), channels(c), values(std::size_t(h) * w * c, 0.0f) {}
  float& at(int y, int x, int c) { return values[(std::size_t(y) * width + x) * channels + c]; }
  const float& at(int y, int x, int c) const { return values[(std::size_t(y) * width + x) * channels + c]; }
};

// A full 3x3 convolution, filters [3, 3, in, out], plus bias [out].
FeatureMap conv3x3(const FeatureMap& in, const std::vector<float>& filters, const std::vector<float>& bias,
                   int out_channels, int stride);
// A 3x3 convolution of each channel by its own filter, filters [3, 3, channels, 1]; no bias.
FeatureMap depthwise3x3(const FeatureMap& in, const std::vector<float>& filters, int stride);
// A 1x1 convolution, weights [in, out], plus bias [out] (empty for none).
FeatureMap pointwise(const FeatureMap& in, const std::vector<float>& weights, const std::vector<float>& bias,
                     int out_channels);
// TensorFlow's separable convolution (depthwise, then pointwise) plus bias.
FeatureMap separable3x3(const FeatureMap& in, const std::vector<float>& depthwise_filters,
                        const std::vector<float>& pointwise_weights, const std::vector<float>& bias,
                        int out_channels, int stride);

// Element-wise a += b (same shape), and max(0, a).
void add_in_place(FeatureMap& a, const FeatureMap& b);
void relu_in_place(FeatureMap& a);
// The mean of each channel over the whole map (a valid average pool as large as the map).
std::vector<float> global_average(const FeatureMap& in);
// x [in] times weights [in, out] plus bias [out].
std::vector<float> fully_connected(const std::vector<float>& x, const std::vector<float>& weights,
                                   const std::vector<float>& bias);

}  // namespace facecap::fusion
