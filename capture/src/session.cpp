#include "facecap/capture/session.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::capture {
namespace fs = std::filesystem;
using nlohmann::json;

const TakeRecord* SessionManifest::find(const std::string& name) const {
  for (const auto& t : takes)
    if (t.name == name) return &t;
  return nullptr;
}

FileDigest digest_file(const fs::path& root, const fs::path& relative) {
  const fs::path path = root / relative;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!fs::exists(path)) throw Error(ErrorKind::file_not_found, path.string(), "no such file");
    throw Error(ErrorKind::io, path.string(), "cannot be read");
  }
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw Error(ErrorKind::internal, "sha256", "OpenSSL digest unavailable");
  std::vector<char> buffer(1 << 16);
  std::uint64_t total = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = in.gcount();
    if (n > 0) {
      EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(n));
      total += static_cast<std::uint64_t>(n);
    }
  }
  if (in.bad()) throw Error(ErrorKind::io, path.string(), "read failed");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &len);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(two, sizeof two, "%02x", md[i]);
    hex += two;
  }
  return {relative.generic_string(), total, hex};
}

std::vector<FileDigest> digest_tree(const fs::path& root, const fs::path& relative) {
  std::vector<FileDigest> out;
  const fs::path start = root / relative;
  if (fs::is_regular_file(start)) return {digest_file(root, relative)};
  if (!fs::is_directory(start)) throw Error(ErrorKind::file_not_found, start.string(), "no such file or folder");
  for (const auto& entry : fs::recursive_directory_iterator(start))
    if (entry.is_regular_file()) out.push_back(digest_file(root, fs::relative(entry.path(), root)));
  std::sort(out.begin(), out.end(), [](const FileDigest& a, const FileDigest& b) { return a.path < b.path; });
  return out;
}

namespace {

json files_json(const std::vector<FileDigest>& files) {
  json a = json::array();
  for (const auto& f : files) a.push_back({{"path", f.path}, {"bytes", f.bytes}, {"sha256", f.sha256}});
  return a;
}

std::vector<FileDigest> files_from(const json& a, const std::string& source) {
  std::vector<FileDigest> out;
  if (!a.is_array()) throw Error(ErrorKind::malformed, source, "'files' must be a list");
  for (const auto& f : a) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("sha256") ||
        !f["sha256"].is_string() || !f.contains("bytes") || !f["bytes"].is_number_unsigned())
      throw Error(ErrorKind::malformed, source, "a file entry needs path, bytes and sha256");
    const std::string p = f["path"].get<std::string>();
    if (p.empty() || p.front() == '/' || p.find("..") != std::string::npos)
      throw Error(ErrorKind::malformed, source, "file path '" + p + "' leaves the session folder");
    out.push_back({p, f["bytes"].get<std::uint64_t>(), f["sha256"].get<std::string>()});
  }
  return out;
}

std::string string_at(const json& j, const char* key, const std::string& source) {
  if (!j.contains(key) || !j[key].is_string()) throw Error(ErrorKind::malformed, source, std::string("'") + key + "' must be a string");
  return j[key].get<std::string>();
}

}  // namespace

std::string format_session(const SessionManifest& m) {
  json j = {{"format", "facecap-session"}, {"version", SessionManifest::kVersion}, {"subject", m.subject},
            {"plan", m.plan}, {"takes", json::array()}};
  for (const auto& t : m.takes)
    j["takes"].push_back({{"name", t.name}, {"photo", t.photo}, {"scan", t.scan}, {"files", files_json(t.files)}});
  if (m.calibration) j["calibration"] = {{"path", *m.calibration}, {"files", files_json(m.calibration_files)}};
  return j.dump(2) + "\n";
}

