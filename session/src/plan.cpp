#include "facecap/session/plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <sstream>

#include "builtin_plans.h"
#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::session {
namespace {

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Where a node is in the plan file: every error names "PLAN.yaml:LINE".
class PlanReader {
 public:
  explicit PlanReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& problem) const { fail_at(at.Mark(), problem); }
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& problem) const {
    const std::string where = mark.is_null() ? source_ : source_ + ":" + std::to_string(mark.line + 1);
    throw Error(ErrorKind::malformed, where, problem);
  }
  int line(const YAML::Node& n) const { return n.Mark().is_null() ? 0 : n.Mark().line + 1; }

  // The keys of a mapping must be among `allowed`: a plan is written by hand, and a misspelt key
  // silently ignored would drop the setting it was meant to make.
  void only_keys(const YAML::Node& map, const std::string& what, const std::set<std::string>& allowed) const {
    for (const auto& kv : map)
      if (!allowed.count(kv.first.Scalar())) fail(kv.first, what + ": unknown key '" + kv.first.Scalar() + "'");
  }
  YAML::Node required(const YAML::Node& map, const std::string& what, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, what + ": missing '" + key + "'");
    return n;
  }
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, what + " must be a non-empty text");
    return n.Scalar();
  }
  int integer(const YAML::Node& n, const std::string& what, int lo, int hi) const {
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v) || v < lo || v > hi)
      fail(n, what + " must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }
  double number(const YAML::Node& n, const std::string& what) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) fail(n, what + " must be a number");
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& what) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, what + " must be true or false");
    return v;
  }

 private:
  std::string source_;
};

void read_qa(const PlanReader& r, const YAML::Node& map, const std::string& what, std::map<std::string, double>& qa) {
  if (!map.IsMap()) r.fail(map, what + " must be a mapping of threshold names to numbers");
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    const auto& keys = qa_threshold_keys();
    const auto it = std::find_if(keys.begin(), keys.end(), [&](const QaThresholdKey& k) { return k.name == key; });
    if (it == keys.end()) r.fail(kv.first, what + ": unknown QA threshold '" + key + "' (docs/formats.md lists them)");
    const double v = r.number(kv.second, what + " '" + key + "'");
    if (v < it->min || v > it->max)
      r.fail(kv.second, what + " '" + key + "' must be in " + format_number(it->min) + ".." + format_number(it->max));
    qa[key] = v;
  }
  const auto lo = qa.find("exposure_min"), hi = qa.find("exposure_max");
  if (lo != qa.end() && hi != qa.end() && !(lo->second < hi->second))
    r.fail(map, what + ": exposure_min must be below exposure_max");
}

CaptureKind read_captures(const PlanReader& r, const YAML::Node& n, const std::string& what) {
  const std::string v = r.text(n, what + " 'captures'");
  if (v == "photo") return CaptureKind::photo;
  if (v == "scan") return CaptureKind::scan;
  if (v == "both") return CaptureKind::both;
  r.fail(n, what + " 'captures' must be photo, scan or both, not '" + v + "'");
}

std::vector<std::string> read_facs(const PlanReader& r, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence()) r.fail(n, what + " 'facs' must be a list of action units ([AU1, AU2], or [] for none)");
  static const std::regex au("AU[0-9]{1,2}[LR]?");
  std::vector<std::string> out;
  for (const auto& unit : n) {
    const std::string u = r.text(unit, what + " 'facs' entry");
    if (!std::regex_match(u, au)) r.fail(unit, what + " 'facs': '" + u + "' is not a FACS action unit such as AU9");
    out.push_back(u);
  }
  return out;
}

PlanTake read_take(const PlanReader& r, const YAML::Node& e, int number, const std::map<std::string, double>& qa_defaults) {
  PlanTake t;
  t.line = r.line(e);
  const YAML::Node name = e["take"];
  t.name = r.text(name, "take " + std::to_string(number) + " name");
  const std::string what = "take " + std::to_string(number) + " '" + t.name + "'";
  if (!blend::find_expression(t.name)) r.fail(name, what + ": not a canonical expression name (blend/expressions.h)");
  r.only_keys(e, what, {"take", "prompt", "facs", "captures", "max_attempts", "qa"});
  const YAML::Node prompt = r.required(e, what, "prompt");
  if (!prompt.IsMap()) r.fail(prompt, what + " 'prompt' must be a mapping with en and ja");
  r.only_keys(prompt, what + " 'prompt'", {"en", "ja"});
  t.prompt_en = r.text(r.required(prompt, what + " 'prompt'", "en"), what + " 'prompt.en'");
  t.prompt_ja = r.text(r.required(prompt, what + " 'prompt'", "ja"), what + " 'prompt.ja'");
  t.facs = read_facs(r, r.required(e, what, "facs"), what);
  t.captures = read_captures(r, r.required(e, what, "captures"), what);
  t.max_attempts = r.integer(r.required(e, what, "max_attempts"), what + " 'max_attempts'", 1, 99);
  t.qa = qa_defaults;
  if (const YAML::Node qa = e["qa"]) read_qa(r, qa, what + " 'qa'", t.qa);
  return t;
}

