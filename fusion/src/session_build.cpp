#include "facecap/fusion/session_build.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <optional>

#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/parallel_tasks.h"
#include "facecap/core/progress.h"
#include "facecap/fusion/build_pictures.h"
#include "facecap/fusion/build_rig.h"
#include "facecap/fusion/build_stage_dir.h"
#include "facecap/fusion/build_stage_inputs.h"
#include "facecap/fusion/face_box.h"
#include "facecap/fusion/model_assembly.h"
#include "facecap/fusion/take_stage_result.h"
#include "facecap/session/session_layout.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
const std::string kNeutralName(blend::kNeutral);

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// How long a stage took, kept beside its record (timing.json) and out of it: the record's bytes
// depend only on the stage's inputs.
json timing_json(Clock::time_point start) { return {{"seconds", seconds_since(start)}}; }

double recorded_seconds(const fs::path& timing_file) {
  try {
    return json::parse(read_file(timing_file, 1u << 16)).at("seconds").get<double>();
  } catch (const std::exception&) {
    return 0;  // a result copied without its timing: the report shows 0
  }
}

// Runs `work` with its errors naming the take.
template <typename Work>
auto naming_take(const std::string& take, Work&& work) {
  try {
    return work();
  } catch (const Error& e) {
    const std::string name = "take " + take;
    if (std::string(e.what()).find(name) != std::string::npos) throw;
    throw Error(e.kind(), name, e.what());
  }
}

// Runs a stage's work, removing its old result when it fails: a later stage must not take it for
// current.
template <typename Work>
void replacing_result(const std::string& take, const fs::path& stage_dir, Work&& work) {
  try {
    naming_take(take, work);
  } catch (...) {
    remove_stage_dir(stage_dir);
    throw;
  }
}

void write_with_timing(const fs::path& dir, const json& record, std::vector<StageFile> files, Clock::time_point start) {
  files.emplace_back("timing.json", timing_json(start).dump() + "\n");
  write_stage_dir(dir, record, files);
}

// A stage's record, which the caller has checked is current.
json whole_record(const fs::path& dir) {
  std::optional<json> record = read_whole_record(dir / "stage.json", dir);
  if (!record) throw Error(ErrorKind::inconsistent, dir.string(), "the stage result changed while the build read it");
  return *record;
}

// The files the assembly writes into MODEL_DIR (every visible file there; stages/ is a folder).
std::vector<std::string> model_files(const fs::path& model_dir) {
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(model_dir))
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The stages of one session's build into one model folder.
class StageRunner {
 public:
  StageRunner(const fs::path& session_dir, const fs::path& model_dir, const BuildOptions& options)
      : options_(check(options)), model_dir_(model_dir), session_(session::read_session(session_dir)),
        graph_(build_stage_graph(session_)) {}

  const BuildStageGraph& graph() const { return graph_; }

  StageRun neutral() {
    const fs::path dir = neutral_stage_dir(model_dir_);
    const json inputs = naming_take(kNeutralName, [&] { return neutral_stage_inputs(session_, options_); });
    if (current_record(dir / "stage.json", dir, inputs)) return {"neutral", "", StageState::up_to_date};
    replacing_result(kNeutralName, dir, [&] { build_neutral(dir, inputs); });
    return {"neutral", "", StageState::built};
  }

  // A take's inputs: they name the neutral's result, which must be current.
  json take_inputs(const std::string& take) {
    const std::string neutral = current_neutral_sha();
    return naming_take(take, [&] { return take_stage_inputs(session_, take, options_, neutral); });
  }

  bool take_is_current(const std::string& take, const json& inputs) const {
    const fs::path dir = take_stage_dir(model_dir_, take);
    return current_record(dir / "stage.json", dir, inputs).has_value();
  }

  StageRun take(const std::string& take, const json& inputs) {
    if (take_is_current(take, inputs)) return {"take", take, StageState::up_to_date};
    const fs::path dir = take_stage_dir(model_dir_, take);
    replacing_result(take, dir, [&] { build_take(take, dir, inputs); });
    return {"take", take, StageState::built};
  }

  // Reads the neutral's result once; the takes side by side then share it read-only.
  void prepare_takes() {
    std::call_once(neutral_loaded_, [&] {
      const fs::path dir = neutral_stage_dir(model_dir_);
      naming_take(kNeutralName, [&] {
        const json record = whole_record(dir);
        rig_ = parse_rig(read_file(dir / "rig.yaml"), (dir / "rig.yaml").string());
        neutral_.emplace(neutral_for_takes(context(), read_take_result(dir, record, wireframe_)));
      });
    });
  }

  StageRun assemble() {
    const json inputs = assemble_stage_inputs(session_, graph_, options_, stage_record_sums());
    if (current_record(assemble_record_path(model_dir_), model_dir_, inputs)) return {"assemble", "", StageState::up_to_date};
    write_model(inputs);
    return {"assemble", "", StageState::built};
  }

