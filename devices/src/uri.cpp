#include "facecap/devices/uri.h"

#include <cctype>

#include "facecap/core/error.h"

namespace facecap::devices {
namespace {

std::string percent_decode(const std::string& text, const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size() || !std::isxdigit(static_cast<unsigned char>(text[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(text[i + 2]))) {
      throw Error(ErrorKind::usage, uri, "bad percent escape in device URI");
    }
    out += static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return out;
}

std::string percent_encode(const std::string& text) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/' || c == ':') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

}  // namespace

DeviceUri parse_device_uri(const std::string& text) {
  const auto sep = text.find("://");
  if (sep == std::string::npos || sep == 0) {
    throw Error(ErrorKind::usage, text, "not a device URI (expected BACKEND://ID, e.g. sim://rig)");
  }
  DeviceUri uri;
  uri.backend = text.substr(0, sep);
  for (char c : uri.backend) {
    if (!std::islower(static_cast<unsigned char>(c)) && !std::isdigit(static_cast<unsigned char>(c))) {
      throw Error(ErrorKind::usage, text, "backend name '" + uri.backend + "' must be lower-case letters and digits");
    }
  }
  std::string rest = text.substr(sep + 3);
  const auto query_start = rest.find('?');
  uri.id = percent_decode(rest.substr(0, query_start), text);
  if (uri.id.empty()) throw Error(ErrorKind::usage, text, "device URI has no ID after '://'");
  if (query_start != std::string::npos) {
    const std::string query = rest.substr(query_start + 1);
    std::size_t start = 0;
    while (start <= query.size()) {
      const auto end = std::min(query.find('&', start), query.size());
      const std::string item = query.substr(start, end - start);
      if (!item.empty()) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0) {
          throw Error(ErrorKind::usage, text, "query item '" + item + "' is not key=value");
        }
        uri.params[percent_decode(item.substr(0, eq), text)] = percent_decode(item.substr(eq + 1), text);
      }
      start = end + 1;
    }
  }
  return uri;
}

std::string DeviceUri::to_string() const {
  std::string out = backend + "://" + percent_encode(id);
  char sep = '?';
  for (const auto& [key, value] : params) {
    out += sep + percent_encode(key) + "=" + percent_encode(value);
    sep = '&';
  }
  return out;
}

std::string DeviceUri::param(const std::string& key, const std::string& fallback) const {
  const auto it = params.find(key);
  return it == params.end() ? fallback : it->second;
}

}  // namespace facecap::devices
