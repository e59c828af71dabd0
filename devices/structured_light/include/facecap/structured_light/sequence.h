#pragma once
// Structured-light pattern sequences: which frames a range finder projects, in which order, and
// how each one looks. Gray code for columns and rows (each bit plane followed by its inverse),
// white and black, and N-step phase shifting for sub-pixel refinement, at any projector size.
//
// The default order is the one of OpenCV's structured_light::GrayCodePattern (column bit planes
// from the most significant, each pattern then its inverse, then the rows likewise), followed by
// white and black, then the phase-shift frames. Real captures made with OpenCV therefore decode
// as they are (opencv_graycode_layout()).
//
// Coding: projector column x (0 .. width-1, pixel centres as in docs/architecture.md) is lit in bit
// plane k when bit k of its reflected Gray code g = x ^ (x >> 1) is 1; the inverse frame lights
// the complement. Phase step n of N lights column x with 127.5 + 127.5 cos(2 pi x / P - 2 pi n / N),
// P the period in projector pixels (it divides the width exactly, so the phase wraps cleanly).
//
// The sequence.json file that describes a recorded sequence is documented in docs/formats.md.

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace facecap::structured_light {

enum class PatternKind { gray_column, gray_row, white, black, phase_column, phase_row };
std::string_view to_string(PatternKind kind) noexcept;

// One frame of a sequence. `bit` and `inverse` are for Gray frames; `step`, `steps` and `period`
// for phase frames; white and black use none of them.
struct PatternFrame {
  PatternKind kind = PatternKind::white;
  int bit = -1;         // Gray bit plane, 0 = least significant
  bool inverse = false;  // the complement of the bit plane
  int step = -1;        // phase step n, 0 .. steps-1
  int steps = 0;        // N
  int period = 0;       // P, projector pixels

  bool operator==(const PatternFrame&) const = default;
};

// Number of Gray bit planes that code `size` positions: ceil(log2(size)), as OpenCV counts.
int gray_bits_for(int size);

struct SequenceOptions {
  int width = 0;   // projector pixels
  int height = 0;
  bool gray_columns = true;
  bool gray_rows = true;
  bool white_black = true;
  // Phase shifting: 0 for none, else the number of steps N (>= 3) at period `phase_period`.
  int phase_steps = 0;
  int phase_period = 16;     // must divide the width (and the height when phase_rows)
  bool phase_rows = false;  // also shift along rows

  // True when usable; otherwise false and, when `error` is given, what is wrong.
  bool IsValid(std::string* error) const;
};

class PatternSequence {
 public:
  PatternSequence() = default;
  // Throws facecap::Error (malformed, naming `source`) when the frames do not form a sequence that
  // can be decoded: bit planes out of range or without their inverse, phase periods that do not
  // divide the projector size, phase without Gray code to unwrap it.
  PatternSequence(int width, int height, std::vector<PatternFrame> frames, const std::string& source = "sequence");

  int width() const { return width_; }
  int height() const { return height_; }
  int size() const { return static_cast<int>(frames_.size()); }
  const std::vector<PatternFrame>& frames() const { return frames_; }
  const PatternFrame& frame(int i) const { return frames_.at(static_cast<std::size_t>(i)); }

  // The 8-bit image of frame i, width x height, exactly as a projector must show it.
  cv::Mat render(int i) const;

  // Index of the frame with this kind (and bit / inverse / step), or -1.
  int find(PatternKind kind, int bit = -1, bool inverse = false, int step = -1) const;
  int column_bits() const { return column_bits_; }  // Gray bit planes present (0 if none)
  int row_bits() const { return row_bits_; }
  int phase_column_steps() const { return phase_column_steps_; }
  int phase_column_period() const { return phase_column_period_; }
  int phase_row_steps() const { return phase_row_steps_; }
  int phase_row_period() const { return phase_row_period_; }

  bool operator==(const PatternSequence& o) const {
    return width_ == o.width_ && height_ == o.height_ && frames_ == o.frames_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<PatternFrame> frames_;
  int column_bits_ = 0, row_bits_ = 0;
  int phase_column_steps_ = 0, phase_column_period_ = 0;
  int phase_row_steps_ = 0, phase_row_period_ = 0;
};

// Throws facecap::Error (usage) naming the bad option when options.IsValid fails.
PatternSequence make_sequence(const SequenceOptions& options);

// OpenCV's GrayCodePattern order followed by white and black: 2*ceil(log2 W) + 2*ceil(log2 H) + 2
// frames (42 for 1024x768).
PatternSequence opencv_graycode_layout(int width, int height);

// The range camera's exposure for a sequence, when the scanner controlled it (exposure_control.h):
// sequence.json's "exposure" object (version 2).
struct SequenceExposure {
  double exposure_us = 0;   // what the camera was set to for the sequence
  double bright_level = 0;  // the lit pixels' percentile in the last white frame measured, share of full scale
  double target_level = 0;  // what the control aimed that percentile at
  double percentile = 0;    // which percentile (0..1)
  long lit_pixels = 0;      // pixels the projector's white lit in that frame
  int white_frames = 0;     // white frames it took (each with a black one)
  bool at_limit = false;    // the exposure limits stopped it short of the target
  bool operator==(const SequenceExposure&) const = default;
};

// sequence.json (format facecap-sl-sequence, version 1, or 2 with "exposure"; docs/formats.md).
// Reading throws facecap::Error: file_not_found, malformed (naming the file and key),
// unsupported_version.
PatternSequence parse_sequence(const std::string& json_text, const std::string& source);
// The "exposure" object of a version 2 file; nullopt for version 1.
std::optional<SequenceExposure> parse_sequence_exposure(const std::string& json_text, const std::string& source);
// Version 1 without an exposure, 2 with it.
std::string format_sequence(const PatternSequence& sequence, const std::optional<SequenceExposure>& exposure = std::nullopt);
PatternSequence read_sequence(const std::filesystem::path& path);
std::optional<SequenceExposure> read_sequence_exposure(const std::filesystem::path& path);
void write_sequence(const PatternSequence& sequence, const std::filesystem::path& path,
                    const std::optional<SequenceExposure>& exposure = std::nullopt);  // atomic

}  // namespace facecap::structured_light