 private:
  static const BuildOptions& check(const BuildOptions& options) {
    if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "build options", why);
    return options;
  }

  const TextureBaker& baker() {
    std::call_once(baker_made_, [&] { baker_.emplace(wireframe_, options_.texture); });
    return *baker_;
  }
  TakeStageContext context() { return {session_, *rig_, options_, wireframe_, baker()}; }

  // The rig every stage uses is the text the neutral's stage keeps (rig.yaml), read back even by
  // that stage, so all stages compute with the same numbers.
  void build_neutral(const fs::path& dir, const json& inputs) {
    const auto start = Clock::now();
    const BuildRig solved = rig_for_build(session_, options_.rig_file);
    const std::string rig_text = format_rig(solved.rig);
    rig_ = parse_rig(rig_text, "the build's rig");
    const TakeStageResult neutral = build_neutral_take(context());
    json result = take_result_json(neutral);
    result["rig"] = {{"source", solved.source}, {"path", solved.path}, {"sha256", solved.sha256},
                     {"calibration_rms_px", solved.calibration_rms_px}};
    std::vector<StageFile> files = take_result_files(neutral, bgr8(read_image(session_.photo_path(kNeutralName))),
                                                     rig_->require("photo").model);
    files.emplace_back("rig.yaml", rig_text);
    write_with_timing(dir, stage_record("neutral", inputs, result, files), files, start);
  }

  void build_take(const std::string& take, const fs::path& dir, const json& inputs) {
    const auto start = Clock::now();
    prepare_takes();
    const TakeStageResult built = build_other_take(context(), take, *neutral_);
    const std::vector<StageFile> files =
        take_result_files(built, bgr8(read_image(session_.photo_path(take))), rig_->require("photo").model);
    write_with_timing(dir, stage_record("take", inputs, take_result_json(built), files), files, start);
  }

  std::string current_neutral_sha() {
    const fs::path dir = neutral_stage_dir(model_dir_);
    if (!current_record(dir / "stage.json", dir, neutral_stage_inputs(session_, options_)))
      throw Error(ErrorKind::inconsistent, "take neutral",
                  "its stage result is missing or stale: run `facecap build --stage neutral` first");
    return file_sha256(dir / "stage.json");
  }

  // Every stage's record, each checked current; the takes whose results are not are named together.
  json stage_record_sums() {
    json takes = json::object();
    std::string stale;
    const std::string neutral = current_neutral_sha();
    for (const std::string& take : graph_.takes) {
      const json inputs = take_inputs(take);
      if (take_is_current(take, inputs)) takes[take] = file_sha256(take_stage_dir(model_dir_, take) / "stage.json");
      else stale += (stale.empty() ? "take " : ", take ") + take;
    }
    if (!stale.empty())
      throw Error(ErrorKind::inconsistent, stale,
                  "stage result missing or stale (failed, or its inputs changed): run `facecap build --stage take` for it");
    return {{"neutral", neutral}, {"takes", takes}};
  }

  std::vector<TakeStageResult> read_results() {
    std::vector<TakeStageResult> out;
    for (const std::string& take : graph_.faces()) {
      const fs::path dir = take == kNeutralName ? neutral_stage_dir(model_dir_) : take_stage_dir(model_dir_, take);
      out.push_back(read_take_result(dir, whole_record(dir), wireframe_));
    }
    return out;
  }

  BuildReport report_start(const json& neutral_record) {
    BuildReport r;
    r.session = session_.dir.string();
    r.subject = session_.manifest.subject;
    r.session_manifest_sha256 = file_sha256(session_.dir / session::kManifestFile);
    r.facecap_version = options_.facecap_version;
    r.options = options_.to_json();
    const json& rig = neutral_record.at("result").at("rig");
    r.rig_source = rig.at("source");
    r.rig_path = rig.at("path");
    r.rig_sha256 = rig.at("sha256");
    r.rig_calibration_rms_px = rig.at("calibration_rms_px");
    for (const SkippedTake& s : graph_.skipped) r.skipped_takes.push_back(s.take);
    r.stage_seconds.emplace_back("neutral", recorded_seconds(neutral_stage_dir(model_dir_) / "timing.json"));
    for (const std::string& take : graph_.takes)
      r.stage_seconds.emplace_back("take " + take, recorded_seconds(take_stage_dir(model_dir_, take) / "timing.json"));
    return r;
  }

  // The model's files are each written atomically with model.json (the manifest) among the last;
  // assemble.json, written after them all, is what says the model is whole and current.
  void write_model(const json& inputs) {
    const auto start = Clock::now();
    const fs::path neutral_dir = neutral_stage_dir(model_dir_);
    const json neutral_record = whole_record(neutral_dir);
    const Rig rig = parse_rig(read_file(neutral_dir / "rig.yaml"), (neutral_dir / "rig.yaml").string());
    AssemblyInputs in{options_, wireframe_, baker(), rig, bgr8(read_image(session_.photo_path(kNeutralName))),
                      read_results(), report_start(neutral_record)};
    AssembledModel assembled = assemble_model(std::move(in), session_.manifest.subject);
    BuildReport& report = assembled.report;
    report.stage_seconds.emplace_back("assemble", seconds_since(start));
    for (const auto& [stage, s] : report.stage_seconds) report.seconds += s;
    ensure_directory(model_dir_);
    write_file_atomic(model_dir_ / "rig.yaml", read_file(neutral_dir / "rig.yaml"));
    write_file_atomic(model_dir_ / "build.json", report.to_json().dump(1) + "\n");
    blend::write_model_dir(assembled.model, model_dir_);
    const json record = {{"format", "facecap-build-stage"}, {"version", 1}, {"stage", "assemble"}, {"inputs", inputs},
                         {"files", file_checksums(model_dir_, model_files(model_dir_))}};
    write_file_atomic(assemble_record_path(model_dir_), record.dump(1) + "\n");
  }

  const BuildOptions& options_;
  fs::path model_dir_;
  session::Session session_;
  BuildStageGraph graph_;
  StandardWireframe wireframe_ = load_standard_wireframe();
  std::once_flag baker_made_, neutral_loaded_;
  std::optional<TextureBaker> baker_;
  std::optional<Rig> rig_;
  std::optional<NeutralForTakes> neutral_;
};

}  // namespace

