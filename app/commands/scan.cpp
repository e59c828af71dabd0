// facecap scan --rangefinder URI --rig RIG.yaml --out DIR: one range scan. DIR receives the raw
// frames as a raw scan folder (sequence.json + frames/, so replay://DIR scans it again), then
// depth.tiff and points.ply.
#include <memory>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/dlpc350.h"
#include "facecap/structured_light/replay.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::app {
namespace {

struct ScanArgs {
  std::string rangefinder, rig, out, method = "auto", sync = "software", camera, projector;
  // The range finder's own phase choice: 8 steps cancel the projector gamma's harmonics up to the
  // 6th (4 steps leave the 3rd, ~0.1 projector px of ripple at gamma 2.2); a 16-px period stays
  // sharp through camera and projector blur, and its Gray code needs to be right only to 4 px.
  int phase_steps = 8, phase_period = 16;
  bool phase_rows = true;
  int timeout_ms = 3000, settle_ms = 0;
  structured_light::DecodeOptions decode;
  structured_light::TriangulationOptions triangulation;
  // A camera pixel spanning more than a quarter of the phase period sees the fringe washed out
  // (triangulate.h); on the virtual face (surface-bound skin spread) it takes the depth RMS from
  // 0.169 to 0.120 mm for 0.2 % of coverage.
  double max_fringe_span_periods = 0.25;
  // triangulate.h; on the virtual face, with the fringe test, 0.120 -> 0.102 mm for 0.7 % of coverage.
  ScanArgs() { triangulation.min_support_fraction = 0.5; }
};

}  // namespace

