#include "facecap/structured_light/scanner.h"

#include "facecap/core/error.h"

namespace facecap::structured_light {
namespace {

SequenceOptions sequence_options(const ScannerProfile& p, int width, int height) {
  SequenceOptions so;
  so.width = width;
  so.height = height;
  so.phase_steps = p.phase_steps;
  so.phase_period = p.phase_period;
  so.phase_rows = p.phase_steps > 0 && p.phase_rows && p.phase_period > 0 && height % p.phase_period == 0;
  return so;
}

}  // namespace

bool ScannerProfile::IsValid(std::string* error) const {
  std::string why;
  auto fail = [&](const std::string& what) {
    if (error) *error = what + ": " + why;
    return false;
  };
  if (!decode.IsValid(&why)) return fail("decoding");
  if (!triangulation.IsValid(&why)) return fail("triangulation");
  if (!(max_fringe_span_periods >= 0)) {
    why = "must be 0 or more, not " + std::to_string(max_fringe_span_periods);
    return fail("max_fringe_span_periods");
  }
  if (phase_steps != 0 && (phase_steps < 3 || phase_period < 1)) {
    why = "phase needs 3 or more steps and a period of 1 px or more (0 steps: Gray code only)";
    return fail("phase");
  }
  return true;
}

PatternSequence ScannerProfile::sequence_for(int projector_width, int projector_height) const {
  const SequenceOptions so = sequence_options(*this, projector_width, projector_height);
  if (std::string why; !so.IsValid(&why)) throw Error(ErrorKind::usage, "phase steps / period", why);
  return make_sequence(so);
}

ProcessedScan process_scan(const ScanFrames& frames, const RangeGeometry& geometry, const ScannerProfile& profile,
                           const std::string& source) {
  ProcessedScan out;
  Decoded decoded;
  try {
    decoded = decode(frames.sequence, frames.images, profile.decode);
  } catch (const Error& e) {
    throw Error(e.kind(), source, e.problem());
  }
  out.decode = decoded.summary;
  // The fringe-compression limit is a fraction of the phase period, which only the sequence knows.
  TriangulationOptions triangulation = profile.triangulation;
  triangulation.max_column_span_px = profile.max_fringe_span_periods * frames.sequence.phase_column_period();
  triangulation.max_row_span_px = profile.max_fringe_span_periods * frames.sequence.phase_row_period();
  out.range = triangulate(decoded, geometry, triangulation);
  return out;
}

ProcessedScan process_scan(const ScanFrames& frames, const Rig& rig, const ScannerProfile& profile,
                           const std::string& source) {
  return process_scan(frames, RangeGeometry::from_rig(rig), profile, source);
}

ScanFrames acquire_scan(devices::Camera& camera, devices::Projector& projector, const ScannerProfile& profile,
                        const AcquisitionOptions& acquisition) {
  const PatternSequence sequence = profile.sequence_for(projector.info().width, projector.info().height);
  return acquire_sequence(camera, projector, sequence, acquisition);
}

ScanFrames acquire_scan_triggered(devices::Camera& camera, TriggeringProjector& projector, const ScannerProfile& profile,
                                  const AcquisitionOptions& acquisition) {
  const PatternSequence sequence = profile.sequence_for(projector.size().width, projector.size().height);
  return acquire_sequence_triggered(camera, projector, sequence, acquisition);
}

Scan scan(devices::Camera& camera, devices::Projector& projector, const RangeGeometry& geometry,
          const ScannerProfile& profile, const AcquisitionOptions& acquisition) {
  Scan out;
  out.frames = acquire_scan(camera, projector, profile, acquisition);
  out.processed = process_scan(out.frames, geometry, profile, camera.info().uri);
  return out;
}

}  // namespace facecap::structured_light