PlanBoardCaptures read_board(const PlanReader& r, const YAML::Node& e, const std::string& where) {
  const std::string what = "board captures at the " + where;
  r.only_keys(e, what, {"board", "poses"});
  return {r.integer(r.required(e, what, "poses"), what + " 'poses'", 1, 999), r.line(e)};
}

void read_entries(const PlanReader& r, const YAML::Node& entries, const std::map<std::string, double>& qa_defaults,
                  Plan& plan) {
  if (!entries.IsSequence() || entries.size() == 0) r.fail(entries, "'entries' must be a non-empty list");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const YAML::Node e = entries[i];
    if (!e.IsMap()) r.fail(e, "entry " + std::to_string(i + 1) + " must be a mapping (take: or board:)");
    if (const YAML::Node board = e["board"]) {
      const std::string where = r.text(board, "entry " + std::to_string(i + 1) + " 'board'");
      const bool first = i == 0, last = i + 1 == entries.size();
      if (where == "start" && first && !plan.board_start) plan.board_start = read_board(r, e, where);
      else if (where == "end" && last && !plan.board_end) plan.board_end = read_board(r, e, where);
      else r.fail(board, "entry " + std::to_string(i + 1) + ": board captures are 'start' (the first entry) or 'end' (the last)");
      continue;
    }
    if (!e["take"]) r.fail(e, "entry " + std::to_string(i + 1) + ": missing 'take' (or 'board')");
    PlanTake t = read_take(r, e, static_cast<int>(plan.takes.size()) + 1, qa_defaults);
    if (!seen.insert(t.name).second) r.fail(e["take"], "take '" + t.name + "' is listed twice");
    plan.takes.push_back(std::move(t));
  }
  if (plan.takes.empty()) r.fail(entries, "the plan has no takes");
}

}  // namespace

std::string_view to_string(CaptureKind kind) {
  switch (kind) {
    case CaptureKind::photo: return "photo";
    case CaptureKind::scan: return "scan";
    case CaptureKind::both: break;
  }
  return "both";
}

const std::vector<QaThresholdKey>& qa_threshold_keys() {
  static const std::vector<QaThresholdKey> keys{
      {"face_sharpness_min", 0, 1e6},      // variance of the Laplacian over the face, grey levels²
      {"clipped_share_max", 0, 1},         // share of face pixels at full scale
      {"range_coverage_min", 0, 1},        // share of the face with a range point
      {"exposure_min", 0, 1},              // the face's median level, share of full scale
      {"exposure_max", 0, 1},
      {"photo_scan_motion_max", 0, 0.1},   // head motion between photo and scan at the face, metres
  };
  return keys;
}

const PlanTake* Plan::find(const std::string& take) const {
  for (const auto& t : takes)
    if (t.name == take) return &t;
  return nullptr;
}

std::vector<std::string> Plan::take_names() const {
  std::vector<std::string> out;
  for (const auto& t : takes) out.push_back(t.name);
  return out;
}

Plan parse_plan(const std::string& text, const std::string& source) {
  const PlanReader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.fail_at(e.mark, "not YAML: " + e.msg);
  }
  if (!root.IsMap()) r.fail(root, "the top level must be a mapping (format, version, name, entries)");
  r.only_keys(root, "plan", {"format", "version", "name", "requires_consent", "qa_defaults", "entries"});
  const YAML::Node format = r.required(root, "plan", "format");
  if (!format.IsScalar() || format.Scalar() != "facecap-plan")
    throw Error(ErrorKind::unsupported_version, source + ":" + std::to_string(r.line(format)),
                "'format' must be facecap-plan");
  const YAML::Node version = r.required(root, "plan", "version");
  if (!version.IsScalar() || version.Scalar() != std::to_string(Plan::kVersion))
    throw Error(ErrorKind::unsupported_version, source + ":" + std::to_string(r.line(version)),
                "'version' must be " + std::to_string(Plan::kVersion) + ", this build reads no other");
  Plan plan;
  plan.name = r.text(r.required(root, "plan", "name"), "'name'");
  if (const YAML::Node consent = root["requires_consent"]) plan.requires_consent = r.boolean(consent, "'requires_consent'");
  std::map<std::string, double> qa_defaults;
  if (const YAML::Node qa = root["qa_defaults"]) read_qa(r, qa, "'qa_defaults'", qa_defaults);
  read_entries(r, r.required(root, "plan", "entries"), qa_defaults, plan);
  return plan;
}

Plan read_plan(const std::filesystem::path& path) {
  return parse_plan(read_file(path, 1u << 20), path.string());
}

std::vector<std::string> builtin_plan_names() {
  std::vector<std::string> out;
  for (const auto& p : detail::builtin_plans()) out.push_back(p.name);
  return out;
}

const std::string& builtin_plan_text(const std::string& name) {
  for (const auto& p : detail::builtin_plans())
    if (p.name == name) return p.text;
  throw Error(ErrorKind::usage, "plan '" + name + "'", "is not a built-in plan (default, japanese_visemes, quick)");
}

Plan builtin_plan(const std::string& name) {
  return parse_plan(builtin_plan_text(name), "fixtures/plans/" + name + ".yaml");
}

std::vector<std::string> default_take_names() { return builtin_plan("default").take_names(); }

}  // namespace facecap::session
