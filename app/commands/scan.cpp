// facecap scan --rangefinder URI --rig RIG.yaml --out DIR: one range scan. DIR receives the raw
// frames as a raw scan folder (sequence.json + frames/, so replay://DIR scans it again), then
// depth.tiff and points.ply. The scanner itself (profile and pipeline) is structured_light's
// (scanner.h); this file reads flags into its profile and reports.
#include <memory>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/structured_light/dlpc350.h"
#include "facecap/structured_light/exposure_control.h"
#include "facecap/structured_light/replay.h"
#include "facecap/structured_light/scanner.h"

namespace facecap::app {
namespace {
namespace sl = structured_light;

struct ScanArgs {
  std::string rangefinder, rig, out, method = "auto", sync = "software", camera, projector;
  int timeout_ms = 3000, settle_ms = 0;
  sl::ScannerProfile profile;  // the library's tuned defaults; flags override them
  std::string exposure = "fixed";
  double start_exposure_us = 0;  // 0: the camera's own
  sl::ExposureControlOptions exposure_control;
};

void add_exposure_options(CLI::App* cmd, ScanArgs& a) {
  sl::ExposureControlOptions& e = a.exposure_control;
  cmd->add_option("--exposure", a.exposure,
                  "range camera exposure: fixed (as the camera is set) or auto (set from white frames before the "
                  "sequence so that the face's bright end sits at --exposure-target of full scale; software sync, live devices)")
      ->check(CLI::IsMember({"fixed", "auto"}))
      ->capture_default_str();
  cmd->add_option("--exposure-target", e.target_level, "auto exposure: the lit pixels' 99th percentile, share of full scale")
      ->capture_default_str();
  cmd->add_option("--exposure-start-us", a.start_exposure_us, "auto exposure: where to start (default: the camera's own)");
  cmd->add_option("--exposure-max-us", e.max_exposure_us,
                  "auto exposure: the longest exposure (the device's limit, or how long the subject holds still)")
      ->capture_default_str();
}

void add_device_options(CLI::App* cmd, ScanArgs& a) {
  cmd->add_option("--rangefinder", a.rangefinder, "range finder URI, e.g. replay://DIR or sim://rig (software sync)");
  cmd->add_option("--sync", a.sync,
                  "software (show, settle, trigger the camera) or hardware (the projector's trigger output drives "
                  "the camera's trigger input; needs --camera and --projector)")
      ->check(CLI::IsMember({"software", "hardware"}))
      ->capture_default_str();
  cmd->add_option("--camera", a.camera, "hardware sync: the range camera's URI, in hardware-trigger mode");
  cmd->add_option("--projector", a.projector, "hardware sync: the pattern-sequence projector, dlpc350://[SERIAL]");
  cmd->add_option("--rig", a.rig, "rig file with range_camera and range_projector")->required();
  cmd->add_option("--out", a.out, "folder for the scan")->required();
}

void add_sequence_options(CLI::App* cmd, ScanArgs& a) {
  sl::ScannerProfile& p = a.profile;
  cmd->add_option("--phase-steps", p.phase_steps, "phase-shift steps (0 for Gray code only; live devices)")
      ->capture_default_str();
  cmd->add_option("--phase-period", p.phase_period, "phase period in projector pixels (divides the width)")
      ->capture_default_str();
  cmd->add_flag("!--no-phase-rows", p.phase_rows, "phase along columns only (live devices; rows get phase where the period divides the height)");
  cmd->add_option("--settle-ms", a.settle_ms, "extra wait after each pattern, on top of the projector's own")
      ->capture_default_str();
  cmd->add_option("--timeout-ms", a.timeout_ms, "longest wait for one frame")->capture_default_str();
}

void add_tuning_options(CLI::App* cmd, ScanArgs& a) {
  sl::ScannerProfile& p = a.profile;
  cmd->add_option("--method", a.method, "triangulation: auto, ray-plane (columns) or ray-ray (columns and rows)")
      ->check(CLI::IsMember({"auto", "ray-plane", "ray-ray"}))
      ->capture_default_str();
  cmd->add_option("--max-row-disagreement", p.triangulation.max_row_disagreement_px,
                  "projector px by which the decoded row may miss the column's reprojection")
      ->capture_default_str();
  cmd->add_option("--min-white-black", p.decode.min_white_black, "decoding: white minus black below this is shadow")
      ->capture_default_str();
  cmd->add_option("--min-direct", p.decode.min_direct, "decoding: Moreno-Taubin minimum direct light")
      ->capture_default_str();
  cmd->add_option("--min-bit-contrast", p.decode.min_bit_contrast,
                  "decoding: pattern minus inverse below this leaves a bit uncertain")
      ->capture_default_str();
  cmd->add_option("--direct-planes", p.decode.direct_light_planes,
                  "decoding: finest Gray planes per direction that estimate direct and global light")
      ->capture_default_str();
  cmd->add_option("--max-neighbour-jump", p.decode.max_neighbour_jump_periods,
                  "decoding: neighbours further apart than this fraction of the phase period are both rejected (0: off)")
      ->capture_default_str();
  cmd->add_option("--max-fringe-span", p.max_fringe_span_periods,
                  "triangulation: reject points where one camera px spans more than this fraction of the phase period (0: off)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--min-support", p.triangulation.min_support_fraction,
                  "triangulation: fraction of the 7x7 neighbourhood that must be surface within --support-depth-gap per px (0: off)")
      ->capture_default_str();
  cmd->add_option("--support-depth-gap", p.triangulation.max_support_depth_gap_m,
                  "triangulation: metres per camera px of separation within which a neighbour supports a point")
      ->capture_default_str();
}

// The flags' checks, each error naming the flags concerned; returns the acquisition options.
sl::AcquisitionOptions validated(ScanArgs& a) {
  std::string why;
  if (!a.profile.decode.IsValid(&why)) throw Error(ErrorKind::usage, "decoding thresholds", why);
  a.profile.triangulation.method = a.method == "ray-plane" ? sl::TriangulationMethod::ray_plane
                                   : a.method == "ray-ray" ? sl::TriangulationMethod::ray_ray
                                                           : sl::TriangulationMethod::automatic;
  if (!a.profile.triangulation.IsValid(&why))
    throw Error(ErrorKind::usage, "--max-row-disagreement / --min-support", why);
  sl::AcquisitionOptions acq;
  acq.frame_timeout = std::chrono::milliseconds(a.timeout_ms);
  acq.extra_settle = std::chrono::milliseconds(a.settle_ms);
  if (!acq.IsValid(&why)) throw Error(ErrorKind::usage, "--timeout-ms / --settle-ms", why);
  if (a.start_exposure_us > 0) a.exposure_control.start_exposure_us = a.start_exposure_us;
  if (!a.exposure_control.IsValid(&why))
    throw Error(ErrorKind::usage, "--exposure-target / --exposure-start-us / --exposure-max-us", why);
  const bool hardware = a.sync == "hardware";
  if (hardware && (a.camera.empty() || a.projector.empty() || !a.rangefinder.empty()))
    throw Error(ErrorKind::usage, "--sync hardware", "needs --camera and --projector, and no --rangefinder");
  if (!hardware && (a.rangefinder.empty() || !a.camera.empty() || !a.projector.empty()))
    throw Error(ErrorKind::usage, "--rangefinder", "is required (--camera and --projector go with --sync hardware)");
  if (hardware && a.exposure == "auto") throw Error(ErrorKind::usage, "--exposure auto", "needs --sync software");
  return acq;
}

// The live sequence's errors name the flags that chose it.
template <typename Acquire>
sl::ScanFrames with_phase_flags(Acquire&& acquire) {
  try {
    return acquire();
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::usage && e.subject() == "phase steps / period")
      throw Error(ErrorKind::usage, "--phase-steps / --phase-period", e.problem());
    throw;
  }
}

sl::ScanFrames acquire_hardware(const ScanArgs& a, const sl::AcquisitionOptions& acq) {
  const devices::DeviceUri puri = devices::parse_device_uri(a.projector);
  if (puri.backend != "dlpc350")
    throw Error(ErrorKind::usage, "--projector", "hardware sync needs a pattern-sequence projector, dlpc350://[SERIAL]");
  auto camera = devices::open_camera(a.camera);
  sl::dlpc350::SequenceProjector projector(puri.id);
  return with_phase_flags([&] { return sl::acquire_scan_triggered(*camera, projector, a.profile, acq); });
}

// A replay of a raw scan folder plays its recorded sequence; a live range finder the profile's.
sl::ScanFrames acquire_software(const ScanArgs& a, const sl::AcquisitionOptions& acq, bool* rescanning_in_place) {
  if (a.exposure == "auto" && devices::parse_device_uri(a.rangefinder).backend == "replay")
    throw Error(ErrorKind::usage, "--exposure auto", "a replay's frames are recorded: there is no exposure to set");
  auto devices = sl::open_scan_range_finder(a.rangefinder);
  if (!devices.camera || !devices.projector)
    throw Error(ErrorKind::device_not_found, a.rangefinder, "is not a camera + projector range finder");
  const devices::DeviceUri uri = devices::parse_device_uri(a.rangefinder);
  const bool replay = uri.backend == "replay" && sl::is_scan_folder(uri.id);
  std::error_code ec;
  *rescanning_in_place = uri.backend == "replay" && std::filesystem::equivalent(a.out, uri.id, ec);
  if (replay) {
    const std::filesystem::path recorded_file = std::filesystem::path(uri.id) / "sequence.json";
    sl::ScanFrames frames = sl::acquire_sequence(*devices.camera, *devices.projector, sl::read_sequence(recorded_file), acq);
    frames.exposure = sl::read_sequence_exposure(recorded_file);  // the recording's, kept in the copy
    return frames;
  }
  std::optional<sl::SequenceExposure> exposure;
  if (a.exposure == "auto") exposure = sl::control_exposure(*devices.camera, *devices.projector, a.exposure_control, acq);
  sl::ScanFrames frames =
      with_phase_flags([&] { return sl::acquire_scan(*devices.camera, *devices.projector, a.profile, acq); });
  frames.exposure = exposure;
  return frames;
}

void report_scan(const Context& ctx, const ScanArgs& a, const std::string& source, const sl::ScanFrames& frames,
                 const sl::ProcessedScan& processed, long points) {
  const auto& ds = processed.decode;
  const auto& ts = processed.range.summary;
  nlohmann::json report = {{"rangefinder", source},
              {"sync", a.sync},
              {"out", a.out},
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
              {"method", ts.method == sl::TriangulationMethod::ray_ray ? "ray-ray" : "ray-plane"}};
  if (frames.exposure)
    report["exposure"] = {{"exposure_us", frames.exposure->exposure_us},
                          {"bright_level", frames.exposure->bright_level},
                          {"white_frames", frames.exposure->white_frames},
                          {"at_limit", frames.exposure->at_limit}};
  ctx.report(report,
             [&](std::ostream& o) {
               if (frames.exposure)
                 o << "exposure " << frames.exposure->exposure_us << " us (bright end at "
                   << 100 * frames.exposure->bright_level << " % of full scale after " << frames.exposure->white_frames
                   << " white frames" << (frames.exposure->at_limit ? ", at its limit" : "") << ")\n";
               o << source << ": " << ds.FullReport() << ts.FullReport() << "wrote " << a.out
                 << " (depth.tiff, points.ply with " << points << " points, raw frames)\n";
             });
}

int run_scan(const Context& ctx, ScanArgs& a) {
  const sl::AcquisitionOptions acq = validated(a);
  const Rig rig = read_rig_file(a.rig);
  const sl::RangeGeometry geometry = sl::RangeGeometry::from_rig(rig);
  const bool hardware = a.sync == "hardware";
  const std::string source = hardware ? a.camera : a.rangefinder;
  bool rescanning_in_place = false;
  const sl::ScanFrames frames = hardware ? acquire_hardware(a, acq) : acquire_software(a, acq, &rescanning_in_place);
  const std::filesystem::path out(a.out);
  ensure_directory(out);
  if (!rescanning_in_place)
    sl::write_scan_frames(out, frames.sequence, frames.images, frames.exposure);  // first: kept even if decoding fails
  const sl::ProcessedScan processed = sl::process_scan(frames, geometry, a.profile, source);
  sl::write_depth(processed.range, out / "depth.tiff");
  const long points = sl::write_ply(processed.range, out / "points.ply");
  report_scan(ctx, a, source, frames, processed, points);
  return 0;
}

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
  add_device_options(cmd, *a);
  add_sequence_options(cmd, *a);
  add_tuning_options(cmd, *a);
  add_exposure_options(cmd, *a);
  cmd->callback([&ctx, a] { ctx.action = [&ctx, a] { return run_scan(ctx, *a); }; });
}

}  // namespace facecap::app
