#include "facecap/console/access_policy.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>

namespace facecap::console {

std::string make_access_token() {
  std::random_device source;  // the kernel's random source on Linux
  std::string token;
  for (int i = 0; i < 4; ++i) {
    std::array<char, 9> word{};
    std::snprintf(word.data(), word.size(), "%08x", static_cast<unsigned>(source()));
    token += word.data();
  }
  return token;
}

std::vector<std::string> own_authorities(const std::string& bind_address, int port) {
  const std::string p = ":" + std::to_string(port);
  std::vector<std::string> names = {"127.0.0.1" + p, "localhost" + p, "[::1]" + p};
  const bool wildcard = bind_address == "0.0.0.0" || bind_address == "::";
  if (!wildcard && std::find(names.begin(), names.end(), bind_address + p) == names.end())
    names.push_back(bind_address.find(':') != std::string::npos ? "[" + bind_address + "]" + p : bind_address + p);
  return names;
}

AccessPolicy::AccessPolicy(std::string token, std::vector<std::string> authorities)
    : token_(std::move(token)), authorities_(std::move(authorities)) {}

bool AccessPolicy::is_own_authority(const std::string& authority) const {
  std::string lower = authority;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(authorities_.begin(), authorities_.end(), lower) != authorities_.end();
}

// Compares every character whatever the first difference is, so the time taken says nothing of
// how much of a guess was right.
bool AccessPolicy::token_matches(const std::string& candidate) const {
  if (candidate.size() != token_.size() || token_.empty()) return false;
  unsigned difference = 0;
  for (std::size_t i = 0; i < token_.size(); ++i)
    difference |= static_cast<unsigned>(candidate[i] ^ token_[i]);
  return difference == 0;
}

std::optional<Refusal> AccessPolicy::check(const RequestCredentials& r) const {
  if (!is_own_authority(r.host)) return Refusal{403, "Host '" + r.host + "' is not this console's"};
  if (!r.origin.empty()) {
    const std::string scheme = "http://";
    const bool own = r.origin.rfind(scheme, 0) == 0 && is_own_authority(r.origin.substr(scheme.size()));
    if (!own) return Refusal{403, "Origin '" + r.origin + "' is not this console's"};
  }
  if (token_matches(cookie_value(r.cookie, kTokenCookie)) || token_matches(r.header_token) ||
      token_matches(r.query_token))
    return std::nullopt;
  return Refusal{401, "the console's access token is missing or wrong (open the address the console printed)"};
}

bool AccessPolicy::has_url_token(const RequestCredentials& r) const { return token_matches(r.query_token); }

std::string AccessPolicy::token_cookie() const {
  return std::string(kTokenCookie) + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict";
}

std::string cookie_value(const std::string& header, const std::string& name) {
  std::size_t at = 0;
  while (at < header.size()) {
    const std::size_t end = std::min(header.find(';', at), header.size());
    std::size_t start = at;
    while (start < end && header[start] == ' ') ++start;
    const std::string pair = header.substr(start, end - start);
    if (pair.size() > name.size() && pair.compare(0, name.size(), name) == 0 && pair[name.size()] == '=')
      return pair.substr(name.size() + 1);
    at = end + 1;
  }
  return {};
}

}  // namespace facecap::console
