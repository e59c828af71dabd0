// facecap decode --patterns DIR --projector WxH --out DIR: one structured-light sequence into
// projector coordinates (docs/formats.md, "Decoded sequence").
#include <memory>
#include <optional>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/image_size.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::app {
namespace {

struct DecodeArgs {
  std::string patterns, projector, out;
  structured_light::DecodeOptions options;
};

std::optional<cv::Size> parse_size(const std::string& text, const std::string& flag) {
  if (text.empty()) return std::nullopt;
  return parse_image_size(text, flag, 2, 16384);
}

}  // namespace

void add_decode_command(CLI::App& root, Context& ctx) {
  auto args = std::make_shared<DecodeArgs>();
  CLI::App* cmd = root.add_subcommand(
      "decode", "decode one Gray-code (+ optional phase-shift) sequence into projector coordinates");
  cmd->footer(
      "Input: a raw scan folder (sequence.json + frames/NNN.png), or a folder of images read in file-name\n"
      "order as OpenCV's GrayCodePattern layout followed by white and black (then --projector is needed).\n"
      "Output: OUT/column.tiff, OUT/row.tiff (32-bit float, projector column/row per camera pixel, NaN where\n"
      "not decoded) and OUT/mask.png (255 where decoded). Thresholds are in 8-bit grey levels.");
  cmd->add_option("--patterns", args->patterns, "folder of the camera frames of the sequence")->required();
  cmd->add_option("--projector", args->projector,
                  "projector size WxH (needed without sequence.json; must agree with it otherwise)");
  cmd->add_option("--out", args->out, "folder for column.tiff, row.tiff, mask.png")->required();
  auto& o = args->options;
  cmd->add_option("--min-white-black", o.min_white_black, "white minus black below this is shadow")
      ->capture_default_str();
  cmd->add_option("--min-direct", o.min_direct, "direct light below this makes every bit uncertain (Moreno-Taubin m)")
      ->capture_default_str();
  cmd->add_option("--min-bit-contrast", o.min_bit_contrast,
                  "pattern minus inverse below this leaves a bit uncertain even under strong direct light")
      ->capture_default_str();
  cmd->add_option("--projector-black", o.projector_black,
                  "projector black level as a fraction of its white, [0, 1) (Moreno-Taubin b)")
      ->capture_default_str();
  cmd->add_option("--direct-planes", o.direct_light_planes,
                  "finest Gray planes per direction that estimate direct and global light")
      ->capture_default_str();
  cmd->add_option("--min-phase-modulation", o.min_phase_modulation, "phase amplitude below this is not decoded")
      ->capture_default_str();
  cmd->add_option("--max-phase-gap", o.max_phase_gray_gap,
                  "projector px by which phase and Gray code may disagree before a pixel is rejected (0: automatic, from the period)")
      ->capture_default_str();
  cmd->add_option("--max-neighbour-jump", o.max_neighbour_jump_periods,
                  "neighbours further apart than this fraction of the phase period are both rejected (0: off)")
      ->capture_default_str();
  cmd->callback([&ctx, args] {
    ctx.action = [&ctx, args] {
      std::string why;
      if (!args->options.IsValid(&why)) throw Error(ErrorKind::usage, "decode thresholds", why);
      const auto projector = parse_size(args->projector, "--projector");
      const structured_light::ScanFrames scan = structured_light::read_scan_frames(args->patterns, projector);
      structured_light::Decoded decoded;
      try {
        decoded = structured_light::decode(scan.sequence, scan.images, args->options);
      } catch (const Error& e) {
        throw Error(e.kind(), args->patterns, e.problem());  // name the folder, not "frames"
      }
      write_decoded(decoded, args->out);
      const auto& s = decoded.summary;
      ctx.report(
          {{"patterns", args->patterns},
           {"out", args->out},
           {"camera", {{"width", s.camera_width}, {"height", s.camera_height}}},
           {"projector", {{"width", s.projector_width}, {"height", s.projector_height}}},
           {"frames", scan.sequence.size()},
           {"decoded_pixels", s.decoded},
           {"shadowed_pixels", s.shadowed},
           {"uncertain_pixels", s.uncertain},
           {"out_of_range_pixels", s.out_of_range},
           {"phase_rejected_pixels", s.phase_rejected},
           {"inconsistent_pixels", s.inconsistent},
           {"seconds", s.seconds}},
          [&](std::ostream& out) { out << args->patterns << ": " << s.FullReport() << "wrote " << args->out << "\n"; });
      return 0;
    };
  });
}

}  // namespace facecap::app