std::string_view to_string(StageState state) { return state == StageState::built ? "built" : "up_to_date"; }

json StageRun::to_json() const {
  json out = {{"stage", stage}, {"state", std::string(to_string(state))}};
  if (!take.empty()) out["take"] = take;
  return out;
}

bool SessionBuild::up_to_date() const {
  return std::all_of(stages.begin(), stages.end(), [](const StageRun& s) { return s.state == StageState::up_to_date; });
}

BuildStageGraph list_build_stages(const fs::path& session_dir) {
  return build_stage_graph(session::read_session(session_dir));
}

StageRun run_neutral_stage(const fs::path& session_dir, const fs::path& model_dir, const BuildOptions& options) {
  return StageRunner(session_dir, model_dir, options).neutral();
}

StageRun run_take_stage(const fs::path& session_dir, const fs::path& model_dir, const BuildOptions& options,
                        const std::string& take) {
  StageRunner runner(session_dir, model_dir, options);
  if (!runner.graph().has_take(take)) {
    std::string why = "is not a take this build makes (the neutral has its own stage)";
    for (const SkippedTake& s : runner.graph().skipped)
      if (s.take == take) why = "is not built: " + s.why;
    throw Error(ErrorKind::usage, "--take", "'" + take + "' " + why + "; `facecap build --list-stages` lists the takes");
  }
  return runner.take(take, runner.take_inputs(take));
}

StageRun run_assemble_stage(const fs::path& session_dir, const fs::path& model_dir, const BuildOptions& options) {
  return StageRunner(session_dir, model_dir, options).assemble();
}

// The takes whose results are stale run side by side (each takes one core: take_stage.h); their
// inputs are checksummed first, here, so the neutral's result is read only when some take needs it.
SessionBuild build_session(const fs::path& session_dir, const fs::path& model_dir, const BuildOptions& options) {
  StageRunner runner(session_dir, model_dir, options);
  const std::vector<std::string>& takes = runner.graph().takes;
  Progress progress("build", takes.size() + 2);
  SessionBuild out;
  out.stages.push_back(runner.neutral());
  progress.step();
  std::vector<json> inputs;
  bool any_stale = false;
  for (const std::string& take : takes) {
    inputs.push_back(runner.take_inputs(take));
    any_stale = any_stale || !runner.take_is_current(take, inputs.back());
  }
  if (any_stale) runner.prepare_takes();
  std::vector<StageRun> runs(takes.size());
  rethrow_first(run_tasks_in_parallel(int(takes.size()), [&](int i) {
    runs[std::size_t(i)] = runner.take(takes[std::size_t(i)], inputs[std::size_t(i)]);
    progress.step();
  }));
  out.stages.insert(out.stages.end(), runs.begin(), runs.end());
  out.stages.push_back(runner.assemble());
  progress.step();
  return out;
}

void write_debug_pictures(const fs::path& model_dir, const fs::path& debug_dir) {
  const json record = json::parse(read_file(assemble_record_path(model_dir)));
  const json& graph = record.at("inputs").at("graph");
  std::vector<std::string> names{kNeutralName};
  for (const json& t : graph.at("takes")) names.push_back(t.get<std::string>());
  ensure_directory(debug_dir);
  std::vector<cv::Mat> textures, states;
  for (const std::string& take : names) {
    const fs::path dir = take == kNeutralName ? neutral_stage_dir(model_dir) : take_stage_dir(model_dir, take);
    write_file_atomic(debug_dir / (take + "_fit.png"), read_file(dir / "fit.png"));
    write_file_atomic(debug_dir / (take + "_depth.png"), read_file(dir / "depth.png"));
    textures.push_back(read_image(dir / "texture.png"));
    states.push_back(read_image(dir / "texel_states.png"));
  }
  write_image(debug_dir / "textures.png", draw_textures_side_by_side(names, textures, states));
}

}  // namespace facecap::fusion