void add_scan_command(CLI::App& root, Context& ctx) {
  auto a = std::make_shared<ScanArgs>();
  CLI::App* cmd = root.add_subcommand("scan", "one range scan: depth.tiff, points.ply and the raw frames");
  cmd->footer(
      "Writes DIR/sequence.json and DIR/frames/NNN.png (the raw scan folder: replay://DIR scans it again),\n"
      "DIR/depth.tiff (z in the range camera's frame, metres, 32-bit float, NaN where none) and\n"
      "DIR/points.ply (rig frame, binary PLY: x y z intensity nx ny nz normal_x normal_y normal_z).\n"
      "The rig file must hold range_camera and range_projector. A replay uses its recorded sequence;\n"
      "a live range finder gets Gray code for columns and rows, white, black and --phase-steps steps.");
  cmd->add_option("--rangefinder", a->rangefinder, "range finder URI, e.g. replay://DIR or sim://rig (software sync)");
  cmd->add_option("--sync", a->sync,
                  "software (show, settle, trigger the camera) or hardware (the projector's trigger output drives "
                  "the camera's trigger input; needs --camera and --projector)")
      ->check(CLI::IsMember({"software", "hardware"}))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "hardware sync: the range camera's URI, in hardware-trigger mode");
  cmd->add_option("--projector", a->projector, "hardware sync: the pattern-sequence projector, dlpc350://[SERIAL]");
  cmd->add_option("--rig", a->rig, "rig file with range_camera and range_projector")->required();
  cmd->add_option("--out", a->out, "folder for the scan")->required();
  cmd->add_option("--phase-steps", a->phase_steps, "phase-shift steps (0 for Gray code only; live devices)")
      ->capture_default_str();
  cmd->add_option("--phase-period", a->phase_period, "phase period in projector pixels (divides the width)")
      ->capture_default_str();
  cmd->add_flag("!--no-phase-rows", a->phase_rows, "phase along columns only (live devices; rows get phase where the period divides the height)");
  cmd->add_option("--settle-ms", a->settle_ms, "extra wait after each pattern, on top of the projector's own")
      ->capture_default_str();
  cmd->add_option("--timeout-ms", a->timeout_ms, "longest wait for one frame")->capture_default_str();
  cmd->add_option("--method", a->method, "triangulation: auto, ray-plane (columns) or ray-ray (columns and rows)")
      ->check(CLI::IsMember({"auto", "ray-plane", "ray-ray"}))
      ->capture_default_str();
  cmd->add_option("--max-row-disagreement", a->triangulation.max_row_disagreement_px,
                  "projector px by which the decoded row may miss the column's reprojection")
      ->capture_default_str();
  cmd->add_option("--min-white-black", a->decode.min_white_black, "decoding: white minus black below this is shadow")
      ->capture_default_str();
  cmd->add_option("--min-direct", a->decode.min_direct, "decoding: Moreno-Taubin minimum direct light")
      ->capture_default_str();
  cmd->add_option("--min-bit-contrast", a->decode.min_bit_contrast,
                  "decoding: pattern minus inverse below this leaves a bit uncertain")
      ->capture_default_str();
  cmd->add_option("--direct-planes", a->decode.direct_light_planes,
                  "decoding: finest Gray planes per direction that estimate direct and global light")
      ->capture_default_str();
  cmd->add_option("--max-neighbour-jump", a->decode.max_neighbour_jump_periods,
                  "decoding: neighbours further apart than this fraction of the phase period are both rejected (0: off)")
      ->capture_default_str();
  cmd->add_option("--max-fringe-span", a->max_fringe_span_periods,
                  "triangulation: reject points where one camera px spans more than this fraction of the phase period (0: off)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--min-support", a->triangulation.min_support_fraction,
                  "triangulation: fraction of the 7x7 neighbourhood that must be surface within --support-depth-gap per px (0: off)")
      ->capture_default_str();
  cmd->add_option("--support-depth-gap", a->triangulation.max_support_depth_gap_m,
                  "triangulation: metres per camera px of separation within which a neighbour supports a point")
      ->capture_default_str();
  cmd->callback([&ctx, a] {
    ctx.action = [&ctx, a] {
      namespace sl = structured_light;
      std::string why;
      if (!a->decode.IsValid(&why)) throw Error(ErrorKind::usage, "decoding thresholds", why);
      a->triangulation.method = a->method == "ray-plane" ? sl::TriangulationMethod::ray_plane
                                : a->method == "ray-ray" ? sl::TriangulationMethod::ray_ray
                                                         : sl::TriangulationMethod::automatic;
      if (!a->triangulation.IsValid(&why)) throw Error(ErrorKind::usage, "--max-row-disagreement / --min-support", why);
      sl::AcquisitionOptions acq;
      acq.frame_timeout = std::chrono::milliseconds(a->timeout_ms);
      acq.extra_settle = std::chrono::milliseconds(a->settle_ms);
      if (!acq.IsValid(&why)) throw Error(ErrorKind::usage, "--timeout-ms / --settle-ms", why);

      const bool hardware = a->sync == "hardware";
      if (hardware && (a->camera.empty() || a->projector.empty() || !a->rangefinder.empty()))
        throw Error(ErrorKind::usage, "--sync hardware", "needs --camera and --projector, and no --rangefinder");
      if (!hardware && (a->rangefinder.empty() || !a->camera.empty() || !a->projector.empty()))
        throw Error(ErrorKind::usage, "--rangefinder", "is required (--camera and --projector go with --sync hardware)");
      const Rig rig = read_rig_file(a->rig);
      const sl::RangeGeometry geometry = sl::RangeGeometry::from_rig(rig);
      auto live_sequence = [&](int width, int height) {
        sl::SequenceOptions so;
        so.width = width;
        so.height = height;
        so.phase_steps = a->phase_steps;
        so.phase_period = a->phase_period;
        // Rows get phase too where the period divides the height (not on the DLPC350's 1140 rows).
        so.phase_rows = a->phase_steps > 0 && a->phase_rows && a->phase_period > 0 && height % a->phase_period == 0;
        if (!so.IsValid(&why)) throw Error(ErrorKind::usage, "--phase-steps / --phase-period", why);
        return sl::make_sequence(so);
      };
      const std::string source = hardware ? a->camera : a->rangefinder;
      sl::ScanFrames frames;
      bool rescanning_in_place = false;
      if (hardware) {
        const devices::DeviceUri puri = devices::parse_device_uri(a->projector);
        if (puri.backend != "dlpc350")
          throw Error(ErrorKind::usage, "--projector", "hardware sync needs a pattern-sequence projector, dlpc350://[SERIAL]");
        auto camera = devices::open_camera(a->camera);
        sl::dlpc350::SequenceProjector projector(puri.id);
        const sl::PatternSequence sequence = live_sequence(projector.size().width, projector.size().height);
        frames = sl::acquire_sequence_triggered(*camera, projector, sequence, acq);
      } else {
        auto devices = sl::open_scan_range_finder(a->rangefinder);
        if (!devices.camera || !devices.projector)
          throw Error(ErrorKind::device_not_found, a->rangefinder, "is not a camera + projector range finder");
        const devices::DeviceUri uri = devices::parse_device_uri(a->rangefinder);
        sl::PatternSequence sequence;
        if (uri.backend == "replay" && sl::is_scan_folder(uri.id)) {
          sequence = sl::read_sequence(std::filesystem::path(uri.id) / "sequence.json");
        } else {
          sequence = live_sequence(devices.projector->info().width, devices.projector->info().height);
        }
        frames = sl::acquire_sequence(*devices.camera, *devices.projector, sequence, acq);
        std::error_code ec;
        rescanning_in_place = uri.backend == "replay" && std::filesystem::equivalent(a->out, uri.id, ec);
      }
      const std::filesystem::path out(a->out);
      ensure_directory(out);
      if (!rescanning_in_place)
        sl::write_scan_frames(out, frames.sequence, frames.images);  // first: kept even if decoding fails
      sl::Decoded decoded;
      try {
        decoded = sl::decode(frames.sequence, frames.images, a->decode);
      } catch (const Error& e) {
        throw Error(e.kind(), source, e.problem());
      }
      // The fringe-compression limit is a fraction of the phase period, which only the sequence knows.
      a->triangulation.max_column_span_px = a->max_fringe_span_periods * frames.sequence.phase_column_period();
      a->triangulation.max_row_span_px = a->max_fringe_span_periods * frames.sequence.phase_row_period();
      const sl::RangeScan scan = sl::triangulate(decoded, geometry, a->triangulation);
      sl::write_depth(scan, out / "depth.tiff");
      const long points = sl::write_ply(scan, out / "points.ply");
      const auto& ds = decoded.summary;
      const auto& ts = scan.summary;
      ctx.report({{"rangefinder", source},
                  {"sync", a->sync},
                  {"out", a->out},
                  {"frames", frames.sequence.size()},
                  {"decoded_pixels", ds.decoded},
                  {"shadowed_pixels", ds.shadowed},
                  {"uncertain_pixels", ds.uncertain},
                  {"phase_rejected_pixels", ds.phase_rejected},
                  {"inconsistent_pixels", ds.inconsistent},
                  {"triangulated_points", ts.triangulated},
                  {"ply_points", points},
                  {"rejected_disagreement", ts.rejected_disagreement},
                  {"rejected_fringe_span", ts.rejected_fringe_span},
                  {"rejected_unsupported", ts.rejected_unsupported},
                  {"rms_row_disagreement_px", ts.rms_row_disagreement_px},
                  {"method", ts.method == sl::TriangulationMethod::ray_ray ? "ray-ray" : "ray-plane"}},
                 [&](std::ostream& o) {
                   o << source << ": " << ds.FullReport() << ts.FullReport() << "wrote " << a->out
                     << " (depth.tiff, points.ply with " << points << " points, raw frames)\n";
                 });
      return 0;
    };
  });
}

}  // namespace facecap::app