SessionManifest read_session(const fs::path& dir) {
  const fs::path path = dir / "session.json";
  const std::string source = path.string();
  json j;
  try {
    j = json::parse(read_file(path, 64 << 20));
  } catch (const json::exception& e) {
    throw Error(ErrorKind::malformed, source, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error(ErrorKind::malformed, source, "top level must be an object");
  if (!j.contains("format") || j["format"] != "facecap-session")
    throw Error(ErrorKind::unsupported_version, source, "format is not facecap-session");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != SessionManifest::kVersion)
    throw Error(ErrorKind::unsupported_version, source, "version must be 1");
  SessionManifest m;
  m.subject = string_at(j, "subject", source);
  if (!j.contains("plan") || !j["plan"].is_array()) throw Error(ErrorKind::malformed, source, "'plan' must be a list");
  for (const auto& p : j["plan"]) {
    if (!p.is_string()) throw Error(ErrorKind::malformed, source, "'plan' entries must be names");
    m.plan.push_back(p.get<std::string>());
  }
  if (!j.contains("takes") || !j["takes"].is_array()) throw Error(ErrorKind::malformed, source, "'takes' must be a list");
  for (const auto& t : j["takes"]) {
    if (!t.is_object()) throw Error(ErrorKind::malformed, source, "a take must be an object");
    TakeRecord r{string_at(t, "name", source), string_at(t, "photo", source), string_at(t, "scan", source), {}};
    if (!t.contains("files")) throw Error(ErrorKind::malformed, source, "take '" + r.name + "' has no 'files'");
    r.files = files_from(t["files"], source);
    m.takes.push_back(std::move(r));
  }
  if (j.contains("calibration")) {
    const json& c = j["calibration"];
    if (!c.is_object()) throw Error(ErrorKind::malformed, source, "'calibration' must be an object");
    m.calibration = string_at(c, "path", source);
    if (c.contains("files")) m.calibration_files = files_from(c["files"], source);
  }
  return m;
}

SessionWriter::SessionWriter(const fs::path& dir, const std::string& subject, const std::vector<std::string>& plan)
    : dir_(dir) {
  ensure_directory(dir);
  if (fs::exists(dir / "session.json")) {
    manifest_ = read_session(dir);
    if (manifest_.plan != plan)
      throw Error(ErrorKind::inconsistent, (dir / "session.json").string(), "holds a different plan; cannot resume");
  } else {
    manifest_.subject = subject;
    manifest_.plan = plan;
    save();
  }
}

fs::path SessionWriter::take_dir(const std::string& name) const {
  const fs::path d = dir_ / "takes" / name;
  ensure_directory(d);
  return d;
}

void SessionWriter::commit_take(const std::string& name) {
  if (std::find(manifest_.plan.begin(), manifest_.plan.end(), name) == manifest_.plan.end())
    throw Error(ErrorKind::inconsistent, name, "take is not in the session's plan");
  const std::string base = "takes/" + name;
  TakeRecord r{name, base + "/photo.png", base + "/scan", digest_tree(dir_, base)};
  std::erase_if(manifest_.takes, [&](const TakeRecord& t) { return t.name == name; });
  manifest_.takes.push_back(std::move(r));
  save();
}

void SessionWriter::commit_calibration() {
  manifest_.calibration = "calibration";
  manifest_.calibration_files = digest_tree(dir_, "calibration");
  save();
}

void SessionWriter::save() const { write_file_atomic(dir_ / "session.json", format_session(manifest_)); }

std::vector<std::string> verify_session(const fs::path& dir) {
  const SessionManifest m = read_session(dir);
  std::vector<std::string> problems;
  auto check = [&](const FileDigest& f) {
    try {
      const FileDigest now = digest_file(dir, f.path);
      if (now.bytes != f.bytes || now.sha256 != f.sha256) problems.push_back(f.path + ": checksum differs from session.json");
    } catch (const Error& e) {
      problems.push_back(f.path + ": " + e.problem());
    }
  };
  for (const auto& t : m.takes) {
    if (std::find(m.plan.begin(), m.plan.end(), t.name) == m.plan.end())
      problems.push_back("take " + t.name + " is not in the plan");
    for (const auto& f : t.files) check(f);
  }
  for (const auto& f : m.calibration_files) check(f);
  return problems;
}

}  // namespace facecap::capture
