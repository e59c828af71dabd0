#pragma once
// Who may talk to the console (docs/console.md, "Security"): the console is a local web server that
// drives the rig and reads a person's face, so every request must carry the access token the
// console printed, and must be addressed to the console itself. A page on another site that the
// operator's browser opens can neither read nor drive the console: it has no token, and a DNS
// rebinding attack (another name made to resolve to 127.0.0.1) shows up as a foreign Host header.
//
// Nothing here knows HTTP's library; the server (console_server.h) hands in the headers.

#include <optional>
#include <string>
#include <vector>

namespace facecap::console {

// The cookie the page keeps the token in once the operator has opened the token URL.
inline constexpr const char* kTokenCookie = "facecap_console_token";
// The header a script (a test, curl) may give the token in instead.
inline constexpr const char* kTokenHeader = "X-Facecap-Token";

// A new random access token: 32 hex digits from the system's random source.
std::string make_access_token();

// The console's own authorities ("127.0.0.1:8080", "localhost:8080", ...) for a server bound to
// `bind_address` on `port`: the loopback names always, and the bound address when it is another.
std::vector<std::string> own_authorities(const std::string& bind_address, int port);

// What a request shows of itself.
struct RequestCredentials {
  std::string host;          // the Host header
  std::string origin;        // the Origin header, empty when absent
  std::string cookie;        // the Cookie header, empty when absent
  std::string header_token;  // kTokenHeader, empty when absent
  std::string query_token;   // the URL's ?token=, empty when absent
};

struct Refusal {
  int status = 403;  // 401: no or a wrong token; 403: a foreign Host or Origin
  std::string reason;
};

class AccessPolicy {
 public:
  AccessPolicy(std::string token, std::vector<std::string> authorities);

  const std::string& token() const { return token_; }
  // Why the request is refused, or nothing when it may proceed.
  std::optional<Refusal> check(const RequestCredentials& request) const;
  // Whether the request carries the token in its URL (the address the console printed): the
  // server answers it by setting the cookie and sending the browser to the same page without it.
  bool has_url_token(const RequestCredentials& request) const;
  // The Set-Cookie value that keeps the token: HttpOnly (no script reads it), SameSite=Strict (no
  // other site's page sends it).
  std::string token_cookie() const;

 private:
  bool is_own_authority(const std::string& authority) const;
  bool token_matches(const std::string& candidate) const;

  std::string token_;
  std::vector<std::string> authorities_;
};

// The value of cookie `name` in a Cookie header, or empty.
std::string cookie_value(const std::string& cookie_header, const std::string& name);

}  // namespace facecap::console
